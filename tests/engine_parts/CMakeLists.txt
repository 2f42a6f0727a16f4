# Walking-engine parts: swing leg, orientation controller, sensor processing (core) and the
# 3D-LIPM plant (rstep::sim, built with RSTEP_BUILD_APP).
if(NOT TARGET rstep::sim)
  message(STATUS "rstep: rstep::sim is not built (RSTEP_BUILD_APP=OFF): no engine-part tests")
  return()
endif()

function(rstep_engine_parts_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE rstep::core rstep::sim GTest::gtest GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${RSTEP_WARNINGS})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

rstep_engine_parts_test(test_engine_parts
  test_swing_leg.cpp
  test_orientation_controller.cpp
  test_sensor_processing.cpp
  test_lipm_plant.cpp
)
# Counts heap allocations by replacing the global operator new: its own executable.
rstep_engine_parts_test(test_engine_parts_alloc test_engine_parts_alloc.cpp)
