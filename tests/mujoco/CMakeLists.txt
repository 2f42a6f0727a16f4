# The simulated Nao in MuJoCo (rstep_mujoco): model checks against the kinematics, the
# simulation loop, sensors, disturbances, falls, video.
if(NOT TARGET rstep_mujoco OR NOT TARGET rstep::config)
  return()
endif()

rstep_test(test_mujoco
  test_mujoco_model.cpp
  test_mujoco_simulation.cpp
  test_mujoco_engine.cpp
  test_mujoco_profiles.cpp
  test_mujoco_loader.cpp
)
target_link_libraries(test_mujoco PRIVATE rstep::mujoco rstep::config rstep::config_mujoco
                                          mujoco::mujoco)
target_compile_definitions(test_mujoco PRIVATE RSTEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Rendering: a process of its own (an OpenGL context; it re-runs itself under xvfb-run when
# there is no display).
rstep_test(test_mujoco_video test_mujoco_video.cpp)
target_link_libraries(test_mujoco_video PRIVATE rstep::mujoco rstep::config)
target_compile_definitions(test_mujoco_video PRIVATE RSTEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
