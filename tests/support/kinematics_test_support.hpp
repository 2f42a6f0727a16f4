// Shared helpers of the kinematics tests: the Nao V5 description from data/robots, random
// sole poses, rotation helpers written independently of core/src.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "rstep/config/robot_loader.hpp"
#include "rstep/core/robot/nao_kinematics.hpp"
#include "rstep/core/robot/robot_description.hpp"

namespace rstep::test {

inline std::string naoV5Path() {
  return std::string(RSTEP_SOURCE_DIR) + "/data/robots/nao_v5.yaml";
}

inline std::string naoV5Text() {
  std::ifstream in(naoV5Path());
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// The description of data/robots/nao_v5.yaml (loaded once).
inline const RobotDescription& naoV5() {
  static const RobotDescription description = [] {
    auto loaded = config::loadRobotDescription(naoV5Path());
    if (!loaded) ADD_FAILURE() << loaded.error().message();
    return loaded ? *loaded : RobotDescription{};
  }();
  return description;
}

/// The kinematics of the Nao V5 (created once).
inline const NaoKinematics& naoV5Kinematics() {
  static const NaoKinematics kinematics = [] {
    auto created = NaoKinematics::create(naoV5());
    if (!created) {
      ADD_FAILURE() << created.error().message();
      std::abort();
    }
    return *created;
  }();
  return kinematics;
}

/// Rotation from yaw (z), then pitch (y), then roll (x) about the rotated axes.
inline Eigen::Matrix3d yawPitchRoll(double yaw, double pitch, double roll) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

inline Eigen::Isometry3d pose(const Eigen::Vector3d& position, const Eigen::Matrix3d& rotation) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = rotation;
  t.translation() = position;
  return t;
}

/// Angle between two rotations [rad].
inline double angleBetween(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

/// A box of sole poses around the nominal stance (sole in the torso frame): the position
/// within +-half_extent of the centre (y mirrored for the right foot), yaw within +-max_yaw,
/// roll and pitch within +-max_tilt.
struct PoseBox {
  Eigen::Vector3d centre{0.01, 0.05, -0.285};  ///< left foot [m]
  Eigen::Vector3d half_extent{0.06, 0.03, 0.015};
  double max_yaw = 0.5;
  double max_tilt = 0.1;

  Eigen::Isometry3d sample(Side side, std::mt19937& rng) const {
    std::uniform_real_distribution<double> u(-1, 1);
    Eigen::Vector3d p = centre;
    for (int i = 0; i < 3; ++i) p[i] += half_extent[i] * u(rng);
    const double yaw = max_yaw * u(rng);
    const double pitch = max_tilt * u(rng);
    const double roll = max_tilt * u(rng);
    if (side == Side::kRight) p.y() = -p.y();
    return pose(p, yawPitchRoll(yaw, pitch, roll));
  }
};

}  // namespace rstep::test
