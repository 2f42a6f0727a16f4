// Robot description (being written).
#include "rstep/core/robot_description.hpp"
