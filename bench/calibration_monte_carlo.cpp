// Paper I's synthetic studies (thesis 5.4.3 and 5.4.4; docs/calibration.md), printed beside the
// thesis' figures:
//   Monte Carlo: random accelerometer errors (gain U(0.5, 1.5), misalignment U(±10°),
//     non-orthogonality U(±30°), bias U(±1 m/s²)), gyroscope bias U(±1 rad/s), noise variances
//     U(1e-3, 1e-1) (acc) and U(1e-3, 1e-2) (gyr); 10 s at rest then one full turn about each
//     axis (the "rotations" scenario) from a random orientation. At most 10 Gauss–Newton
//     iterations, as the thesis.
//   CRLB: one fixed parameter set, many noise realisations; √diag of the inverse mean Fisher
//     matrix at the truth against the RMSE of the 12 estimates.
// Usage: mova_calibration_mc [--runs 1000] [--crlb-runs 200] [--seed 1] [--threads 2]
//                            [--from-identity] [--check]
// --from-identity starts from D = I, b = 0 as Algorithm 1 instead of the ellipsoid fit of the
// samples (mova's default).
// With --check the exit code is 1 when a target of the issue is missed.

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "mova/calibration/accelerometer.hpp"
#include "mova/core/rotation.hpp"
#include "mova/sim/simulator.hpp"
#include "mova/sim/trajectory.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kRate = 100.0;

struct Draw {
  Eigen::Matrix3d D;
  Eigen::Vector3d b, gyr_bias, acc_var, gyr_var;
  Eigen::Quaterniond q0;
};

Draw draw(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * 0.5 * (u(rng) + 1.0); };
  Draw d;
  const Eigen::Vector3d gain(uniform(0.5, 1.5), uniform(0.5, 1.5), uniform(0.5, 1.5));
  // Non-orthogonal axes: x along x, y turned towards x by a1, z tilted by a2 (about y) and
  // a3 (about x); each sensor axis a unit row.
  const double a1 = uniform(-30, 30) * kDeg, a2 = uniform(-30, 30) * kDeg,
               a3 = uniform(-30, 30) * kDeg;
  Eigen::Matrix3d T;
  T << 1, 0, 0, std::sin(a1), std::cos(a1), 0, std::sin(a2), -std::sin(a3) * std::cos(a2),
      std::cos(a3) * std::cos(a2);
  const Eigen::Matrix3d misalignment = mova::matrix_from_euler<double>(
      Eigen::Vector3d(uniform(-10, 10), uniform(-10, 10), uniform(-10, 10)) * kDeg);
  d.D = gain.asDiagonal() * T * misalignment;
  d.b = Eigen::Vector3d(u(rng), u(rng), u(rng));
  d.gyr_bias = Eigen::Vector3d(u(rng), u(rng), u(rng));
  d.acc_var = Eigen::Vector3d(uniform(1e-3, 1e-1), uniform(1e-3, 1e-1), uniform(1e-3, 1e-1));
  d.gyr_var = Eigen::Vector3d(uniform(1e-3, 1e-2), uniform(1e-3, 1e-2), uniform(1e-3, 1e-2));
  std::normal_distribution<double> n01;
  d.q0 = Eigen::Quaterniond(n01(rng), n01(rng), n01(rng), n01(rng)).normalized();
  return d;
}

mova::sim::SimulatedRecording simulate(const Draw& d, std::uint64_t seed) {
  mova::sim::SimulationOptions so;
  so.rate_hz = kRate;
  so.with_mag = false;
  so.seed = seed;
  so.sensor = mova::sim::SensorModel::ideal();
  so.sensor.acc.gain = d.D;
  so.sensor.acc.bias = d.b;
  so.sensor.acc.noise_density = (d.acc_var / kRate).cwiseSqrt();
  so.sensor.gyr.bias = d.gyr_bias;
  so.sensor.gyr.noise_density = (d.gyr_var / kRate).cwiseSqrt();
  return mova::sim::simulate(mova::sim::axis_rotations(d.q0), so);
}

// Mean |roll| and |pitch| errors [deg] of the filter over segment 2 against the truth: the
// rotation that takes the estimated up direction (in sensor coordinates) to the true one, about
// the sensor's x axis (roll) and y axis (pitch). Euler angles would do the same for small errors
// but are singular at ±90° pitch, which every full turn about x or y passes through. Both are
// independent of the heading, which the filter does not know.
Eigen::Vector2d roll_pitch_error(const mova::Quaternions& q, const mova::sim::GroundTruth& truth,
                                 Eigen::Index begin) {
  auto up = [](const Eigen::Vector4d& wxyz) -> Eigen::Vector3d {
    return mova::rotation_matrix(mova::from_wxyz<double>(wxyz)).row(2).transpose();
  };
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (Eigen::Index k = begin; k < q.rows(); ++k) {
    const Eigen::Vector3d est = up(q.row(k).transpose()), tru = up(truth.q_ns.row(k).transpose());
    const Eigen::Vector3d axis = est.cross(tru);
    const double angle = std::atan2(axis.norm(), est.dot(tru));
    const Eigen::Vector3d rotvec =
        axis.norm() > 0 ? Eigen::Vector3d(axis * (angle / axis.norm())) : Eigen::Vector3d::Zero();
    sum += rotvec.head<2>().cwiseAbs();
  }
  return sum / static_cast<double>(q.rows() - begin) / kDeg;
}

// The initial rest is given: the thesis' noise (up to 0.1 rad/s and 0.3 m/s² per sample) is
// far above what the still-segment detector accepts as rest. The simulator samples the rate
// at an instant, so the mid-point rule integrates it without the lag of T/2 · ω.
bool g_from_identity = false;
mova::calibration::AccCalibrationOptions options() {
  mova::calibration::AccCalibrationOptions o;
  o.initial_rest =
      mova::calibration::TimeSpan{0.0, mova::sim::AxisRotationsOptions{}.initial_rest_s - 0.1};
  o.gyr_midpoint = true;
  o.initialise_from_poses = !g_from_identity;
  return o;
}

struct RunResult {
  bool ok = false;
  int iterations = 0;
  Eigen::Vector2d before = Eigen::Vector2d::Zero(), after = Eigen::Vector2d::Zero();
  double angle_before = 0, angle_after = 0;  // [deg] mean angle to the true specific force
  double norm_before = 0, norm_after = 0;    // [m/s²] mean |y|
};

RunResult monte_carlo_run(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const Draw d = draw(rng);
  const auto sim = simulate(d, seed);
  mova::calibration::AccCalibrationOptions o = options();
  o.solver.max_iterations = 10;
  const mova::calibration::AccCalibrationResult r =
      mova::calibration::calibrate_accelerometer(sim.recording, o);
  RunResult out;
  out.ok = r.ok();
  out.iterations = r.iterations;
  const mova::calibration::CalibrationData data =
      mova::calibration::calibration_data(sim.recording, r, o);
  const mova::calibration::CalibrationParameters theta0 =
      mova::calibration::pack_calibration(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
  const mova::calibration::CalibrationParameters theta =
      mova::calibration::pack_calibration(r.calibration.D, r.calibration.b);
  out.before =
      roll_pitch_error(mova::calibration::filter_orientations(data, theta0), sim.truth, data.begin);
  out.after =
      roll_pitch_error(mova::calibration::filter_orientations(data, theta), sim.truth, data.begin);
  const auto& raw = sim.recording.imu().acc;
  const mova::Samples3 cal = r.calibration.apply(raw);
  const Eigen::Index n = raw.rows() - data.begin;
  for (Eigen::Index k = data.begin; k < raw.rows(); ++k) {
    const Eigen::Vector3d f = sim.truth.acc.row(k).transpose();
    auto angle = [&f](const Eigen::Vector3d& y) {
      return std::atan2(y.cross(f).norm(), y.dot(f)) / kDeg;
    };
    out.angle_before += angle(raw.row(k).transpose()) / static_cast<double>(n);
    out.angle_after += angle(cal.row(k).transpose()) / static_cast<double>(n);
    out.norm_before += raw.row(k).norm() / static_cast<double>(n);
    out.norm_after += cal.row(k).norm() / static_cast<double>(n);
  }
  return out;
}

template <typename Fn>
void parallel_for(int count, int threads, Fn fn) {
  std::vector<std::thread> pool;
  std::mutex mutex;
  int next = 0;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&] {
      while (true) {
        int i = 0;
        {
          std::lock_guard<std::mutex> lock(mutex);
          if (next == count) return;
          i = next++;
        }
        fn(i);
      }
    });
  }
  for (auto& t : pool) t.join();
}

struct MeanStd {
  double mean = 0, std = 0;
};
MeanStd mean_std(const std::vector<double>& x) {
  MeanStd m;
  for (double v : x) m.mean += v / static_cast<double>(x.size());
  for (double v : x) m.std += (v - m.mean) * (v - m.mean) / static_cast<double>(x.size() - 1);
  m.std = std::sqrt(m.std);
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 1000, crlb_runs = 200, threads = 2;
  std::uint64_t seed = 1;
  bool check = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--runs")
      runs = std::stoi(next());
    else if (a == "--crlb-runs")
      crlb_runs = std::stoi(next());
    else if (a == "--seed")
      seed = std::stoull(next());
    else if (a == "--threads")
      threads = std::stoi(next());
    else if (a == "--check")
      check = true;
    else if (a == "--from-identity")
      g_from_identity = true;
    else {
      std::fprintf(
          stderr,
          "usage: %s [--runs N] [--crlb-runs N] [--seed S] [--threads T] [--from-identity] "
          "[--check]\n",
          argv[0]);
      return 2;
    }
  }
  if (runs < 2 || crlb_runs < 2 || threads < 1) {
    std::fprintf(stderr, "--runs and --crlb-runs must be at least 2, --threads at least 1\n");
    return 2;
  }
  bool pass = true;
  const auto t0 = std::chrono::steady_clock::now();

  // ---- Monte Carlo (5.4.3) ----
  std::vector<RunResult> mc(static_cast<std::size_t>(runs));
  parallel_for(runs, threads, [&](int i) {
    mc[static_cast<std::size_t>(i)] =
        monte_carlo_run(seed * 1000003ULL + static_cast<std::uint64_t>(i));
  });
  std::vector<double> rb, ra, pb, pa, it, ab, aa, nb, na;
  int failed = 0;
  for (const RunResult& r : mc) {
    failed += r.ok ? 0 : 1;
    rb.push_back(r.before(0));
    ra.push_back(r.after(0));
    pb.push_back(r.before(1));
    pa.push_back(r.after(1));
    it.push_back(r.iterations);
    ab.push_back(r.angle_before);
    aa.push_back(r.angle_after);
    nb.push_back(r.norm_before);
    na.push_back(r.norm_after);
  }
  const auto p = [](const char* name, const MeanStd& b, const MeanStd& a, const char* thesis) {
    std::printf("%-30s %7.3f (σ %6.3f) -> %7.3f (σ %6.3f)   thesis: %s\n", name, b.mean, b.std,
                a.mean, a.std, thesis);
  };
  std::printf("Monte Carlo, %d runs (thesis 5.4.3), start: %s; before -> after calibration\n", runs,
              g_from_identity ? "D = I, b = 0 (Algorithm 1)" : "ellipsoid fit of the samples");
  p("roll error [deg]", mean_std(rb), mean_std(ra), "8.3 (σ 7.1) -> 0.32 (σ 0.40)");
  p("pitch error [deg]", mean_std(pb), mean_std(pa), "8.3 (σ 6.9) -> 0.33 (σ 0.43)");
  p("angle to true vector [deg]", mean_std(ab), mean_std(aa), "-> ~2 on average");
  p("mean |y| [m/s², |g| 9.80665]", mean_std(nb), mean_std(na), "-> close to |g|");
  const MeanStd iters = mean_std(it);
  std::printf("%-30s %7.2f (σ %5.2f), cap 10; not converged in %d runs   thesis: <= 6 on average\n",
              "Gauss-Newton iterations", iters.mean, iters.std, failed);
  pass = pass && mean_std(ra).mean <= 0.32 && mean_std(pa).mean <= 0.33 && iters.mean <= 6.0;

  // ---- CRLB (5.4.4) ----
  std::mt19937_64 rng(seed ^ 0x5eedULL);
  const Draw fixed = draw(rng);
  const mova::calibration::CalibrationParameters truth =
      mova::calibration::pack_calibration(fixed.D, fixed.b);
  std::vector<mova::calibration::CalibrationParameters> estimates(
      static_cast<std::size_t>(crlb_runs));
  std::vector<mova::calibration::CalibrationMatrix> fishers(static_cast<std::size_t>(crlb_runs));
  parallel_for(crlb_runs, threads, [&](int i) {
    const auto sim = simulate(fixed, seed * 7919ULL + static_cast<std::uint64_t>(i));
    const mova::calibration::AccCalibrationResult r =
        mova::calibration::calibrate_accelerometer(sim.recording, options());
    estimates[static_cast<std::size_t>(i)] =
        mova::calibration::pack_calibration(r.calibration.D, r.calibration.b);
    const mova::calibration::CalibrationData data =
        mova::calibration::calibration_data(sim.recording, r, options());
    fishers[static_cast<std::size_t>(i)] =
        mova::calibration::evaluate_likelihood(data, truth,
                                               mova::calibration::DerivativeMethod::kExact)
            .fisher;
  });
  mova::calibration::CalibrationMatrix mean_fisher = mova::calibration::CalibrationMatrix::Zero();
  mova::calibration::CalibrationParameters mse = mova::calibration::CalibrationParameters::Zero();
  for (int i = 0; i < crlb_runs; ++i) {
    mean_fisher += fishers[static_cast<std::size_t>(i)] / crlb_runs;
    mse += (estimates[static_cast<std::size_t>(i)] - truth).cwiseAbs2() / crlb_runs;
  }
  const mova::calibration::CalibrationParameters crlb = mean_fisher.inverse().diagonal();
  std::printf("\nCramér-Rao bound, %d runs with one parameter set (thesis 5.4.4, Fig. 5.4)\n",
              crlb_runs);
  std::printf("%-6s %10s %12s %12s %8s\n", "param", "true", "sqrt(CRLB)", "RMSE", "ratio");
  const char* names[12] = {"D11", "D21", "D31", "D12", "D22", "D32",
                           "D13", "D23", "D33", "b1",  "b2",  "b3"};
  double worst = 0.0;
  for (int j = 0; j < 12; ++j) {
    const double ratio = std::sqrt(mse(j)) / std::sqrt(crlb(j));
    worst = std::max(worst, std::abs(ratio - 1.0));
    std::printf("%-6s %10.5f %12.3e %12.3e %8.3f\n", names[j], truth(j), std::sqrt(crlb(j)),
                std::sqrt(mse(j)), ratio);
  }
  std::printf("largest |RMSE/sqrt(CRLB) - 1| = %.3f (target <= 0.20; thesis: \"close\")\n", worst);
  pass = pass && worst <= 0.20;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("\n%.1f s on %d thread(s)\n", elapsed, threads);
  if (check) std::printf("%s\n", pass ? "all targets met" : "TARGET MISSED");
  return check && !pass ? 1 : 0;
}
