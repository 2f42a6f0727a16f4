# rstep_core: controller, observer, step modification (and, later, the walking engine and
# kinematics). Depends on Eigen alone: this is what a robot embeds.
add_library(rstep_core
  src/axis_controller.cpp
  src/dare.cpp
  src/delay_compensation.cpp
  src/expected.cpp
  src/lipm.cpp
  src/nao_kinematics.cpp
  src/preview_buffer.cpp
  src/preview_controller.cpp
  src/preview_gains.cpp
  src/robot_description.cpp
  src/step_modifier.cpp
  src/swing_leg.cpp
  src/validation.cpp
  src/orientation_controller.cpp
  src/sensor_processing.cpp
  src/walking_parameters.cpp
  src/pattern_generator.cpp
  src/polygon.cpp
  src/zmp_generator.cpp
  src/walking_engine.cpp
)
add_library(rstep::core ALIAS rstep_core)
target_include_directories(rstep_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(rstep_core PUBLIC cxx_std_20)
target_link_libraries(rstep_core PUBLIC Eigen3::Eigen)
target_compile_options(rstep_core PRIVATE ${RSTEP_WARNINGS})
