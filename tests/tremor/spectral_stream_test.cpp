// The tremor spectra fed in blocks (TremorSpectraStream) and the spectra-only analysis read
// from a file in blocks (analyse_tremor_spectra_streamed) against the whole-recording
// tremor_spectra() and analyse_tremor(), on the simulated phone task (sim/phone_task.hpp).

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "../test_support.hpp"
#include "mova/core/error.hpp"
#include "mova/io/reader.hpp"
#include "mova/io/recording_stream.hpp"
#include "mova/io/writer.hpp"
#include "mova/sim/phone_task.hpp"
#include "mova/tremor/analysis.hpp"
#include "mova/tremor/analysis_stream.hpp"
#include "mova/tremor/spectral.hpp"

namespace mova {
namespace {

using test::TempDir;

Recording phone_task(std::uint64_t seed) {
  sim::PhoneTaskOptions task;
  task.seed = seed;
  sim::SimulationOptions so;
  so.seed = seed + 100;
  Recording rec = sim::simulate_phone_task(task, so).sim.recording;
  rec.extra.clear();  // the truth columns
  return rec;
}

// Rows [begin, begin + n) of an IMU's samples.
ImuSamples rows(const ImuSamples& imu, Eigen::Index begin, Eigen::Index n) {
  ImuSamples out = imu;
  for (Samples3* m : {&out.acc, &out.gyr, &out.mag}) {
    if (m->rows() > 0) *m = m->middleRows(begin, n).eval();
  }
  return out;
}

// The streamed spectra equal the whole-recording ones to rounding: every PSD value within
// 1e-12 of the axis's largest, the band power within 1e-12 relative, the same dominant bin.
void expect_same_spectra(const tremor::SpectralResult& streamed,
                         const tremor::SpectralResult& whole) {
  ASSERT_EQ(streamed.axes.size(), whole.axes.size());
  EXPECT_EQ(streamed.rate_hz, whole.rate_hz);
  for (std::size_t axis = 0; axis < whole.axes.size(); ++axis) {
    const tremor::AxisSpectrum& s = streamed.axes[axis];
    const tremor::AxisSpectrum& w = whole.axes[axis];
    EXPECT_EQ(s.name, w.name);
    ASSERT_EQ(s.spectrum.psd.size(), w.spectrum.psd.size());
    EXPECT_EQ(s.spectrum.segments, w.spectrum.segments);
    const double peak = w.spectrum.psd.maxCoeff();
    EXPECT_GT(peak, 0.0);
    EXPECT_LE((s.spectrum.psd - w.spectrum.psd).cwiseAbs().maxCoeff(), 1e-12 * peak) << s.name;
    EXPECT_NEAR(s.power, w.power, 1e-12 * w.power) << s.name;
    EXPECT_EQ(s.dominant_frequency_hz, w.dominant_frequency_hz) << s.name;
  }
}

TEST(TremorSpectraStream, BlocksOfAnyLengthEqualTheWholeRecordingSpectra) {
  const Recording rec = phone_task(3);
  const double rate_hz = 100.0;
  const tremor::SpectralResult whole = tremor::tremor_spectra(rec.imu(), rate_hz);
  ASSERT_EQ(whole.axes.size(), 6u);
  for (const Eigen::Index block :
       {Eigen::Index{1}, Eigen::Index{7}, Eigen::Index{1000}, rec.size()}) {
    tremor::TremorSpectraStream stream(true);
    for (Eigen::Index k = 0; k < rec.size(); k += block) {
      stream.add_to_trend(rows(rec.imu(), k, std::min(block, rec.size() - k)));
    }
    stream.begin_spectra(rate_hz);
    for (Eigen::Index k = 0; k < rec.size(); k += block) {
      stream.add(rows(rec.imu(), k, std::min(block, rec.size() - k)));
    }
    expect_same_spectra(stream.result(), whole);
  }
}

TEST(TremorSpectraStream, RefusesPassesThatDoNotMatch) {
  const Recording rec = phone_task(3);
  tremor::TremorSpectraStream stream(true);
  EXPECT_THROW(stream.add(rec.imu()), ConfigError);  // before begin_spectra()
  stream.add_to_trend(rows(rec.imu(), 0, 1000));
  stream.begin_spectra(100.0);
  stream.add(rows(rec.imu(), 0, 600));
  EXPECT_THROW(static_cast<void>(stream.result()), InputError);   // 600 of 1000 samples
  EXPECT_THROW(stream.add(rows(rec.imu(), 0, 600)), InputError);  // 1200 of 1000
  EXPECT_THROW(tremor::TremorSpectraStream(true).begin_spectra(20.0), ConfigError);  // band > fs/2
}

// analyse_tremor_spectra_streamed over a CSV file of the recording, in blocks of `block`.
std::optional<tremor::TremorAnalysis> streamed(const std::filesystem::path& path,
                                               const tremor::TremorOptions& options,
                                               Eigen::Index block,
                                               tremor::StreamedRecording* seen = nullptr) {
  io::ReadOptions read;
  read.allow_gaps = true;  // as mova tremor reads: the analysis handles the gaps
  return tremor::analyse_tremor_spectra_streamed(
      [&path, read, block] { return io::RecordingStream(path, read, block); }, options, seen);
}

void expect_same_warnings(const tremor::TremorAnalysis& a, const tremor::TremorAnalysis& b) {
  ASSERT_EQ(a.warnings.size(), b.warnings.size());
  for (std::size_t i = 0; i < a.warnings.size(); ++i) {
    EXPECT_EQ(a.warnings[i].code, b.warnings[i].code);
    EXPECT_EQ(a.warnings[i].message, b.warnings[i].message);
  }
}

TEST(TremorSpectraStreamed, SpectraOnlyAnalysisOfAFileEqualsTheWholeRecordingOne) {
  const TempDir dir;
  const auto path = dir / "task.csv";
  io::write_recording_csv(path, phone_task(5));
  const Recording rec = io::read_recording(path);  // the values the file holds
  tremor::TremorOptions options;
  options.spectra_only = true;
  const tremor::TremorAnalysis whole = tremor::analyse_tremor(rec, options);
  for (const Eigen::Index block : {Eigen::Index{7}, Eigen::Index{1000}, Eigen::Index{1} << 16}) {
    tremor::StreamedRecording seen;
    const auto s = streamed(path, options, block, &seen);
    ASSERT_TRUE(s.has_value()) << "block " << block;
    expect_same_spectra(s->spectral, whole.spectral);
    expect_same_warnings(*s, whole);
    EXPECT_EQ(s->warnings.front().code, "spectra_only");
    EXPECT_FALSE(s->time_domain);
    EXPECT_FALSE(s->resampled_hz.has_value());
    EXPECT_EQ(s->rate_hz, whole.rate_hz);
    EXPECT_EQ(seen.samples, rec.size());
    EXPECT_EQ(seen.first_block.size(), std::min(block, rec.size()));
  }
  // With its gyroscope and no spectra_only, the time domain needs the whole recording.
  EXPECT_FALSE(streamed(path, tremor::TremorOptions{}, 1000).has_value());
}

TEST(TremorSpectraStreamed, AccelerometerOnlyRecordingStreamsAndGapsGoToTheWholePath) {
  const TempDir dir;
  Recording rec = phone_task(6);
  rec.imu().gyr.resize(0, 3);
  rec.imu().mag.resize(0, 3);
  const auto path = dir / "acc.csv";
  io::write_recording_csv(path, rec);
  const Recording read = io::read_recording(path);
  const tremor::TremorAnalysis whole = tremor::analyse_tremor(read);
  const auto s = streamed(path, tremor::TremorOptions{}, 1000);
  ASSERT_TRUE(s.has_value());
  expect_same_spectra(s->spectral, whole.spectral);
  expect_same_warnings(*s, whole);
  EXPECT_EQ(s->warnings.back().code, "no_gyroscope");

  // A 3 s gap: the contiguous parts are resampled and pooled by analyse_tremor(); the streamed
  // path declines.
  Recording gapped = rec;
  const Eigen::Index cut = 1000;
  const Eigen::Index n = rec.size();
  gapped.t_s.tail(n - cut).array() += 3.0;
  io::write_recording_csv(dir / "gapped.csv", gapped);
  EXPECT_FALSE(streamed(dir / "gapped.csv", tremor::TremorOptions{}, 1000).has_value());
  // Irregular time stamps (one step 0.5 % long) are resampled: declined too.
  Recording irregular = rec;
  irregular.t_s.tail(n - cut).array() += 0.00005;
  io::write_recording_csv(dir / "irregular.csv", irregular);
  EXPECT_FALSE(streamed(dir / "irregular.csv", tremor::TremorOptions{}, 1000).has_value());
}

}  // namespace
}  // namespace mova
