# rstep_bench: Google Benchmark suite of the per-frame control path and of the gain computation
# (docs/performance.md). Its own main() adds a standalone mode (--rstep_frames=K) for
# instruction counts under valgrind, so it links benchmark::benchmark without benchmark_main.
add_executable(rstep_bench bench_controller.cpp)
target_link_libraries(rstep_bench PRIVATE rstep::core benchmark::benchmark)
# The whole walking-engine frame (needs the YAML robot description and the LIPM robot).
if(TARGET rstep::config AND TARGET rstep::sim)
  target_sources(rstep_bench PRIVATE bench_engine.cpp)
  target_link_libraries(rstep_bench PRIVATE rstep::config rstep::sim)
  target_compile_definitions(rstep_bench PRIVATE RSTEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
target_compile_options(rstep_bench PRIVATE ${RSTEP_WARNINGS})

# Smoke test: every benchmark runs (briefly) and the per-frame path reports no allocation.
# Figures come from full runs (docs/performance.md), never from this test.
if(RSTEP_BUILD_TESTS)
  add_test(NAME BenchSmoke COMMAND rstep_bench --benchmark_min_time=0.001)
endif()

# Benchmarks of the optional targets (each folder guards on its target).
foreach(part mpc mujoco)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
