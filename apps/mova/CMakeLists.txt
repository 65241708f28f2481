find_package(CLI11 REQUIRED)

file(GLOB MOVA_CLI_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_executable(mova_cli ${MOVA_CLI_SOURCES})
set_target_properties(mova_cli PROPERTIES OUTPUT_NAME mova)
target_link_libraries(mova_cli PRIVATE mova::mova CLI11::CLI11)
mova_set_warnings(mova_cli)
install(TARGETS mova_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
target_compile_definitions(mova_cli PRIVATE MOVA_SOURCE_SAMPLE_DIR="${PROJECT_SOURCE_DIR}/data")
set(MOVA_SAMPLE_DATA "${PROJECT_SOURCE_DIR}/data/phone_rest_tremor_right_hand.csv"
  "${PROJECT_SOURCE_DIR}/data/README.md")
install(FILES ${MOVA_SAMPLE_DATA} DESTINATION ${CMAKE_INSTALL_DATADIR}/mova/data)

# The Python package carries the CLI (python/mova/_cli.py runs it) in mova/bin/, and `mova demo`
# finds its sample data at <exe>/../share/mova/data (cmd_demo.cpp): see python/CMakeLists.txt.
install(TARGETS mova_cli RUNTIME DESTINATION bin COMPONENT python_package EXCLUDE_FROM_ALL)
install(FILES ${MOVA_SAMPLE_DATA} DESTINATION share/mova/data COMPONENT python_package
  EXCLUDE_FROM_ALL)
