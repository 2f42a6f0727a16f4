# The package test (ctest PackageConsumer): installs the build tree into a temporary prefix,
# builds tests/consumer against it with find_package(rstep), runs it, and runs the installed
# rstep from another directory on a short walk (the installed data files, not the source tree's),
# and the installed Python module.
# cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=... [-DGENERATOR=...] [-DCXX_FLAGS=...]
#       [-DPYTHON=...] -P run.cmake
foreach(variable BUILD_DIR SOURCE_DIR WORK_DIR)
  if(NOT DEFINED ${variable})
    message(FATAL_ERROR "run.cmake: -D${variable}=... is required")
  endif()
endforeach()

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE result)
  if(NOT result EQUAL 0)
    list(JOIN ARGN " " command)
    message(FATAL_ERROR "failed (${result}): ${command}")
  endif()
endfunction()

# The README and docs/install.md show this project's find_package lines as they are.
file(READ ${SOURCE_DIR}/tests/consumer/CMakeLists.txt consumer)
string(REGEX MATCH "# \\[embed\\]\n(.*)\n# \\[embed\\]" _ "${consumer}")
foreach(doc README.md docs/install.md)
  file(READ ${SOURCE_DIR}/${doc} text)
  string(FIND "${text}" "${CMAKE_MATCH_1}" at)
  if(CMAKE_MATCH_1 STREQUAL "" OR at EQUAL -1)
    message(FATAL_ERROR "${doc} does not show tests/consumer/CMakeLists.txt's [embed] lines")
  endif()
endforeach()

set(prefix ${WORK_DIR}/prefix)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR}/elsewhere)

run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(file bin/rstep lib/cmake/rstep/rstepConfig.cmake lib/cmake/rstep/rstepConfigVersion.cmake
        lib/pkgconfig/rstep.pc share/rstep/robots/nao_v5.yaml share/rstep/engine/default.yaml
        share/doc/rstep/README.md include/rstep/core/engine/walking_engine.hpp)
  if(NOT EXISTS ${prefix}/${file})
    message(FATAL_ERROR "not installed: ${prefix}/${file}")
  endif()
endforeach()

set(generator)
if(DEFINED GENERATOR)
  set(generator -G ${GENERATOR})
endif()
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/consumer -B ${WORK_DIR}/build ${generator}
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix} "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}")
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run(${WORK_DIR}/build/my_robot)

# The installed program, from a directory without data/.
execute_process(COMMAND ${prefix}/bin/rstep walk --plant lipm --duration 2 --out walk
                WORKING_DIRECTORY ${WORK_DIR}/elsewhere RESULT_VARIABLE result)
if(NOT result EQUAL 0 OR NOT EXISTS ${WORK_DIR}/elsewhere/walk/summary.json)
  message(FATAL_ERROR "installed rstep walk failed (${result})")
endif()

# The installed Python module (when built: -DPYTHON=the interpreter), from the same directory,
# with the installed robot description.
if(DEFINED PYTHON)
  execute_process(COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${prefix}/lib/python3/dist-packages
                  ${PYTHON} -c "import rstep; path = rstep.data_file('robots/nao_v5.yaml'); \
assert path.startswith('${prefix}/share/rstep/'), path; \
assert not rstep.walk(duration=2.0)['summary']['fell']"
                  WORKING_DIRECTORY ${WORK_DIR}/elsewhere RESULT_VARIABLE result)
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "the installed Python module failed (${result})")
  endif()
endif()
message(STATUS "rstep consumer: find_package, build, run and installed rstep walk passed")
