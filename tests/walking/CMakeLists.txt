# Pattern generator, ZMP generator and walking parameters (walking-engine issue).
function(rstep_walking_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE rstep::core GTest::gtest GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${RSTEP_WARNINGS})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

rstep_walking_test(test_walking_plan test_walking_plan.cpp)
# Counts heap allocations by replacing the global operator new: its own executable.
rstep_walking_test(test_walking_alloc test_walking_alloc.cpp)
