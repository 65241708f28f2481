// Fuzz target: the phone-export readers (read_phyphox, read_sensor_logger, and read_recording's
// recognition of the folder) on an export folder made from the input.
//
// Input: one byte of settings, then up to three files separated by NUL bytes: the
// accelerometer's, the gyroscope's, the magnetometer's (fewer parts: fewer files).
//   bit 0: a Sensor Logger export (TotalAcceleration.csv, Gyroscope.csv, Magnetometer.csv),
//          else phyphox (Accelerometer.csv, Gyroscope.csv, Magnetometer.csv)
//   bit 1: read_recording (the folder's format found from the files' headers)
//   bit 2: allow gaps; bit 3: resample; bit 4: rate 100 Hz
//   bit 5: Sensor Logger only: also its Accelerometer.csv (gravity removed; a copy of the first)

#include <array>

#include "fuzz_support.hpp"
#include "mova/core/error.hpp"
#include "mova/io/reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::uint8_t flags = data[0];
  const bool logger = (flags & 1) != 0;
  const std::vector<std::string_view> parts =
      mova::fuzz::split_at_nul(mova::fuzz::as_text(data + 1, size - 1), 3);

  const std::filesystem::path folder = mova::fuzz::empty_folder("export");
  const std::array<const char*, 3> names{logger ? "TotalAcceleration.csv" : "Accelerometer.csv",
                                         "Gyroscope.csv", "Magnetometer.csv"};
  for (std::size_t i = 0; i < parts.size(); ++i)
    mova::fuzz::write_file(folder / names[i], parts[i]);
  if (logger && (flags & 32) != 0) mova::fuzz::write_file(folder / "Accelerometer.csv", parts[0]);

  mova::io::ReadOptions options;
  options.allow_gaps = (flags & 4) != 0;
  options.resample = (flags & 8) != 0;
  options.rate_hz = (flags & 16) != 0 ? 100.0 : 0.0;
  try {
    if ((flags & 2) != 0) {
      (void)mova::io::read_recording(folder, options);
    } else if (logger) {
      (void)mova::io::read_sensor_logger(folder, options);
    } else {
      (void)mova::io::read_phyphox(folder, options);
    }
  } catch (const mova::Error& e) {
    mova::fuzz::note_refusal(e);
    // A documented outcome: the export is refused with a message.
  }
  return 0;
}
