find_package(CLI11 REQUIRED)

file(GLOB MOVA_CLI_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_executable(mova_cli ${MOVA_CLI_SOURCES})
set_target_properties(mova_cli PROPERTIES OUTPUT_NAME mova)
target_link_libraries(mova_cli PRIVATE mova::mova CLI11::CLI11)
mova_set_warnings(mova_cli)
install(TARGETS mova_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
target_compile_definitions(mova_cli PRIVATE MOVA_SOURCE_SAMPLE_DIR="${PROJECT_SOURCE_DIR}/data")
install(FILES "${PROJECT_SOURCE_DIR}/data/phone_rest_tremor_right_hand.csv"
  "${PROJECT_SOURCE_DIR}/data/README.md" DESTINATION ${CMAKE_INSTALL_DATADIR}/mova/data)
