#pragma once
// Helpers for the io tests: fixture folder, writing small files, checking error messages.

#include <gtest/gtest.h>
#include <zlib.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "mova/core/error.hpp"

namespace mova::test {

/// tests/io/data beside this file.
inline std::filesystem::path io_fixture_dir() {
  return std::filesystem::path(__FILE__).parent_path() / "data";
}

inline void write_text(const std::filesystem::path& path, const std::string& content) {
  std::ofstream(path, std::ios::binary) << content;
}

inline void write_gz(const std::filesystem::path& path, const std::string& content) {
  gzFile file = gzopen(path.c_str(), "wb");
  ASSERT_NE(file, nullptr);
  ASSERT_EQ(gzwrite(file, content.data(), static_cast<unsigned>(content.size())),
            static_cast<int>(content.size()));
  ASSERT_EQ(gzclose(file), Z_OK);
}

/// The bytes of a file.
inline std::string read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string bytes(std::filesystem::file_size(path), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return bytes;
}

/// Runs `fn`, expects a mova::InputError, and returns it.
inline std::string input_error_message(const std::function<void()>& fn,
                                       mova::Location* where = nullptr) {
  try {
    fn();
  } catch (const mova::InputError& error) {
    if (where != nullptr) *where = error.where();
    EXPECT_FALSE(error.fix().empty()) << error.what();
    return error.what();
  } catch (const std::exception& error) {
    ADD_FAILURE() << "expected mova::InputError, got: " << error.what();
    return {};
  }
  ADD_FAILURE() << "expected mova::InputError, nothing was thrown";
  return {};
}

}  // namespace mova::test
