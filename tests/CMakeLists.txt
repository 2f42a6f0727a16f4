include(GoogleTest)

# Path of the shared data (the published example's input), beside the checkout.
get_filename_component(RSTEP_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" ABSOLUTE)

# The layout mirrors the sources (docs/architecture.md, "Tests"): the tests of
# core/src/<group>/<unit>.cpp are in core/<group>/test_<unit>.cpp, those of config/, sim/,
# sim/mujoco/, experiments/, mpc/ and app/ in the folder of the same name, the closed-loop
# scenarios apart in scenarios/ and the helpers shared between folders in support/. An
# executable may take files from several folders: its name, not its folder, gives the labels.
#
# Each test carries its executable's name without "test_" as label (`ctest -L engine_parts`),
# its group's label and a timeout well above its longest run: 900 s, or RSTEP_TIMEOUT_<name>
# (test_experiments: the demo takes about 2 minutes in Release and 18 with ASan, where its MPC
# stage runs 20 to 30 times slower). Groups: unit (one unit each, fast: `ctest -L unit`),
# scenario (closed loops on the LIPM robot), mpc, mujoco, cli (the program end to end), package,
# python (the Python module, tests/python), slow (over 20 s in Release).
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
set(RSTEP_TIMEOUT_test_experiments 2700)
# The helpers of support/ are found by name ("temp_dir.hpp") from every folder.
function(rstep_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE rstep::core GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  target_compile_options(${name} PRIVATE ${RSTEP_WARNINGS})
  target_compile_definitions(${name} PRIVATE RSTEP_SHARED_DIR="${RSTEP_SHARED_DIR}")
  string(REGEX REPLACE "^test_" "" label "${name}")
  set(timeout 900)
  if(DEFINED RSTEP_TIMEOUT_${name})
    set(timeout ${RSTEP_TIMEOUT_${name}})
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${timeout})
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
endfunction()

# ---- The core library (core/): Eigen alone ----------------------------------------------------

# Common parts and the controller (core/src/common, core/src/control).
rstep_test(test_core
  core/control/test_dare.cpp
  core/control/test_preview_gains.cpp
  core/control/test_preview_buffer.cpp
  core/control/test_axis_controller.cpp
  core/control/test_preview_controller.cpp
  core/control/test_step_modifier.cpp
  core/common/test_parameter_declaration.cpp
)
# The real-time path of the controller allocates nothing (support/counting_new.cpp's counter).
rstep_alloc_test(test_realtime core/control/test_realtime.cpp)
# The counter of the rstep_alloc_test executables sees operator new, malloc and Eigen.
rstep_alloc_test(test_allocation_counter support/test_counting_new.cpp)

# Pattern generator, ZMP generator and walking parameters (core/src/planning).
rstep_test(test_walking_plan
  core/planning/test_walking_parameters.cpp
  core/planning/test_pattern_generator.cpp
  core/planning/test_zmp_generator.cpp
)
rstep_alloc_test(test_walking_alloc core/planning/test_walking_alloc.cpp)

# Robot description and Nao kinematics (core/src/robot), and the robot's YAML loading
# (config/src/robot_loader.cpp, rstep_config): data/robots/nao_v5.yaml is found from the source
# tree.
if(TARGET rstep::config)
  rstep_test(test_kinematics
    core/robot/test_robot_description.cpp
    config/test_robot_loader.cpp
    core/robot/test_nao_kinematics.cpp
  )
  rstep_alloc_test(test_kinematics_alloc core/robot/test_kinematics_alloc.cpp)
  foreach(name test_kinematics test_kinematics_alloc)
    target_link_libraries(${name} PRIVATE rstep::config)
    target_compile_definitions(${name} PRIVATE RSTEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endforeach()
else()
  message(STATUS "rstep: RSTEP_BUILD_CONFIG is OFF: the kinematics tests are not built")
endif()

# Walking-engine parts: swing leg, orientation controller, sensor processing, delay compensation
# (core) and the 3D-LIPM plant (sim/, rstep::sim, built with RSTEP_BUILD_APP).
if(TARGET rstep::sim)
  rstep_test(test_engine_parts
    core/planning/test_swing_leg.cpp
    core/engine/test_orientation_controller.cpp
    core/estimation/test_sensor_processing.cpp
    core/control/test_delay_compensation.cpp
    sim/test_lipm_plant.cpp
  )
  rstep_alloc_test(test_engine_parts_alloc core/engine/test_engine_parts_alloc.cpp)
  target_link_libraries(test_engine_parts PRIVATE rstep::sim)
  target_link_libraries(test_engine_parts_alloc PRIVATE rstep::sim)
else()
  message(STATUS "rstep: rstep::sim is not built (RSTEP_BUILD_APP=OFF): no engine-part tests")
endif()

# The walking engine (core/src/engine/walking_engine.cpp): API, bad input, allocation, and its
# walks in closed loop with the LIPM robot (scenarios/lipm), with the plant the LIPM robot makes
# for an engine (sim/src/lipm_robot.cpp); and the engine's YAML loading
# (config/src/engine_loader.cpp). They need rstep_config and the experiments, not the program.
if(TARGET rstep::config AND TARGET rstep::experiments)
  rstep_test(test_walking_engine core/engine/test_walking_engine.cpp
             scenarios/lipm/test_walking_engine_lipm.cpp sim/test_lipm_robot.cpp)
  rstep_alloc_test(test_walking_engine_alloc core/engine/test_walking_engine_alloc.cpp)
  rstep_test(test_engine_loader config/test_engine_loader.cpp)
  foreach(name test_walking_engine test_walking_engine_alloc test_engine_loader)
    target_link_libraries(${name} PRIVATE rstep::config rstep::experiments)
    target_compile_definitions(${name} PRIVATE RSTEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endforeach()
else()
  message(STATUS "rstep: the walking-engine tests need rstep_config and the experiments")
endif()

# ---- The experiments (experiments/) and the program (app/) ------------------------------------

# The LIPM example, reports, trial statistics, the envelope (experiments/), and the program end
# to end (app/: app/main.cpp in test_cli.cpp, each app/cmd_<command>.cpp in test_cmd_<command>.cpp).
if(RSTEP_BUILD_APP)
  rstep_test(test_experiments
    experiments/test_lipm_example.cpp
    experiments/test_report.cpp
    experiments/test_trial_statistics.cpp
    experiments/test_envelope.cpp
    app/test_cli.cpp
    app/test_cmd_gains.cpp
    app/test_cmd_config.cpp
    app/test_cmd_lipm_example.cpp
    app/test_cmd_demo.cpp
    app/test_cmd_walk.cpp
    app/test_cmd_experiment.cpp
    app/test_cmd_envelope.cpp
  )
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

# The MPC baseline and its QP solvers (mpc/, its own folder: Ipopt cross-checks it).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/mpc/CMakeLists.txt)
  add_subdirectory(mpc)
endif()

# ---- The simulated Nao in MuJoCo (sim/mujoco/, rstep_mujoco) ----------------------------------

# Model checks against the kinematics, the simulation loop, sensors, disturbances, falls and
# profiles (sim/mujoco), its options from YAML (config/mujoco), the engine standing and walking
# on it (scenarios/mujoco).
if(TARGET rstep_mujoco AND TARGET rstep::config)
  rstep_test(test_mujoco
    sim/mujoco/test_model.cpp
    sim/mujoco/test_simulation.cpp
    scenarios/mujoco/test_mujoco_engine.cpp
    sim/mujoco/test_simulation_profiles.cpp
    sim/mujoco/test_stance.cpp
    config/mujoco/test_mujoco_loader.cpp
  )
  target_link_libraries(test_mujoco PRIVATE rstep::mujoco rstep::config rstep::config_mujoco
                                            mujoco::mujoco)
  target_compile_definitions(test_mujoco PRIVATE RSTEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  # Rendering: a process of its own (an OpenGL context; it re-runs itself under xvfb-run when
  # there is no display).
  rstep_test(test_mujoco_video sim/mujoco/test_video.cpp)
  target_link_libraries(test_mujoco_video PRIVATE rstep::mujoco rstep::config)
  target_compile_definitions(test_mujoco_video PRIVATE RSTEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# The walk and the trial experiments on the MuJoCo Nao (experiments/, rstep_mujoco_experiments):
# the loop, its log and summary, reproducibility, the trials' draws and their independence of
# --jobs; push recovery and the MPC as the engine's balance controller (scenarios/mujoco).
if(TARGET rstep_mujoco_experiments AND TARGET rstep::config)
  rstep_test(test_mujoco_experiments
    experiments/test_mujoco_walk.cpp
    experiments/test_mujoco_experiment.cpp
    scenarios/mujoco/test_mujoco_push_recovery.cpp
  )
  target_link_libraries(test_mujoco_experiments PRIVATE rstep::mujoco_experiments rstep::config)
  target_compile_definitions(test_mujoco_experiments
                             PRIVATE RSTEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  if(TARGET rstep_mpc)
    rstep_test(test_mujoco_mpc scenarios/mujoco/test_mujoco_mpc.cpp)
    target_link_libraries(test_mujoco_mpc PRIVATE rstep::mujoco_experiments rstep::mpc
                                                  rstep::config)
    target_compile_definitions(test_mujoco_mpc PRIVATE RSTEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
endif()

# Campaigns under mpirun write the same files as one process (app/mpi, guarded on MPI).
add_subdirectory(app/mpi)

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
