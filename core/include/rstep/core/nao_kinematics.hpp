// Nao kinematics (being written).
#pragma once

#include "rstep/core/robot_description.hpp"
