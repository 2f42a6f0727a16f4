# rstep_mujoco: the simulated Nao in MuJoCo 2.2.2 (Debian's libmujoco-dev), generated from the
# robot description; the simulation loop and off-screen video (GLFW, ffmpeg).
# Depends on the core (Eigen) and MuJoCo; the core never depends on it. docs/simulation.md.
find_package(mujoco REQUIRED)
find_package(glfw3 REQUIRED)

# Debian's mujoco::mujoco names /usr/include/libqhull_r/, which libmujoco-dev does not install
# (and MuJoCo's public headers do not need): keep only the include directories that exist.
get_target_property(_rstep_mujoco_includes mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
set(_rstep_mujoco_existing)
foreach(dir IN LISTS _rstep_mujoco_includes)
  if(EXISTS "${dir}")
    list(APPEND _rstep_mujoco_existing "${dir}")
  endif()
endforeach()
set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES
  "${_rstep_mujoco_existing}")
# The tests and benchmarks (other folders) use MuJoCo's API directly.
set_target_properties(mujoco::mujoco PROPERTIES IMPORTED_GLOBAL TRUE)

add_library(rstep_mujoco
  src/model.cpp
  src/simulation.cpp
  src/stance.cpp
  src/video.cpp
)
add_library(rstep::mujoco ALIAS rstep_mujoco)
target_include_directories(rstep_mujoco PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(rstep_mujoco PUBLIC cxx_std_20)
target_link_libraries(rstep_mujoco PUBLIC rstep::core PRIVATE mujoco::mujoco glfw)
target_compile_options(rstep_mujoco PRIVATE ${RSTEP_WARNINGS})
