# rstep_config_mujoco: YAML -> the MuJoCo Nao's options (rstep walk --model FILE). Depends on
# rstep_config's readers and rstep_mujoco; added by the root once both exist.
add_library(rstep_config_mujoco src/mujoco_loader.cpp)
add_library(rstep::config_mujoco ALIAS rstep_config_mujoco)
target_include_directories(rstep_config_mujoco
                           PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../src)
target_compile_features(rstep_config_mujoco PUBLIC cxx_std_20)
target_link_libraries(rstep_config_mujoco PUBLIC rstep::config rstep::mujoco PRIVATE yaml-cpp)
target_compile_options(rstep_config_mujoco PRIVATE ${RSTEP_WARNINGS})
