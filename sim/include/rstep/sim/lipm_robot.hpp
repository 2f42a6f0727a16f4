// The 3D-LIPM plant as a robot with sensors: closes the walking engine's whole loop (request
// and SensorFrame in, joint command out) without a rigid-body simulator (docs/plant.md).
//
// Per frame, after WalkingEngine::step():
//   advance(signals): the LIPM's ZMP integrates the engine's input u[k] (the ZMP rate of eq. 5)
//   over the period, so the plant is the controller's model plus the pushes (the separation of
//   controller and observer holds, and the observer sees exactly what the pushes did); the
//   support polygon of the
//   fall test is the commanded feet of frame k+1 (both soles in double support, the support
//   sole in single support): the LIPM's feet are where the engine puts them.
//   The ZMP saturates at the polygon's edge (saturate_zmp, default): a robot cannot push its
//   ZMP beyond its feet; it tips instead, which the LIPM models as the CoM accelerating with
//   the ZMP held at the edge. Use FallCriterion::kCapturePoint with it.
// sensors(): the SensorFrame of a robot whose body holds the commanded posture, rotated about
//   the ground pivot by the body angles (paper Fig. 1), and whose CoM is the LIPM's:
//   - body angles phi solve  q + R(phi) (c_target - q) = c_lipm  in x and y, R(phi) = Ry(pitch)
//     Rx(roll), q the pivot of SensorProcessor (support sole origin, feet midpoint in double
//     support), c_target the engine's target CoM of the same (delayed) frame; closed form.
//   - FSR forces: M g split over the loaded feet and, within each foot, over its four FSRs so
//     that their centre of pressure is the LIPM's ZMP (the least-norm weights around equal
//     shares; a ZMP outside the FSRs' hull is moved onto it).
//   - joint angles: the last command (position-controlled joints that follow exactly);
//     accelerometer (0, 0, g) rotated into the torso; gyro: the roll and pitch rates that move
//     the CoM relative to the target by the LIPM's velocity residual (noise-free, delayed like
//     the rest), plus the plant's gyro_noise_std.
// The plant's delay and noise (LipmPlantParameters) apply: the SensorFrame of frame k describes
// frame k - d. Deterministic for a seed. Allocation-free after create().
#pragma once

#include <Eigen/Core>
#include <array>
#include <span>

#include "rstep/core/common/expected.hpp"
#include "rstep/core/engine/walking_engine.hpp"
#include "rstep/core/estimation/sensor_processing.hpp"
#include "rstep/core/robot/robot_description.hpp"
#include "rstep/sim/lipm_plant.hpp"

namespace rstep::sim {

/// The plant an engine with `parameters` walks on: their g, zc and dt, the description's mass,
/// the sensor delay the engine compensates (sensors.delay_frames) and the capture-point fall
/// test (LipmRobot saturates the ZMP at the support polygon, docs/plant.md). Seed and noise are
/// the caller's (none by default).
LipmPlantParameters plantFor(const EngineParameters& parameters,
                             const RobotDescription& description);

class LipmRobot {
 public:
  /// `feet`: the robot's soles and FSRs (the same description the engine uses).
  [[nodiscard]] static Expected<LipmRobot> create(const LipmPlantParameters& parameters,
                                                  const FootDescription& feet,
                                                  std::span<const Push> pushes = {},
                                                  ComPivot pivot = ComPivot::kSupportFoot,
                                                  bool saturate_zmp = true);

  /// Starts from an engine that was just reset: its CoM at rest, its feet, its first command.
  void reset(const WalkingEngine& engine) noexcept;
  /// One control period with the engine's output of this frame (see the header comment).
  void advance(const WalkingEngine& engine) noexcept;
  /// What the robot's sensors report now.
  [[nodiscard]] const SensorFrame& sensors() const noexcept { return sensors_; }

  [[nodiscard]] const LipmPlant& plant() const noexcept { return plant_; }
  [[nodiscard]] LipmPlant& plant() noexcept { return plant_; }
  /// The support polygon of the fall test now (counter-clockwise), world frame.
  [[nodiscard]] std::span<const Eigen::Vector2d> supportPolygon() const noexcept {
    return {polygon_.data(), static_cast<std::size_t>(polygon_count_)};
  }

 private:
  LipmRobot(LipmPlant plant, const FootDescription& feet, ComPivot pivot,
            bool saturate_zmp) noexcept;

  struct Commanded {
    std::array<FootPose, kSideCount> foot{};
    std::array<bool, kSideCount> loaded{true, true};
    Eigen::Vector3d com_target = Eigen::Vector3d::Zero();
    Eigen::Vector2d com_target_velocity = Eigen::Vector2d::Zero();
  };
  void record(const WalkingEngine& engine) noexcept;
  void synthesize(const JointAngles& joints) noexcept;
  [[nodiscard]] const Commanded& delayed() const noexcept;

  LipmPlant plant_;
  FootDescription feet_;
  ComPivot pivot_;
  bool saturate_ = true;
  std::array<Commanded, LipmPlantParameters::kMaxDelay + 1> history_{};
  int history_next_ = 0;
  int history_count_ = 0;
  std::array<Eigen::Vector2d, kMaxHullInput + 1> polygon_{};
  int polygon_count_ = 0;
  SensorFrame sensors_;
};

/// Body angles (roll, pitch) such that pivot + R(phi) (target - pivot) has the x and y of
/// `com_xy`, R(phi) = Ry(pitch) Rx(roll) (closed form; the small-angle branch). Targets beyond
/// the reach of the rotation are clamped to it.
Eigen::Vector2d bodyAngleFor(const Eigen::Vector3d& pivot, const Eigen::Vector3d& target,
                             const Eigen::Vector2d& com_xy) noexcept;

/// Forces of four FSRs at `positions` (x, y) summing to `total` whose centre of pressure is
/// `cop` (least-norm deviation from equal shares; a cop outside their hull is moved towards
/// the centroid until all forces are >= 0). Returns the achieved centre of pressure.
Eigen::Vector2d fsrForces(const std::array<Eigen::Vector2d, kFsrCount>& positions,
                          const Eigen::Vector2d& cop, double total,
                          std::array<double, kFsrCount>& forces) noexcept;

}  // namespace rstep::sim
