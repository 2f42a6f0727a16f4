cmake_minimum_required(VERSION 3.25)
# The one place of the version: the program (`rstep --version`), the libraries' VERSION and
# SOVERSION, the CMake package's version file, rstep.pc and the Debian package derive from it.
project(rstep VERSION 0.1.0 LANGUAGES CXX)

# C++20 is also a usage requirement of every library (target_compile_features), so that the
# installed targets carry it; this sets it for the executables as well.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(CMakeDependentOption)
include(GNUInstallDirs)

# Tests, benchmarks and the program are built when rstep is the top-level project (not when
# a robot's project adds it with add_subdirectory or FetchContent).
option(RSTEP_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(RSTEP_BUILD_BENCHMARKS "Build the Google Benchmark suite" ${PROJECT_IS_TOP_LEVEL})
option(RSTEP_BUILD_CONFIG "Build rstep_config (YAML loader, needs yaml-cpp)" ON)
# The program loads YAML files: it needs rstep_config.
cmake_dependent_option(RSTEP_BUILD_APP
  "Build the rstep command-line program and the experiments (needs RSTEP_BUILD_CONFIG)"
  ${PROJECT_IS_TOP_LEVEL} "RSTEP_BUILD_CONFIG" OFF)
option(RSTEP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# The MPC, the MuJoCo Nao and MPI are parts of the experiments: only with RSTEP_BUILD_APP.
cmake_dependent_option(RSTEP_BUILD_MPC "Build rstep_mpc (MPC baseline, active-set QP solver)" ON
  "RSTEP_BUILD_APP" OFF)
cmake_dependent_option(RSTEP_BUILD_MUJOCO "Build rstep_mujoco (the Nao in MuJoCo)" ON
  "RSTEP_BUILD_APP" OFF)
# Experiment campaigns split over MPI ranks under mpirun (OpenMPI: libopenmpi-dev, openmpi-bin).
cmake_dependent_option(RSTEP_WITH_MPI
  "Build the experiments with MPI (mpirun -np K rstep experiment ...)" ON "RSTEP_BUILD_APP" OFF)
option(RSTEP_INSTALL "Generate the install rules, the CMake package and the Debian package"
  ${PROJECT_IS_TOP_LEVEL})
# The Python module `rstep` (python/, docs/python.md): pybind11, NumPy and the interpreter from
# Debian (python3-pybind11, python3-numpy, python3-dev). Debian's /usr/bin/python3 is the default
# interpreter, since the one first on PATH may be another that does not see Debian's packages.
# OFF under RSTEP_SANITIZE: an ASan-built extension cannot be loaded into an uninstrumented
# interpreter.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter of the bindings")
endif()
set(_rstep_python_found OFF)
if(RSTEP_BUILD_APP AND NOT RSTEP_SANITIZE)
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  if(Python3_FOUND)
    find_package(pybind11 CONFIG QUIET)
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    set(_rstep_python_found ON)
  else()
    message(STATUS "rstep: no Python 3 development files or pybind11 for ${Python3_EXECUTABLE} "
                   "(python3-dev, python3-pybind11): the Python module is not built")
  endif()
endif()
cmake_dependent_option(RSTEP_BUILD_PYTHON
  "Build the Python module rstep (needs RSTEP_BUILD_APP, pybind11 and Python 3; not with RSTEP_SANITIZE)"
  ON "_rstep_python_found" OFF)
if(RSTEP_BUILD_PYTHON)
  # The module links the static libraries into a shared object.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()
if(NOT RSTEP_BUILD_CONFIG)
  message(STATUS "rstep: RSTEP_BUILD_CONFIG is OFF, so RSTEP_BUILD_APP is too")
endif()
if(NOT RSTEP_BUILD_APP)
  message(STATUS "rstep: RSTEP_BUILD_APP is OFF: the program, rstep_sim, rstep_experiments, "
                 "rstep_mpc and rstep_mujoco are not built, whatever RSTEP_BUILD_MPC, "
                 "RSTEP_BUILD_MUJOCO and RSTEP_WITH_MPI say")
endif()

# Shared libraries (-DBUILD_SHARED_LIBS=ON; default: static): the installed program finds them
# in ../lib beside it.
if(BUILD_SHARED_LIBS AND NOT DEFINED CMAKE_INSTALL_RPATH)
  set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
endif()

if(RSTEP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Warnings for the project's own targets.
set(RSTEP_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# Libraries in dependency order; each folder's CMakeLists names what it depends on.
# The core library: what a robot embeds. Depends on Eigen alone.
add_subdirectory(core)

# Configuration loading (YAML robot descriptions); depends on the core and yaml-cpp.
if(RSTEP_BUILD_CONFIG)
  add_subdirectory(config)
endif()

if(RSTEP_BUILD_APP)
  # The plants (the 3D-LIPM robot); depend on the core.
  add_subdirectory(sim)
  # The simulated Nao in MuJoCo 2.2.2 (libmujoco-dev); depends on the core.
  if(RSTEP_BUILD_MUJOCO AND EXISTS ${PROJECT_SOURCE_DIR}/sim/mujoco/CMakeLists.txt)
    add_subdirectory(sim/mujoco)
    # Its options from YAML (rstep walk --model FILE); depends on both.
    if(TARGET rstep_config)
      add_subdirectory(config/mujoco)
    endif()
  endif()
  # Experiments (LIPM example, reports, plots, and on the MuJoCo Nao); depend on the plants.
  add_subdirectory(experiments)
  # The MPC baseline with automatic footstep placement (Herdt et al. 2010) and its QP solver;
  # depends on the core (and, for walking, on the LIPM plant and the experiments).
  if(RSTEP_BUILD_MPC AND EXISTS ${PROJECT_SOURCE_DIR}/mpc/CMakeLists.txt)
    add_subdirectory(mpc)
  endif()
  # The rstep program: all of the above.
  find_package(CLI11 REQUIRED)
  add_subdirectory(app)
endif()

# The Python module: the libraries above bound with pybind11.
if(RSTEP_BUILD_PYTHON)
  add_subdirectory(python)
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
if(PROJECT_IS_TOP_LEVEL)
  add_executable(rstep_example_minimal examples/minimal.cpp)
  target_link_libraries(rstep_example_minimal PRIVATE rstep::core)
endif()

# cmake --install, the CMake package rstep::*, rstep.pc (cmake/Install.cmake); cpack -G DEB
# (cmake/Packaging.cmake). docs/install.md.
if(RSTEP_INSTALL)
  include(cmake/Install.cmake)
  include(cmake/Packaging.cmake)
endif()
