#pragma once
// Internal to src/io: the column names of known apps, datasets and loggers, translated into
// mova's naming rule (classify_column), and what a per-sensor file's name says about its x, y, z
// columns. The sources of each layout are listed in tests/io/data/README.md.

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mova::io::detail {

/// A column name of a known app or dataset, in mova's words.
struct VendorName {
  std::string name;              ///< mova's name: "t_s", "timestamp_ns", "acc_x_m_s2", "gyr_y"
  std::string layout;            ///< whose name it is, for the note: "phyphox", "EuRoC/ASL", …
  bool unit_unknown = false;     ///< a sensor name without a unit (AccX): inferred or asked for
  bool gravity_removed = false;  ///< linear acceleration; then `name` is linear_acc_<axis>_<unit>
};

/// The mova name of a lower-case column name that is not one of mova's own: phyphox
/// ("time (s)", "acceleration x (m/s^2)", "linear acceleration x (m/s^2)", "gyroscope x (deg/s)",
/// "magnetic field x (µt)"), EuRoC/ASL ("#timestamp [ns]", "w_rs_s_x [rad s^-1]",
/// "a_rs_s_x [m s^-2]") and logger styles ("accx", "accel_x", "gyro_x (dps)", "magx",
/// "rotation_rate_x_rad_s"). nullopt for anything else (an extra column).
std::optional<VendorName> vendor_column_name(std::string_view lower);

/// The quantity of the x, y, z columns of a per-sensor file, told by the file's name.
enum class FileQuantity {
  kNone,                      ///< the name says nothing
  kSpecificForce,             ///< acceleration including gravity
  kLinearAcceleration,        ///< gravity removed
  kGravity,                   ///< the gravity estimate alone
  kUncalibratedAcceleration,  ///< Sensor Logger's raw accelerometer (unit and sign by platform)
  kAngularRate,
  kMagneticField,
};

/// What `source`'s file name (without .csv / .csv.gz) says: Sensor Logger's names
/// (TotalAcceleration, Accelerometer — gravity removed —, AccelerometerUncalibrated, Gravity,
/// Gyroscope[Uncalibrated], Magnetometer[Uncalibrated]) when `sensor_logger` (the header has
/// seconds_elapsed); otherwise generic names containing acc/accel, linear, gyro/gyr, mag.
FileQuantity quantity_of_file(const std::string& source, bool sensor_logger);

/// The columns of an iOS CoreMotion device-motion table (CMDeviceMotion flattened to one row a
/// sample, as mPower / mhealthtools, Sensor Logger and many iOS loggers write it).
struct DeviceMotionColumns {
  std::array<std::size_t, 3> user{};     ///< userAcceleration x, y, z
  std::array<std::size_t, 3> gravity{};  ///< gravity x, y, z
  bool in_g = true;                      ///< CoreMotion's unit g; false: the names say m/s²
  bool unit_stated = false;              ///< the names carry the unit (_g, (G), _m_s2)
};

/// The device-motion columns of a header (lower-case names), when it has all six of
/// user_acc_* / user_acceleration_* / useracceleration.* and gravity_* in one unit.
std::optional<DeviceMotionColumns> find_device_motion(const std::vector<std::string>& lower);

/// Lower-case name with '.', ' ', '(', '[' made '_', ')' and ']' dropped, and runs of '_' made
/// one, without a trailing '_': "userAcceleration.x" → "useracceleration_x",
/// "user_acc_x(G)" → "user_acc_x_g".
std::string flatten_name(std::string_view lower);

}  // namespace mova::io::detail
