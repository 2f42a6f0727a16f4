# Robot description, YAML loading (rstep_config) and Nao kinematics.
if(NOT TARGET rstep::config)
  message(STATUS "rstep: RSTEP_BUILD_CONFIG is OFF: the kinematics tests are not built")
  return()
endif()

function(rstep_kinematics_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE rstep::core rstep::config GTest::gtest GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${RSTEP_WARNINGS})
  # data/robots/nao_v5.yaml is found from the source tree.
  target_compile_definitions(${name} PRIVATE RSTEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

rstep_kinematics_test(test_kinematics
  test_robot_description.cpp
  test_nao_kinematics.cpp
)
# Counts heap allocations by replacing the global operator new: its own executable.
rstep_kinematics_test(test_kinematics_alloc test_kinematics_alloc.cpp)
