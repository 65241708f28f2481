find_package(GTest REQUIRED)
find_package(Ceres REQUIRED)  # Jets: the orientation EKF is differentiated through (Paper I)
include(GoogleTest)

# One executable for all C++ tests: tests/<area>/<algorithm>_test.cpp.
file(GLOB_RECURSE MOVA_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
if(NOT TARGET mova_cli)
  list(FILTER MOVA_TEST_SOURCES EXCLUDE REGEX "/cli/")
endif()
# The paths the tests need are compiled into one generated file, so that the other test objects
# do not depend on where the checkout is (ccache then shares them between checkouts).
file(GENERATE OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/test_paths.cpp" CONTENT
"#include \"test_paths.hpp\"
namespace mova::test {
const char* const kDefaultDataDir = \"${PROJECT_SOURCE_DIR}/../shared/data\";
const char* const kSourceDir = \"${PROJECT_SOURCE_DIR}\";
const char* const kCliPath = \"$<$<TARGET_EXISTS:mova_cli>:$<TARGET_FILE:mova_cli>>\";
}  // namespace mova::test
")
add_executable(mova_tests ${MOVA_TEST_SOURCES} "${CMAKE_CURRENT_BINARY_DIR}/test_paths.cpp")
target_include_directories(mova_tests PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(mova_tests PRIVATE mova::mova GTest::gtest_main ZLIB::ZLIB Ceres::ceres)
if(TARGET mova_cli)
  add_dependencies(mova_tests mova_cli)  # tests/cli runs the built command
endif()
mova_set_warnings(mova_tests)
gtest_discover_tests(mova_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# Oracle tests in Python: the module's results against SciPy.
if(MOVA_BUILD_PYTHON AND Python3_Interpreter_FOUND)
  add_test(NAME python_oracle_tests
    COMMAND ${Python3_EXECUTABLE} -m pytest -q "${CMAKE_CURRENT_SOURCE_DIR}/python"
            -p no:cacheprovider)
  set_tests_properties(python_oracle_tests PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;MOVA_CLI=$<$<TARGET_EXISTS:mova_cli>:$<TARGET_FILE:mova_cli>>"
    TIMEOUT 600)
endif()
