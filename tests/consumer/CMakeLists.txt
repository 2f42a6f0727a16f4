# A robot's project using an installed rstep (cmake --install, or the .deb): built and run by
# the ctest test PackageConsumer (run.cmake) against a temporary prefix. The README's
# "Install and embed" section shows the lines between the markers.
cmake_minimum_required(VERSION 3.25)
project(rstep_consumer LANGUAGES CXX)

# [embed]
find_package(rstep REQUIRED COMPONENTS core config)

add_executable(my_robot main.cpp)
target_link_libraries(my_robot PRIVATE rstep::core rstep::config)
# The robot descriptions and engine parameters installed with rstep (share/rstep).
target_compile_definitions(my_robot PRIVATE RSTEP_DATA_DIR="${rstep_DATA_DIR}")
# [embed]
