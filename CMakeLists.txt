cmake_minimum_required(VERSION 3.25)
project(rstep VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RSTEP_BUILD_TESTS "Build the GoogleTest suite" ON)
option(RSTEP_BUILD_BENCHMARKS "Build the Google Benchmark suite" ON)
option(RSTEP_BUILD_APP "Build the rstep command-line program and the experiments" ON)
option(RSTEP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

if(RSTEP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Warnings for the project's own targets.
set(RSTEP_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# The core library: what a robot embeds. Depends on Eigen alone.
add_subdirectory(core)

# Configuration loading (YAML robot descriptions); depends on the core and yaml-cpp.
option(RSTEP_BUILD_CONFIG "Build rstep_config (YAML loader, needs yaml-cpp)" ON)
if(RSTEP_BUILD_CONFIG)
  add_subdirectory(config)
endif()

if(RSTEP_BUILD_APP)
  # Experiments (LIPM example, reports, plots) and the rstep program depend on the core.
  find_package(CLI11 REQUIRED)
  add_subdirectory(experiments)
  add_subdirectory(app)
  add_subdirectory(sim)
endif()

if(RSTEP_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(RSTEP_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# The README's library example, built so that it always compiles.
add_executable(rstep_example_minimal examples/minimal.cpp)
target_link_libraries(rstep_example_minimal PRIVATE rstep::core)
