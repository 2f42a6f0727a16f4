# The rstep command-line program.
add_executable(rstep main.cpp cmd_gains.cpp cmd_lipm_example.cpp cmd_demo.cpp)
target_link_libraries(rstep PRIVATE rstep::experiments CLI11::CLI11)
target_compile_options(rstep PRIVATE ${RSTEP_WARNINGS})
