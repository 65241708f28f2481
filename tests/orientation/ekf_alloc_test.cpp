// OrientationEkf::update() must not allocate, as docs/orientation.md promises: a streaming filter
// runs once per sample on a device, where an allocation takes unbounded time.
// Eigen allocates with malloc, so its run-time check (EIGEN_RUNTIME_NO_MALLOC) guards the
// Eigen side; a replaced operator new counts everything else (std containers, strings). The
// filter is instantiated here, from its internal definitions, for long double so that this
// file's Eigen settings apply to it (the double instantiation is compiled once, in the library,
// without them).

#define EIGEN_RUNTIME_NO_MALLOC
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "../../src/orientation/ekf_impl.hpp"
#include "mova/sim/scenarios.hpp"

// The replacements pair malloc with free, which GCC cannot see through the inlined new/delete.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
namespace {
std::atomic<long> g_allocations{0};
}  // namespace
void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
// The nothrow form too (std::stable_sort's buffer): otherwise its memory comes from the
// sanitizer's new and goes back through the free() above, which ASan reports as a mismatch.
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  ++g_allocations;
  return std::malloc(size == 0 ? 1 : size);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }

namespace mova::orientation {
namespace {

using Real = long double;
using Vec3L = Eigen::Matrix<Real, 3, 1>;

TEST(OrientationEkf, StreamingUpdateDoesNotAllocate) {
  sim::ScenarioOptions so;
  const sim::SimulatedRecording sim = sim::simulate_scenario("rotations", so);
  for (const MagnetometerUse use : {MagnetometerUse::kHeading, MagnetometerUse::kVector}) {
    OrientationOptions options;
    options.magnetometer = use;
    OrientationEkf<Real> ekf(options);
    const Eigen::Quaterniond q0 = from_wxyz<double>(sim.truth.q_ns.row(0).transpose());
    ekf.initialize(q0.cast<Real>(), Vec3L::Zero(), Eigen::Matrix<Real, 6, 6>::Identity() * 1e-4L,
                   MagneticReference{sim.m_n, sim.m_n.norm(), 65.0 * 3.14159265358979 / 180.0});
    const auto& imu = sim.recording.imu();
    // Converted up front: the conversion is the caller's, not the filter's.
    std::vector<Vec3L> gyr, acc, mag;
    for (Eigen::Index k = 0; k < sim.recording.size(); ++k) {
      gyr.push_back(imu.gyr.row(k).transpose().cast<Real>());
      acc.push_back(imu.acc.row(k).transpose().cast<Real>());
      mag.push_back(imu.mag.row(k).transpose().cast<Real>());
    }
    const long before = g_allocations.load();
    Eigen::internal::set_is_malloc_allowed(false);
    for (std::size_t k = 1; k < gyr.size(); ++k) ekf.update(gyr[k], acc[k], mag[k], 0.01);
    Eigen::internal::set_is_malloc_allowed(true);
    EXPECT_EQ(g_allocations.load(), before) << to_string(use);
    EXPECT_TRUE(ekf.last().acc_used);
  }
}

}  // namespace
}  // namespace mova::orientation
