add_executable(rstep_bench bench_controller.cpp)
target_link_libraries(rstep_bench PRIVATE rstep::core benchmark::benchmark benchmark::benchmark_main)
target_compile_options(rstep_bench PRIVATE ${RSTEP_WARNINGS})
