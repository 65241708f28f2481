#pragma once
// Shared by the fuzz targets: a private scratch folder, and writing fuzz input into files there.
//
// The targets call the readers as a user would, on files. Every outcome the library documents
// (mova::Error: InputError, ConfigError) is a normal end of an input; anything else — a crash, a
// sanitizer report, another exception (libFuzzer reports it as "deadly signal") — is a finding.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace mova::fuzz {

// A folder of this process's own, made once and removed at exit.
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    std::string pattern = (std::filesystem::temp_directory_path() / "mova-fuzz-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) std::abort();
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(scratch_dir(), ec);
    });
    return std::filesystem::path(pattern);
  }();
  return dir;
}

// A fresh, empty folder under scratch_dir() (the phone-export readers read a whole folder).
inline std::filesystem::path empty_folder(const std::string& name) {
  const std::filesystem::path folder = scratch_dir() / name;
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  return folder;
}

inline void write_file(const std::filesystem::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) std::abort();  // the scratch folder is broken: not a finding of the reader
}

// Splits `bytes` at NUL bytes into at most `parts` pieces (the last keeps any further NULs).
inline std::vector<std::string_view> split_at_nul(std::string_view bytes, std::size_t parts) {
  std::vector<std::string_view> pieces;
  while (pieces.size() + 1 < parts) {
    const std::size_t nul = bytes.find('\0');
    if (nul == std::string_view::npos) break;
    pieces.push_back(bytes.substr(0, nul));
    bytes.remove_prefix(nul + 1);
  }
  pieces.push_back(bytes);
  return pieces;
}

// With MOVA_FUZZ_VERBOSE set, prints why an input was refused (to check that seeds load).
inline void note_refusal(const std::exception& e) {
  static const bool verbose = std::getenv("MOVA_FUZZ_VERBOSE") != nullptr;
  if (verbose) std::fprintf(stderr, "refused: %s\n", e.what());
}

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace mova::fuzz
