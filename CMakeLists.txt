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
# Declared here, before app/ reads them: the program compiles its MPC commands only with the MPC.
option(RSTEP_BUILD_MPC "Build rstep_mpc (MPC baseline, active-set QP solver)" ON)
option(RSTEP_BUILD_MUJOCO "Build rstep_mujoco (the Nao in MuJoCo)" ON)
# Experiment campaigns split over MPI ranks under mpirun (OpenMPI: libopenmpi-dev, openmpi-bin).
option(RSTEP_WITH_MPI "Build the experiments with MPI (mpirun -np K rstep experiment ...)" ON)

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

# The MPC baseline with automatic footstep placement (Herdt et al. 2010) and its QP solver;
# depends on the core (and the LIPM plant for walking).
if(RSTEP_BUILD_APP AND RSTEP_BUILD_MPC AND EXISTS ${PROJECT_SOURCE_DIR}/mpc/CMakeLists.txt)
  add_subdirectory(mpc)
endif()

# The simulated Nao in MuJoCo 2.2.2 (libmujoco-dev); depends on the core.
if(RSTEP_BUILD_APP AND RSTEP_BUILD_MUJOCO AND EXISTS ${PROJECT_SOURCE_DIR}/sim/mujoco/CMakeLists.txt)
  add_subdirectory(sim/mujoco)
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
