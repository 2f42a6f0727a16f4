# rstep_mpc: the MPC baseline with automatic footstep placement (Herdt et al. 2010) and its dense
# active-set QP solver and the stage-wise Riccati interior-point solver (docs/mpc.md), and the
# MPC as the walking engine's balance controller (MpcBalance). Depends on the core (Eigen) only.
add_library(rstep_mpc
  src/qp_solver.cpp
  src/herdt_mpc.cpp
  src/riccati_ipm.cpp
  src/mpc_balance.cpp
)
add_library(rstep::mpc ALIAS rstep_mpc)
target_include_directories(rstep_mpc PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(rstep_mpc PUBLIC cxx_std_20)
target_link_libraries(rstep_mpc PUBLIC rstep::core)
target_compile_options(rstep_mpc PRIVATE ${RSTEP_WARNINGS})

# rstep_mpc_walk: the MPC walking on the LIPM plant, and the timing experiment (paper VI-B).
add_library(rstep_mpc_walk
  src/mpc_walk.cpp
  src/timing_experiment.cpp
)
add_library(rstep::mpc_walk ALIAS rstep_mpc_walk)
target_compile_features(rstep_mpc_walk PUBLIC cxx_std_20)
target_link_libraries(rstep_mpc_walk PUBLIC rstep::mpc rstep::sim rstep::experiments)
target_compile_options(rstep_mpc_walk PRIVATE ${RSTEP_WARNINGS})
