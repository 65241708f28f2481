// How well a model's response matches the measurements, as JSON (see
// mova/sysid/metrics_json.hpp).

#include "mova/sysid/metrics_json.hpp"

#include <nlohmann/json.hpp>
#include <string>

#include "../core/json_arrays.hpp"
#include "mova/core/error.hpp"

namespace mova::sysid {

namespace {

nlohmann::json numbers_or_null(const Eigen::VectorXd& v) {
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(detail::finite_or_null(v(i)));
  return out;
}

void require_matching(const ModelResponse& r, const Eigen::Ref<const Eigen::MatrixXd>& measured) {
  if (measured.rows() != r.output.rows() || measured.cols() != r.output.cols() || r.init < 0 ||
      r.init >= measured.rows()) {
    throw InputError("the measured output (" + std::to_string(measured.rows()) + " × " +
                         std::to_string(measured.cols()) + ") does not match the response (" +
                         std::to_string(r.output.rows()) + " × " + std::to_string(r.output.cols()) +
                         ", init " + std::to_string(r.init) + ")",
                     {}, "score the response against the output it was computed from");
  }
}

// RMSE and FIT over the rows the response computed itself: [init, N).
FitMetrics response_fit(const ModelResponse& r, const Eigen::Ref<const Eigen::MatrixXd>& measured) {
  require_matching(r, measured);
  const Eigen::Index n = measured.rows() - r.init;
  return fit_metrics(measured.bottomRows(n), r.output.bottomRows(n));
}

}  // namespace

nlohmann::json to_json(const FitMetrics& fit) {
  return {{"rmse", numbers_or_null(fit.rmse)}, {"fit", numbers_or_null(fit.fit_pct)}};
}

nlohmann::json to_json(const ModelResponse& response,
                       const Eigen::Ref<const Eigen::MatrixXd>& measured) {
  require_matching(response, measured);
  nlohmann::json out;
  out["samples"] = measured.rows();
  out["init"] = response.init;
  out["clamped"] = response.clamped;
  if (response.diverged_at >= 0) {
    // From the divergence on the output is NaN: no metric means anything.
    out["rmse"] = nullptr;
    out["fit"] = nullptr;
    out["diverged_at"] = response.diverged_at;
    return out;
  }
  out.update(to_json(response_fit(response, measured)));
  out["diverged_at"] = nullptr;
  return out;
}

nlohmann::json validation_to_json(const ModelResponse& free_run, const ModelResponse& one_step,
                                  const Eigen::Ref<const Eigen::MatrixXd>& measured) {
  nlohmann::json out = to_json(free_run, measured);
  const nlohmann::json step = to_json(response_fit(one_step, measured));
  out["one_step_rmse"] = step["rmse"];
  out["one_step_fit"] = step["fit"];
  out["one_step_clamped"] = one_step.clamped;
  return out;
}

}  // namespace mova::sysid
