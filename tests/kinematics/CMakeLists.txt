# Robot description, YAML loading (rstep_config) and Nao kinematics.
if(NOT TARGET rstep::config)
  message(STATUS "rstep: RSTEP_BUILD_CONFIG is OFF: the kinematics tests are not built")
  return()
endif()

# data/robots/nao_v5.yaml is found from the source tree.
function(rstep_kinematics_setup name)
  target_link_libraries(${name} PRIVATE rstep::config)
  target_compile_definitions(${name} PRIVATE RSTEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

rstep_test(test_kinematics
  test_robot_description.cpp
  test_robot_loader.cpp
  test_nao_kinematics.cpp
)
rstep_kinematics_setup(test_kinematics)
rstep_alloc_test(test_kinematics_alloc test_kinematics_alloc.cpp)
rstep_kinematics_setup(test_kinematics_alloc)
