# The walk and the trial experiments on the MuJoCo Nao (rstep_mujoco_experiments): the loop,
# its log and summary, reproducibility, the trials' draws and their independence of --jobs.
if(NOT TARGET rstep_mujoco_experiments OR NOT TARGET rstep::config)
  return()
endif()

rstep_test(test_mujoco_experiments
  test_mujoco_walk.cpp
  test_mujoco_experiment.cpp
  test_mujoco_push_recovery.cpp
)
target_link_libraries(test_mujoco_experiments PRIVATE rstep::mujoco_experiments rstep::config)
target_compile_definitions(test_mujoco_experiments PRIVATE RSTEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The MPC as the engine's balance controller on the MuJoCo Nao.
if(TARGET rstep_mpc)
  rstep_test(test_mujoco_mpc test_mujoco_mpc.cpp)
  target_link_libraries(test_mujoco_mpc PRIVATE rstep::mujoco_experiments rstep::mpc rstep::config)
  target_compile_definitions(test_mujoco_mpc PRIVATE RSTEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
