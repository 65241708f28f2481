find_package(pybind11 CONFIG REQUIRED)

# The package `mova` = python/mova/*.py, its stubs (*.pyi, py.typed) plus the compiled extension
# `mova._mova`.
file(GLOB MOVA_BINDING_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
pybind11_add_module(mova_python ${MOVA_BINDING_SOURCES})
set_target_properties(mova_python PROPERTIES OUTPUT_NAME _mova
  LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/python/mova")
target_link_libraries(mova_python PRIVATE mova::mova)
mova_set_warnings(mova_python)

# build/<dir>/python is the same package as the installed one (PYTHONPATH for development, mypy).
file(GLOB MOVA_PY_FILES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/mova/*.py"
  "${CMAKE_CURRENT_SOURCE_DIR}/mova/*.pyi" "${CMAKE_CURRENT_SOURCE_DIR}/mova/py.typed")
foreach(py ${MOVA_PY_FILES})
  get_filename_component(py_name "${py}" NAME)
  configure_file("${py}" "${PROJECT_BINARY_DIR}/python/mova/${py_name}" COPYONLY)
endforeach()

# The component python_package is the package directory itself (setup.py installs it with
# --prefix <site-packages>/mova); apps/mova adds bin/mova and share/mova/data to it. It is left
# out of a plain `cmake --install`, whose layout (lib/, include/, bin/) is for C++ consumers.
install(TARGETS mova_python LIBRARY DESTINATION . COMPONENT python_package EXCLUDE_FROM_ALL)
install(FILES ${MOVA_PY_FILES} DESTINATION . COMPONENT python_package EXCLUDE_FROM_ALL)
