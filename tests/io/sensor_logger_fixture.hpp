#pragma once
// Sensor Logger exports with holes, written from a recording: the layout of its Android and iOS
// CSV exports (one file per sensor: `time` [ns since the epoch], `seconds_elapsed`, `z`, `y`,
// `x`), as in the public exports where the gaps were first seen.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

#include "mova/core/recording.hpp"

namespace mova::test {

/// An open time interval (from_s, to_s) in which a sensor delivered nothing.
struct Hole {
  double from_s;
  double to_s;
};

inline bool in_hole(double t, const std::vector<Hole>& holes) {
  for (const Hole& h : holes) {
    if (t > h.from_s && t < h.to_s) return true;
  }
  return false;
}

/// One Sensor Logger file, leaving out the samples inside `holes`.
inline void write_logger_file(const std::filesystem::path& path, const Eigen::VectorXd& t,
                              const Samples3& xyz, const std::vector<Hole>& holes) {
  std::ofstream out(path);
  out << "time,seconds_elapsed,z,y,x\n";
  char line[200];
  for (Eigen::Index k = 0; k < t.size(); ++k) {
    if (in_hole(t(k), holes)) continue;
    std::snprintf(line, sizeof line, "%lld,%.9f,%.17g,%.17g,%.17g\n",
                  1700000000000000000LL + std::llround(t(k) * 1e9), t(k), xyz(k, 2), xyz(k, 1),
                  xyz(k, 0));
    out << line;
  }
}

/// A Sensor Logger export of a recording whose gyroscope and magnetometer have holes
/// while the accelerometer runs on (as seen in a real export: 85 s without gyroscope).
inline void write_logger_export(const std::filesystem::path& dir, const Recording& rec,
                                const std::vector<Hole>& gyr_holes,
                                const std::vector<Hole>& mag_holes) {
  std::filesystem::create_directories(dir);
  const ImuSamples& imu = rec.imu();
  write_logger_file(dir / "TotalAcceleration.csv", rec.t_s, imu.acc, {});
  write_logger_file(dir / "Gyroscope.csv", rec.t_s, imu.gyr, gyr_holes);
  write_logger_file(dir / "Magnetometer.csv", rec.t_s, imu.mag, mag_holes);
}

}  // namespace mova::test
