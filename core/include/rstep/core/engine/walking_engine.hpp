// The walking engine (paper section V, Fig. 3): one object, one call per frame, from a speed
// request and a sensor frame to the angles of every joint of the Nao, with the ZMP preview
// controller, its observer and reactive stepping (Theorem 1, Algorithm 1) on real footsteps.
//
// One frame k (step()) is nine stages, in this order (docs/engine.md, "One frame"):
//   planFrame   footsteps until k + N + margin (PatternGenerator), p_ref[k+N] into the buffers.
//   measure     SensorProcessor: measured CoM (body tilt, paper Fig. 1), ZMP (FSRs), CoM
//               velocity (gyro), delay compensated (DelayCompensation): the observer's y (8).
//   control     Algorithm 1's inputs with vetoes (plan limits, IK of the landing pose), then
//               PreviewController::step: eq. (5) and (8), Algorithm 1 on e[k], the buffers
//               shifted by m from T_k (Theorem 1) and the plan by the same amount (clamped:
//               buffers corrected, so that buffer and plan stay one reference); or the
//               capture-point rule / the authors' structure.
//   placeFeet   the stance of k + 1; the swing foot's B-spline, replanned when the landing moved.
//   holdZmp     the observer's ZMP held inside the support polygon, the integral's anti-windup;
//               this frame's corrections recorded for the delay compensation.
//   orient      section V-C: swing foot rotated by the measured tilt, the landed foot erected
//               with gamma1, the CoM lowered by gamma2; sole poses and the target CoM.
//   guardFall   the fall guard (tilt, CoM outside the feet): latched until reset().
//   solveJoints section V-D (f_R = ch_R - c + f_W) and the IK of both legs (support leg
//               first, shared HipYawPitch), arms that counter the legs, head still.
//   publish     what the next frame's sensors are compared with; the signals.
//
// With an external balance controller (balance_controller.hpp) active, control asks it for the
// CoM of k + 1 and the next landings instead (the observer's correction of this frame still
// runs; the preview controller takes over again, from the estimate, when it is not active).
//
// Real time: create() allocates everything and computes the gains; step(), reset() and the
// accessors never allocate, never throw, do no I/O and take bounded time (O(N) per frame); an
// external balance controller's step() is part of the frame and must do the same.
// No static state: engines are independent.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <optional>

#include "rstep/core/common/expected.hpp"
#include "rstep/core/common/side.hpp"
#include "rstep/core/control/preview_controller.hpp"
#include "rstep/core/control/step_modifier.hpp"
#include "rstep/core/engine/balance_controller.hpp"
#include "rstep/core/engine/orientation_controller.hpp"
#include "rstep/core/estimation/sensor_processing.hpp"
#include "rstep/core/planning/pattern_generator.hpp"
#include "rstep/core/planning/swing_leg.hpp"
#include "rstep/core/planning/walking_parameters.hpp"
#include "rstep/core/planning/zmp_generator.hpp"
#include "rstep/core/robot/nao_kinematics.hpp"
#include "rstep/core/robot/robot_description.hpp"

namespace rstep {

/// Arm motion that counters the legs: each arm's ShoulderPitch follows the forward position of
/// the opposite foot relative to the torso; the other arm joints hold their rest angles.
/// Angles of the left arm; the right arm's roll and yaw angles are the negated ones (Nao
/// convention, robot_description.hpp mirrored()).
struct ArmParameters {
  double shoulder_pitch = 1.5708;  ///< rest ShoulderPitch [rad] (arms hanging)
  double shoulder_roll = 0.15;     ///< rest LShoulderRoll [rad] (away from the body)
  double elbow_yaw = -1.2;         ///< rest LElbowYaw [rad]
  double elbow_roll = -0.5;        ///< rest LElbowRoll [rad]
  double wrist_yaw = 0.0;          ///< rest LWristYaw [rad]
  /// ShoulderPitch change per metre of the opposite foot's forward position relative to the
  /// midpoint of the feet, torso frame [rad/m]: pitch = rest - gain * x (arm forward when the
  /// opposite leg is forward). 0 = arms still.
  double swing_gain = 4.0;
};

/// The rule that moves future steps when reactive stepping is on (modifier.enabled).
enum class StepAdjustment : std::uint8_t {
  /// The paper: the next steps move by Theorem 1's amount Ge(t0) e (26), bounded and deferred
  /// by Algorithm 1 (modifier.*).
  kAlgorithm1,
  /// The capture-point baseline of the push-recovery literature (an rstep comparison, not the
  /// paper's method): each frame the next landing moves by the observer correction's part of
  /// the divergent component grown to the touch-down, (e_c + e_c'/omega) exp(omega t0 dt),
  /// clipped to the reachable region (the plan's limits and the IK veto).
  kCapturePoint,
};

/// What of the observer's state the ZMP hold replaces (EngineParameters::zmp_hold).
enum class ZmpHold : std::uint8_t { kZmp, kState };

/// Which measurement corrects the observer and which one moves steps.
enum class FeedbackStructure : std::uint8_t {
  /// The paper's eq. (8): e = L (y - Cm xh) with the measured CoM and ZMP corrects the observer
  /// every frame and is what the step adjustment acts on.
  kPaper,
  /// What the authors' robot code does instead (an rstep comparison): the ZMP error, scaled by
  /// authors_zmp_ratio, corrects the observer every frame and never moves a step; the CoM
  /// error's correction L (c_meas - c, 0) only moves steps, and enters the observer in the
  /// share of it that a step absorbed.
  kAuthors,
  /// rstep's: eq. (8) with a third measurement, the CoM velocity from the gyro
  /// (MeasuredState::com_velocity_world), through the observer gain L_v of Cm = I
  /// (PreviewGains::l_velocity, weight preview.rv): a push shows in e within the sensor delay
  /// instead of after the tilt has built up a position error.
  kVelocity,
};

/// Why the fall guard stopped the engine (EngineSignals::fall).
enum class FallCause : std::uint8_t {
  kNone,
  kTilt,        ///< the measured body tilt exceeded fall.max_tilt
  kComOutside,  ///< the observed CoM was farther than fall.max_com_distance outside the feet
};

/// The fall guard (an rstep addition, docs/engine.md): once the robot is seen falling the
/// engine stops walking and holds its last command until reset(), instead of stepping on
/// estimates that no longer describe a robot on its feet (a LIPM state far outside the feet
/// diverges exponentially).
struct FallParameters {
  bool enabled = true;
  /// Largest measured tilt, the norm of the body angles (roll, pitch) the engine uses (the
  /// torso's or the support sole's, sensors.tilt_source) [rad], in (0, pi/2].
  double max_tilt = 0.8;
  /// Largest distance of the observed CoM outside the support polygon of the commanded feet
  /// [m], > 0.
  double max_com_distance = 0.2;
};

/// Everything the engine needs beyond the robot description. docs/parameters.md lists each
/// field with unit, default and range; validate() names the first refused one.
struct EngineParameters {
  /// Controller and observer (dt must equal walking's). The engine's default discretisation is
  /// the exact one: on a physical LIPM the Euler step (4) leaves a steady observer error that
  /// Algorithm 1 would turn into a drift of every footstep (docs/walking.md).
  /// The observer's weight on the CoM velocity (unmeasured) is 1000 instead of the published
  /// example's 1: its slowest mode becomes 0.717 per frame instead of 0.989 (0.9 s), so that a
  /// push shows in e at once and Algorithm 1 moves the next step instead of drifting over
  /// seconds of slowly decaying errors (docs/engine.md).
  PreviewParameters preview{.ql = Eigen::Vector3d(1.0, 1000.0, 1.0).asDiagonal(),
                            .discretization = LipmDiscretization::kExact};
  StepModifierParameters modifier;    ///< Algorithm 1 (modifier.enabled: reactive stepping)
  WalkingParameters walking;          ///< pattern and ZMP generator; foot outline from the robot
  SwingParameters swing;              ///< swing foot shape
  OrientationParameters orientation;  ///< gamma1, gamma2
  SensorParameters sensors;           ///< delay, ranges, fallbacks
  ArmParameters arms;

  /// Feed the observer with the measured CoM and ZMP (eq. 8). false: open loop, the observer
  /// only predicts (the paper's "without observer" configuration; also no step modification,
  /// since e = 0).
  bool observer_feedback = true;
  /// Hold the observer's ZMP inside the support polygon of the next frame (the real ZMP cannot
  /// leave it; without this the observer winds up when the controller asks for more).
  bool saturate_observed_zmp = true;
  /// What the integral of the ZMP error (v, eq. 5) does in a frame in which the observer's ZMP
  /// is held at the support polygon's edge (saturate_observed_zmp); docs/engine.md.
  AntiWindup anti_windup = AntiWindup::kFreeze;
  /// What of the observer's state the ZMP hold replaces (saturate_observed_zmp): only its ZMP
  /// (`zmp`), or the whole state, as if the frame's input had ended at the held ZMP (`state`;
  /// the CoM and its velocity then do not keep the acceleration of a ZMP beyond the edge).
  ZmpHold zmp_hold = ZmpHold::kZmp;
  /// How reactive stepping moves the steps: the paper's Algorithm 1, or the capture-point
  /// baseline (docs/engine.md).
  StepAdjustment step_adjustment = StepAdjustment::kAlgorithm1;
  /// Which measurement corrects the observer and which moves steps (docs/engine.md).
  FeedbackStructure feedback = FeedbackStructure::kPaper;
  /// feedback = authors: the share of the ZMP error fed to the observer, [0, 1] (the authors'
  /// robot: 0.25).
  double authors_zmp_ratio = 0.25;
  /// feedback = authors: the steps also take the gyro's CoM velocity error (an rstep addition,
  /// docs/engine.md): their correction is L_v (c_meas - c, c'_meas - c', 0) of the observer
  /// gain with the velocity as a third output (PreviewGains::l_velocity, weight preview.rv)
  /// instead of L (c_meas - c, 0); the observer still sees only the scaled ZMP error. false:
  /// the authors' robot code.
  bool authors_velocity = false;
  /// Observer weights Ql (diagonal) of a faster correction that only steps take (an rstep
  /// addition, docs/engine.md): each frame Algorithm 1 also offers the steps what this
  /// observer's gain would add to the sagittal (x) correction, (L_step - L) (y - Cm xh), and
  /// the share a step absorbed enters the observer (as in the authors' structure). 0: off (the
  /// paper).
  Eigen::Vector3d step_observer_ql = Eigen::Vector3d::Zero();
  FallParameters fall;  ///< the fall guard
  /// Apply the orientation controller (section V-C). false: feet planned as if upright.
  bool orientation_control = true;
  /// Veto step modifications whose landing pose the inverse kinematics cannot reach (joint
  /// limits), checked with the torso above the midpoint of the feet.
  bool ik_veto = true;
  /// Forward/inverse kinematics passes per frame for the coordinate conversion (1 = the
  /// authors' one pass with last frame's CoM; more passes converge ch_R within the frame).
  int com_iterations = 1;
  /// Torso pitch in the world frame [rad] (positive: leaning forward).
  double torso_pitch = 0.0;
  /// Horizon margin of the pattern generator beyond the preview [frames].
  int horizon_margin = 10;
  /// A step counts as modified (EngineSignals::modified_steps) once the sum of what the plan
  /// applied to it reaches this much on an axis [m]. Algorithm 1 itself has no threshold: it
  /// also moves steps by the sub-millimetre amounts of ordinary tracking errors.
  double modified_step_threshold = 0.001;
};

inline constexpr std::array<std::string_view, 2> kStepAdjustmentNames{"algorithm1",
                                                                      "capture_point"};
inline constexpr std::array<std::string_view, 3> kFeedbackNames{"paper", "authors", "velocity"};
inline constexpr std::array<std::string_view, 2> kZmpHoldNames{"zmp", "state"};

/// The declaration of every field (parameter_declaration.hpp).
template <class V>
void visit(ArmParameters& p, V& v) {
  const Range angle = Range::closed(-2.1, 2.1);
  v.number({"shoulder_pitch", "rad", angle, "rest ShoulderPitch"}, p.shoulder_pitch);
  v.number({"shoulder_roll", "rad", angle, "rest LShoulderRoll (right: negated)"}, p.shoulder_roll);
  v.number({"elbow_yaw", "rad", angle, "rest LElbowYaw (right: negated)"}, p.elbow_yaw);
  v.number({"elbow_roll", "rad", angle, "rest LElbowRoll (right: negated)"}, p.elbow_roll);
  v.number({"wrist_yaw", "rad", angle, "rest LWristYaw (right: negated)"}, p.wrist_yaw);
  v.number({"swing_gain", "rad/m", Range::closed(-50, 50),
            "ShoulderPitch = rest - gain x (opposite foot forward); 0: arms still"},
           p.swing_gain);
}

template <class V>
void visit(FallParameters& p, V& v) {
  v.flag("enabled", "the fall guard: stop and hold the last command until reset()", p.enabled);
  v.number({"max_tilt", "rad", Range::leftOpen(0, 1.5707963267948966, "upper bound pi/2"),
            "measured body tilt (norm of roll, pitch) beyond which the robot has fallen"},
           p.max_tilt);
  v.number({"max_com_distance", "m", Range::positive(),
            "observed CoM outside the support polygon beyond which the robot has fallen"},
           p.max_com_distance);
}

/// Every part in the order of the parameter file; the engine's own fields under "engine".
template <class V>
void visit(EngineParameters& p, V& v) {
  v.section("preview", "the preview controller and observer (eq. 5, 8)",
            [&] { visit(p.preview, v); });
  v.section("step_modifier", "Algorithm 1", [&] { visit(p.modifier, v); });
  v.section("walking", "the pattern and ZMP generators", [&] { visit(p.walking, v); });
  v.section("swing", "the swing foot's path", [&] { visit(p.swing, v); });
  v.section("orientation", "the orientation controller (section V-C)",
            [&] { visit(p.orientation, v); });
  v.section("sensors", "sensor processing: delay, filters, ranges", [&] { visit(p.sensors, v); });
  v.section("arms", "the arms' rest pose and swing", [&] { visit(p.arms, v); });
  v.section("fall", "the fall guard (rstep)", [&] { visit(p.fall, v); });
  v.section("engine", "the engine's own switches", [&] {
    v.flag("observer_feedback", "feed the observer with the measurements; false: open loop",
           p.observer_feedback);
    v.flag("orientation_control", "apply the orientation controller (section V-C)",
           p.orientation_control);
    v.flag("ik_veto", "veto modifications whose landing the inverse kinematics cannot reach",
           p.ik_veto);
    v.flag("saturate_observed_zmp",
           "hold the observer's ZMP inside the next frame's support polygon (rstep)",
           p.saturate_observed_zmp);
    v.choice("anti_windup", "the integral of the ZMP error while the ZMP is held (rstep)",
             p.anti_windup, kAntiWindupNames);
    v.choice("zmp_hold",
             "what the ZMP hold replaces in the observer's state: its ZMP, or the whole state "
             "(as if the frame's input had ended at the held ZMP) (rstep)",
             p.zmp_hold, kZmpHoldNames);
    v.choice("step_adjustment",
             "how reactive stepping moves steps: Algorithm 1 or the capture-point baseline",
             p.step_adjustment, kStepAdjustmentNames);
    v.choice("feedback",
             "which measurement corrects the observer and which moves steps: eq. (8), the "
             "authors' robot code, or eq. (8) with the gyro's CoM velocity (rstep)",
             p.feedback, kFeedbackNames);
    v.number({"authors_zmp_ratio", "", Range::closed(0, 1),
              "feedback: authors: the share of the ZMP error fed to the observer"},
             p.authors_zmp_ratio);
    v.flag("authors_velocity",
           "feedback: authors: the gyro's CoM velocity error also moves steps (rstep)",
           p.authors_velocity);
    v.numbers({"step_observer_ql", "", Range::nonNegative(),
               "observer weights (diagonal) of a faster sagittal correction that only steps "
               "take; 0: off (rstep)"},
              numbersOf(p.step_observer_ql));
    v.integer({"com_iterations", "passes", Range::closed(1, 10),
               "forward/inverse kinematics passes per frame for the CoM conversion"},
              p.com_iterations);
    v.number({"torso_pitch", "rad", Range::closed(-0.5, 0.5),
              "torso pitch in the world frame (positive: leaning forward)"},
             p.torso_pitch);
    v.integer({"horizon_margin", "frames", Range::closed(1, 1000),
               "the plan reaches this far beyond the preview"},
              p.horizon_margin);
    v.number({"modified_step_threshold", "m", Range::nonNegative(),
              "a step counts as modified once moved this much (counting only)"},
             p.modified_step_threshold);
  });
}

/// The first refused parameter of any part, named "<part>.<field> = value: allowed range".
/// Also checks consistency: preview.dt == walking.frame_period == sensors.control_period.
std::optional<Error> validate(const EngineParameters& parameters);

/// The stages of one frame, in their order (the header's comment describes each).
enum class EngineStage : std::uint8_t {
  kPlanFrame,
  kMeasure,
  kControl,
  kPlaceFeet,
  kHoldZmp,
  kOrient,
  kGuardFall,
  kSolveJoints,
  kPublish,
};
inline constexpr std::size_t kEngineStageCount = 9;
inline constexpr std::array<std::string_view, kEngineStageCount> kEngineStageNames{
    "planFrame", "measure",   "control",     "placeFeet", "holdZmp",
    "orient",    "guardFall", "solveJoints", "publish"};

/// Flags of one engine frame (bit set = it happened).
enum EngineFlag : std::uint32_t {
  kEngineOk = 0,
  kEngineNotInitialized = 1u << 0,  ///< step() of a moved-from engine: the command is all zeros
  kEngineIkClamped = 1u << 1,       ///< at least one leg joint was clamped to its range
  kEngineOutOfReach = 1u << 2,      ///< a foot target was beyond the leg's length
  kEngineNonFinite = 1u << 3,       ///< a non-finite value appeared: last command kept
  kEngineModificationClamped = 1u << 4,  ///< the plan applied less than Algorithm 1 decided
  kEngineModificationRefused = 1u << 5,  ///< the plan refused a decided modification
  kEngineSwingReplanned = 1u << 6,       ///< the swing foot's landing point moved this frame
  kEngineZmpSaturated = 1u << 7,  ///< the observed ZMP was held at the support polygon's edge
  /// The fall guard tripped (this frame or earlier, EngineSignals::fall): the last command is
  /// held, the request ignored, until reset().
  kEngineFallen = 1u << 8,
  /// The external balance controller (WalkingEngine::initialize) commanded this frame's CoM and
  /// steps instead of the preview controller.
  kEngineExternalBalance = 1u << 9,
  /// The external balance controller's optimisation failed this frame: its last plan is used.
  kEngineBalanceFailed = 1u << 10,
};

/// One applied modification, as the plan carried it out.
struct AppliedModification {
  Modification decided;  ///< what Algorithm 1 decided (amount m = Ge(t0) e)
  double applied = 0;    ///< what the plan applied (clamped to the kinematic limits) [m]
  unsigned veto = 0;     ///< VetoReason bits that clamped or refused it
};

/// The engine's signals of one frame, for logging and for the caller's own checks (every
/// number finite). World frame unless named otherwise.
struct EngineSignals {
  std::int64_t frame = 0;  ///< k
  double time = 0;         ///< k dt [s]
  WalkState state = WalkState::kStanding;
  Phase phase = Phase::kStanding;  ///< of frame k + 1 (the command's frame)
  Side support = Side::kLeft;      ///< support foot of frame k + 1
  Eigen::Vector3d commanded_speed = Eigen::Vector3d::Zero();  ///< after filter and limits

  Eigen::Vector2d zmp_reference =
      Eigen::Vector2d::Zero();  ///< p_ref[k+1] (buffer), the target of zmp_command [m]
  Eigen::Vector2d zmp_observed = Eigen::Vector2d::Zero();           ///< p of xh[k] [m]
  Eigen::Vector2d zmp_command = Eigen::Vector2d::Zero();            ///< p of xh[k+1] [m]
  Eigen::Vector2d zmp_rate = Eigen::Vector2d::Zero();               ///< u[k] of eq. (5) [m/s]
  Eigen::Vector2d zmp_measured = Eigen::Vector2d::Zero();           ///< delay-compensated [m]
  Eigen::Vector2d com_observed = Eigen::Vector2d::Zero();           ///< c of xh[k] [m]
  Eigen::Vector2d com_velocity_observed = Eigen::Vector2d::Zero();  ///< c' of xh[k] [m/s]
  Eigen::Vector2d com_measured = Eigen::Vector2d::Zero();           ///< delay-compensated [m]
  /// Delay-compensated, from the gyro (MeasuredState::com_velocity_world) [m/s].
  Eigen::Vector2d com_velocity_measured = Eigen::Vector2d::Zero();
  Eigen::Vector3d com_target = Eigen::Vector3d::Zero();           ///< xh[k+1] c, and zc' [m]
  Eigen::Vector2d com_target_velocity = Eigen::Vector2d::Zero();  ///< c' of xh[k+1] [m/s]
  std::array<Eigen::Vector3d, 2> observer_error{};                ///< e[k] per axis (x, y)
  Eigen::Vector2d integrated_error = Eigen::Vector2d::Zero();     ///< v[k+1] of eq. (5) [m]
  std::array<bool, 2> zmp_held{};  ///< the ZMP of the axis was held at the polygon's edge
  bool measurement_used = false;   ///< the observer was fed this frame (at least one channel)

  std::array<FootPose, kSideCount> foot{};  ///< commanded sole poses (planned, uncompensated)
  FootPose swing_target;                    ///< single support: the landing pose
  Eigen::Vector2d body_angle = Eigen::Vector2d::Zero();  ///< measured (roll, pitch) used [rad]
  Eigen::Vector2d landed_foot_angle = Eigen::Vector2d::Zero();  ///< phi_df [rad]
  Eigen::Vector3d torso_position = Eigen::Vector3d::Zero();     ///< commanded torso origin [m]
  double torso_yaw = 0;                                         ///< [rad]
  Eigen::Vector3d com_in_torso = Eigen::Vector3d::Zero();       ///< ch_R of the command [m]

  /// This frame's (count below): at most one per axis from each of its two decisions (the
  /// controller's, and the steps-only one of engine.step_observer_ql).
  std::array<AppliedModification, 4> modifications{};
  int modification_count = 0;
  std::int64_t modified_steps = 0;  ///< steps moved by >= modified_step_threshold since reset()
  std::array<std::uint8_t, kSideCount> clamped_joints{};  ///< LegIkResult::clamped per side
  FallCause fall = FallCause::kNone;        ///< why the fall guard stopped the engine, if it did
  double fall_time = -1;                    ///< time of the frame it tripped [s]; -1: not fallen
  unsigned controller_status = kFrameOk;    ///< FrameStatus bits
  std::uint32_t sensor_flags = kSensorsOk;  ///< SensorFlag bits
  std::uint32_t flags = kEngineOk;          ///< EngineFlag bits
};

/// The command of one frame: every joint, in rstep's joint order (Joint, kJointNames).
struct JointCommand {
  JointAngles angles{};  ///< [rad], within the joint ranges, always finite
  std::uint32_t flags = kEngineOk;
};

class WalkingEngine {
 public:
  /// Checks the description and the parameters, computes the gains, allocates every buffer and
  /// stands at the world origin (reset()): the only way to build an engine.
  /// `balance`: an external balance controller (balance_controller.hpp) that, whenever it is
  /// active, decides the CoM and the next landings instead of the preview controller and
  /// Algorithm 1; null: the preview controller always. Its initialize() runs here.
  [[nodiscard]] static Expected<WalkingEngine> create(
      const RobotDescription& description, const EngineParameters& parameters,
      std::unique_ptr<BalanceController> balance = nullptr);

  ~WalkingEngine();
  WalkingEngine(WalkingEngine&&) noexcept;
  WalkingEngine& operator=(WalkingEngine&&) noexcept;
  WalkingEngine(const WalkingEngine&) = delete;
  WalkingEngine& operator=(const WalkingEngine&) = delete;

  /// Back to standing, feet at centre +- lateral_distance, CoM above the centre at rest,
  /// frame 0, no modification, every filter and history cleared.
  void reset(const Pose2& centre_world = {}) noexcept;

  /// One control frame. Returns the joint command for the next period.
  const JointCommand& step(const WalkRequest& request, const SensorFrame& sensors) noexcept;

  /// Switches reactive stepping (Algorithm 1) on or off at run time.
  void setReactiveStepping(bool enabled) noexcept;

  /// Times each stage of every following frame with the steady clock (off by default: then no
  /// clock is read). For profiling (the engine-frame benchmark's breakdown).
  void setStageTiming(bool enabled) noexcept;
  /// The last frame's time per stage [ns], by EngineStage; zeros without stage timing or on a
  /// frame the fall guard held.
  [[nodiscard]] const std::array<std::int64_t, kEngineStageCount>& stageNanoseconds()
      const noexcept;

  /// False only for an engine that was moved from: its step() returns zeros and
  /// kEngineNotInitialized, reset() does nothing, and plan(), controller(), kinematics() and
  /// parameters() must not be called.
  [[nodiscard]] bool initialized() const noexcept { return impl_ != nullptr; }
  [[nodiscard]] const EngineSignals& signals() const noexcept;
  [[nodiscard]] const JointCommand& command() const noexcept;
  /// The footstep plan (timeline, modifications already folded in).
  [[nodiscard]] const PatternGenerator& plan() const noexcept;
  [[nodiscard]] const PreviewController& controller() const noexcept;
  [[nodiscard]] const NaoKinematics& kinematics() const noexcept;
  [[nodiscard]] const EngineParameters& parameters() const noexcept;
  /// The standing joint angles the engine starts from (after reset(): its first command).
  [[nodiscard]] JointAngles standingPose() const noexcept;

 private:
  WalkingEngine() noexcept;
  std::optional<Error> initialize(const RobotDescription& description,
                                  const EngineParameters& parameters,
                                  std::unique_ptr<BalanceController> balance);

  struct Impl;
  std::unique_ptr<Impl> impl_;  // allocated in initialize() only; null after a move
};

}  // namespace rstep
