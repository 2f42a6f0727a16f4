// An external balance controller for the walking engine: instead of the preview controller and
// Algorithm 1 it decides the CoM of the next frame and where the next steps land, from the
// engine's estimate of the CoM state. The engine keeps everything else of its frame: the
// pattern generator's gait timing, the sensors and the observer, the swing leg, the
// orientation controller, the coordinate conversion and the inverse kinematics. The core
// declares only the interface; an implementation (the MPC of mpc/) is plugged in at
// WalkingEngine::initialize.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>

#include "rstep/core/common/expected.hpp"
#include "rstep/core/control/step_modifier.hpp"
#include "rstep/core/planning/pattern_generator.hpp"

namespace rstep {

struct EngineParameters;

/// What the engine hands the balance controller in frame k (world frame).
struct BalanceInput {
  std::int64_t frame = 0;  ///< k
  /// The observer's state of frame k per axis (x, y), (c, c', p) [m, m/s, m], corrected by this
  /// frame's measurement (eq. 8's e added).
  std::array<Eigen::Vector3d, 2> state{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  /// The request after the plan's filter and limits, robot frame (vx, vy, vtheta).
  Eigen::Vector3d commanded_speed = Eigen::Vector3d::Zero();
  /// The footstep plan: its timeline gives the gait timing and the steps to place.
  const PatternGenerator* plan = nullptr;
};

/// Where a step of the plan should land [m, world]; the engine moves it there within the plan's
/// kinematic limits.
struct StepTarget {
  std::int64_t step_id = -1;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
};

/// What the balance controller decides in frame k.
struct BalanceOutput {
  static constexpr int kMaxTargets = StepModifierParameters::kMaxSteps;
  /// false: the controller does not act this frame (e.g. before the first step or standing
  /// after a stop); the engine's preview controller runs instead.
  bool active = false;
  /// The CoM state of frame k + 1 per axis, (c, c', p): the command and the observer's
  /// prediction.
  std::array<Eigen::Vector3d, 2> next{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::array<StepTarget, kMaxTargets> targets{};  ///< in the order of the plan
  int target_count = 0;
  bool solved = true;  ///< false: the controller's optimisation failed and it kept its last plan
};

/// The interface. initialize() may allocate; reset() and step() must not allocate, throw or do
/// I/O (the engine's frame), unless the implementation documents otherwise.
class BalanceController {
 public:
  virtual ~BalanceController() = default;
  /// Called by WalkingEngine::initialize with the engine's validated parameters: sizes
  /// everything, refuses what it cannot do (naming the parameter, value and allowed range).
  virtual std::optional<Error> initialize(const EngineParameters& parameters) = 0;
  /// Called by WalkingEngine::reset: standing, nothing planned.
  virtual void reset() noexcept = 0;
  /// One frame.
  virtual void step(const BalanceInput& input, BalanceOutput& output) noexcept = 0;
};

}  // namespace rstep
