#include "mova/tremor/analysis_stream.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "parts.hpp"

namespace mova::tremor {
namespace {

// Whether every sample of a block can enter the spectra as analyse_tremor() would take it:
// finite, its square finite, in SI units. Anything else goes to the whole-recording analysis,
// which drops, refuses or names it.
bool usable(const ImuSamples& imu) {
  if (imu.acc_unit != AccUnit::kMetersPerSecond2) return false;
  if (imu.has_gyr() && imu.gyr_unit != GyrUnit::kRadPerSecond) return false;
  // A magnetometer with gaps of its own is left out by the CLI, with a note: the whole path.
  for (const Samples3* m : {&imu.acc, &imu.gyr, &imu.mag}) {
    if (m->rows() == 0) continue;
    if (!m->allFinite()) return false;
    if (m != &imu.mag && m->cwiseAbs().maxCoeff() > detail::kOverflowLimit) return false;
  }
  return true;
}

// The time stamps' statistics that decide analyse_tremor()'s resampling and parts.
struct StepStatistics {
  Eigen::Index samples = 0;
  double first_s = 0.0;
  double last_s = 0.0;
  double min_step_s = std::numeric_limits<double>::infinity();
  double max_step_s = 0.0;

  void add(const Eigen::VectorXd& t_s) {
    for (Eigen::Index k = 0; k < t_s.size(); ++k, ++samples) {
      if (samples == 0) {
        first_s = t_s(k);
      } else {
        const double step = t_s(k) - last_s;
        min_step_s = std::min(min_step_s, step);
        max_step_s = std::max(max_step_s, step);
      }
      last_s = t_s(k);
    }
  }
};

}  // namespace

std::optional<TremorAnalysis> analyse_tremor_spectra_streamed(const RecordingStreamOpener& open,
                                                              const TremorOptions& options,
                                                              StreamedRecording* seen) {
  options.validate();
  // Pass 1: the time stamps, the gyroscope's range and each axis's linear trend.
  io::RecordingStream first_pass = open();
  Recording block;
  if (!first_pass.next(block) || block.imus.empty() || !block.imu().has_acc()) return std::nullopt;
  const bool has_gyr = block.imu().has_gyr();
  if (has_gyr && !options.spectra_only) return std::nullopt;  // the time domain needs it all
  Recording first_block = block;
  StepStatistics steps;
  Eigen::RowVector3d gyr_min =
      Eigen::RowVector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::RowVector3d gyr_max = -gyr_min;
  TremorSpectraStream spectra(has_gyr, options.spectral);
  do {
    const ImuSamples& imu = block.imu();
    if (imu.has_gyr() != has_gyr || !usable(imu)) return std::nullopt;
    steps.add(block.t_s);
    if (has_gyr && imu.gyr.rows() > 0) {
      gyr_min = gyr_min.cwiseMin(imu.gyr.colwise().minCoeff());
      gyr_max = gyr_max.cwiseMax(imu.gyr.colwise().maxCoeff());
    }
    spectra.add_to_trend(imu);
  } while (first_pass.next(block));

  // The decisions analyse_tremor() makes on the whole recording, from the statistics: resample
  // when a step deviates from the mean step by more than max_step_deviation_rel (the largest
  // deviation is that of the shortest or the longest step), or when another rate is asked for;
  // parts when a step exceeds kGapPeriods median steps, which no step does when the longest is
  // within kGapPeriods of the shortest.
  const Eigen::Index n = steps.samples;
  if (n < 2) return std::nullopt;
  const double mean_step = (steps.last_s - steps.first_s) / static_cast<double>(n - 1);
  const double irregular = std::max(std::abs(steps.max_step_s - mean_step) / mean_step,
                                    std::abs(steps.min_step_s - mean_step) / mean_step);
  if (irregular > options.signal.max_step_deviation_rel) return std::nullopt;
  const double rate_hz = static_cast<double>(n - 1) / (steps.last_s - steps.first_s);
  const bool same_rate = std::abs(rate_hz - options.resample_rate_hz) <= 1e-6 * rate_hz;
  if (options.resample_rate_hz != 0.0 && !same_rate) return std::nullopt;
  if (steps.max_step_s > detail::kGapPeriods * steps.min_step_s) return std::nullopt;
  const Eigen::Index segment = options.spectral.welch.segment_samples > 0
                                   ? options.spectral.welch.segment_samples
                                   : std::lround(2.0 * rate_hz);
  if (n < segment) return std::nullopt;

  // Pass 2: the spectra, each block detrended by pass 1's line.
  spectra.begin_spectra(rate_hz);
  io::RecordingStream second_pass = open();
  while (second_pass.next(block)) {
    if (block.imus.empty() || !usable(block.imu())) {
      throw InputError("the recording changed between the two passes of the streamed spectra",
                       Location{first_block.provenance.source, {}, {}, {}, {}},
                       "do not write to the file while it is analysed");
    }
    spectra.add(block.imu());
  }

  TremorAnalysis out;
  out.voluntary_filter = options.signal.voluntary_filter;
  out.rate_hz = rate_hz;
  const bool gyr_constant = has_gyr && (gyr_max - gyr_min).maxCoeff() == 0.0;
  if (gyr_constant) {
    out.warnings.push_back(TremorWarning{"gyroscope_constant", detail::kGyroscopeConstantMessage});
  }
  out.spectral = spectra.result();
  if (gyr_constant) out.spectral.axes.resize(3);
  if (options.spectra_only) {
    out.warnings.push_back(TremorWarning{"spectra_only", detail::kSpectraOnlyMessage});
  } else {
    out.warnings.push_back(TremorWarning{"no_gyroscope", detail::kNoGyroscopeMessage});
  }
  if (seen != nullptr) {
    seen->samples = n;
    seen->notes = second_pass.notes();
    seen->first_block = std::move(first_block);
  }
  return out;
}

}  // namespace mova::tremor
