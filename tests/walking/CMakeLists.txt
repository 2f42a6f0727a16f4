# Pattern generator, ZMP generator and walking parameters (walking-engine issue).
rstep_test(test_walking_plan test_walking_plan.cpp)
rstep_alloc_test(test_walking_alloc test_walking_alloc.cpp)
