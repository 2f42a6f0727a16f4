# The Python module's tests (pytest from Debian, python3-pytest): one CTest test per file, run
# by Debian's interpreter with the package built in <build>/python.
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest, numpy"
                RESULT_VARIABLE rstep_pytest_missing OUTPUT_QUIET ERROR_QUIET)
if(rstep_pytest_missing)
  message(STATUS "rstep: ${Python3_EXECUTABLE} has no pytest or NumPy (python3-pytest, "
                 "python3-numpy): the Python tests are not added")
  return()
endif()

# test name, file, labels besides `python`, comma-separated (unit: under a second).
set(rstep_python_tests
  PythonGains test_gains.py unit
  PythonEngine test_engine.py scenario,unit
  PythonWalk test_walk.py scenario,cli
  PythonEnvelope test_envelope.py scenario
  PythonMujoco test_mujoco.py mujoco
  PythonTiming test_timing.py mpc
  PythonExamples test_examples.py scenario
  PythonReadme test_readme.py scenario,unit)
while(rstep_python_tests)
  list(POP_FRONT rstep_python_tests name file labels)
  string(REPLACE "," ";" labels "${labels}")
  add_test(NAME ${name}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/${file})
  set_tests_properties(${name} PROPERTIES LABELS "python;${labels}" TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg;RSTEP_BINARY=$<TARGET_FILE:rstep>;RSTEP_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endwhile()
