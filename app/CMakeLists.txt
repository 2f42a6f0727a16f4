# The rstep command-line program.
add_executable(rstep main.cpp cmd_gains.cpp cmd_lipm_example.cpp cmd_demo.cpp cmd_walk.cpp
                     cmd_experiment.cpp cmd_envelope.cpp cmd_config.cpp)
target_link_libraries(rstep PRIVATE rstep::experiments rstep::config CLI11::CLI11)
target_compile_options(rstep PRIVATE ${RSTEP_WARNINGS})
# RSTEP_SOURCE_DIR: `rstep demo` looks for ../shared beside the source tree as well as beside
# the current directory.
target_compile_definitions(rstep PRIVATE RSTEP_VERSION="${PROJECT_VERSION}"
                                         RSTEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# `rstep experiment timing` needs the MPC baseline (the root adds mpc/ before app/).
if(TARGET rstep_mpc_walk)
  target_sources(rstep PRIVATE cmd_timing.cpp)
  target_link_libraries(rstep PRIVATE rstep::mpc_walk)
  target_compile_definitions(rstep PRIVATE RSTEP_HAVE_MPC=1)
endif()
# `rstep walk --plant mujoco` and `rstep experiment push|pendulum|beam` need the MuJoCo
# experiments (experiments/ defines the target before app/ is added).
if(TARGET rstep_mujoco_experiments)
  target_sources(rstep PRIVATE cmd_experiment_trials.cpp)
  target_link_libraries(rstep PRIVATE rstep::mujoco_experiments rstep::config_mujoco)
  target_compile_definitions(rstep PRIVATE RSTEP_HAVE_MUJOCO=1)
endif()

