// The whole tremor analysis (Paper IV, thesis chapter 8) on simulated recordings of the task
// (sim/phone_task.hpp): cycle segmentation and hands, recovery of the true severity, and the bad
// inputs a real recording brings (no rest, open cycles, a cycle shorter than the Savitzky-Golay
// window, a radius too small, no magnetometer, no gyroscope, irregular sampling).

#include "mova/tremor/analysis.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "mova/core/error.hpp"
#include "mova/sim/phone_task.hpp"

namespace mova {
namespace {

using tremor::Hand;

sim::PhoneTaskRecording simulate(std::uint64_t seed, bool with_mag = true) {
  sim::PhoneTaskOptions task;
  task.seed = seed;
  task.right.amplitude_min_mm = 1.5;
  task.right.amplitude_max_mm = 4.0;
  task.left.amplitude_min_mm = 2.0;
  task.left.amplitude_max_mm = 5.0;
  sim::SimulationOptions so;
  so.with_mag = with_mag;
  so.seed = seed + 100;
  return sim::simulate_phone_task(task, so);
}

// The truth to compare with: the thesis' chain on the true tremor projected onto the plane
// perpendicular to the true voluntary velocity, over the held samples of one hand's cycles.
tremor::MarkovResult true_chain(const sim::PhoneTaskTruth& truth, Hand hand) {
  return tremor::estimate_markov_chain(truth.held_amplitudes(hand));
}

bool has_warning(const std::vector<std::string>& warnings, const std::string& text) {
  return std::any_of(warnings.begin(), warnings.end(),
                     [&](const std::string& w) { return w.find(text) != std::string::npos; });
}

bool has_warning(const std::vector<tremor::TremorWarning>& warnings, const std::string& text) {
  return std::any_of(warnings.begin(), warnings.end(), [&](const tremor::TremorWarning& w) {
    return w.message.find(text) != std::string::npos;
  });
}

TEST(TremorCycles, FindsTheSixCyclesAndTheirLiftOffWithinATenthOfASecond) {
  const sim::PhoneTaskRecording s = simulate(1);
  const tremor::CycleSegmentation seg = tremor::find_movement_cycles(s.sim.recording);
  ASSERT_EQ(seg.cycles.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    // Lift-off is found from the first sample that departs from the rest by 6 sigma: the
    // tremor fades in over 0.3 s and the path starts as (pi tau)^4, so a few samples late.
    EXPECT_NEAR(seg.cycles[i].held_start_s, s.task.cycles[i].start_s, 0.1) << "cycle " << i;
    EXPECT_NEAR(seg.cycles[i].held_end_s, s.task.cycles[i].end_s, 0.1) << "cycle " << i;
    // The integration span keeps rest at both ends (rest_margin_s = 0.6 s, at most half the
    // 4 s rest), so that the Savitzky-Golay window's ends fall on the table.
    EXPECT_LT(seg.cycles[i].start_s, s.task.cycles[i].start_s - 0.5);
    EXPECT_GT(seg.cycles[i].end_s, s.task.cycles[i].end_s + 0.5);
    EXPECT_LT(seg.cycles[i].pose_change_deg, 1.0);  // put back where it was lifted from
  }
  EXPECT_TRUE(seg.warnings.empty()) << seg.warnings.front();
}

TEST(TremorCycles, HandsByBlocksPerCycleOrRefusedWhenTheyDoNotFit) {
  std::vector<tremor::MovementCycle> cycles(6);
  tremor::assign_hands(cycles, tremor::parse_hands("right,left"));
  EXPECT_EQ(cycles[2].hand, Hand::kRight);
  EXPECT_EQ(cycles[3].hand, Hand::kLeft);
  tremor::assign_hands(cycles, tremor::parse_hands("left"));
  EXPECT_EQ(cycles[5].hand, Hand::kLeft);
  tremor::assign_hands(cycles, tremor::parse_hands("r,r,l,l,l,r"));
  EXPECT_EQ(cycles[5].hand, Hand::kRight);
  std::vector<tremor::MovementCycle> seven(7);  // thesis DBS1: four repetitions with one hand
  EXPECT_THROW(tremor::assign_hands(seven, tremor::parse_hands("right,left")), InputError);
  EXPECT_THROW((void)tremor::parse_hands("right,centre"), ConfigError);
  EXPECT_EQ(tremor::parse_hands(" Right,\tLEFT ")[1], Hand::kLeft);
  EXPECT_THROW((void)tremor::parse_time_ranges("3:2"), ConfigError);
  EXPECT_THROW((void)tremor::parse_time_ranges("1:2,x"), ConfigError);
  const auto ranges = tremor::parse_time_ranges("1.5:4, 6:9.25");
  ASSERT_EQ(ranges.size(), 2u);
  EXPECT_DOUBLE_EQ(ranges[1].end_s, 9.25);
}

TEST(TremorCycles, RangesThatStartWhileMovingDoNotClose) {
  const sim::PhoneTaskRecording s = simulate(1);
  const auto& c = s.task.cycles;
  const tremor::CycleSegmentation ok = tremor::cycles_from_ranges(
      s.sim.recording,
      {{c[0].start_s - 1.0, c[0].end_s + 1.0}, {c[1].start_s - 1.0, c[1].end_s + 1.0}});
  EXPECT_TRUE(ok.warnings.empty());
  EXPECT_NEAR(ok.cycles[1].held_start_s, c[1].start_s, 0.1);
  const double mid = 0.5 * (c[0].start_s + c[0].end_s);
  const tremor::CycleSegmentation open =
      tremor::cycles_from_ranges(s.sim.recording, {{mid, c[0].end_s + 1.0}});
  EXPECT_TRUE(has_warning(open.warnings, "does not close"));
  EXPECT_THROW((void)tremor::cycles_from_ranges(s.sim.recording, {{-5.0, 3.0}}), InputError);
  EXPECT_THROW((void)tremor::cycles_from_ranges(s.sim.recording, {{10.0, 20.0}, {15.0, 25.0}}),
               InputError);
}

TEST(TremorCycles, NoRestAndAnOpenEndAreReported) {
  const sim::PhoneTaskRecording s = simulate(1);
  // Cut the recording in the middle of the last cycle: that movement does not close.
  const auto& last = s.task.cycles.back();
  Recording cut = s.sim.recording;
  const auto keep = static_cast<Eigen::Index>(0.5 * (last.start_s + last.end_s) * 100.0);
  cut.t_s.conservativeResize(keep);
  for (auto* m : {&cut.imu().acc, &cut.imu().gyr, &cut.imu().mag}) m->conservativeResize(keep, 3);
  cut.extra.clear();
  const tremor::CycleSegmentation seg = tremor::find_movement_cycles(cut);
  EXPECT_EQ(seg.cycles.size(), 5u);
  EXPECT_TRUE(has_warning(seg.warnings, "ends while the phone moves"));
  // Only the movement of the first cycle, never at rest for a second.
  Recording moving = s.sim.recording;
  const auto b = static_cast<Eigen::Index>((s.task.cycles[0].start_s + 0.3) * 100.0);
  const Eigen::Index n = static_cast<Eigen::Index>((s.task.cycles[0].end_s - 0.3) * 100.0) - b;
  moving.t_s = moving.t_s.segment(b, n).eval();
  for (auto* m : {&moving.imu().acc, &moving.imu().gyr, &moving.imu().mag})
    *m = m->middleRows(b, n).eval();
  moving.extra.clear();
  EXPECT_THROW((void)tremor::find_movement_cycles(moving), InputError);
  // The whole analysis goes on (a held phone is a valid recording): the spectra, a warning that
  // says why there is no severity, and the postural tremor of the held phone instead.
  const tremor::TremorAnalysis a = tremor::analyse_tremor(moving);
  EXPECT_FALSE(a.time_domain);
  EXPECT_EQ(a.spectral.axes.size(), 6u);
  ASSERT_FALSE(a.warnings.empty());
  EXPECT_TRUE(std::any_of(a.warnings.begin(), a.warnings.end(),
                          [](const tremor::TremorWarning& w) { return w.code == "no_cycles"; }));
  EXPECT_TRUE(has_warning(a.warnings, "never at rest"));
  EXPECT_TRUE(a.postural.has_value());
}

// The recording with every rest between cycles cut to `rest_s` (samples removed from the middle
// of each rest, the time stamps kept regular).
Recording with_short_rests(const sim::PhoneTaskRecording& s, double rest_s) {
  const Recording& rec = s.sim.recording;
  std::vector<Eigen::Index> keep;
  for (Eigen::Index k = 0; k < rec.size(); ++k) {
    bool drop = false;
    for (std::size_t c = 0; c + 1 < s.task.cycles.size(); ++c) {
      const double gap_start = s.task.cycles[c].end_s;
      const double gap_end = s.task.cycles[c + 1].start_s;
      const double mid = 0.5 * (gap_start + gap_end);
      const double cut = 0.5 * (gap_end - gap_start - rest_s);
      if (std::abs(rec.t_s(k) - mid) < cut) drop = true;
    }
    if (!drop) keep.push_back(k);
  }
  Recording out = rec;
  const auto n = static_cast<Eigen::Index>(keep.size());
  out.t_s = Eigen::VectorXd::LinSpaced(n, 0.0, static_cast<double>(n - 1) * 0.01);
  for (auto* m : {&out.imu().acc, &out.imu().gyr, &out.imu().mag}) {
    const Samples3 all = *m;
    m->resize(n, 3);
    for (Eigen::Index i = 0; i < n; ++i) m->row(i) = all.row(keep[static_cast<std::size_t>(i)]);
  }
  out.extra.clear();
  return out;
}

TEST(TremorCycles, RestsOfOneSecondAndAQuarterStillSeparateTheCycles) {
  // A patient who puts the phone down only briefly: 1.25 s on the table between lifts.
  const sim::PhoneTaskRecording s = simulate(1);
  const tremor::CycleSegmentation seg = tremor::find_movement_cycles(with_short_rests(s, 1.25));
  EXPECT_EQ(seg.cycles.size(), 6u);
  for (const auto& c : seg.cycles) EXPECT_LT(c.held_end_s - c.held_start_s, 6.5);
}

TEST(TremorAnalysis, AConstantGyroscopeIsTreatedAsAbsent) {
  Recording rec = simulate(1).sim.recording;
  rec.imu().gyr.setZero();
  const tremor::TremorAnalysis a = tremor::analyse_tremor(rec);
  EXPECT_FALSE(a.time_domain);
  EXPECT_TRUE(has_warning(a.warnings, "same value at every sample"));
  EXPECT_EQ(a.spectral.axes.size(), 3u);
}

TEST(TremorAnalysis, ARecordingThatStartsMidMovementUsesTheFirstRest) {
  const sim::PhoneTaskRecording s = simulate(1);
  // Start in the middle of the first cycle.
  const auto b =
      static_cast<Eigen::Index>(0.5 * (s.task.cycles[0].start_s + s.task.cycles[0].end_s) * 100.0);
  Recording rec = s.sim.recording;
  const Eigen::Index n = rec.size() - b;
  rec.t_s = (rec.t_s.tail(n).array() + 1000.0).matrix().eval();  // a clock that is not at 0
  for (auto* m : {&rec.imu().acc, &rec.imu().gyr, &rec.imu().mag}) *m = m->bottomRows(n).eval();
  rec.extra.clear();
  tremor::TremorOptions o;
  o.bootstrap.resamples = 50;
  const tremor::TremorAnalysis a = tremor::analyse_tremor(rec, o);
  EXPECT_TRUE(a.time_domain);
  EXPECT_EQ(a.cycles.size(), 5u);
  EXPECT_TRUE(has_warning(a.warnings, "starts while the phone moves"));
  EXPECT_NEAR(a.cycles[0].held_start_s - 1000.0, s.task.cycles[1].start_s, 0.1);
}

// The CLI's way: the recording given away (its sensor columns released once the cycles are
// analysed) and only the cycles' t, v_v, p_t2d and amplitude kept; the severity, frequency and
// signals are those of the whole analysis, exactly.
TEST(TremorAnalysis, AGivenAwayRecordingWithLeanSignalsGivesTheSameResult) {
  const sim::PhoneTaskRecording s = simulate(2);
  tremor::TremorOptions o;
  o.bootstrap.resamples = 50;
  const tremor::TremorAnalysis a = tremor::analyse_tremor(s.sim.recording, o);
  ASSERT_TRUE(a.time_domain);
  tremor::TremorOptions lean = o;
  lean.keep_signal_intermediates = false;
  Recording given = s.sim.recording;
  const tremor::TremorAnalysis b = tremor::analyse_tremor(std::move(given), lean);
  EXPECT_TRUE(given.imus.empty());
  ASSERT_TRUE(b.time_domain);
  ASSERT_EQ(b.signals.size(), a.signals.size());
  for (std::size_t i = 0; i < a.signals.size(); ++i) {
    const tremor::TremorSignal& full = a.signals[i].signal;
    const tremor::TremorSignal& kept = b.signals[i].signal;
    EXPECT_GT(full.acc_n.rows(), 0);
    EXPECT_EQ(kept.acc_n.rows(), 0);
    EXPECT_EQ(kept.p_t3d.rows(), 0);
    EXPECT_EQ(kept.t_s, full.t_s);
    EXPECT_EQ(kept.p_t2d, full.p_t2d);
    EXPECT_EQ(kept.v_v, full.v_v);
    EXPECT_EQ(b.signals[i].amplitude_rms_m, a.signals[i].amplitude_rms_m);
  }
  EXPECT_EQ(b.all->markov.estimate.d_mean_m, a.all->markov.estimate.d_mean_m);
  EXPECT_EQ(b.all->markov.estimate.d_95_m, a.all->markov.estimate.d_95_m);
  EXPECT_EQ(b.all->markov.d_mean_m.low, a.all->markov.d_mean_m.low);
  EXPECT_EQ(b.all->frequency.mean_hz, a.all->frequency.mean_hz);
  EXPECT_EQ(b.all->kinetic_rms_m, a.all->kinetic_rms_m);
  EXPECT_EQ(b.warnings.size(), a.warnings.size());
}

TEST(TremorAnalysis, RecoversTheTrueSeverityOfEachHand) {
  const sim::PhoneTaskRecording s = simulate(1);
  tremor::TremorOptions o;
  o.hands = {Hand::kRight, Hand::kLeft};
  const tremor::TremorAnalysis a = tremor::analyse_tremor(s.sim.recording, o);
  ASSERT_TRUE(a.time_domain);
  ASSERT_EQ(a.hands.size(), 2u);
  EXPECT_FALSE(a.resampled_hz.has_value());
  for (const tremor::TremorSummary& h : a.hands) {
    const tremor::MarkovResult truth = true_chain(s.task, h.hand);
    const tremor::MarkovResult& est = h.markov.estimate;
    SCOPED_TRACE(std::string(enum_name(h.hand)));
    // Targets of the issue: d_mean within 10 %, d_std within 25 %, d_95 within one radius.
    EXPECT_NEAR(est.d_mean_m, truth.d_mean_m, 0.10 * truth.d_mean_m);
    EXPECT_NEAR(est.d_std_m, truth.d_std_m, 0.25 * truth.d_std_m);
    EXPECT_LE(std::abs(est.d_95_m - truth.d_95_m), truth.state_radius_m + 1e-12);
    // The bootstrap interval over the three cycles is a few tenths of a mm wide and holds the
    // estimate.
    ASSERT_TRUE(h.markov.available);
    EXPECT_LE(h.markov.d_mean_m.low, est.d_mean_m);
    EXPECT_GE(h.markov.d_mean_m.high, est.d_mean_m);
    EXPECT_LT(h.markov.d_mean_m.high - h.markov.d_mean_m.low, 0.5 * est.d_mean_m);
    // Frequency within 0.3 Hz of the mean true instantaneous frequency over the held samples.
    double f = 0.0;
    Eigen::Index count = 0;
    for (Eigen::Index k = 0; k < s.task.held.size(); ++k) {
      if (s.task.held(k) > 0 && s.task.hand(k) == (h.hand == Hand::kRight ? 1.0 : 2.0)) {
        f += s.task.tremor_frequency_hz(k);
        ++count;
      }
    }
    EXPECT_NEAR(h.frequency.mean_hz, f / static_cast<double>(count), 0.3);
    EXPECT_GT(h.kinetic_samples, 0);
  }
  // The left hand has the larger tremor in this simulation, and the analysis says so.
  EXPECT_GT(a.hands[1].markov.estimate.d_mean_m, a.hands[0].markov.estimate.d_mean_m);
  ASSERT_EQ(a.spectral.axes.size(), 6u);
  for (const auto& axis : a.spectral.axes) {
    EXPECT_GT(axis.dominant_frequency_hz, 4.5);  // the 5.5-6 Hz tremor dominates every axis
    EXPECT_LT(axis.dominant_frequency_hz, 7.0);
  }
}

TEST(TremorAnalysis, WithoutMagnetometerTheAmplitudesBarelyChange) {
  tremor::TremorOptions o;
  o.bootstrap.resamples = 50;
  const tremor::TremorAnalysis with = tremor::analyse_tremor(simulate(2).sim.recording, o);
  const tremor::TremorAnalysis without =
      tremor::analyse_tremor(simulate(2, false).sim.recording, o);
  EXPECT_TRUE(has_warning(without.warnings, "no magnetometer"));
  EXPECT_FALSE(has_warning(with.warnings, "no magnetometer"));
  // Same task and noise seeds: only the heading information differs (< 2 % here).
  EXPECT_NEAR(without.all->markov.estimate.d_mean_m, with.all->markov.estimate.d_mean_m,
              0.02 * with.all->markov.estimate.d_mean_m);
}

TEST(TremorAnalysis, AccelerometerOnlyGivesTheSpectraAndSaysWhy) {
  Recording rec = simulate(1).sim.recording;
  rec.imu().gyr.resize(0, 3);
  rec.imu().mag.resize(0, 3);
  const tremor::TremorAnalysis a = tremor::analyse_tremor(rec);
  EXPECT_FALSE(a.time_domain);
  EXPECT_FALSE(a.all.has_value());
  EXPECT_EQ(a.spectral.axes.size(), 3u);
  EXPECT_TRUE(has_warning(a.warnings, "no gyroscope"));
}

TEST(TremorAnalysis, IrregularStampsAreResampledAndSaid) {
  Recording rec = simulate(1).sim.recording;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> jitter(-3e-3, 3e-3);  // ±3 ms on a 10 ms period
  for (Eigen::Index k = 1; k + 1 < rec.size(); ++k) rec.t_s(k) += jitter(rng);
  tremor::TremorOptions o;
  o.bootstrap.resamples = 50;
  const tremor::TremorAnalysis a = tremor::analyse_tremor(rec, o);
  ASSERT_TRUE(a.resampled_hz.has_value());
  EXPECT_EQ(*a.resampled_hz, 100.0);
  EXPECT_TRUE(has_warning(a.warnings, "irregular time stamps"));
  EXPECT_TRUE(a.time_domain);
}

TEST(TremorAnalysis, AGapInARestSplitsTheRecordingAndEveryCycleIsStillAnalysed) {
  sim::PhoneTaskOptions task;
  task.seed = 1;
  std::vector<sim::TimeInterval> cycles;
  (void)sim::phone_task_trajectory(task, NavFrame::kEnu, &cycles);
  sim::SimulationOptions so;
  so.seed = 101;
  // 1 s lost in the middle of the 4 s rest after the third cycle.
  so.dropouts = {{cycles[2].end_s + 1.5, cycles[2].end_s + 2.5}};
  const sim::PhoneTaskRecording s = sim::simulate_phone_task(task, so);
  tremor::TremorOptions o;
  o.bootstrap.resamples = 50;
  o.hands = tremor::parse_hands("right,left");
  const tremor::TremorAnalysis a = tremor::analyse_tremor(s.sim.recording, o);
  EXPECT_EQ(a.parts, 2u);
  EXPECT_TRUE(a.time_domain);
  ASSERT_EQ(a.cycles.size(), 6u);
  EXPECT_EQ(a.signals.size(), 6u);
  EXPECT_EQ(a.cycles[3].hand, Hand::kLeft);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_NEAR(a.cycles[i].held_start_s, s.task.cycles[i].start_s, 0.1) << i;
    // The tremor signal's time stamps are those of the cycle (indices shifted across parts).
    EXPECT_NEAR(a.signals[i].signal.t_s(0), a.cycles[i].start_s, 1e-9) << i;
  }
  EXPECT_FALSE(a.postural.has_value());
}

TEST(TremorAnalysis, TooSmallARadiusIsEnlargedAndReported) {
  tremor::TremorOptions o;
  o.markov.state_radius_m = 0.02e-3;  // 20 µm rings: the rare large amplitudes are not revisited
  o.bootstrap.resamples = 50;
  const tremor::TremorAnalysis a = tremor::analyse_tremor(simulate(1).sim.recording, o);
  ASSERT_TRUE(a.all.has_value());
  EXPECT_TRUE(a.all->markov.estimate.radius_enlarged);
  EXPECT_GT(a.all->markov.estimate.state_radius_m, o.markov.state_radius_m);
  EXPECT_TRUE(has_warning(a.warnings, "enlarged"));
}

TEST(TremorAnalysis, ACycleShorterThanTheSavgolWindowIsLeftOut) {
  const sim::PhoneTaskRecording s = simulate(1);
  const auto& c = s.task.cycles;
  tremor::TremorOptions o;
  o.bootstrap.resamples = 50;
  o.cycle_ranges = {{c[0].start_s - 1.0, c[0].end_s + 1.0},
                    {c[1].start_s + 0.2, c[1].start_s + 0.8}};
  const tremor::TremorAnalysis a = tremor::analyse_tremor(s.sim.recording, o);
  EXPECT_EQ(a.signals.size(), 1u);
  EXPECT_TRUE(has_warning(a.warnings, "cycle 2"));
  EXPECT_TRUE(has_warning(a.warnings, "left out"));
}

TEST(TremorAnalysis, OptionsAreValidated) {
  tremor::TremorOptions o;
  o.orientation.frame = NavFrame::kNed;
  EXPECT_THROW(o.validate(), ConfigError);
  o = {};
  o.spectral.band_low_hz = 12.0;
  o.spectral.band_high_hz = 3.0;
  EXPECT_THROW(o.validate(), ConfigError);
  o = {};
  o.resample_rate_hz = -1.0;
  EXPECT_THROW(o.validate(), ConfigError);
}

}  // namespace
}  // namespace mova
