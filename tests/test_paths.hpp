#pragma once
// Paths the tests need, defined in a file CMake generates (tests/CMakeLists.txt).

namespace mova::test {

/// The shared reference recordings beside the repository (../shared/data); the environment
/// variable MOVA_DATA_DIR overrides it at run time (shared_data_dir()).
extern const char* const kDefaultDataDir;
/// The repository's root.
extern const char* const kSourceDir;
/// The built `mova` command; empty when the CLI is not built.
extern const char* const kCliPath;

}  // namespace mova::test
