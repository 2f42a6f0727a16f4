#include "rstep/config/robot_loader.hpp"
