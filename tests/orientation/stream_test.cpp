// OrientationStream (include/mova/orientation/stream.hpp): fed in blocks of any size it gives
// what the whole recording gives, restarts once after a gap that spans two blocks, needs a
// second survey pass when a long step is no gap, and its smoother (through temporary files)
// equals the RTS smoother on the filter's states held in memory.

#include "mova/orientation/stream.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mova/core/frames.hpp"
#include "mova/core/rotation.hpp"
#include "mova/io/timing.hpp"
#include "mova/orientation/ekf.hpp"
#include "mova/orientation/estimate.hpp"
#include "mova/orientation/estimate_json.hpp"
#include "mova/sim/scenarios.hpp"
#include "test_support.hpp"

namespace mova::orientation {
namespace {

Recording simulated(const std::string& scenario, double duration_s = 0.0) {
  sim::ScenarioOptions so;
  so.seed = 3;
  so.duration_s = duration_s;
  return sim::simulate_scenario(scenario, so).recording;
}

// The stream fed `block` samples at a time; the rows it sent, gathered.
OrientationResult streamed(const Recording& rec, const OrientationOptions& o, Eigen::Index block,
                           int* passes = nullptr) {
  std::vector<OrientationRows> parts;
  OrientationStream stream(o, 0, [&](const OrientationRows& rows) { parts.push_back(rows); });
  const Eigen::Index n = rec.size();
  int pass = 0;
  do {
    ++pass;
    for (Eigen::Index b = 0; b < n; b += block) {
      stream.survey(io::slice_samples(rec, b, std::min(n, b + block)));
    }
  } while (!stream.end_survey());
  if (passes != nullptr) *passes = pass;
  for (Eigen::Index b = 0; b < n; b += block) {
    stream.filter(io::slice_samples(rec, b, std::min(n, b + block)));
  }
  OrientationResult r = stream.finish();
  Eigen::Index rows = 0;
  for (const OrientationRows& p : parts) rows += p.size();
  r.t_s.resize(rows);
  r.q_ns.resize(rows, 4);
  r.gyr_bias.resize(rows, 3);
  r.orientation_std_rad.resize(rows, 3);
  Eigen::Index at = 0;
  for (const OrientationRows& p : parts) {
    r.t_s.segment(at, p.size()) = p.t_s;
    r.q_ns.middleRows(at, p.size()) = p.q_ns;
    r.gyr_bias.middleRows(at, p.size()) = p.gyr_bias;
    r.orientation_std_rad.middleRows(at, p.size()) = p.orientation_std_rad;
    r.flags.insert(r.flags.end(), p.flags.begin(), p.flags.end());
    at += p.size();
  }
  return r;
}

void expect_same(const OrientationResult& a, const OrientationResult& b) {
  ASSERT_EQ(a.row_count, b.row_count);
  ASSERT_EQ(a.q_ns.rows(), b.q_ns.rows());
  // Bit for bit: the same arithmetic in the same order, whatever the block size.
  EXPECT_TRUE(a.t_s == b.t_s);
  EXPECT_TRUE(a.q_ns == b.q_ns);
  EXPECT_TRUE(a.gyr_bias == b.gyr_bias);
  EXPECT_TRUE(a.orientation_std_rad == b.orientation_std_rad);
  EXPECT_EQ(a.flags, b.flags);
  EXPECT_EQ(summary_to_json(a).dump(), summary_to_json(b).dump());
}

TEST(OrientationStream, AnyBlockSizeGivesTheWholeRecordingResult) {
  const Recording rec = simulated("random-motion", 30.0);
  OrientationOptions o;
  const OrientationResult whole = estimate_orientation(rec, o);
  ASSERT_EQ(whole.row_count, rec.size());
  ASSERT_TRUE(whole.init.rest.has_value());  // the scenario starts at rest: the rest path is used
  EXPECT_GT(whole.count(kAccUsed), 0U);
  for (const Eigen::Index block :
       {Eigen::Index{1}, Eigen::Index{7}, Eigen::Index{1000}, rec.size()}) {
    SCOPED_TRACE("block " + std::to_string(block));
    expect_same(streamed(rec, o, block), whole);
  }
  o.smooth = true;
  const OrientationResult smoothed = estimate_orientation(rec, o);
  EXPECT_TRUE(smoothed.smoothed);
  EXPECT_FALSE(smoothed.q_ns == whole.q_ns);  // the smoother changed the rows
  for (const Eigen::Index block : {Eigen::Index{7}, Eigen::Index{1000}}) {
    SCOPED_TRACE("smoothed, block " + std::to_string(block));
    expect_same(streamed(rec, o, block), smoothed);
  }
}

TEST(OrientationStream, FirstPoseAndSixDGiveTheWholeRecordingResult) {
  const Recording rec = simulated("rotations");
  OrientationOptions o;
  o.initial_pose = InitialPose::kIdentity;
  o.magnetometer = MagnetometerUse::kNone;
  const OrientationResult whole = estimate_orientation(rec, o);
  // R(1) = I: the first row is the identity (Paper IV).
  EXPECT_NEAR(whole.q_ns(0, 0), 1.0, 1e-15);
  expect_same(streamed(rec, o, 333), whole);
}

// The recording with the samples of [from_s, to_s) taken out: a gap in the time stamps.
Recording with_gap(const Recording& rec, double from_s, double to_s) {
  Eigen::Index cut = 0;
  while (rec.t_s(cut) < from_s) ++cut;
  Eigen::Index resume = cut;
  while (rec.t_s(resume) < to_s) ++resume;
  Recording a = io::slice_samples(rec, 0, cut);
  Recording b = io::slice_samples(rec, resume, rec.size());
  Recording out = a;
  const Eigen::Index n = a.size() + b.size();
  out.t_s.resize(n);
  out.t_s << a.t_s, b.t_s;
  ImuSamples& imu = out.imus[0];
  for (auto [to, x, y] : {std::tuple{&imu.acc, &a.imus[0].acc, &b.imus[0].acc},
                          std::tuple{&imu.gyr, &a.imus[0].gyr, &b.imus[0].gyr},
                          std::tuple{&imu.mag, &a.imus[0].mag, &b.imus[0].mag}}) {
    if (x->rows() == 0) continue;
    to->resize(n, 3);
    *to << *x, *y;
  }
  out.extra.clear();
  return out;
}

TEST(OrientationStream, AGapAcrossABlockBoundaryRestartsOnce) {
  const Recording rec = with_gap(simulated("random-motion", 30.0), 12.0, 14.0);
  Eigen::Index after = 1;
  while (rec.t_s(after) - rec.t_s(after - 1) < 1.0) ++after;  // first sample after the gap
  const OrientationResult whole = estimate_orientation(rec);
  ASSERT_EQ(whole.segments.size(), 2U);
  EXPECT_EQ(whole.segments[1].begin, after);
  const auto restarts = std::count_if(
      whole.warnings.begin(), whole.warnings.end(),
      [](const std::string& w) { return w.find("restarted after a gap") != std::string::npos; });
  EXPECT_EQ(restarts, 1);
  // Blocks that end just before the gap, and blocks that start in the middle of the segment
  // before it and end after it.
  for (const Eigen::Index block : {after, after / 2 + 1, Eigen::Index{7}}) {
    SCOPED_TRACE("block " + std::to_string(block));
    const OrientationResult r = streamed(rec, {}, block);
    ASSERT_EQ(r.segments.size(), 2U);
    expect_same(r, whole);
  }
}

TEST(OrientationStream, ALongStepThatIsNoGapTakesASecondSurveyPass) {
  // 10 Hz and restart_after_gap_s = 0.15: a step of 0.3 s is longer than restart_after_gap_s,
  // so the first pass cuts there, but only 3 median periods long, so it is no gap (5 periods,
  // io::contiguous_segments): the second pass surveys one segment.
  sim::ScenarioOptions so;
  so.rate_hz = 10.0;
  so.duration_s = 60.0;
  const Recording full = sim::simulate_scenario("random-motion", so).recording;
  const Recording rec = with_gap(full, 30.01, 30.21);  // two samples out: one 0.3 s step
  OrientationOptions o;
  o.restart_after_gap_s = 0.15;
  int passes = 0;
  const OrientationResult r = streamed(rec, o, 100, &passes);
  EXPECT_EQ(passes, 2);
  EXPECT_EQ(r.segments.size(), 1U);
  expect_same(r, estimate_orientation(rec, o));
}

// The RTS smoother of docs/orientation.md on the forward states held in memory: the previous
// implementation of estimate_orientation's smoother, as the reference for the one that goes
// through temporary files.
struct Forward {
  Quaternions q;
  Samples3 b;
  std::vector<Eigen::Matrix<double, 6, 6>> P;
};

Quaternions rts_in_memory(const OrientationOptions& o, const Recording& rec, const Forward& f) {
  using Mat6 = Eigen::Matrix<double, 6, 6>;
  const Eigen::Index n = f.q.rows();
  const Samples3& gyr = rec.imus[0].gyr;
  Quaternions out = f.q;
  Mat6 P_s = f.P.back();
  Eigen::Quaterniond q_next = from_wxyz<double>(f.q.row(n - 1).transpose());
  Eigen::Vector3d b_next = f.b.row(n - 1).transpose();
  for (Eigen::Index k = n - 2; k >= 0; --k) {
    const Mat6& P_k = f.P[static_cast<std::size_t>(k)];
    const Eigen::Vector3d b_k = f.b.row(k).transpose();
    Eigen::Quaterniond q_pred = from_wxyz<double>(f.q.row(k).transpose());
    const Eigen::Quaterniond q_k = q_pred;
    Mat6 P_pred = P_k;
    const double dt = rec.t_s(k + 1) - rec.t_s(k);
    const Eigen::Vector3d rate =
        o.gyr_midpoint ? Eigen::Vector3d(0.5 * (gyr.row(k) + gyr.row(k + 1)).transpose())
                       : Eigen::Vector3d(gyr.row(k + 1).transpose());
    OrientationEkf<double>::predict(o, rate, dt, q_pred, b_k, P_pred);
    Mat6 F = Mat6::Identity();
    F.topRightCorner<3, 3>() = -dt * rotation_matrix(q_pred);
    Eigen::Matrix<double, 6, 1> delta;
    delta.head<3>() = 2.0 * log_q<double>(quat_mul(q_next, conjugate(q_pred)));
    delta.tail<3>() = b_next - b_k;
    const Mat6 C = P_pred.ldlt().solve(F * P_k).transpose();
    const Eigen::Matrix<double, 6, 1> dx = C * delta;
    const Eigen::Quaterniond q_s = normalize(quat_mul(exp_q<double>(dx.head<3>() / 2.0), q_k));
    P_s = P_k + C * (P_s - P_pred) * C.transpose();
    out.row(k) = to_wxyz(q_s).transpose();
    q_next = q_s;
    b_next = b_k + dx.tail<3>();
  }
  return out;
}

TEST(OrientationStream, SmootherEqualsTheRtsSmootherInMemory) {
  const Recording rec = simulated("random-motion", 20.0);
  OrientationOptions o;
  o.magnetometer = MagnetometerUse::kNone;  // the forward filter below runs 6D
  const OrientationResult online = estimate_orientation(rec, o);
  ASSERT_TRUE(online.init.rest.has_value());
  // The forward filter again, keeping its covariances: started as estimate_orientation starts
  // it (its init, and the prior of initial_covariance with the rest's bias spread).
  const StationarySegment& rest = *online.init.rest;
  const Samples3 g = rec.imus[0].gyr.middleRows(rest.begin, rest.count());
  const Eigen::RowVector3d var =
      (g.rowwise() - g.colwise().mean()).array().square().colwise().sum() /
      static_cast<double>(rest.count() - 1);
  Eigen::Matrix<double, 6, 6> P0 = initial_covariance(online.options, true);
  for (int a = 0; a < 3; ++a) {
    P0(3 + a, 3 + a) = var(a) / static_cast<double>(rest.count()) + 1e-3 * 1e-3;
  }
  OrientationEkf<double> ekf(online.options);
  ekf.initialize(from_wxyz<double>(online.init.q_ns), online.init.gyr_bias, P0,
                 online.init.mag_ref);
  ekf.reset_filters(rec.imus[0].acc.row(0).transpose());
  Forward f{Quaternions(rec.size(), 4), Samples3(rec.size(), 3), {}};
  for (Eigen::Index k = 0; k < rec.size(); ++k) {
    ekf.update(rec.imus[0].gyr.row(k).transpose(), rec.imus[0].acc.row(k).transpose(),
               k == 0 ? 0.0 : rec.t_s(k) - rec.t_s(k - 1));
    f.q.row(k) = to_wxyz(ekf.q_ns()).transpose();
    f.b.row(k) = ekf.gyr_bias().transpose();
    f.P.push_back(ekf.covariance());
  }
  // The reference forward pass is the stream's forward pass.
  ASSERT_TRUE(f.q == online.q_ns);
  const Quaternions reference = rts_in_memory(online.options, rec, f);
  o.smooth = true;
  const OrientationResult smoothed = streamed(rec, o, 500);
  ASSERT_EQ(smoothed.q_ns.rows(), reference.rows());
  EXPECT_LE((smoothed.q_ns - reference).cwiseAbs().maxCoeff(), 1e-12);
  // And it smoothed: the rows differ from the filter's by more than rounding.
  EXPECT_GT((smoothed.q_ns - online.q_ns).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(OrientationStream, ClippingLevelsMatchTheWholeRecordingRule) {
  // A gyroscope held at +4 rad/s on one axis for 20 samples (a real clip) and a different
  // value held 5 samples: the stream's run bookkeeping gives io::clipping_levels' levels, so the
  // same samples are flagged as the whole recording's clipped_samples flags them.
  Recording rec = simulated("random-motion", 20.0);
  Samples3& gyr = rec.imus[0].gyr;
  gyr.block(900, 0, 20, 1).setConstant(4.0);
  gyr.block(1200, 0, 5, 1).setConstant(3.9);
  const io::ClippingLevels levels = io::clipping_levels(gyr, io::kMinGyrRange_rad_s);
  ASSERT_EQ(levels.upper(0), 4.0);
  const std::vector<bool> hit = io::clipped_samples(gyr, levels);
  const OrientationResult r = streamed(rec, {}, 64);
  ASSERT_EQ(r.flags.size(), hit.size());
  std::size_t flagged = 0;
  for (std::size_t k = 0; k < hit.size(); ++k) {
    EXPECT_EQ((r.flags[k] & kGyrSaturated) != 0, hit[k]) << "sample " << k;
    flagged += (r.flags[k] & kGyrSaturated) != 0;
  }
  EXPECT_EQ(flagged, 20U);
}

}  // namespace
}  // namespace mova::orientation
