# rstep_bench_mpc: the MPC baseline's QP solver and one MPC step (docs/mpc.md, "Benchmarks").
if(TARGET rstep_mpc)
  add_executable(rstep_bench_mpc bench_mpc.cpp)
  target_link_libraries(rstep_bench_mpc PRIVATE rstep::mpc benchmark::benchmark)
  target_compile_options(rstep_bench_mpc PRIVATE ${RSTEP_WARNINGS})
  if(RSTEP_BUILD_TESTS)
    # Smoke test: every benchmark runs once, briefly; figures come from full runs only.
    add_test(NAME BenchMpcSmoke COMMAND rstep_bench_mpc --benchmark_min_time=0.001
                                        --benchmark_filter=fine:0)
  endif()
endif()

# rstep_bench_mpc_100hz: the dense and the structured MPC solve on the same instances, per solve
# (median, p99, ratio; docs/mpc.md, "The structured solver").
if(TARGET rstep_mpc)
  add_executable(rstep_bench_mpc_100hz bench_mpc_100hz.cpp)
  target_link_libraries(rstep_bench_mpc_100hz PRIVATE rstep::mpc)
  target_compile_options(rstep_bench_mpc_100hz PRIVATE ${RSTEP_WARNINGS})
  if(RSTEP_BUILD_TESTS)
    add_test(NAME BenchMpc100HzSmoke COMMAND rstep_bench_mpc_100hz --rounds 1 --solves 20)
  endif()
endif()
