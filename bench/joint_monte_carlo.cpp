// Paper II's simulation with ideal excitation (thesis 6.5.2, Table 6.1), printed beside the
// thesis: M runs of N samples with ω, ω̇ ~ N(0, 10²) per axis and sensor, each sensor in a
// uniformly random orientation with the joint at rest (a0 = R_iᵀ g, g = [0 0 9.82]), noise
// variances 1e-2 m²/s⁴ (acc), 1e-5 rad²/s² (gyr), 5e-2 rad²/s⁴ (ω̇), orientation errors of 5°
// per axis for LS, r1 = [334 0 28] mm, r2 = [−325 0 28] mm, one start ~ N(0, I) m per run.
// Then a Table 6.4-style run: the two-link simulator's random motion with soft-tissue
// artefacts (6.29), every method on the same recordings.
// Usage: mova_joint_mc [--runs 100] [--samples 500] [--seed 1] [--sta] [--sta-runs K] [--check]
//   --sta adds the artefacts to the ideal-excitation table too; K defaults to runs / 5.
//   --check: exit 1 when Table 6.1's Eavg exceeds the thesis' (within the Monte Carlo spread) or
//   the 100 SS runs take 1 s or more.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "mova/core/rotation.hpp"
#include "mova/joint/joint_centre.hpp"
#include "mova/sim/simulator.hpp"
#include "mova/sim/two_link.hpp"

namespace {

using mova::Samples3;
using mova::joint::JointData;
using mova::joint::JointMethod;

const Eigen::Vector3d kR1(0.334, 0.0, 0.028), kR2(-0.325, 0.0, 0.028);

Eigen::Quaterniond random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n01;
  return Eigen::Quaterniond(n01(rng), n01(rng), n01(rng), n01(rng)).normalized();
}

// H_i of (6.29) per run, elements ~ N(0, sta²) [m/rad]; zero without artefacts.
JointData simulate(int n, std::mt19937_64& rng, double sta_std) {
  std::normal_distribution<double> n01;
  auto vec = [&](double s) { return Eigen::Vector3d(s * n01(rng), s * n01(rng), s * n01(rng)); };
  const Eigen::Vector3d g(0.0, 0.0, 9.82);
  JointData d;
  for (Samples3* s : {&d.acc1, &d.gyr1, &d.gyr_dot1, &d.acc2, &d.gyr2, &d.gyr_dot2})
    s->resize(n, 3);
  d.q1.resize(n, 4);
  d.q2.resize(n, 4);
  Eigen::Matrix3d H[2];
  for (auto& h : H)
    for (int i = 0; i < 9; ++i) h(i / 3, i % 3) = sta_std * n01(rng);
  for (int k = 0; k < n; ++k) {
    for (int i = 0; i < 2; ++i) {
      const Eigen::Vector3d w = vec(10.0), wd = vec(10.0);
      const Eigen::Quaterniond q = random_rotation(rng);
      const Eigen::Vector3d r = i == 0 ? kR1 : kR2;
      const Eigen::Vector3d a = q.toRotationMatrix().transpose() * g +
                                mova::joint::kinematic_matrix(w, wd) * r + H[i] * wd;
      // The orientation LS is given, 5° off per axis.
      const Eigen::Quaterniond q_est = mova::quat_mul(
          q, mova::quat_from_rotvec<double>(vec(5.0 * 3.14159265358979323846 / 180.0)));
      (i == 0 ? d.acc1 : d.acc2).row(k) = (a + vec(std::sqrt(1e-2))).transpose();
      (i == 0 ? d.gyr1 : d.gyr2).row(k) = (w + vec(std::sqrt(1e-5))).transpose();
      (i == 0 ? d.gyr_dot1 : d.gyr_dot2).row(k) = (wd + vec(std::sqrt(5e-2))).transpose();
      (i == 0 ? d.q1 : d.q2).row(k) = mova::to_wxyz(q_est).transpose();
    }
  }
  return d;
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 100, samples = 500;
  double sta = 0.0;
  int sta_runs = 0;
  std::uint64_t seed = 1;
  bool check = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--check") {
      check = true;
    } else if (a == "--sta") {
      sta = 0.018 / 3.14159265358979323846;  // thesis 6.5.4: 18/π mm/rad
    } else if ((a == "--runs" || a == "--samples" || a == "--seed" || a == "--sta-runs") &&
               i + 1 < argc) {
      const std::string v = argv[++i];
      if (a == "--runs")
        runs = std::stoi(v);
      else if (a == "--sta-runs")
        sta_runs = std::stoi(v);
      else if (a == "--samples")
        samples = std::stoi(v);
      else
        seed = std::stoull(v);
    } else {
      std::fprintf(
          stderr,
          "usage: %s [--runs M] [--samples N] [--seed S] [--sta] [--sta-runs K] [--check]\n",
          argv[0]);
      return 2;
    }
  }
  if (runs < 2 || samples < 10) {
    std::fprintf(stderr, "--runs must be at least 2 and --samples at least 10\n");
    return 2;
  }
  struct Row {
    JointMethod method;
    const char* thesis;
    double limit1, limit2;  // thesis Eavg [mm]
  };
  const Row rows[] = {{JointMethod::kLeastSquares, "0.22 (0.09)  0.23 (0.10)", 0.22, 0.23},
                      {JointMethod::kSumOfSquares, "0.07 (0.03)  0.07 (0.03)", 0.07, 0.07},
                      {JointMethod::kSumOfAbsolute, "0.08 (0.03)  0.09 (0.04)", 0.08, 0.09},
                      {JointMethod::kIrls, "(SA by IRLS)", 0.08, 0.09}};
  std::printf("Table 6.1: ideal excitation, M = %d runs of N = %d samples; Eavg (Std) [mm]\n", runs,
              samples);
  std::printf("%-5s %-26s %-26s %9s\n", "", "r1            r2", "thesis", "time [s]");
  bool pass = true;
  for (const Row& row : rows) {
    std::mt19937_64 rng(seed);  // the same data for every method
    std::vector<double> e1, e2;
    double seconds = 0.0;
    for (int j = 0; j < runs; ++j) {
      const JointData d = simulate(samples, rng, sta);
      mova::joint::JointOptions o;
      o.method = row.method;
      o.starts = 1;
      o.seed = seed * 7919 + static_cast<std::uint64_t>(j);
      const auto t0 = std::chrono::steady_clock::now();
      const mova::joint::JointResult r = mova::joint::estimate_joint_centre(d, o);
      seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      e1.push_back(1e3 * (r.r1 - kR1).norm());
      e2.push_back(1e3 * (r.r2 - kR2).norm());
    }
    auto mean_std = [](const std::vector<double>& x) {
      double m = 0, s = 0;
      for (double v : x) m += v / static_cast<double>(x.size());
      for (double v : x) s += (v - m) * (v - m) / static_cast<double>(x.size());  // (6.27)
      return std::pair<double, double>(m, std::sqrt(s));
    };
    const auto [m1, s1] = mean_std(e1);
    const auto [m2, s2] = mean_std(e2);
    char ours[64];
    std::snprintf(ours, sizeof ours, "%.2f (%.2f)  %.2f (%.2f)", m1, s1, m2, s2);
    std::printf("%-5s %-26s %-26s %9.3f\n", mova::joint::to_string(row.method).c_str(), ours,
                row.thesis, seconds);
    // Within the Monte Carlo spread: Eavg ≤ the thesis' + 3 standard errors of our mean.
    const double tol1 = row.limit1 + 3.0 * s1 / std::sqrt(static_cast<double>(runs));
    const double tol2 = row.limit2 + 3.0 * s2 / std::sqrt(static_cast<double>(runs));
    pass = pass && m1 <= tol1 && m2 <= tol2;
    if (row.method == JointMethod::kSumOfSquares && runs == 100 && samples == 500)
      pass = pass && seconds < 1.0;  // issue target: the 100-run SS reproduction in < 1 s
  }

  // Table 6.4 style: the thesis added simulated soft-tissue artefacts (6.29) to its recording
  // of hand-held motion; here the two-link simulator's random motion (100 Hz, MEMS sensors)
  // with H_i ~ N(0, (18/π mm/rad)²) drawn per run.
  if (sta_runs < 2) sta_runs = std::max(2, runs / 5);
  std::printf(
      "\nTable 6.4 style: simulated two-link motion (60 s, 100 Hz, MEMS) with soft-tissue "
      "artefacts, %d runs; Eavg (Std) [mm]\n",
      sta_runs);
  std::vector<std::vector<double>> err(4);
  const JointMethod methods[] = {JointMethod::kLeastSquares, JointMethod::kSumOfSquares,
                                 JointMethod::kSumOfAbsolute, JointMethod::kIrls};
  for (int j = 0; j < sta_runs; ++j) {
    mova::sim::TwoLinkOptions link;
    link.sta_std_m_per_rad = 0.018 / 3.14159265358979323846;
    link.seed = seed * 104729ULL + static_cast<std::uint64_t>(j);
    mova::sim::SimulationOptions so;
    so.seed = link.seed;
    const mova::sim::TwoLinkRecording two = mova::sim::simulate_two_link(link, so);
    for (int m = 0; m < 4; ++m) {
      mova::joint::JointDataOptions dopt;
      dopt.orientations = methods[m] == JointMethod::kLeastSquares;
      mova::joint::JointOptions o;
      o.method = methods[m];
      const mova::joint::JointResult r =
          mova::joint::estimate_joint_centre(mova::joint::joint_data(two.recording, dopt), o);
      err[static_cast<std::size_t>(m)].push_back(
          1e3 * 0.5 * ((r.r1 - two.r1_m).norm() + (r.r2 - two.r2_m).norm()));
    }
  }
  double mean[4];
  for (int m = 0; m < 4; ++m) {
    double mu = 0, sd = 0;
    for (double v : err[static_cast<std::size_t>(m)]) mu += v / sta_runs;
    for (double v : err[static_cast<std::size_t>(m)]) sd += (v - mu) * (v - mu) / sta_runs;
    mean[m] = mu;
    std::printf("%-5s mean of r1, r2 errors %.2f (%.2f)\n",
                mova::joint::to_string(methods[m]).c_str(), mu, std::sqrt(sd));
  }
  std::printf(
      "thesis Table 6.4 (its real recording + STA): LS 31.6/22.7, SS 17.6/11.2, SA 15.2/10.4\n");
  const bool robust_wins = mean[2] <= mean[1] && mean[3] <= mean[1];
  std::printf("SA and IRLS %s SS\n", robust_wins ? "at most" : "NOT at most");

  // Thesis 6.5.5: the cost surfaces over the x-coordinates of r1 and r2 (±40 mm around the truth)
  // for the simulated circles (link 2 on a cone, link 1 swinging a little, as S6) and for the
  // random motion: local minima and how flat the valley is along r1 (Figs. 6.4–6.5).
  std::printf("\nCost surfaces (thesis 6.5.5), x of r1 and r2 within ±40 mm of the truth:\n");
  for (const auto motion :
       {mova::sim::TwoLinkMotion::kRandom, mova::sim::TwoLinkMotion::kCircles}) {
    mova::sim::TwoLinkOptions link;
    link.motion = motion;
    link.seed = seed;
    mova::sim::SimulationOptions so;
    so.seed = seed;
    const mova::sim::TwoLinkRecording two = mova::sim::simulate_two_link(link, so);
    mova::joint::JointVector truth;
    truth << two.r1_m, two.r2_m;
    const JointData d = mova::joint::joint_data(two.recording);
    const mova::joint::CostSurface cs = mova::joint::cost_surface(d, truth, 0.04, 41);
    const mova::joint::JointResult r = mova::joint::estimate_joint_centre(d, {});
    std::printf(
        "%-8s minima SS %d, SA %d; curvature along x1 / along x2: SS %.3f, SA %.3f; "
        "excitation sensor 1 %.2f, sensor 2 %.2f; %s\n",
        motion == mova::sim::TwoLinkMotion::kRandom ? "random" : "circles", cs.ss_minima,
        cs.sa_minima, cs.ss_curvature_ratio, cs.sa_curvature_ratio, r.excitation1, r.excitation2,
        r.well_conditioned ? "determined" : "refused as not determined");
  }

  if (check) std::printf("%s\n", pass ? "all targets met" : "TARGET MISSED");
  return check && !pass ? 1 : 0;
}
