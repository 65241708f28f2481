// Fuzz target: the library's calibration-file loader (src/calibration/calibration_file.cpp), the
// one `mova apply-calibration` uses, on a file holding the input.

#include "fuzz_support.hpp"
#include "mova/calibration/calibration_file.hpp"
#include "mova/core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path path = mova::fuzz::scratch_dir() / "calibration.json";
  mova::fuzz::write_file(path, mova::fuzz::as_text(data, size));
  try {
    (void)mova::calibration::read_calibration_file(path);
  } catch (const mova::Error& e) {
    mova::fuzz::note_refusal(e);
    // A documented outcome: the file is refused with a message.
  }
  return 0;
}
