#pragma once
// Shared helpers for the GoogleTest suite.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <initializer_list>
#include <string>
#include <vector>

#include "mova/core/error.hpp"
#include "mova/core/recording.hpp"
#include "test_paths.hpp"

namespace mova::test {

/// A BROAD trial's optical reference (opt_qw..opt_qz, NaN where occluded) and its movement mask
/// (movement == 1: the samples BROAD's metric counts).
struct BroadReference {
  Quaternions q_ref;
  std::vector<bool> moving;
};
inline BroadReference broad_reference(const Recording& rec) {
  BroadReference r;
  r.q_ref.resize(rec.size(), 4);
  const char* names[] = {"opt_qw", "opt_qx", "opt_qy", "opt_qz"};
  for (int c = 0; c < 4; ++c) r.q_ref.col(c) = rec.find_extra(names[c])->values;
  const Eigen::VectorXd& movement = rec.find_extra("movement")->values;
  r.moving.resize(static_cast<std::size_t>(rec.size()));
  for (Eigen::Index k = 0; k < rec.size(); ++k) {
    r.moving[static_cast<std::size_t>(k)] = movement(k) == 1.0;
  }
  return r;
}

/// The folder of shared reference recordings: $MOVA_DATA_DIR, else ../shared/data beside the
/// repository. Empty when it does not exist.
inline std::filesystem::path shared_data_dir() {
  const char* env = std::getenv("MOVA_DATA_DIR");
  std::filesystem::path dir = env != nullptr ? env : kDefaultDataDir;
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

/// Runs fn, which must throw ConfigError whose message contains every one of parts and a fix.
template <typename F>
void expect_config_error(F fn, std::initializer_list<const char*> parts) {
  try {
    fn();
    ADD_FAILURE() << "no ConfigError; expected one mentioning " << *parts.begin();
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    for (const char* p : parts) EXPECT_NE(msg.find(p), std::string::npos) << msg;
    EXPECT_NE(msg.find("Fix"), std::string::npos) << msg;
  }
}

}  // namespace mova::test

/// Skip the current test, with a message, when the shared data folder (or a subfolder) is absent.
#define MOVA_REQUIRE_DATA(subdir)                                                      \
  const std::filesystem::path data_dir = ::mova::test::shared_data_dir() / (subdir);   \
  if (::mova::test::shared_data_dir().empty() || !std::filesystem::exists(data_dir)) { \
    GTEST_SKIP() << "shared reference data not found (" << (subdir)                    \
                 << "); set MOVA_DATA_DIR to the shared/data folder to run this test"; \
  }
