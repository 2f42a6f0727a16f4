# rstep_experiments: the paper's experiments, reports, CSV and plots. Depends on the core.
add_library(rstep_experiments
  src/lipm_example.cpp
  src/lipm_example_output.cpp
  src/report.cpp
  src/walk.cpp
)
add_library(rstep::experiments ALIAS rstep_experiments)
target_include_directories(rstep_experiments PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rstep_experiments PUBLIC rstep::core rstep::sim)
target_compile_options(rstep_experiments PRIVATE ${RSTEP_WARNINGS})
