# rstep_mujoco_bench: speed of the simulated Nao, rendering off (docs/simulation.md).
if(NOT TARGET rstep_mujoco OR NOT TARGET rstep::config)
  return()
endif()
add_executable(rstep_mujoco_bench bench_mujoco.cpp)
target_link_libraries(rstep_mujoco_bench PRIVATE rstep::mujoco rstep::config mujoco::mujoco
  benchmark::benchmark)
target_compile_options(rstep_mujoco_bench PRIVATE ${RSTEP_WARNINGS})
target_compile_definitions(rstep_mujoco_bench PRIVATE RSTEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Smoke test: every benchmark runs (briefly); figures come from full runs, never from this.
if(RSTEP_BUILD_TESTS)
  add_test(NAME MujocoBenchSmoke COMMAND rstep_mujoco_bench --benchmark_min_time=0.001)
endif()
