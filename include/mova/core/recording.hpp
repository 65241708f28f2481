#pragma once
/// @file
/// @brief In-memory inertial recordings: time stamps, accelerometer, gyroscope, magnetometer.
///
/// Values are stored in SI units (docs/conventions.md, Units) — acceleration in m/s², angular rate
/// in rad/s, time in s — with two exceptions that cannot be converted without a calibration:
/// raw sensor counts, and magnetometer readings in arbitrary units. The magnetic field is stored
/// in µT, the unit every magnetometer reports and in which the geomagnetic field (25–65 µT)
/// reads naturally. Each sample is one row of an N×3 matrix.

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include "mova/core/enum_names.hpp"

namespace mova {

/// @brief N×3 matrix, one sample (x, y, z) per row.
using Samples3 = Eigen::Matrix<double, Eigen::Dynamic, 3>;
/// @brief N×4 quaternions, one row [w x y z] per sample (q_ns: sensor → navigation frame).
using Quaternions = Eigen::Matrix<double, Eigen::Dynamic, 4>;

/// @brief Unit of stored accelerometer values.
enum class AccUnit {
  kMetersPerSecond2,  ///< specific force in m/s² (g-units are converted on reading)
  kCounts,            ///< raw ADC counts: needs a calibration (Paper I) before use
};

/// @brief Names of AccUnit: "m_s2", "counts" (core/enum_names.hpp).
inline constexpr EnumNames<AccUnit, 2> kAccUnitNames{
    "accelerometer unit", {{{AccUnit::kMetersPerSecond2, "m_s2"}, {AccUnit::kCounts, "counts"}}}};
[[nodiscard]] constexpr const auto& enum_names(AccUnit) { return kAccUnitNames; }
[[nodiscard]] inline std::string to_string(AccUnit value) { return std::string(enum_name(value)); }
/// @brief Unit of stored gyroscope values.
enum class GyrUnit {
  kRadPerSecond,  ///< rad/s (deg/s are converted on reading)
  kCounts,        ///< raw ADC counts
};

/// @brief Names of GyrUnit: "rad_s", "counts" (core/enum_names.hpp).
inline constexpr EnumNames<GyrUnit, 2> kGyrUnitNames{
    "gyroscope unit", {{{GyrUnit::kRadPerSecond, "rad_s"}, {GyrUnit::kCounts, "counts"}}}};
[[nodiscard]] constexpr const auto& enum_names(GyrUnit) { return kGyrUnitNames; }
[[nodiscard]] inline std::string to_string(GyrUnit value) { return std::string(enum_name(value)); }
/// @brief Unit of stored magnetometer values.
enum class MagUnit {
  kMicroTesla,  ///< µT (nT and gauss are converted on reading)
  kArbitrary,   ///< arbitrary units: only direction and relative norm are meaningful
};

/// @brief Names of MagUnit: "uT", "au" (core/enum_names.hpp).
inline constexpr EnumNames<MagUnit, 2> kMagUnitNames{
    "magnetometer unit", {{{MagUnit::kMicroTesla, "uT"}, {MagUnit::kArbitrary, "au"}}}};
[[nodiscard]] constexpr const auto& enum_names(MagUnit) { return kMagUnitNames; }
[[nodiscard]] inline std::string to_string(MagUnit value) { return std::string(enum_name(value)); }

/// @brief The samples of one IMU. A matrix with zero rows means the sensor is absent.
struct ImuSamples {
  Samples3 acc;  ///< accelerometer, specific force in the sensor frame (+|g| up at rest)
  Samples3 gyr;  ///< gyroscope, angular rate of the sensor frame in the sensor frame
  Samples3 mag;  ///< magnetometer, field in the sensor frame
  AccUnit acc_unit = AccUnit::kMetersPerSecond2;
  GyrUnit gyr_unit = GyrUnit::kRadPerSecond;
  MagUnit mag_unit = MagUnit::kMicroTesla;

  [[nodiscard]] bool has_acc() const { return acc.rows() > 0; }
  [[nodiscard]] bool has_gyr() const { return gyr.rows() > 0; }
  [[nodiscard]] bool has_mag() const { return mag.rows() > 0; }
};

/// @brief A named column that is not a sensor channel (e.g. BROAD's `opt_qw`, `movement`).
struct ExtraColumn {
  std::string name;        ///< header name, as in the file
  Eigen::VectorXd values;  ///< one value per sample (NaN where the file says nan)
};

/// @brief Where a recording came from and what the reader assumed or changed.
struct Provenance {
  std::string source;              ///< file or folder it was read from, or "simulator: ..."
  std::string format;              ///< "csv", "csv.gz", "phyphox", "sensor-logger", "simulated"
  std::vector<std::string> notes;  ///< conversions, assumptions, resampling, in plain words
  /// false when a reader made the time stamps t = k / rate from a stated rate because the
  /// file has no time column; true when they were read from the file (phone exports always
  /// have them) or given with the data (the simulator)
  bool time_from_file = true;
};

/// @brief The time stamps of one sensor stream as the device delivered them, before the
///        streams of an export were merged onto one time base (io::merge_streams).
///
/// Inside a gap of its own stream a merged sensor holds NaN: no sensor is interpolated across
/// one of its own gaps.
struct SensorStream {
  std::string sensor;   ///< what the stream delivered: "acc", "gyr" or "mag"
  std::string source;   ///< the file it was read from (its name within an export folder)
  Eigen::VectorXd t_s;  ///< [s] its own time stamps, on the recording's clock
};

/// @brief A recording of one IMU (imus.size() == 1) or of two IMUs on two links
///        (imus.size() == 2, Paper II), all sampled at the same time stamps.
struct Recording {
  Eigen::VectorXd t_s;             ///< time stamps [s], strictly increasing
  std::vector<ImuSamples> imus;    ///< one entry per sensor; `acc1_…` is imus[0]
  std::vector<ExtraColumn> extra;  ///< further numeric columns, in file order
  /// The sensor streams merged onto t_s, each with its own time stamps (phone exports, one file
  /// per sensor, or each sensor of a multi-rate file). Empty when every sensor was sampled at
  /// t_s (one CSV file whose lines all hold every sensor).
  std::vector<SensorStream> streams;
  double nominal_rate_hz = 0.0;  ///< stated rate, or the median rate of the time stamps
  bool resampled = false;        ///< true when the samples were interpolated onto a grid
  Provenance provenance;

  /// @brief Number of samples.
  [[nodiscard]] Eigen::Index size() const { return t_s.size(); }
  /// @brief The i-th IMU; throws mova::Error when the recording has fewer sensors.
  [[nodiscard]] const ImuSamples& imu(std::size_t i = 0) const;
  [[nodiscard]] ImuSamples& imu(std::size_t i = 0);
  /// @brief The extra column with this name, or nullptr.
  [[nodiscard]] const ExtraColumn* find_extra(std::string_view name) const;
  /// @brief Duration from the first to the last time stamp [s] (0 for fewer than 2 samples).
  [[nodiscard]] double duration_s() const;
};

}  // namespace mova
