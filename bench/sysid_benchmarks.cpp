// System identification on two public nonlinear benchmarks, printed beside the reference
// results of ../shared/data/sysid/README.md: Silverbox (an electronic Duffing oscillator,
// multisine test block, RMSE in mV) and Cascaded Tanks (RMSE in V). Every RMSE is of the
// free-run simulation (7.6)-(7.7) from the test input, after the benchmark's initial samples.
//
// Usage: mova_sysid_benchmarks [--data DIR] [--no-explore]
//   DIR is the shared data folder (default: $MOVA_DATA_DIR, else ../shared/data beside the
//   repository). The first table is the benchmark's settings; unless --no-explore, the
//   following ones vary one thing at a time (the input delay nk, the basis' domain scale, the
//   coordinate-descent sweeps, M, the intercept) to show what the figures depend on.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "mova/core/error.hpp"
#include "mova/io/reader.hpp"
#include "mova/sysid/metrics.hpp"
#include "mova/sysid/model.hpp"

namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using mova::sysid::BasisKind;
using mova::sysid::IdentificationData;
using mova::sysid::IdentificationOptions;
using mova::sysid::IdentifiedModel;

// A benchmark's training record, test record, initial samples and RMSE unit.
struct Benchmark {
  std::string name;
  IdentificationData train;
  MatrixXd test_input, test_output;
  Index init = 0;
  double unit = 1.0;  // RMSE multiplier: 1e3 for mV
  std::string unit_name;
};

Eigen::VectorXd column(const mova::Recording& r, const char* name, const std::string& file) {
  const mova::ExtraColumn* c = r.find_extra(name);
  if (c == nullptr)
    throw mova::InputError(std::string("no column '") + name + "'", {}, "use the file in " + file);
  return c->values;
}

// Silverbox, the official multisine split: train [40650, 105712), test [105712, 127400); the
// first 50 test samples initialise the simulation. No time column: fs = 1e7 / 2^14.
Benchmark silverbox(const std::filesystem::path& dir) {
  mova::io::ReadOptions ro;
  ro.rate_hz = 1e7 / 16384.0;
  const std::string file = (dir / "silverbox_SNLS80mV.csv").string();
  const mova::Recording r = mova::io::read_csv(file, ro);
  const Eigen::VectorXd u = column(r, "u_V", file), y = column(r, "y_V", file);
  Benchmark b;
  b.name = "Silverbox";
  const Index t0 = 40650, t1 = 105712, t2 = 127400;
  b.train.input = u.segment(t0, t1 - t0);
  b.train.output = y.segment(t0, t1 - t0);
  b.train.source = file;
  b.train.first_row = 2 + t0;
  b.test_input = u.segment(t1, t2 - t1);
  b.test_output = y.segment(t1, t2 - t1);
  b.init = 50;
  b.unit = 1e3;
  b.unit_name = "mV";
  return b;
}

// Cascaded Tanks: estimate on *_est, test on *_val, 5 initial samples.
Benchmark tanks(const std::filesystem::path& dir) {
  const std::string file = (dir / "cascaded_tanks.csv").string();
  const mova::Recording r = mova::io::read_csv(file);
  Benchmark b;
  b.name = "Tanks";
  b.train.input = column(r, "u_est_V", file);
  b.train.output = column(r, "y_est_V", file);
  b.train.source = file;
  b.train.first_row = 2;
  b.test_input = column(r, "u_val_V", file);
  b.test_output = column(r, "y_val_V", file);
  b.init = 5;
  b.unit = 1.0;
  b.unit_name = "V";
  return b;
}

struct Result {
  IdentifiedModel model;
  double rmse = NAN;
  Index clamped = 0;
  Index diverged_at = -1;
  double seconds = 0;
};

Result run(const Benchmark& b, const IdentificationOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  Result r;
  r.model = mova::sysid::identify({b.train}, o);
  const mova::sysid::ModelResponse sim =
      mova::sysid::simulate(r.model, b.test_input, b.test_output, b.init);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.clamped = sim.clamped;
  r.diverged_at = sim.diverged_at;
  if (sim.diverged_at < 0) {
    const Index n = b.test_output.rows() - b.init;
    r.rmse =
        b.unit *
        mova::sysid::fit_metrics(b.test_output.bottomRows(n), sim.output.bottomRows(n)).rmse(0);
  }
  return r;
}

IdentificationOptions options(int na, int nb, int nk, BasisKind basis, int m = 3,
                              double scale = 1.3, int sweeps = 3, bool intercept = true) {
  IdentificationOptions o;
  o.orders.na = na;
  o.orders.nb = nb;
  o.orders.nk = nk;
  o.orders.intercept = intercept;
  o.basis = basis;
  o.basis_functions = m;
  o.latent_lags = 1;
  o.domain_scale = scale;
  o.lava.sweeps = sweeps;
  return o;
}

std::string describe(const IdentificationOptions& o) {
  char text[160];
  if (o.basis == BasisKind::kNone)
    std::snprintf(text, sizeof text, "na=%d nb=%d nk=%d%s", o.orders.na, o.orders.nb, o.orders.nk,
                  o.orders.intercept ? "" : " no-1");
  else
    std::snprintf(text, sizeof text, "na=%d nb=%d nk=%d M=%d L=%.2f sw=%d%s", o.orders.na,
                  o.orders.nb, o.orders.nk, o.basis_functions, o.domain_scale, o.lava.sweeps,
                  o.orders.intercept ? "" : " no-1");
  return text;
}

void header() {
  std::printf("%-10s %-5s %-36s %6s %7s %10s %9s %8s %8s\n", "benchmark", "model", "orders", "nz",
              "|Z|_0", "RMSE", "reference", "clamped", "time_s");
}

void row(const Benchmark& b, const IdentificationOptions& o, const char* reference) {
  const Result r = run(b, o);
  char rmse[32];
  if (r.diverged_at >= 0)
    std::snprintf(rmse, sizeof rmse, "div@%ld", static_cast<long>(r.diverged_at));
  else
    std::snprintf(rmse, sizeof rmse, "%.3f %s", r.rmse, b.unit_name.c_str());
  std::printf("%-10s %-5s %-36s %6ld %7ld %10s %9s %8ld %8.3f\n", b.name.c_str(),
              o.basis == BasisKind::kNone ? "ARX" : "LAVA", describe(o).c_str(),
              static_cast<long>(r.model.nz()), static_cast<long>(r.model.nonzero()), rmse,
              reference, static_cast<long>(r.clamped), r.seconds);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path dir;
  bool explore = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--data" && i + 1 < argc) {
      dir = argv[++i];
    } else if (a == "--no-explore") {
      explore = false;
    } else {
      std::fprintf(stderr, "usage: mova_sysid_benchmarks [--data DIR] [--no-explore]\n");
      return 2;
    }
  }
  if (dir.empty()) {
    const char* env = std::getenv("MOVA_DATA_DIR");
    dir = env != nullptr ? env : MOVA_DEFAULT_DATA_DIR;
  }
  dir /= "sysid";
  if (!std::filesystem::is_directory(dir)) {
    std::printf("skipped: %s not found (set MOVA_DATA_DIR or --data)\n", dir.string().c_str());
    return 0;
  }
  try {
    const Benchmark sb = silverbox(dir);
    const Benchmark ct = tanks(dir);
    constexpr BasisKind kNone = BasisKind::kNone, kLap = BasisKind::kLaplace;

    std::printf("Free-run simulation RMSE on the test data (references: the data README)\n");
    header();
    row(sb, options(2, 2, 0, kNone), "7.79 mV");
    row(sb, options(2, 2, 1, kNone), "7.79 mV");
    row(sb, options(4, 4, 1, kLap, 6, 1.3), "4.02 mV");
    row(ct, options(3, 3, 0, kNone), "0.65 V");
    row(ct, options(3, 3, 1, kNone), "0.65 V");
    row(ct, options(3, 3, 1, kLap, 3, 1.3), "-");
    if (!explore) return 0;

    std::printf("\nSilverbox LAVA (na=nb=4, M=6): input delay, domain scale, sweeps\n");
    header();
    for (int nk : {0, 1})
      for (double scale : {1.2, 1.3, 1.4, 1.5}) row(sb, options(4, 4, nk, kLap, 6, scale), "4.02");
    for (int sweeps : {1, 5, 10}) row(sb, options(4, 4, 1, kLap, 6, 1.3, sweeps), "4.02");
    row(sb, options(4, 4, 1, kLap, 6, 1.3, 3, false), "4.02");

    std::printf("\nSilverbox: other orders and M\n");
    header();
    for (int m : {4, 8, 10}) row(sb, options(4, 4, 1, kLap, m, 1.3), "-");
    row(sb, options(2, 2, 1, kLap, 6, 1.3), "-");
    row(sb, options(4, 4, 0, kNone), "-");
    row(sb, options(4, 4, 1, kNone), "-");

    std::printf("\nCascaded Tanks LAVA (na=nb=3): input delay, M, domain scale, sweeps\n");
    header();
    for (int nk : {0, 1})
      for (int m : {2, 3, 4, 6, 8}) row(ct, options(3, 3, nk, kLap, m, 1.3), "-");
    for (double scale : {1.2, 1.4, 1.5}) row(ct, options(3, 3, 1, kLap, 3, scale), "-");
    for (int sweeps : {1, 10}) row(ct, options(3, 3, 1, kLap, 3, 1.3, sweeps), "-");
    row(ct, options(2, 2, 1, kLap, 3, 1.3), "-");
    row(ct, options(3, 3, 1, kLap, 3, 1.3, 3, false), "-");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
