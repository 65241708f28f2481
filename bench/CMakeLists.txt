find_package(benchmark REQUIRED)
find_package(Threads REQUIRED)

# Paper I's Monte Carlo and Cramér-Rao studies (thesis 5.4.3-5.4.4): a program of its own.
add_executable(mova_calibration_mc calibration_monte_carlo.cpp)
target_link_libraries(mova_calibration_mc PRIVATE mova::mova Threads::Threads)
mova_set_warnings(mova_calibration_mc)

# Paper II's Table 6.1 (thesis 6.5.2).
add_executable(mova_joint_mc joint_monte_carlo.cpp)
target_link_libraries(mova_joint_mc PRIVATE mova::mova)
mova_set_warnings(mova_joint_mc)

# Paper III's Tables 7.1-7.4 (thesis 7.3.1, 7.4.1): LAVA on the balance and servo controllers.
add_executable(mova_lava_paper3 lava_paper3.cpp)
target_link_libraries(mova_lava_paper3 PRIVATE mova::mova)
mova_set_warnings(mova_lava_paper3)

# System identification on the Silverbox and Cascaded Tanks benchmarks (Paper III's LAVA).
add_executable(mova_sysid_benchmarks sysid_benchmarks.cpp)
target_link_libraries(mova_sysid_benchmarks PRIVATE mova::mova)
target_compile_definitions(mova_sysid_benchmarks PRIVATE
  MOVA_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
mova_set_warnings(mova_sysid_benchmarks)

# Reading speed and memory: RecordingStream or read_recording over a file (bench/read_speed.py).
add_executable(mova_read_speed_driver read_speed_driver.cpp)
target_link_libraries(mova_read_speed_driver PRIVATE mova::mova)
mova_set_warnings(mova_read_speed_driver)

# Peak memory of the streamed tremor spectra over HOURS of blocks (docs/tremor.md, "Memory").
add_executable(mova_tremor_spectra_memory tremor_spectra_memory.cpp)
target_link_libraries(mova_tremor_spectra_memory PRIVATE mova::mova)
mova_set_warnings(mova_tremor_spectra_memory)

# One executable for all Google Benchmark suites: bench/<area>_bench.cpp.
file(GLOB MOVA_BENCH_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp")
if(NOT MOVA_BENCH_SOURCES)
  return()
endif()
add_executable(mova_bench ${MOVA_BENCH_SOURCES})
target_link_libraries(mova_bench PRIVATE mova::mova benchmark::benchmark_main)
target_compile_definitions(mova_bench PRIVATE
  MOVA_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
mova_set_warnings(mova_bench)

