# rstep_sim: plants that close the walking engine's loop (now: the 3D-LIPM plant,
# docs/plant.md). Depends on the core only.
add_library(rstep_sim
  src/lipm_plant.cpp
  src/lipm_robot.cpp
)
add_library(rstep::sim ALIAS rstep_sim)
target_include_directories(rstep_sim PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(rstep_sim PUBLIC cxx_std_20)
target_link_libraries(rstep_sim PUBLIC rstep::core)
target_compile_options(rstep_sim PRIVATE ${RSTEP_WARNINGS})
