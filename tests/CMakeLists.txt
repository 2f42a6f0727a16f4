include(GoogleTest)

# Path of the shared data (the published example's input), beside the checkout.
get_filename_component(RSTEP_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" ABSOLUTE)

# Each test carries its executable's name without "test_" as label (`ctest -L engine_parts`),
# its group's label and a timeout well above its longest run (the demo: about 70 s in Release,
# minutes with ASan). Groups: unit (one unit each, fast: `ctest -L unit`), scenario (closed
# loops on the LIPM robot), mpc, mujoco, cli (the program end to end), package, python (the
# Python module, tests/python), slow (over 20 s in Release).
set(RSTEP_GROUPS_test_core unit)
set(RSTEP_GROUPS_test_realtime unit)
set(RSTEP_GROUPS_test_allocation_counter unit)
set(RSTEP_GROUPS_test_kinematics unit)
set(RSTEP_GROUPS_test_kinematics_alloc unit)
set(RSTEP_GROUPS_test_engine_parts unit)
set(RSTEP_GROUPS_test_engine_parts_alloc unit)
set(RSTEP_GROUPS_test_walking_plan unit)
set(RSTEP_GROUPS_test_walking_alloc unit)
set(RSTEP_GROUPS_test_engine_loader unit)
set(RSTEP_GROUPS_test_walking_engine scenario)
set(RSTEP_GROUPS_test_walking_engine_alloc scenario)
set(RSTEP_GROUPS_test_experiments cli scenario slow)
set(RSTEP_GROUPS_test_mpc_qp mpc)
set(RSTEP_GROUPS_test_mpc mpc slow)
set(RSTEP_GROUPS_test_mpc_riccati mpc slow)
set(RSTEP_GROUPS_test_mpc_timing mpc)
set(RSTEP_GROUPS_test_mpc_alloc mpc)
set(RSTEP_GROUPS_test_mpc_balance mpc scenario)
set(RSTEP_GROUPS_test_mpc_balance_alloc mpc)
set(RSTEP_GROUPS_test_mujoco_mpc mujoco mpc)
set(RSTEP_GROUPS_test_mujoco mujoco)
set(RSTEP_GROUPS_test_mujoco_video mujoco)
set(RSTEP_GROUPS_test_mujoco_experiments mujoco scenario slow)
function(rstep_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE rstep::core GTest::gtest GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${RSTEP_WARNINGS})
  target_compile_definitions(${name} PRIVATE RSTEP_SHARED_DIR="${RSTEP_SHARED_DIR}")
  string(REGEX REPLACE "^test_" "" label "${name}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
  # The labels are set by a script that ctest reads after the discovered tests (a list does
  # not survive gtest_discover_tests' PROPERTIES): ${name}_TESTS holds their names.
  set(labels ${label} ${RSTEP_GROUPS_${name}})
  set(script "${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake")
  file(WRITE ${script} "if(${name}_TESTS)\n  set_tests_properties(\${${name}_TESTS} "
                       "PROPERTIES LABELS \"${labels}\")\nendif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${script})
endfunction()

# An "allocates nothing" test: its own executable, with the global operator new and the
# malloc family replaced by the counting ones of support/counting_new.cpp.
function(rstep_alloc_test name)
  rstep_test(${name} ${ARGN} ${PROJECT_SOURCE_DIR}/tests/support/counting_new.cpp)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
endfunction()

rstep_test(test_core
  test_dare.cpp
  test_preview_gains.cpp
  test_preview_buffer.cpp
  test_axis_controller.cpp
  test_preview_controller.cpp
  test_step_modifier.cpp
  test_parameter_declaration.cpp
)
# The real-time path of the controller allocates nothing (support/counting_new.cpp's counter).
rstep_alloc_test(test_realtime test_realtime.cpp)
# The counter of the rstep_alloc_test executables sees operator new, malloc and Eigen.
rstep_alloc_test(test_allocation_counter support/test_counting_new.cpp)

if(RSTEP_BUILD_APP)
  rstep_test(test_experiments test_lipm_example.cpp test_cli.cpp test_report.cpp
             test_trial_statistics.cpp test_envelope.cpp)
  target_link_libraries(test_experiments PRIVATE rstep::experiments)
  target_compile_definitions(test_experiments PRIVATE RSTEP_BINARY="$<TARGET_FILE:rstep>"
                                                      RSTEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(test_experiments rstep)
  if(TARGET rstep_mpc_walk)
    target_compile_definitions(test_experiments PRIVATE RSTEP_HAVE_MPC=1)
  endif()
  if(TARGET rstep_mujoco_experiments)
    target_compile_definitions(test_experiments PRIVATE RSTEP_HAVE_MUJOCO=1)
  endif()
endif()

# Robot description, kinematics (walking-engine issue).
add_subdirectory(kinematics)
add_subdirectory(engine_parts)
add_subdirectory(walking)
add_subdirectory(engine)

# Suites of the optional targets (each folder guards on its target).
foreach(part mpc mujoco mujoco_experiments mpi)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()

# The Python module (python/): pytest through CTest.
if(RSTEP_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# The package: the build tree installed into a temporary prefix, tests/consumer built against it
# with find_package(rstep) and run, and the installed rstep walking from another directory (and
# the installed Python module importing from there).
if(RSTEP_INSTALL AND TARGET rstep)
  set(consumer_flags)
  set(consumer_options)
  if(RSTEP_SANITIZE)  # the installed static libraries need the sanitizers' runtime
    set(consumer_flags "-fsanitize=address,undefined -fno-omit-frame-pointer")
  endif()
  if(RSTEP_BUILD_PYTHON)
    list(APPEND consumer_options -DPYTHON=${Python3_EXECUTABLE})
  endif()
  add_test(NAME PackageConsumer
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} ${consumer_options}
                   -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer
                   "-DGENERATOR=${CMAKE_GENERATOR}" "-DCXX_FLAGS=${consumer_flags}"
                   -P ${PROJECT_SOURCE_DIR}/tests/consumer/run.cmake)
  set_tests_properties(PackageConsumer PROPERTIES LABELS "package;cli" TIMEOUT 300)
endif()
