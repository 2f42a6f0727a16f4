# rstep_experiments: the paper's experiments, reports, CSV and plots. Depends on the core.
add_library(rstep_experiments
  src/lipm_example.cpp
  src/lipm_example_output.cpp
  src/report.cpp
  src/walk.cpp
  src/configuration.cpp
  src/envelope.cpp
  src/process_group.cpp
)
add_library(rstep::experiments ALIAS rstep_experiments)
target_include_directories(rstep_experiments PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(rstep_experiments PUBLIC cxx_std_20)
target_link_libraries(rstep_experiments PUBLIC rstep::core rstep::sim)
target_compile_options(rstep_experiments PRIVATE ${RSTEP_WARNINGS})
target_sources(rstep_experiments PRIVATE src/trial_statistics.cpp)
# The configuration `mpc`: the MPC as the engine's balance controller. rstep_mpc depends on the
# core alone (mpc/ is added after this folder; the link is resolved at generation).
if(RSTEP_BUILD_MPC AND EXISTS ${PROJECT_SOURCE_DIR}/mpc/CMakeLists.txt)
  target_link_libraries(rstep_experiments PUBLIC rstep_mpc)
  target_compile_definitions(rstep_experiments PRIVATE RSTEP_EXPERIMENTS_HAVE_MPC=1)
endif()
# Campaigns over MPI ranks (ProcessGroup): OpenMPI from Debian, through its C interface (the
# deprecated C++ bindings are skipped).
if(RSTEP_WITH_MPI)
  set(MPI_CXX_SKIP_MPICXX TRUE)
  find_package(MPI REQUIRED COMPONENTS CXX)
  target_link_libraries(rstep_experiments PRIVATE MPI::MPI_CXX)
  target_compile_definitions(rstep_experiments PRIVATE RSTEP_HAVE_MPI=1)
endif()

# rstep_mujoco_experiments: the walk and the trial experiments on the MuJoCo Nao. Depends on
# rstep::experiments, rstep::mujoco and the core (never the reverse); the root adds sim/mujoco
# before experiments/.
if(TARGET rstep_mujoco)
  find_package(Threads REQUIRED)
  add_library(rstep_mujoco_experiments
    src/mujoco_walk.cpp
    src/mujoco_experiment.cpp
    src/mujoco_envelope.cpp
  )
  add_library(rstep::mujoco_experiments ALIAS rstep_mujoco_experiments)
  target_link_libraries(rstep_mujoco_experiments PUBLIC rstep::experiments rstep::mujoco
                                                        rstep::core PRIVATE Threads::Threads)
  target_compile_features(rstep_mujoco_experiments PUBLIC cxx_std_20)
  target_compile_options(rstep_mujoco_experiments PRIVATE ${RSTEP_WARNINGS})
endif()
