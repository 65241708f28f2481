#include "mova/sysid/metrics.hpp"

#include <cmath>

#include "mova/core/error.hpp"

namespace mova::sysid {

FitMetrics fit_metrics(const Eigen::Ref<const Eigen::MatrixXd>& truth,
                       const Eigen::Ref<const Eigen::MatrixXd>& estimate) {
  if (truth.rows() != estimate.rows() || truth.cols() != estimate.cols() || truth.rows() == 0) {
    throw InputError("fit metrics need two equal-sized, non-empty signals", {},
                     "compare signals sampled at the same instants");
  }
  FitMetrics out{Eigen::VectorXd(truth.cols()), Eigen::VectorXd(truth.cols())};
  for (Eigen::Index c = 0; c < truth.cols(); ++c) {
    const double err = (truth.col(c) - estimate.col(c)).norm();
    const double spread = (truth.col(c).array() - truth.col(c).mean()).matrix().norm();
    out.rmse(c) = err / std::sqrt(static_cast<double>(truth.rows()));  // (7.8)
    out.fit_pct(c) = 100.0 * (1.0 - err / spread);                     // (7.9)
  }
  return out;
}

}  // namespace mova::sysid
