#pragma once
// Private to src/tremor: the contiguous parts of a recording between its time gaps. (A shared
// helper in core is planned; this one stays internal until then.)

#include <Eigen/Core>
#include <vector>

namespace mova::tremor::detail {

/// A half-open sample range [begin, end).
struct IndexRange {
  Eigen::Index begin = 0;
  Eigen::Index end = 0;
};

/// The median time step [s] of t_s (at least 2 samples).
double median_step_s(const Eigen::VectorXd& t_s);

/// The contiguous parts of t_s: a new part starts after every step longer than gap_periods
/// median steps (the readers' notion of a gap, io::TimingOptions). One part for fewer than 2
/// samples.
std::vector<IndexRange> contiguous_parts(const Eigen::VectorXd& t_s, double gap_periods);

}  // namespace mova::tremor::detail
