# `cmake --install build --prefix P`: the libraries (one install component and one exported
# target rstep::<name> each), their headers, the rstep program, the robot descriptions and
# engine parameters (P/share/rstep), the docs (P/share/doc/rstep), the CMake package
# (P/lib/cmake/rstep) and rstep.pc for the core. docs/install.md.
include(CMakePackageConfigHelpers)

set(RSTEP_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/rstep)
# 0.y releases may break the ABI in every minor version.
set(RSTEP_SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})

# component  target  the folder whose include/ tree it installs (or -)
set(_rstep_components
  core rstep_core core/include
  config rstep_config config/include
  sim rstep_sim sim/include
  mujoco rstep_mujoco sim/mujoco/include
  config_mujoco rstep_config_mujoco config/mujoco/include
  experiments rstep_experiments experiments/include
  mujoco_experiments rstep_mujoco_experiments -
  mpc rstep_mpc mpc/include
  mpc_walk rstep_mpc_walk -)
set(RSTEP_INSTALLED_COMPONENTS)
while(_rstep_components)
  list(POP_FRONT _rstep_components component target headers)
  if(NOT TARGET ${target})
    continue()
  endif()
  list(APPEND RSTEP_INSTALLED_COMPONENTS ${component})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${component}
    VERSION ${PROJECT_VERSION} SOVERSION ${RSTEP_SOVERSION})
  install(TARGETS ${target} EXPORT rstep-${component} COMPONENT ${component}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  if(NOT headers STREQUAL "-")
    install(DIRECTORY ${PROJECT_SOURCE_DIR}/${headers}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
      COMPONENT ${component})
  endif()
  install(EXPORT rstep-${component} NAMESPACE rstep:: FILE rstep-${component}-targets.cmake
    DESTINATION ${RSTEP_CMAKE_DIR} COMPONENT ${component})
endwhile()

if(TARGET rstep)
  install(TARGETS rstep RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT app)
endif()
# The program finds them there (app/cmd_walk.cpp, shippedFile): data/X is share/rstep/X.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/rstep
  COMPONENT data)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT doc)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT doc)

# The CMake package: find_package(rstep REQUIRED COMPONENTS core config).
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/rstepConfig.cmake.in
  ${PROJECT_BINARY_DIR}/rstepConfig.cmake INSTALL_DESTINATION ${RSTEP_CMAKE_DIR}
  PATH_VARS CMAKE_INSTALL_INCLUDEDIR CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/rstepConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/rstepConfig.cmake ${PROJECT_BINARY_DIR}/rstepConfigVersion.cmake
  DESTINATION ${RSTEP_CMAKE_DIR} COMPONENT core)

# pkg-config for the core (relocatable: the prefix is found from the .pc file's folder).
file(RELATIVE_PATH RSTEP_PC_TO_PREFIX "/prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/prefix")
string(REGEX REPLACE "/$" "" RSTEP_PC_TO_PREFIX "${RSTEP_PC_TO_PREFIX}")
configure_file(${CMAKE_CURRENT_LIST_DIR}/rstep.pc.in ${PROJECT_BINARY_DIR}/rstep.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/rstep.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig
  COMPONENT core)
