# The walking engine: closed loop on the LIPM robot, API, bad input, allocation.
if(NOT TARGET rstep::config OR NOT TARGET rstep::experiments)
  message(STATUS "rstep: the walking-engine tests need rstep_config and the experiments")
  return()
endif()

function(rstep_engine_setup name)
  target_link_libraries(${name} PRIVATE rstep::config rstep::experiments)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/kinematics)
  target_compile_definitions(${name} PRIVATE RSTEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

rstep_test(test_walking_engine test_walking_engine.cpp)
rstep_engine_setup(test_walking_engine)
rstep_alloc_test(test_walking_engine_alloc test_walking_engine_alloc.cpp)
rstep_engine_setup(test_walking_engine_alloc)
rstep_test(test_engine_loader test_engine_loader.cpp)
rstep_engine_setup(test_engine_loader)
