cmake_minimum_required(VERSION 3.20)
project(mova VERSION 0.1.0 DESCRIPTION "Inertial sensors for human movement analysis" LANGUAGES CXX)

option(MOVA_BUILD_TESTS "Build the GoogleTest suite and register it with CTest" ON)
option(MOVA_BUILD_CLI "Build the mova command-line tool" ON)
option(MOVA_BUILD_PYTHON "Build the pybind11 module" ON)
option(MOVA_BUILD_BENCH "Build the Google Benchmark suites" ON)
option(MOVA_WERROR "Treat compiler warnings as errors" OFF)
option(MOVA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# The Python module links the static library into a shared object.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(MovaWarnings)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)
# fast_float (header-only; Debian libfast-float-dev) parses the numbers of CSV files.
find_path(FAST_FLOAT_INCLUDE_DIR fast_float/fast_float.h)
if(NOT FAST_FLOAT_INCLUDE_DIR)
  message(FATAL_ERROR "fast_float/fast_float.h not found: install libfast-float-dev "
                      "(scripts/install-deps.sh does), or give -DFAST_FLOAT_INCLUDE_DIR=<dir>")
endif()
# Ceres' Jets differentiate Paper I's likelihood through the EKF; they are used inside the
# library's sources only, so its installed headers and consumers do not need Ceres.
find_package(Ceres 2 REQUIRED)

# ---- the library: one target, sources grouped by area under src/<area>/ ----
file(GLOB_RECURSE MOVA_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
add_library(mova ${MOVA_SOURCES})
add_library(mova::mova ALIAS mova)
target_compile_features(mova PUBLIC cxx_std_20)
configure_file(cmake/version.hpp.in "${PROJECT_BINARY_DIR}/include/mova/version.hpp" @ONLY)
target_include_directories(mova PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(mova PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
                      PRIVATE ZLIB::ZLIB Threads::Threads)
target_include_directories(mova SYSTEM PRIVATE ${FAST_FLOAT_INCLUDE_DIR})
target_include_directories(mova SYSTEM PRIVATE
  $<TARGET_PROPERTY:Ceres::ceres,INTERFACE_INCLUDE_DIRECTORIES>)
mova_set_warnings(mova)
set_target_properties(mova PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})

if(MOVA_BUILD_CLI)
  add_subdirectory(apps/mova)
endif()

if(MOVA_BUILD_TESTS OR MOVA_BUILD_PYTHON)
  # Debian's interpreter: SciPy (the test oracle) and pybind11 come from Debian's packages.
  find_package(Python3 COMPONENTS Interpreter Development.Module)
endif()

if(MOVA_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(MOVA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(MOVA_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# ---- install and export: find_package(mova) from an outside project ----
include(CMakePackageConfigHelpers)
install(TARGETS mova EXPORT movaTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/mova DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES "${PROJECT_BINARY_DIR}/include/mova/version.hpp"
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/mova)
install(EXPORT movaTargets NAMESPACE mova:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mova)
configure_package_config_file(cmake/movaConfig.cmake.in
  "${CMAKE_CURRENT_BINARY_DIR}/movaConfig.cmake"
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mova)
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/movaConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/movaConfig.cmake"
  "${CMAKE_CURRENT_BINARY_DIR}/movaConfigVersion.cmake"
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mova)
