# Walking-engine parts: swing leg, orientation controller, sensor processing, delay compensation
# (core) and the 3D-LIPM plant (rstep::sim, built with RSTEP_BUILD_APP).
if(NOT TARGET rstep::sim)
  message(STATUS "rstep: rstep::sim is not built (RSTEP_BUILD_APP=OFF): no engine-part tests")
  return()
endif()

rstep_test(test_engine_parts
  test_swing_leg.cpp
  test_orientation_controller.cpp
  test_sensor_processing.cpp
  test_delay_compensation.cpp
  test_lipm_plant.cpp
)
rstep_alloc_test(test_engine_parts_alloc test_engine_parts_alloc.cpp)
target_link_libraries(test_engine_parts PRIVATE rstep::sim)
target_link_libraries(test_engine_parts_alloc PRIVATE rstep::sim)
