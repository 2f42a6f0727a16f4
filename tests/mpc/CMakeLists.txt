# The MPC baseline and its QP solver (issue 5). The cross-check needs Ipopt (pkg-config ipopt,
# Debian coinor-libipopt-dev).
if(TARGET rstep_mpc)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
  rstep_test(test_mpc_qp test_qp_solver.cpp ipopt_reference.cpp)
  target_link_libraries(test_mpc_qp PRIVATE rstep::mpc PkgConfig::IPOPT)
  rstep_test(test_mpc test_mpc.cpp ipopt_reference.cpp)
  target_link_libraries(test_mpc PRIVATE rstep::mpc_walk PkgConfig::IPOPT)
  rstep_test(test_mpc_timing test_timing.cpp)
  target_link_libraries(test_mpc_timing PRIVATE rstep::mpc_walk)
  rstep_alloc_test(test_mpc_alloc test_mpc_alloc.cpp)
  target_link_libraries(test_mpc_alloc PRIVATE rstep::mpc)
endif()
