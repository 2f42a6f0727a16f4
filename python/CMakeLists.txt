# The Python module `rstep` (docs/python.md): the package python/rstep/ with the extension
# rstep._rstep, which binds the libraries (never the reverse). In the build tree the package is
# assembled in <build>/python/rstep, so PYTHONPATH=<build>/python imports it.
pybind11_add_module(rstep_python MODULE
  src/module.cpp
  src/parameters.cpp
  src/engine.cpp
  src/plants.cpp
  src/experiments.cpp
)
set(RSTEP_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/rstep)
set_target_properties(rstep_python PROPERTIES OUTPUT_NAME _rstep
  LIBRARY_OUTPUT_DIRECTORY ${RSTEP_PYTHON_PACKAGE_DIR})
target_link_libraries(rstep_python PRIVATE rstep::experiments rstep::config)
target_compile_options(rstep_python PRIVATE ${RSTEP_WARNINGS})
# The shipped robot descriptions and engine parameters when the package is not installed.
target_compile_definitions(rstep_python PRIVATE RSTEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(TARGET rstep_mujoco_experiments)
  target_link_libraries(rstep_python PRIVATE rstep::mujoco_experiments)
  target_compile_definitions(rstep_python PRIVATE RSTEP_HAVE_MUJOCO=1)
endif()
if(TARGET rstep_mpc_walk)
  target_link_libraries(rstep_python PRIVATE rstep::mpc_walk)
  target_compile_definitions(rstep_python PRIVATE RSTEP_HAVE_MPC=1)
endif()
configure_file(rstep/__init__.py ${RSTEP_PYTHON_PACKAGE_DIR}/__init__.py COPYONLY)

# Debian's layout (python3 -c 'import sys; print(sys.path)': /usr/lib/python3/dist-packages),
# relative to the prefix; the package finds share/rstep in the prefix, four levels up.
set(RSTEP_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
  "Where cmake --install puts the Python package rstep, relative to the prefix")
if(RSTEP_INSTALL)
  install(TARGETS rstep_python LIBRARY DESTINATION ${RSTEP_PYTHON_INSTALL_DIR}/rstep
    COMPONENT python)
  install(FILES rstep/__init__.py DESTINATION ${RSTEP_PYTHON_INSTALL_DIR}/rstep
    COMPONENT python)
endif()
