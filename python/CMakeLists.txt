find_package(pybind11 CONFIG REQUIRED)

# The package `mova` = python/mova/*.py plus the compiled extension `mova._mova`.
file(GLOB MOVA_BINDING_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
pybind11_add_module(mova_python ${MOVA_BINDING_SOURCES})
set_target_properties(mova_python PROPERTIES OUTPUT_NAME _mova
  LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/python/mova")
target_link_libraries(mova_python PRIVATE mova::mova)
mova_set_warnings(mova_python)

file(GLOB MOVA_PY_FILES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/mova/*.py")
foreach(py ${MOVA_PY_FILES})
  get_filename_component(py_name "${py}" NAME)
  configure_file("${py}" "${PROJECT_BINARY_DIR}/python/mova/${py_name}" COPYONLY)
endforeach()
