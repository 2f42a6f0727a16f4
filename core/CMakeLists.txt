# rstep_core: what a robot embeds. Depends on Eigen alone. Folders (include/rstep/core/<group>/
# and src/<group>/):
#   common/      errors, parameter declarations and checks, small shared types, geometry
#   control/     the paper's controller: LIPM, Riccati solver, gains, preview controller and
#                observer, Algorithm 1, the delay compensation
#   planning/    footsteps, reference ZMP, swing foot
#   estimation/  sensors in, measured state out
#   robot/       the robot description and the Nao's kinematics
#   engine/      the walking engine's frame and the orientation controller
add_library(rstep_core
  src/common/expected.cpp
  src/common/parameter_declaration.cpp
  src/common/polygon.cpp
  src/common/validation.cpp
  src/control/axis_controller.cpp
  src/control/dare.cpp
  src/control/delay_compensation.cpp
  src/control/lipm.cpp
  src/control/preview_buffer.cpp
  src/control/preview_controller.cpp
  src/control/preview_gains.cpp
  src/control/step_modifier.cpp
  src/planning/pattern_generator.cpp
  src/planning/swing_leg.cpp
  src/planning/walking_parameters.cpp
  src/planning/zmp_generator.cpp
  src/estimation/sensor_processing.cpp
  src/robot/nao_kinematics.cpp
  src/robot/robot_description.cpp
  src/engine/orientation_controller.cpp
  src/engine/walking_engine.cpp
)
add_library(rstep::core ALIAS rstep_core)
target_include_directories(rstep_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(rstep_core PUBLIC cxx_std_20)
target_link_libraries(rstep_core PUBLIC Eigen3::Eigen)
target_compile_options(rstep_core PRIVATE ${RSTEP_WARNINGS})
