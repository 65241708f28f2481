#pragma once
// Private to src/tremor: the contiguous parts of a recording between its time gaps. (A shared
// helper in core is planned; this one stays internal until then.)

#include <Eigen/Core>
#include <vector>

namespace mova::tremor::detail {

/// A step longer than this many median periods is a gap (the readers' default,
/// io::TimingOptions::gap_periods): nothing is computed across it.
inline constexpr double kGapPeriods = 5.0;

/// The messages of the warnings `spectra_only` and `no_gyroscope` (analyse_tremor() and its
/// streamed spectra give the same).
inline constexpr const char* kSpectraOnlyMessage =
    "only the spectra were asked for (spectra only): no cycles, d_mean, d_std, d_95, tremor "
    "frequency or postural amplitude";
inline constexpr const char* kNoGyroscopeMessage =
    "no gyroscope: only the spectral analysis is possible; d_mean, d_std, d_95, the tremor "
    "frequency and the postural displacement amplitude are not computed. The time-domain "
    "tremor signal (8.4) needs the phone's orientation at every sample to remove gravity "
    "from the acceleration: on its way to the ear the phone turns by tens of degrees, and "
    "from the accelerometer alone that turn of gravity (up to 9.8 m/s^2) cannot be told "
    "apart from the movement; in a held phone a tilt tremor of 1 degree alone puts 0.17 "
    "m/s^2 of gravity into the band";
inline constexpr const char* kGyroscopeConstantMessage =
    "the gyroscope reads the same value at every sample (disconnected or not recorded): it "
    "is treated as absent";
inline constexpr double kOverflowLimit = 1e150;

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
