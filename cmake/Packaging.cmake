# `cpack -G DEB` in the build directory: rstep_<version>_amd64.deb with everything
# `cmake --install` installs, under /usr. docs/install.md.
set(CPACK_PACKAGE_NAME rstep)
set(CPACK_PACKAGE_VENDOR rstep)
set(CPACK_PACKAGE_CONTACT "rstep maintainers <maintainers@rstep.invalid>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
  "walking engine for biped robots with reactive stepping (ZMP preview control with observer)")
set(CPACK_PACKAGE_DESCRIPTION
  "The rstep program (rstep walk, rstep experiment, rstep demo), the libraries rstep::core, \
rstep::config, rstep::sim, rstep::mujoco, rstep::experiments, rstep::mpc with their headers, \
CMake package and pkg-config file, the Python module rstep, the Nao robot description and \
engine parameter files.")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # rstep_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# Depends: the shared libraries the program links (dpkg-shlibdeps: libyaml-cpp0.7,
# libmujoco2.2.2, libglfw3, libopenmpi3, libc6, libstdc++6, ...), and Eigen, which the installed
# headers include; with the Python module, the interpreter of its ABI and NumPy.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libeigen3-dev (>= 3.4)")
if(RSTEP_BUILD_PYTHON)
  math(EXPR _rstep_python_next "${Python3_VERSION_MINOR} + 1")
  string(APPEND CPACK_DEBIAN_PACKAGE_DEPENDS
    ", python3 (>= ${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}~), "
    "python3 (<< ${Python3_VERSION_MAJOR}.${_rstep_python_next}), python3-numpy")
  # examples/python/walk_and_push.py plots with matplotlib.
  set(_rstep_python_recommends ", python3-matplotlib")
endif()
# Linking the installed static libraries beyond the core needs the -dev packages of their
# dependencies; plots need gnuplot, videos ffmpeg and an X server (xvfb-run).
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS
  "gnuplot-nox, libyaml-cpp-dev, libmujoco-dev, libglfw3-dev, libopenmpi-dev, openmpi-bin${_rstep_python_recommends}")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "ffmpeg, xvfb, xauth")
include(CPack)
