// Pattern generator (paper section V, Fig. 3, block 1): from a speed request to a timeline of
// footsteps in the world frame, far enough ahead for the preview controller.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "rstep/core/common/expected.hpp"
#include "rstep/core/common/side.hpp"
#include "rstep/core/control/planned_step.hpp"
#include "rstep/core/planning/walking_parameters.hpp"

namespace rstep {

/// A pose on the ground: position [m] and yaw [rad], world frame.
struct Pose2 {
  double x = 0;
  double y = 0;
  double yaw = 0;
  [[nodiscard]] Eigen::Vector2d position() const noexcept { return {x, y}; }
};

/// The speed request, robot frame (x forward, y left): (vx [m/s], vy [m/s], vtheta [rad/s]).
/// walk = false asks to stop (the feet are brought together and the robot stands);
/// walk = true with zero speed walks in place.
struct WalkRequest {
  double vx = 0;
  double vy = 0;
  double vtheta = 0;
  bool walk = true;
};

enum class WalkState : std::uint8_t { kStanding, kStarting, kWalking, kStopping };
enum class Phase : std::uint8_t { kStanding, kDoubleSupport, kSingleSupport };

/// One entry of the timeline: the support phase of one foot.
///
///   kStand: both feet down; in [begin, ss_begin) the ZMP moves from the previous entry's end
///           point to between the feet (stop), then stays there. end = kOpenEnd while standing.
///   kStart: both feet down in [begin, ss_begin) while the ZMP moves from between the feet to
///           `side`'s foot; single support on it in [ss_begin, end).
///   kStep:  `side`'s foot lands at begin (touch-down): double support in [begin, ss_begin),
///           single support in [ss_begin, end); the other foot swings from `other_world` to
///           the next entry's `support_world` and lands at `end`.
struct Footstep {
  enum class Kind : std::uint8_t { kStand, kStart, kStep };
  static constexpr std::int64_t kOpenEnd = std::numeric_limits<std::int64_t>::max() / 4;

  std::int64_t id = 0;  ///< stable while the entry is in the timeline (increasing)
  Kind kind = Kind::kStand;
  bool landing = false;     ///< `side`'s foot lands at begin_frame (a real, modifiable step)
  Side side = Side::kLeft;  ///< the support foot of this entry (kStand: the last to land)
  Pose2 support_world;      ///< that foot's pose
  Pose2 other_world;        ///< the other foot at begin_frame (where its swing starts)
  Eigen::Vector3d speed_robot = Eigen::Vector3d::Zero();  ///< (vx, vy, vtheta) it was planned at
  std::int64_t begin_frame = 0;     ///< touch-down of `side` (PlannedStep::begin_frame)
  std::int64_t ss_begin_frame = 0;  ///< single support begins (kStand: ZMP between the feet)
  std::int64_t end_frame = 0;       ///< the next entry's begin_frame
  /// Sum of the modifications of this entry itself (applyModification on its id), world frame
  /// [m]. The preview buffer is shifted by the whole amount from begin_frame on (Theorem 1's
  /// premise), so the ZMP generator starts this entry's double support from the previous
  /// entry's end point plus this shift: regenerated samples then equal the buffered ones.
  Eigen::Vector2d modification_world = Eigen::Vector2d::Zero();

  [[nodiscard]] const Pose2& left() const noexcept {
    return side == Side::kLeft ? support_world : other_world;
  }
  [[nodiscard]] const Pose2& right() const noexcept {
    return side == Side::kRight ? support_world : other_world;
  }
};

/// The feet at one frame.
struct Stance {
  Phase phase = Phase::kStanding;
  Side support = Side::kLeft;  ///< single support: the foot on the ground
  Pose2 left_world;            ///< on the ground, or (single support, swing foot) its start
  Pose2 right_world;
  Pose2 swing_target_world;        ///< single support: where the swing foot lands
  const Footstep* step = nullptr;  ///< the entry containing the frame (null: none)
};

/// Why a modification of a step is not possible (bit flags; 0 = possible).
enum VetoReason : unsigned {
  kVetoNone = 0,
  kVetoNotPlanned = 1u << 0,    ///< no such step in the timeline, or it has landed already
  kVetoOutsideReach = 1u << 1,  ///< landing ankle outside the reachable box (x or outward y)
  kVetoTooClose = 1u << 2,      ///< lateral distance below the minimum (incl. turning clearance)
  kVetoCrossing = 1u << 3,      ///< the landing foot would be on the support foot's other side
  kVetoBadAmount = 1u << 4,     ///< non-finite amount or axis not 0/1
};

/// What applyModification did.
struct ModificationResult {
  bool applied = false;       ///< false: refused (see veto), nothing moved
  double amount = 0;          ///< the shift actually applied (clamped to the kinematic limits) [m]
  unsigned veto = kVetoNone;  ///< kVetoNotPlanned/kVetoBadAmount when refused; the limits
                              ///< that clamped the amount otherwise
  explicit operator bool() const noexcept { return applied; }
};

/// Footstep planning, frame by frame.
///
/// Planning rule (support-foot frame, T = step duration, s = sign of the landing foot, d =
/// lateral_distance, speeds after filter and limits):
///   x   = vx T - s d sin(a)                     (turning about the midpoint of the feet)
///   y   = s (2 d + o_y + b sin|a|)              (b = foot.back: the heel's clearance)
///   yaw = a
/// with o_y = 2 |vy| T and a = 2 vtheta T on steps of the foot on the side of the motion (the
/// "leading" foot opens the stance first), 0 on the others (they close it again), so feet
/// never come closer than nominal and never cross; then clamped into the reachable box.
/// Average speeds equal the request: two steps advance 2 vx T, 2 vy T and 2 vtheta T.
///
/// Latency: an entry is planned (and then fixed, except for modifications) when it enters the
/// horizon, so the reference ZMP samples already given to the controller never change.
///
/// Per frame: update(), then the ZMP generator and plannedSteps(). create() allocates the ring
/// once; nothing else allocates, throws or does I/O, and the work is bounded by the capacity.
class PatternGenerator {
 public:
  /// horizon_frames: how far ahead of the current frame the timeline must reach (preview N
  /// plus a margin, e.g. N + 10). Refuses invalid parameters (validate()) and horizons outside
  /// 1..100000.
  [[nodiscard]] static Expected<PatternGenerator> create(const WalkingParameters& parameters,
                                                         int horizon_frames);

  /// Stands with the ankles at centre +- lateral_distance (left +y of centre's heading) from
  /// `frame` on; forgets the request filter and every planned step.
  void reset(const Pose2& centre_world, std::int64_t frame) noexcept;

  /// Runs frame `frame` (non-decreasing; one filter step per new frame): filters and limits
  /// the request, drops entries that ended, plans entries until the timeline covers
  /// frame + horizon. Non-finite request components are treated as 0.
  void update(std::int64_t frame, const WalkRequest& request) noexcept;

  /// Moves step `step_id` and every later one by `amount` [m] along world axis `axis` (0 = x,
  /// 1 = y), clamping the amount so that the step stays inside its kinematic limits relative
  /// to its support foot (the later steps keep their relative placement, so only that pair
  /// changes). Refused (nothing moves) if the step is not in the timeline, has landed
  /// (begin_frame <= now) or is not a landing, or the amount/axis is invalid.
  ModificationResult applyModification(std::int64_t step_id, int axis, double amount) noexcept;

  /// The limits `amount` would violate for that step (0: the whole amount is possible).
  [[nodiscard]] unsigned vetoFor(std::int64_t step_id, int axis, double amount) const noexcept;

  /// Interval [lo, hi] of the amounts possible for a step along a world axis ({0, 0} if the
  /// step cannot be modified).
  [[nodiscard]] std::array<double, 2> modificationRange(std::int64_t step_id,
                                                        int axis) const noexcept;

  /// The future landings (begin_frame > now), in order, for StepModifier::decide: id,
  /// begin_frame (touch-down) and a veto per axis. Veto semantics (the amount of Algorithm 1
  /// is unknown before decide() runs): for axis a, if probe_world(a) != 0 the step is vetoed
  /// when it cannot move by probe_world(a) (the caller's expected modification, e.g. last
  /// frame's amount or sign * veto_margin); if probe_world(a) == 0, it is vetoed when it
  /// cannot move by veto_margin in either direction (already at a limit). Returns the number
  /// written (at most out.size()).
  int plannedSteps(std::span<PlannedStep> out,
                   const Eigen::Vector2d& probe_world = Eigen::Vector2d::Zero()) const noexcept;

  /// The feet and phase at `frame` (null step if the frame is outside the timeline).
  [[nodiscard]] Stance stanceAt(std::int64_t frame) const noexcept;

  [[nodiscard]] WalkState state() const noexcept;
  [[nodiscard]] std::int64_t now() const noexcept { return now_; }
  [[nodiscard]] int horizon() const noexcept { return horizon_; }
  /// The speed after filter and limits, robot frame (vx, vy, vtheta).
  [[nodiscard]] const Eigen::Vector3d& commandedSpeed() const noexcept { return commanded_; }
  [[nodiscard]] const WalkingParameters& parameters() const noexcept { return parameters_; }

  /// The timeline: entries 0..stepCount()-1, oldest first. Entry 0 may have ended already (it
  /// is kept as the predecessor of the current entry, whose double support starts on it).
  [[nodiscard]] int stepCount() const noexcept { return count_; }
  [[nodiscard]] const Footstep& step(int i) const noexcept {
    return ring_[static_cast<std::size_t>((head_ + i) % capacity_)];
  }
  /// Index of the entry containing `frame` (begin <= frame < end), or -1.
  [[nodiscard]] int indexAt(std::int64_t frame) const noexcept;
  /// Index of the entry with that id, or -1.
  [[nodiscard]] int indexOf(std::int64_t step_id) const noexcept;
  [[nodiscard]] int capacity() const noexcept { return capacity_; }

 private:
  PatternGenerator(const WalkingParameters& parameters, int horizon_frames);

  Footstep& at(int i) noexcept { return ring_[static_cast<std::size_t>((head_ + i) % capacity_)]; }
  bool append(const Footstep& step) noexcept;
  void filterRequest(const WalkRequest& request) noexcept;
  void planAhead() noexcept;
  Footstep nextStep(const Footstep& last, bool final_stand) const noexcept;
  /// Feasible amounts for moving entry i along a world axis.
  [[nodiscard]] std::array<double, 2> rangeOf(int i, int axis) const noexcept;

  WalkingParameters parameters_;
  int horizon_ = 0;
  int capacity_ = 0;
  std::vector<Footstep> ring_;  // sized in create(), never resized
  int head_ = 0;
  int count_ = 0;
  std::int64_t next_id_ = 1;
  std::int64_t now_ = 0;
  bool has_frame_ = false;
  bool walk_requested_ = false;
  Eigen::Vector3d filtered_ = Eigen::Vector3d::Zero();   // request after the low-pass
  Eigen::Vector3d commanded_ = Eigen::Vector3d::Zero();  // after acceleration limits
  Eigen::Vector3d target_ = Eigen::Vector3d::Zero();     // request after the speed limits
};

/// Lateral clearance the heel needs when the landing foot is yawed by `relative_yaw` against
/// the support foot: foot.back * sin|relative_yaw| [m].
double turningClearance(const WalkingParameters& parameters, double relative_yaw) noexcept;

/// The landing foot's pose in the support foot's frame.
Pose2 relativePose(const Pose2& support_world, const Pose2& landing_world) noexcept;
/// Composes a pose given in the support foot's frame back into the world frame.
Pose2 composePose(const Pose2& support_world, const Pose2& relative) noexcept;

}  // namespace rstep
