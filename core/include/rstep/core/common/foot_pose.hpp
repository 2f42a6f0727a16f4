// A foot's pose: what the planner, the swing leg, the sensors and the engine exchange.
#pragma once

#include <Eigen/Core>

namespace rstep {

/// A foot pose on the ground or in the air: sole origin and heading.
struct FootPose {
  Eigen::Vector3d position_world = Eigen::Vector3d::Zero();  ///< sole origin [m], world frame
  double yaw_world = 0;                                      ///< heading about z [rad]
};

}  // namespace rstep
