# rstep_config: configuration files (YAML) -> the core's plain-data descriptions.
# Depends on the core and yaml-cpp; the core never depends on it.
find_package(yaml-cpp REQUIRED)

add_library(rstep_config
  src/robot_loader.cpp
  src/engine_loader.cpp
)
add_library(rstep::config ALIAS rstep_config)
target_include_directories(rstep_config PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(rstep_config PUBLIC cxx_std_20)
target_link_libraries(rstep_config PUBLIC rstep::core PRIVATE yaml-cpp)
target_compile_options(rstep_config PRIVATE ${RSTEP_WARNINGS})
