// Nao leg kinematics (being written).
#include "rstep/core/nao_kinematics.hpp"
