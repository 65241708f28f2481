# libFuzzer targets for mova's readers and loaders (scripts/fuzz.sh builds and runs them).
# A project of its own: clang++ with -fsanitize=fuzzer,address,undefined, and only the library
# sources the targets link (core, io, the sysid model and the CLI's calibration-file loader),
# so that scripts/test.sh builds it in a minute or two.
cmake_minimum_required(VERSION 3.20)
project(mova_fuzz LANGUAGES CXX)

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "libFuzzer needs clang: configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  # -O1 -g1: ASan's advice; line numbers in the reports.
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
  set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O1 -g1" CACHE STRING "" FORCE)
endif()
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)

get_filename_component(MOVA_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/.." ABSOLUTE)
set(sanitizers -fsanitize=address,undefined -fno-sanitize-recover=undefined
  -fno-omit-frame-pointer)
set(warnings -Wall -Wextra -Wpedantic -Wshadow -Werror)

# The library sources the targets need, instrumented for coverage (fuzzer-no-link).
file(GLOB core_io_sources CONFIGURE_DEPENDS "${MOVA_ROOT}/src/core/*.cpp" "${MOVA_ROOT}/src/io/*.cpp")
add_library(mova_fuzz_lib STATIC ${core_io_sources}
  "${MOVA_ROOT}/src/sysid/model.cpp" "${MOVA_ROOT}/src/sysid/regressors.cpp"
  "${MOVA_ROOT}/src/sysid/lava.cpp" "${MOVA_ROOT}/src/calibration/calibration_file.cpp")
target_include_directories(mova_fuzz_lib PUBLIC "${MOVA_ROOT}/include" "${MOVA_ROOT}/apps/mova")
target_link_libraries(mova_fuzz_lib PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json ZLIB::ZLIB
  Threads::Threads)
target_compile_options(mova_fuzz_lib PUBLIC -fsanitize=fuzzer-no-link ${sanitizers})
target_compile_options(mova_fuzz_lib PRIVATE ${warnings})

foreach(name csv_reader phone_export model_json calibration_json)
  add_executable(fuzz_${name} "${name}.cpp")
  target_link_libraries(fuzz_${name} PRIVATE mova_fuzz_lib)
  target_compile_options(fuzz_${name} PRIVATE ${warnings})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer ${sanitizers})
endforeach()
