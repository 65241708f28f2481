#pragma once
// Shared helpers for the GoogleTest suite.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace mova::test {

/// The folder of shared reference recordings: $MOVA_DATA_DIR, else ../shared/data beside the
/// repository. Empty when it does not exist.
inline std::filesystem::path shared_data_dir() {
  const char* env = std::getenv("MOVA_DATA_DIR");
  std::filesystem::path dir = env != nullptr ? env : MOVA_DEFAULT_DATA_DIR;
  return std::filesystem::is_directory(dir) ? dir : std::filesystem::path{};
}

/// A fresh, empty temporary folder, removed with the object.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "mova-test-XXXXXX").string();
    path_ = mkdtemp(pattern.data());
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  [[nodiscard]] std::filesystem::path operator/(const std::string& name) const {
    return path_ / name;
  }

 private:
  std::filesystem::path path_;
};

}  // namespace mova::test

/// Skip the current test, with a message, when the shared data folder (or a subfolder) is absent.
#define MOVA_REQUIRE_DATA(subdir)                                                      \
  const std::filesystem::path data_dir = ::mova::test::shared_data_dir() / (subdir);   \
  if (::mova::test::shared_data_dir().empty() || !std::filesystem::exists(data_dir)) { \
    GTEST_SKIP() << "shared reference data not found (" << (subdir)                    \
                 << "); set MOVA_DATA_DIR to the shared/data folder to run this test"; \
  }
