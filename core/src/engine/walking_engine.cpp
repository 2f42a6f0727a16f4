// The walking engine: the frame order of walking_engine.hpp.
#include "rstep/core/engine/walking_engine.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <span>
#include <utility>

#include "rstep/core/common/polygon.hpp"
#include "rstep/core/common/validation.hpp"
#include "rstep/core/control/delay_compensation.hpp"

namespace rstep {
namespace {

constexpr int kMaxPlanned = StepModifierParameters::kMaxSteps;
constexpr int kModifiedIdRing = 32;

bool finite(const Eigen::Vector3d& v) noexcept { return v.allFinite(); }

Eigen::Matrix3d yawRotation(double yaw) noexcept {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

FootPose footOnGround(const Pose2& pose) noexcept {
  FootPose foot;
  foot.position_world = {pose.x, pose.y, 0.0};
  foot.yaw_world = pose.yaw;
  return foot;
}

/// The soles on the ground at a stance (both in double support and standing), their corners in
/// the world frame, as a convex polygon (counter-clockwise). Returns the vertex count.
int supportPolygon(const std::array<FootPose, kSideCount>& foot, Phase phase, Side support,
                   const FootOutline& o, std::array<Eigen::Vector2d, 9>& hull) noexcept {
  std::array<Eigen::Vector2d, 8> points{};
  std::size_t n = 0;
  for (Side side : {Side::kLeft, Side::kRight}) {
    if (phase == Phase::kSingleSupport && side != support) continue;
    const FootPose& f = foot[index(side)];
    for (const Eigen::Vector2d& corner :
         soleCorners(o, side, f.position_world.head<2>(), f.yaw_world)) {
      points[n++] = corner;
    }
  }
  return convexHull(std::span<const Eigen::Vector2d>(points.data(), n), hull);
}

/// Each stage's time when stage timing is on; reads no clock when it is off.
class StageClock {
 public:
  StageClock(bool enabled, std::array<std::int64_t, kEngineStageCount>& out) noexcept
      : enabled_(enabled), out_(out) {
    if (enabled_) last_ = std::chrono::steady_clock::now();
  }
  void lap(EngineStage stage) noexcept {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    out_[static_cast<std::size_t>(stage)] =
        std::chrono::duration_cast<std::chrono::nanoseconds>(now - last_).count();
    last_ = now;
  }

 private:
  bool enabled_;
  std::array<std::int64_t, kEngineStageCount>& out_;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace

std::optional<Error> validate(const EngineParameters& p) {
  if (auto e = validate(p.preview)) return e;
  if (auto e = validate(p.modifier, p.preview.preview)) return e;
  if (auto e = validate(p.walking)) return e;
  if (auto e = validate(p.swing)) return e;
  if (auto e = validate(p.orientation)) return e;
  if (auto e = validate(p.sensors)) return e;
  if (auto e = checkDeclared(p, "")) return e;  // the arms, the fall guard and the engine's own
  const double dt = p.preview.dt;
  const auto same = [dt](double other) { return std::abs(other - dt) <= 1e-12 * dt; };
  if (!same(p.walking.frame_period)) {
    return valueError("walking.frame_period", p.walking.frame_period,
                      "must equal preview.dt = " + formatValue(dt) + " (s)");
  }
  if (!same(p.sensors.control_period)) {
    return valueError("sensors.control_period", p.sensors.control_period,
                      "must equal preview.dt = " + formatValue(dt) + " (s)");
  }
  return std::nullopt;
}

struct WalkingEngine::Impl {
  Impl(EngineParameters p, NaoKinematics k, PatternGenerator pg, ZmpGenerator zg,
       PreviewController pc, SwingTrajectory sw, OrientationController oc, SensorProcessor sp)
      : parameters(std::move(p)),
        kinematics(std::move(k)),
        plan(std::move(pg)),
        zmp(std::move(zg)),
        controller(std::move(pc)),
        swing(std::move(sw)),
        orientation(std::move(oc)),
        sensors(std::move(sp)) {}

  EngineParameters parameters;
  NaoKinematics kinematics;
  PatternGenerator plan;
  ZmpGenerator zmp;
  PreviewController controller;
  SwingTrajectory swing;
  OrientationController orientation;
  SensorProcessor sensors;
  std::unique_ptr<BalanceController> balance;  // external: CoM and steps instead of control
  bool balance_active = false;                 // it commanded the last frame
  BalanceOutput balance_out;

  // Per-frame state (all fixed size).
  std::int64_t frame = 0;
  std::int64_t next_reference_frame = 1;                  // next p_ref sample to push
  std::int64_t swing_step_id = -1;                        // entry whose swing `swing` carries out
  Eigen::Vector2d last_amount = Eigen::Vector2d::Zero();  // probe for the vetoes
  DelayCompensation delay;  // the observer's corrections since the sensors' frame
  // This frame's share of a correction that steps absorbed (stepsAbsorb).
  std::array<Eigen::Vector3d, 2> absorbed{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  // engine.step_observer_ql: L_step - L (and for the velocity channel), what the faster
  // correction adds; only steps take it.
  bool step_observer = false;
  Eigen::Matrix<double, 3, 2> l_step = Eigen::Matrix<double, 3, 2>::Zero();
  Eigen::Matrix3d l_step_velocity = Eigen::Matrix3d::Zero();
  FallCause fallen = FallCause::kNone;  // latched by the fall guard until reset()
  struct StepSum {
    std::int64_t id = -1;
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    bool counted = false;
  };
  std::array<StepSum, kModifiedIdRing> modified{};  // recent steps' applied sums
  int modified_next = 0;
  Eigen::Vector3d com_in_torso = Eigen::Vector3d::Zero();  // ch_R of the last command
  double torso_height = 0;                                 // torso z above the soles, standing
  JointAngles standing{};
  std::array<PlannedStep, kMaxPlanned> planned{};
  SensorContext context;  // what was commanded for the frame now being measured
  MeasuredState measured;
  ControllerFrame controller_frame;
  EngineSignals signals;
  JointCommand command;

  /// What the stages of one frame hand on to each other (fixed size, on the stack).
  struct FrameScratch {
    std::int64_t k = 0;                            // this frame
    std::int64_t next = 0;                         // the command's frame, k + 1
    std::array<AxisMeasurement, 2> measurement{};  // y of eq. (8), delay compensated
    bool use_measurement = false;
    Stance stance;                            // of frame k + 1
    std::array<FootPose, kSideCount> foot{};  // commanded soles (planned, upright)
    FootPose swing_target;
    bool in_air = false;
    std::array<Eigen::Vector2d, 9> hull{};  // support polygon of frame k + 1
    int hull_count = 0;
    OrientationOutput orientation;
    std::array<Eigen::Isometry3d, kSideCount> sole_world{};  // with the orientation control
    Eigen::Vector3d com_target = Eigen::Vector3d::Zero();    // xh[k+1] c, zc'
    double yaw = 0;                                          // torso heading
    Eigen::Vector3d torso = Eigen::Vector3d::Zero();         // commanded torso origin
    bool ok = false;                                         // joints solved and finite
    [[nodiscard]] std::span<const Eigen::Vector2d> polygon() const noexcept {
      return {hull.data(), static_cast<std::size_t>(hull_count)};
    }
  };

  bool stage_timing = false;
  std::array<std::int64_t, kEngineStageCount> stage_ns{};

  void reset(const Pose2& centre) noexcept;
  /// One frame: the stages below, in this order.
  void step(const WalkRequest& request, const SensorFrame& sensor_frame) noexcept;
  void holdFallen() noexcept;  ///< after the fall guard tripped: the last command stands
  void planFrame(const WalkRequest& request, FrameScratch& s) noexcept;  ///< steps, p_ref
  /// p_ref[next_reference_frame..last] from the plan into the controller's buffer.
  void pushReferenceUntil(std::int64_t last) noexcept;
  void measure(const SensorFrame& sensor_frame, FrameScratch& s) noexcept;  ///< y of eq. (8)
  void control(FrameScratch& s) noexcept;  ///< eq. (5), (8), Algorithm 1 or the engine's rule
  /// The external balance controller's frame; false when it is not active (control runs).
  bool externalControl(FrameScratch& s) noexcept;
  /// The preview controller from the observer's estimate at frame k, its buffer refilled.
  void restartPreview(std::int64_t k) noexcept;
  void placeFeet(FrameScratch& s) noexcept;        ///< stance of k + 1, swing foot
  void holdZmp(FrameScratch& s) noexcept;          ///< ZMP hold, anti-windup, corrections recorded
  void orient(FrameScratch& s) noexcept;           ///< section V-C, sole poses, target CoM
  void guardFall(const FrameScratch& s) noexcept;  ///< the fall guard
  void solveJoints(FrameScratch& s) noexcept;      ///< section V-D and the IK
  void publish(const FrameScratch& s) noexcept;    ///< next frame's context, the signals

  /// Joint angles for sole poses (world) and a target CoM (world), torso heading `yaw`;
  /// updates com_in_torso. Returns the leg IK results.
  LegsIkResult convert(const std::array<Eigen::Isometry3d, kSideCount>& sole_world,
                       const Eigen::Vector3d& com_world, double yaw, Side support,
                       JointAngles& angles, Eigen::Vector3d& torso_world) noexcept;
  void armAngles(const std::array<Eigen::Isometry3d, kSideCount>& sole_in_torso,
                 JointAngles& angles) const noexcept;
  [[nodiscard]] Side loadedSole(const SensorFrame& sensor_frame) const noexcept;
  [[nodiscard]] Eigen::Vector2d supportSoleTilt(const SensorFrame& sensor_frame) const noexcept;
  /// The CoM from the legs' kinematics (sensors.com_source = kinematics); invalid when a joint
  /// or body angle is not usable (the processor then uses the tilt model).
  [[nodiscard]] LegMeasurement legMeasurement(const SensorFrame& sensor_frame,
                                              double heading) const noexcept;
  [[nodiscard]] bool ikVeto(const Footstep& landing, const Footstep& support, int axis,
                            double amount) const noexcept;
  /// e = L (y - Cm xh) of this frame from the CoM and/or the ZMP channel (zero without y).
  [[nodiscard]] std::array<Eigen::Vector3d, 2> innovationCorrections(
      const std::array<AxisMeasurement, 2>* measurement, bool use_com,
      bool use_zmp) const noexcept {
    return innovationCorrections(measurement, use_com, use_zmp, controller.gains().l,
                                 controller.gains().l_velocity);
  }
  /// The same with other observer gains (of the CoM and ZMP, and with the velocity channel).
  [[nodiscard]] std::array<Eigen::Vector3d, 2> innovationCorrections(
      const std::array<AxisMeasurement, 2>* measurement, bool use_com, bool use_zmp,
      const Eigen::Matrix<double, 3, 2>& l, const Eigen::Matrix3d& l_velocity) const noexcept;
  void setVetoes(int count, const std::array<Eigen::Vector3d, 2>& e) noexcept;
  /// Algorithm 1 on a correction e the observer did not apply; the share a step absorbed enters
  /// the observer, the rest is dropped (FeedbackStructure::kAuthors on the CoM channel's e,
  /// engine.step_observer_ql on the faster correction's extra part).
  void stepsAbsorb(int count, const std::array<Eigen::Vector3d, 2>& e) noexcept;
  /// Moves the plan (clamped to its limits) by the decided amounts, keeps the buffer equal to
  /// it, and publishes the modifications.
  void applyDecision(const Decision& decision) noexcept;
  /// applyDecision for a decision the engine made itself: shifts the buffers first.
  void applyOwnDecision(const Decision& decision) noexcept;
  /// StepAdjustment::kCapturePoint: this frame's move of the next landing.
  void adjustToCapturePoint(int count, const std::array<Eigen::Vector3d, 2>& e) noexcept;
  /// Algorithm 1 decides this frame's modifications (reactive stepping by the paper's rule).
  [[nodiscard]] bool algorithm1() const noexcept {
    return parameters.modifier.enabled && parameters.step_adjustment == StepAdjustment::kAlgorithm1;
  }
  void countModified(std::int64_t id, int axis, double amount) noexcept;
};

WalkingEngine::WalkingEngine() noexcept = default;
WalkingEngine::~WalkingEngine() = default;
WalkingEngine::WalkingEngine(WalkingEngine&&) noexcept = default;
WalkingEngine& WalkingEngine::operator=(WalkingEngine&&) noexcept = default;

std::optional<Error> WalkingEngine::initialize(const RobotDescription& description,
                                               const EngineParameters& parameters_in,
                                               std::unique_ptr<BalanceController> balance) {
  impl_.reset();
  EngineParameters parameters = parameters_in;
  // The sole outline is the robot's (one source of truth): the plan and the ZMP use it.
  parameters.walking.foot = description.feet.outline;
  if (auto e = validate(parameters)) return e;
  if (std::abs(description.control_period - parameters.preview.dt) >
      1e-12 * parameters.preview.dt) {
    return valueError("robot.control_period", description.control_period,
                      "must equal preview.dt = " + formatValue(parameters.preview.dt) + " (s)");
  }
  auto kinematics = NaoKinematics::create(description);
  if (!kinematics) return kinematics.error();
  auto plan = PatternGenerator::create(parameters.walking,
                                       parameters.preview.preview + parameters.horizon_margin);
  if (!plan) return plan.error();
  auto zmp = ZmpGenerator::create(parameters.walking);
  if (!zmp) return zmp.error();
  auto controller = PreviewController::create(parameters.preview, parameters.modifier);
  if (!controller) return controller.error();
  auto swing = SwingTrajectory::create(parameters.swing);
  if (!swing) return swing.error();
  auto orientation = OrientationController::create(parameters.orientation);
  if (!orientation) return orientation.error();
  auto sensors = SensorProcessor::create(parameters.sensors, description.feet);
  if (!sensors) return sensors.error();
  if (balance) {
    if (auto e = balance->initialize(parameters)) return e;
  }
  // The step decisions' faster observer gain (engine.step_observer_ql): all weights > 0 or off.
  const Eigen::Vector3d& ql_step = parameters.step_observer_ql;
  std::optional<PreviewGains> step_gains;
  if (ql_step.any()) {
    const Error refused{"engine.step_observer_ql",
                        "[" + formatValue(ql_step(0)) + ", " + formatValue(ql_step(1)) + ", " +
                            formatValue(ql_step(2)) + "]",
                        "must be all 0 (off) or all > 0 (a solvable observer DARE)"};
    if (ql_step.minCoeff() <= 0) return refused;
    PreviewParameters fast = parameters.preview;
    fast.ql = ql_step.asDiagonal();
    auto gains = computePreviewGains(fast);
    if (!gains) return refused;
    step_gains = std::move(gains).value();
  }
  auto delay =
      DelayCompensation::create(controller->gains().model.a0, parameters.sensors.delay_frames);
  if (!delay) return delay.error();
  impl_ = std::make_unique<Impl>(parameters, std::move(*kinematics), std::move(*plan),
                                 std::move(*zmp), std::move(*controller), std::move(*swing),
                                 std::move(*orientation), std::move(*sensors));
  impl_->delay = *delay;
  impl_->balance = std::move(balance);
  if (step_gains) {
    impl_->step_observer = true;
    impl_->l_step = step_gains->l - impl_->controller.gains().l;
    impl_->l_step_velocity = step_gains->l_velocity - impl_->controller.gains().l_velocity;
  }
  reset();
  return std::nullopt;
}

Expected<WalkingEngine> WalkingEngine::create(const RobotDescription& description,
                                              const EngineParameters& parameters,
                                              std::unique_ptr<BalanceController> balance) {
  WalkingEngine engine;
  if (auto e = engine.initialize(description, parameters, std::move(balance))) return *e;
  return engine;
}

void WalkingEngine::reset(const Pose2& centre_world) noexcept {
  if (impl_) impl_->reset(centre_world);
}

const JointCommand& WalkingEngine::step(const WalkRequest& request,
                                        const SensorFrame& sensors) noexcept {
  static constexpr JointCommand kUninitialized{JointAngles{}, kEngineNotInitialized};
  if (!impl_) return kUninitialized;
  impl_->step(request, sensors);
  return impl_->command;
}

void WalkingEngine::setReactiveStepping(bool enabled) noexcept {
  if (impl_) {
    impl_->parameters.modifier.enabled = enabled;
    impl_->controller.modifier().setEnabled(impl_->algorithm1());
  }
}

void WalkingEngine::setStageTiming(bool enabled) noexcept {
  if (impl_) {
    impl_->stage_timing = enabled;
    impl_->stage_ns = {};
  }
}

const std::array<std::int64_t, kEngineStageCount>& WalkingEngine::stageNanoseconds()
    const noexcept {
  static constexpr std::array<std::int64_t, kEngineStageCount> kNone{};
  return impl_ ? impl_->stage_ns : kNone;
}

const EngineSignals& WalkingEngine::signals() const noexcept {
  static const EngineSignals kEmpty{};
  return impl_ ? impl_->signals : kEmpty;
}
const JointCommand& WalkingEngine::command() const noexcept {
  static constexpr JointCommand kUninitialized{JointAngles{}, kEngineNotInitialized};
  return impl_ ? impl_->command : kUninitialized;
}
const PatternGenerator& WalkingEngine::plan() const noexcept { return impl_->plan; }
const PreviewController& WalkingEngine::controller() const noexcept { return impl_->controller; }
const NaoKinematics& WalkingEngine::kinematics() const noexcept { return impl_->kinematics; }
const EngineParameters& WalkingEngine::parameters() const noexcept { return impl_->parameters; }
JointAngles WalkingEngine::standingPose() const noexcept {
  return impl_ ? impl_->standing : JointAngles{};
}

// --- Impl -----------------------------------------------------------------------------------

void WalkingEngine::Impl::reset(const Pose2& centre) noexcept {
  const EngineParameters& p = parameters;
  frame = 0;
  delay.reset();
  fallen = FallCause::kNone;
  swing_step_id = -1;
  last_amount.setZero();
  modified.fill(StepSum{});
  modified_next = 0;
  orientation.reset();
  sensors.reset();
  controller.modifier().setEnabled(algorithm1());
  balance_active = false;
  if (balance) balance->reset();

  plan.reset(centre, 0);
  WalkRequest stand;
  stand.walk = false;
  plan.update(0, stand);

  // The CoM at rest above the centre, the ZMP there too; p_ref[1..N] into the buffers.
  const Eigen::Vector2d c = zmp.referenceAt(plan, 0);
  controller.reset({c.x(), 0.0, c.x()}, {c.y(), 0.0, c.y()}, 0);
  next_reference_frame = 1;
  pushReferenceUntil(p.preview.preview);

  // The standing pose: iterate the coordinate conversion from a neutral CoM guess.
  const Stance stance = plan.stanceAt(0);
  const std::array<Eigen::Isometry3d, kSideCount> soles{
      Eigen::Translation3d(stance.left_world.x, stance.left_world.y, 0.0) *
          Eigen::AngleAxisd(stance.left_world.yaw, Eigen::Vector3d::UnitZ()),
      Eigen::Translation3d(stance.right_world.x, stance.right_world.y, 0.0) *
          Eigen::AngleAxisd(stance.right_world.yaw, Eigen::Vector3d::UnitZ())};
  JointAngles angles{};
  com_in_torso = kinematics.comInTorso(angles);
  Eigen::Vector3d torso = Eigen::Vector3d::Zero();
  const double yaw = meanYaw(stance.left_world.yaw, stance.right_world.yaw);
  const Eigen::Vector3d com_world{c.x(), c.y(), p.preview.zc};
  for (int i = 0; i < 8; ++i) convert(soles, com_world, yaw, Side::kLeft, angles, torso);
  standing = angles;
  torso_height = torso.z();

  command = JointCommand{angles, kEngineOk};
  context = SensorContext{};
  context.foot_world = {footOnGround(stance.left_world), footOnGround(stance.right_world)};
  context.loaded = {true, true};
  context.target_com_world = com_world;
  context.expected_zmp_world = c;
  measured = MeasuredState{};

  signals = EngineSignals{};
  signals.foot = context.foot_world;
  signals.com_target = com_world;
  signals.zmp_reference = c;
  signals.zmp_observed = c;
  signals.zmp_command = c;
  signals.zmp_rate.setZero();
  signals.com_observed = c;
  signals.torso_position = torso;
  signals.torso_yaw = yaw;
  signals.com_in_torso = com_in_torso;
}

LegsIkResult WalkingEngine::Impl::convert(
    const std::array<Eigen::Isometry3d, kSideCount>& sole_world, const Eigen::Vector3d& com_world,
    double yaw, Side support, JointAngles& angles, Eigen::Vector3d& torso_world) noexcept {
  // Section V-D: the torso is placed so that the CoM of the commanded posture (ch_R, in the
  // torso frame) is at the target c:  torso = c - R ch_R, and f_R = R^T (f_W - torso), which is
  // f_R = ch_R - c + f_W for an upright torso (R = I).
  const Eigen::Matrix3d rotation =
      yawRotation(yaw) *
      Eigen::AngleAxisd(parameters.torso_pitch, Eigen::Vector3d::UnitY()).toRotationMatrix();
  LegsIkResult legs;
  for (int pass = 0; pass < parameters.com_iterations; ++pass) {
    torso_world = com_world - rotation * com_in_torso;
    Eigen::Isometry3d world_to_torso = Eigen::Isometry3d::Identity();
    world_to_torso.linear() = rotation.transpose();
    world_to_torso.translation() = -(rotation.transpose() * torso_world);
    const std::array<Eigen::Isometry3d, kSideCount> sole_in_torso{world_to_torso * sole_world[0],
                                                                  world_to_torso * sole_world[1]};
    legs = kinematics.solveLegs(support, sole_in_torso[0], sole_in_torso[1]);
    legs.writeTo(angles);
    armAngles(sole_in_torso, angles);
    com_in_torso = kinematics.comInTorso(angles);
  }
  return legs;
}

void WalkingEngine::Impl::armAngles(const std::array<Eigen::Isometry3d, kSideCount>& sole_in_torso,
                                    JointAngles& angles) const noexcept {
  const ArmParameters& a = parameters.arms;
  const double mid_x =
      0.5 * (sole_in_torso[0].translation().x() + sole_in_torso[1].translation().x());
  const RobotDescription& d = kinematics.description();
  for (Side side : {Side::kLeft, Side::kRight}) {
    // The arm counters the opposite leg: forward when that foot is forward.
    const double x_other = sole_in_torso[index(other(side))].translation().x() - mid_x;
    const double s = side == Side::kLeft ? 1.0 : -1.0;  // roll and yaw are negated on the right
    const std::array<double, kArmJointCount> rest{a.shoulder_pitch - a.swing_gain * x_other,
                                                  s * a.shoulder_roll, s * a.elbow_yaw,
                                                  s * a.elbow_roll, s * a.wrist_yaw};
    for (std::size_t j = 0; j < kArmJointCount; ++j) {
      const JointDescription joint =
          side == Side::kLeft ? d.arms.joints[j] : mirrored(d.arms.joints[j]);
      angles[index(rstep::joint(side, static_cast<ArmJoint>(j)))] =
          std::clamp(rest[j], joint.min, joint.max);
    }
  }
}

Side WalkingEngine::Impl::loadedSole(const SensorFrame& sensor_frame) const noexcept {
  // The sole that carries more of the weight (FSRs; the planned support foot when neither reads
  // a valid load).
  std::array<double, kSideCount> load{};
  for (std::size_t side = 0; side < kSideCount; ++side) {
    for (double f : sensor_frame.fsr_force[side]) {
      if (!std::isfinite(f) || f < 0.0) {
        load[side] = -1.0;
        break;
      }
      load[side] += f;
    }
  }
  Side side = context.loaded[index(Side::kLeft)] ? Side::kLeft : Side::kRight;
  if (load[0] > 0.0 || load[1] > 0.0) side = load[0] >= load[1] ? Side::kLeft : Side::kRight;
  return side;
}

Eigen::Vector2d WalkingEngine::Impl::supportSoleTilt(
    const SensorFrame& sensor_frame) const noexcept {
  // The loaded sole's z axis in the torso's heading frame: Ry(pitch) Rx(roll) R_torso_sole e_z
  // from the measured leg angles; then the (roll, pitch) that tilt e_z onto it, in the
  // convention of bodyRotation(). Invalid inputs are passed through for the sensor processor's
  // checks (body angles) or keep the IMU's angles (joint angles).
  const Eigen::Vector2d& imu = sensor_frame.body_angle;
  if (!imu.allFinite()) return imu;
  const Side side = loadedSole(sensor_frame);
  const LegAngles leg = legAngles(sensor_frame.joint_angles, side);
  for (double q : leg) {
    if (!std::isfinite(q)) return imu;
  }
  const Eigen::Vector3d z =
      bodyRotation(imu) * kinematics.soleInTorso(side, leg).linear() * Eigen::Vector3d::UnitZ();
  return tiltOf(z);  // in the heading frame
}

LegMeasurement WalkingEngine::Impl::legMeasurement(const SensorFrame& sensor_frame,
                                                   double heading) const noexcept {
  // The whole-body CoM of the measured angles relative to the loaded sole, in the torso frame,
  // turned into world axes by the IMU's tilt and the torso's heading: Rz(heading) R(phi).
  LegMeasurement legs;
  const Eigen::Vector2d& imu = sensor_frame.body_angle;
  const double limit = parameters.sensors.max_joint_angle;
  for (double q : sensor_frame.joint_angles) {
    if (!std::isfinite(q) || std::abs(q) > limit) return legs;
  }
  if (!imu.allFinite() || imu.cwiseAbs().maxCoeff() > parameters.sensors.max_body_angle) {
    return legs;
  }
  legs.sole = loadedSole(sensor_frame);
  const Eigen::Vector3d com_from_sole =
      kinematics.comInTorso(sensor_frame.joint_angles) -
      kinematics.soleInTorso(legs.sole, legAngles(sensor_frame.joint_angles, legs.sole))
          .translation();
  legs.com_from_sole_world =
      Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()) * (bodyRotation(imu) * com_from_sole);
  legs.valid = legs.com_from_sole_world.allFinite();
  return legs;
}

bool WalkingEngine::Impl::ikVeto(const Footstep& landing, const Footstep& support, int axis,
                                 double amount) const noexcept {
  // The landing pose (moved by `amount`) and its support foot, torso above their midpoint at
  // the standing torso height, heading between the feet.
  Pose2 moved = landing.support_world;
  (axis == 0 ? moved.x : moved.y) += amount;
  const Pose2& base = support.support_world;
  const double yaw = meanYaw(base.yaw, moved.yaw);
  const Eigen::Vector3d torso{0.5 * (base.x + moved.x), 0.5 * (base.y + moved.y), torso_height};
  const Eigen::Matrix3d r = yawRotation(yaw);
  const auto in_torso = [&](const Pose2& pose) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = r.transpose() * yawRotation(pose.yaw);
    t.translation() = r.transpose() * (Eigen::Vector3d{pose.x, pose.y, 0.0} - torso);
    return t;
  };
  const Side landing_side = landing.side;
  const Eigen::Isometry3d landing_in_torso = in_torso(moved);
  const Eigen::Isometry3d support_in_torso = in_torso(base);
  const LegsIkResult legs = kinematics.solveLegs(
      other(landing_side), landing_side == Side::kLeft ? landing_in_torso : support_in_torso,
      landing_side == Side::kLeft ? support_in_torso : landing_in_torso);
  return !legs.legs[0].reachable() || !legs.legs[1].reachable();
}

std::array<Eigen::Vector3d, 2> WalkingEngine::Impl::innovationCorrections(
    const std::array<AxisMeasurement, 2>* measurement, bool use_com, bool use_zmp,
    const Eigen::Matrix<double, 3, 2>& l, const Eigen::Matrix3d& l_velocity) const noexcept {
  // e = L (y - Cm xh[k]) (8) of this frame, from the channels asked for.
  std::array<Eigen::Vector3d, 2> e{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  if (measurement == nullptr) return e;
  for (int axis = 0; axis < 2; ++axis) {
    const Eigen::Vector3d& xh = controller.axis(axis).observedState();
    const AxisMeasurement& y = (*measurement)[static_cast<std::size_t>(axis)];
    if (y.has_velocity) {
      const Eigen::Vector3d innovation{use_com ? y.com - xh(0) : 0.0, y.com_velocity - xh(1),
                                       use_zmp ? y.zmp - xh(2) : 0.0};
      e[static_cast<std::size_t>(axis)] = l_velocity * innovation;
      continue;
    }
    const Eigen::Vector2d innovation{use_com ? y.com - xh(0) : 0.0, use_zmp ? y.zmp - xh(2) : 0.0};
    e[static_cast<std::size_t>(axis)] = l * innovation;
  }
  return e;
}

void WalkingEngine::Impl::setVetoes(int count, const std::array<Eigen::Vector3d, 2>& e) noexcept {
  // Algorithm 1 will offer step k the amount m = Ge(t0) e (26), with this frame's e, which is
  // known before the controller runs: the vetoes ask the plan (and the inverse kinematics)
  // about exactly that signed amount, so a step that can move only one way (e.g. outward, at
  // the minimum lateral distance) is vetoed only when m points the other way.
  const PreviewGains& gains = controller.gains();
  const int kmax = std::min(count, parameters.modifier.kmax);
  const int preview = gains.parameters.preview;
  for (int k = 0; k < kmax; ++k) {
    PlannedStep& s = planned[static_cast<std::size_t>(k)];
    const int i = plan.indexOf(s.id);
    if (i <= 0) continue;
    const std::int64_t t0 = s.begin_frame - frame;
    if (t0 < 2 || t0 > preview + 1) continue;
    const Footstep& landing = plan.step(i);
    const Footstep& support = plan.step(i - 1);
    for (int axis = 0; axis < 2; ++axis) {
      const double amount = gains.ge_table.row(static_cast<Eigen::Index>(t0 - 2))
                                .dot(e[static_cast<std::size_t>(axis)]);
      if (amount == 0 || !std::isfinite(amount)) continue;  // keep the plan's own veto
      bool veto = plan.vetoFor(s.id, axis, amount) != kVetoNone;
      if (!veto && parameters.ik_veto) veto = ikVeto(landing, support, axis, amount);
      s.veto[static_cast<std::size_t>(axis)] = veto;
    }
  }
}

void WalkingEngine::Impl::countModified(std::int64_t id, int axis, double amount) noexcept {
  StepSum* entry = nullptr;
  for (StepSum& known : modified) {
    if (known.id == id) entry = &known;
  }
  if (entry == nullptr) {
    entry = &modified[static_cast<std::size_t>(modified_next)];
    modified_next = (modified_next + 1) % kModifiedIdRing;
    *entry = StepSum{id, Eigen::Vector2d::Zero(), false};
  }
  entry->sum(axis) += amount;
  if (!entry->counted && entry->sum.cwiseAbs().maxCoeff() >= parameters.modified_step_threshold) {
    entry->counted = true;
    ++signals.modified_steps;
  }
}

void WalkingEngine::Impl::adjustToCapturePoint(
    int count, const std::array<Eigen::Vector3d, 2>& e_all) noexcept {
  // The observer's correction of this frame, e = L (y - Cm xh) (8), is the estimated
  // disturbance of the state; its part of the divergent component, e_c + e_c' / omega, grows
  // by exp(omega t) until the next touch-down t0 frames later, and so does the capture point:
  // the landing (and every later step) moves by (e_c + e_c' / omega) exp(omega t0 dt). The
  // frames' moves add up to the capture point's displacement by the disturbance since the step
  // began. Unlike Theorem 1's Ge(t0) e it ignores what the controller itself will do about the
  // error (the literature's rule for a robot that keeps its ZMP in place).
  if (count <= 0) return;
  const PlannedStep& next = planned[0];
  const std::int64_t t0 = next.begin_frame - controller_frame.axes[0].frame;
  // Only the landing that ends the current step, and not in its last frame (as Algorithm 1).
  if (t0 < 2 || t0 > parameters.walking.stepFrames()) return;
  const int i = plan.indexOf(next.id);
  if (i <= 0) return;
  const PreviewParameters& pp = parameters.preview;
  const double omega = std::sqrt(pp.g / pp.zc);
  const double grow = std::exp(omega * static_cast<double>(t0) * pp.dt);
  Decision decision;
  for (int axis = 0; axis < 2; ++axis) {
    const Eigen::Vector3d& e = e_all[static_cast<std::size_t>(axis)];
    const double amount = (e(0) + e(1) / omega) * grow;
    if (!std::isfinite(amount) || std::abs(amount) <= parameters.modifier.dead_band) continue;
    if (parameters.ik_veto && ikVeto(plan.step(i), plan.step(i - 1), axis, amount)) continue;
    decision.items[static_cast<std::size_t>(decision.count++)] =
        Modification{next.id, 0, axis, static_cast<int>(t0), next.begin_frame, amount, amount};
  }
  applyOwnDecision(decision);
}

void WalkingEngine::Impl::stepsAbsorb(int count,
                                      const std::array<Eigen::Vector3d, 2>& e_com) noexcept {
  // Algorithm 1 on a correction the observer has not applied. What a step absorbed enters the
  // observer: Theorem 1's premise, the state corrected by the share of e whose effect the
  // shifted reference cancels.
  setVetoes(count, e_com);
  const Decision decision = controller.modifier().decide(
      controller_frame.axes[0].frame, e_com,
      std::span<const PlannedStep>(planned.data(), static_cast<std::size_t>(count)));
  const int first = signals.modification_count;
  applyOwnDecision(decision);
  for (int i = first; i < signals.modification_count; ++i) {
    const AppliedModification& a = signals.modifications[static_cast<std::size_t>(i)];
    if (a.decided.wanted == 0 || a.applied == 0) continue;
    AxisController& axis = controller.axis(a.decided.axis);
    // Of the amount Ge(t0) e the error asked for (more than the step got if filled to its bound).
    const double share = a.applied / a.decided.wanted;
    const Eigen::Vector3d part = share * e_com[static_cast<std::size_t>(a.decided.axis)];
    axis.setObservedState(axis.observedState() + part);
    absorbed[static_cast<std::size_t>(a.decided.axis)] += part;  // a correction of this frame
  }
}

void WalkingEngine::Impl::applyOwnDecision(const Decision& decision) noexcept {
  // The reference from each landing on, as the controller does for Algorithm 1's decisions
  // (Theorem 1's premise: the buffer equals the plan); then as those.
  for (int i = 0; i < decision.count; ++i) {
    const Modification& m = decision.items[static_cast<std::size_t>(i)];
    controller.axis(m.axis).reference().add(m.from_frame, m.amount);
  }
  applyDecision(decision);
}

void WalkingEngine::Impl::applyDecision(const Decision& decision) noexcept {
  const int room = static_cast<int>(signals.modifications.size()) - signals.modification_count;
  for (int i = 0; i < std::min(decision.count, room); ++i) {
    const Modification& m = decision.items[static_cast<std::size_t>(i)];
    const ModificationResult result = plan.applyModification(m.step_id, m.axis, m.amount);
    const double applied = result.applied ? result.amount : 0.0;
    if (!result.applied) {
      signals.flags |= kEngineModificationRefused;
    } else if (applied != m.amount) {
      signals.flags |= kEngineModificationClamped;
    }
    if (applied != m.amount) {
      // Keep the buffer equal to the plan: undo the part the plan did not carry out.
      controller.axis(m.axis).reference().add(m.from_frame, applied - m.amount);
    }
    if (applied != 0) countModified(m.step_id, m.axis, applied);
    last_amount(m.axis) = applied != 0 ? applied : m.amount;
    AppliedModification& out =
        signals.modifications[static_cast<std::size_t>(signals.modification_count++)];
    out.decided = m;
    out.applied = applied;
    out.veto = result.veto;
  }
}

void WalkingEngine::Impl::step(const WalkRequest& request,
                               const SensorFrame& sensor_frame) noexcept {
  if (fallen != FallCause::kNone) {
    stage_ns = {};
    holdFallen();
    return;
  }
  FrameScratch s;
  s.k = frame;
  s.next = frame + 1;
  signals.flags = kEngineOk;
  signals.zmp_held = {};
  StageClock clock(stage_timing, stage_ns);
  planFrame(request, s);
  clock.lap(EngineStage::kPlanFrame);
  measure(sensor_frame, s);
  clock.lap(EngineStage::kMeasure);
  control(s);
  clock.lap(EngineStage::kControl);
  placeFeet(s);
  clock.lap(EngineStage::kPlaceFeet);
  holdZmp(s);
  clock.lap(EngineStage::kHoldZmp);
  orient(s);
  clock.lap(EngineStage::kOrient);
  guardFall(s);
  clock.lap(EngineStage::kGuardFall);
  solveJoints(s);
  clock.lap(EngineStage::kSolveJoints);
  publish(s);
  clock.lap(EngineStage::kPublish);
  frame = s.next;
}

void WalkingEngine::Impl::holdFallen() noexcept {
  // The fall guard tripped: the last command stands, nothing else runs (bounded, no state
  // that could diverge). The other signals are those of the frame it tripped.
  signals.frame = frame;
  signals.time = static_cast<double>(frame) * parameters.preview.dt;
  signals.flags = kEngineFallen;
  signals.modification_count = 0;
  command.flags = kEngineFallen;
  ++frame;
}

void WalkingEngine::Impl::planFrame(const WalkRequest& request, FrameScratch& s) noexcept {
  // Footsteps until k + N + margin, then the newest reference samples p_ref[..k+N].
  plan.update(s.k, request);
  pushReferenceUntil(s.k + parameters.preview.preview);
}

void WalkingEngine::Impl::pushReferenceUntil(std::int64_t last) noexcept {
  // The plan's reference samples from next_reference_frame to `last` into the buffer.
  while (next_reference_frame <= last) {
    const Eigen::Vector2d r = zmp.referenceAt(plan, next_reference_frame);
    if (!controller.pushReference(r.x(), r.y())) break;
    ++next_reference_frame;
  }
}

void WalkingEngine::Impl::measure(const SensorFrame& sensor_frame, FrameScratch& s) noexcept {
  const EngineParameters& p = parameters;
  // Compared with what was commanded for this frame. The IMU's angles (and the sole's tilt)
  // and rates are about the torso's axes; the processor and the orientation controller rotate
  // about the world's: turn them by the torso's heading.
  {
    SensorFrame tilted = sensor_frame;
    if (p.sensors.tilt_source == TiltSource::kSupportSole) {
      tilted.body_angle = supportSoleTilt(sensor_frame);
    }
    const double heading =
        meanYaw(context.foot_world[0].yaw_world, context.foot_world[1].yaw_world);
    tilted.body_angle = tiltInWorld(tilted.body_angle, heading);
    tilted.gyro_torso.head<2>() =
        Eigen::Rotation2Dd(heading) * sensor_frame.gyro_torso.head<2>().eval();
    if (p.sensors.com_source == ComSource::kKinematics) {
      const LegMeasurement legs = legMeasurement(sensor_frame, heading);
      sensors.process(tilted, context, measured, &legs);
    } else {
      sensors.process(tilted, context, measured);
    }
  }
  // A CoP without a foot that should carry weight is biased towards the other foot: the
  // observer is better off without it (open loop on the ZMP channel this frame).
  if (measured.has(kZmpPartial)) measured.zmp_valid = false;
  s.use_measurement = p.observer_feedback && (measured.com_valid || measured.zmp_valid);
  for (int axis = 0; axis < 2; ++axis) {
    const Eigen::Vector3d& xh = controller.axis(axis).observedState();
    AxisMeasurement& y = s.measurement[static_cast<std::size_t>(axis)];
    y = measured.axisMeasurement(axis, xh(0), xh(2));
    // The gyro's CoM velocity: an observer output (velocity), or what moves steps (authors).
    if (p.feedback == FeedbackStructure::kVelocity ||
        (p.feedback == FeedbackStructure::kAuthors && p.authors_velocity)) {
      y.has_velocity = true;
      y.com_velocity = measured.com_velocity_valid ? measured.com_velocity_world(axis) : xh(1);
    }
    // The sensors describe frame k - d: compare with the corrected estimate of that frame.
    const Eigen::Vector3d since = delay.since(axis);
    if (measured.com_valid) y.com -= since(0);
    if (measured.zmp_valid) y.zmp -= since(2);
    if (measured.com_velocity_valid) y.com_velocity -= since(1);
  }
}

void WalkingEngine::Impl::restartPreview(std::int64_t k) noexcept {
  // The state the external controller left, v = 0, p_ref[k+1..k+N] regenerated from the plan.
  controller.reset(controller.axis(0).observedState(), controller.axis(1).observedState(), k);
  next_reference_frame = k + 1;
  pushReferenceUntil(k + parameters.preview.preview);
}

bool WalkingEngine::Impl::externalControl(FrameScratch& s) noexcept {
  // The observer's correction e of this frame as in eq. (8); the balance controller plans from
  // the corrected estimate, its next state is the command and the observer's prediction; its
  // landings move the plan's steps (clamped to the plan's limits).
  const std::array<AxisMeasurement, 2>* y = s.use_measurement ? &s.measurement : nullptr;
  const std::array<Eigen::Vector3d, 2> e = innovationCorrections(y, true, true);
  BalanceInput in;
  in.frame = s.k;
  in.commanded_speed = plan.commandedSpeed();
  in.plan = &plan;
  for (int axis = 0; axis < 2; ++axis) {
    in.state[static_cast<std::size_t>(axis)] =
        controller.axis(axis).observedState() + e[static_cast<std::size_t>(axis)];
  }
  balance_out.active = false;
  balance_out.target_count = 0;
  balance_out.solved = true;
  balance->step(in, balance_out);
  if (!balance_out.active) {
    if (balance_active) restartPreview(s.k);
    balance_active = false;
    return false;
  }
  balance_active = true;
  signals.flags |= kEngineExternalBalance;
  if (!balance_out.solved) signals.flags |= kEngineBalanceFailed;
  const double dt = parameters.preview.dt;
  controller_frame.status = kFrameOk;
  controller_frame.decision = Decision{};
  for (int axis = 0; axis < 2; ++axis) {
    const auto a = static_cast<std::size_t>(axis);
    AxisFrame& f = controller_frame.axes[a];
    f.frame = s.k;
    f.observed = controller.axis(axis).observedState();
    f.error = e[a];
    f.next = balance_out.next[a];
    f.u = (f.next(2) - in.state[a](2)) / dt;
    f.reference_zmp = f.next(2);
    f.integrated_error = 0;
    controller.axis(axis).setObservedState(f.next);
  }
  signals.modification_count = 0;
  last_amount.setZero();
  const int count = std::min(balance_out.target_count, BalanceOutput::kMaxTargets);
  for (int t = 0; t < count; ++t) {
    const StepTarget& target = balance_out.targets[static_cast<std::size_t>(t)];
    const int i = plan.indexOf(target.step_id);
    if (i <= 0 || !target.position.allFinite()) continue;
    for (int axis = 0; axis < 2; ++axis) {
      const Pose2& now = plan.step(i).support_world;  // after the moves of earlier targets
      const double amount = target.position(axis) - (axis == 0 ? now.x : now.y);
      if (std::abs(amount) <= 1e-9) continue;
      const ModificationResult r = plan.applyModification(target.step_id, axis, amount);
      if (!r.applied) {
        signals.flags |= kEngineModificationRefused;
        continue;
      }
      if (r.amount != amount) signals.flags |= kEngineModificationClamped;
      if (r.amount != 0) countModified(target.step_id, axis, r.amount);
    }
  }
  return true;
}

void WalkingEngine::Impl::control(FrameScratch& s) noexcept {
  // Algorithm 1's inputs with vetoes, then eq. (5) and (8) on both axes, then the
  // modifications: Algorithm 1's inside the controller, or the engine's own rule.
  if (balance && externalControl(s)) return;
  const EngineParameters& p = parameters;
  const int count = plan.plannedSteps(planned, last_amount);
  const std::array<AxisMeasurement, 2>* y = s.use_measurement ? &s.measurement : nullptr;
  const bool authors = p.feedback == FeedbackStructure::kAuthors;
  // The step adjustment's error: the paper's e (both channels), the authors' CoM channel.
  const std::array<Eigen::Vector3d, 2> e_step = innovationCorrections(y, true, !authors);
  // engine.step_observer_ql: what the faster correction adds, offered to the steps alone.
  const bool fast_steps = step_observer && algorithm1() && !authors && y != nullptr;
  // Sagittal only: laterally the walk's own sway at every support exchange would move steps.
  std::array<Eigen::Vector3d, 2> e_fast{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  if (fast_steps) e_fast[0] = innovationCorrections(y, true, true, l_step, l_step_velocity)[0];
  absorbed = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  if (authors && y != nullptr) {
    // The observer sees only the scaled ZMP error (its CoM input is its own estimate, and
    // its gain the paper's L: the velocity, with authors_velocity, only moves steps).
    for (int axis = 0; axis < 2; ++axis) {
      const Eigen::Vector3d& xh = controller.axis(axis).observedState();
      AxisMeasurement& ya = s.measurement[static_cast<std::size_t>(axis)];
      ya.com = xh(0);
      ya.has_velocity = false;
      ya.zmp = xh(2) + p.authors_zmp_ratio * (ya.zmp - xh(2));
    }
  }
  if (algorithm1() && !authors) setVetoes(count, e_step);
  // With the authors' structure the controller runs without steps (no decision of its own).
  controller.step(
      y,
      std::span<const PlannedStep>(planned.data(), static_cast<std::size_t>(authors ? 0 : count)),
      controller_frame);
  signals.modification_count = 0;
  last_amount.setZero();
  applyDecision(controller_frame.decision);
  if (fast_steps) stepsAbsorb(count, e_fast);
  if (p.modifier.enabled && y != nullptr) {
    if (p.step_adjustment == StepAdjustment::kCapturePoint) {
      adjustToCapturePoint(count, e_step);
    } else if (authors) {
      stepsAbsorb(count, e_step);  // the controller ran without steps
    }
  }
}

void WalkingEngine::Impl::placeFeet(FrameScratch& s) noexcept {
  // The stance of frame k + 1 (the command's frame); the swing foot on a B-spline from
  // lift-off to the landing point, replanned (continuous) when the landing point moved.
  const double dt = parameters.preview.dt;
  s.stance = plan.stanceAt(s.next);
  const Stance& stance = s.stance;
  s.foot = {footOnGround(stance.left_world), footOnGround(stance.right_world)};
  s.in_air = stance.phase == Phase::kSingleSupport && stance.step != nullptr;
  if (!s.in_air) {
    swing_step_id = -1;
    return;
  }
  const Footstep& e = *stance.step;
  const Side swing_side = other(e.side);
  s.swing_target = footOnGround(stance.swing_target_world);
  const double duration = static_cast<double>(e.end_frame - e.ss_begin_frame) * dt;
  if (swing_step_id != e.id) {
    swing.start(footOnGround(e.other_world), s.swing_target, parameters.walking.step_height,
                duration);
    swing_step_id = e.id;
  } else if ((swing.landing().position_world - s.swing_target.position_world).norm() > 1e-9 ||
             std::abs(swing.landing().yaw_world - s.swing_target.yaw_world) > 1e-9) {
    const double t_now = static_cast<double>(s.k - e.ss_begin_frame) * dt;
    if (swing.replan(std::max(0.0, t_now), s.swing_target)) {
      signals.flags |= kEngineSwingReplanned;
    }
  }
  const SwingSample sample = swing.evaluate(static_cast<double>(s.next - e.ss_begin_frame) * dt);
  s.foot[index(swing_side)].position_world = sample.position_world;
  s.foot[index(swing_side)].yaw_world = sample.yaw_world;
}

void WalkingEngine::Impl::holdZmp(FrameScratch& s) noexcept {
  // The ZMP cannot leave the support polygon: where the controller asks for more, the real ZMP
  // stops at the edge (the feet would tip). The observer's ZMP is held there too, so that its
  // model does not wind up on a ZMP that no measurement can confirm (an rstep addition to the
  // paper; saturate_observed_zmp). The same polygon serves the fall guard.
  const EngineParameters& p = parameters;
  s.hull_count = supportPolygon(s.foot, s.stance.phase, s.stance.support, p.walking.foot, s.hull);
  if (p.saturate_observed_zmp) {
    const Eigen::Vector2d zmp_next{controller_frame.axes[0].next(2),
                                   controller_frame.axes[1].next(2)};
    const Eigen::Vector2d held = projectIntoPolygon(s.polygon(), zmp_next);
    if (held != zmp_next) {
      const unsigned axes_held =
          controller.holdZmp(held, p.anti_windup, controller_frame, p.zmp_hold == ZmpHold::kState);
      signals.zmp_held = {(axes_held & 1u) != 0, (axes_held & 2u) != 0};
      signals.flags |= kEngineZmpSaturated;
    }
  }
  for (int axis = 0; axis < 2; ++axis) {
    signals.integrated_error(axis) = controller.axis(axis).integratedError();
  }
  // This frame's correction of the estimate, for the delay compensation: the observer's e only.
  // The ZMP hold is not a correction but the input the feet could realise (the real ZMP stops
  // at the edge too, so the delayed measurement already shows it). Counted as a correction it
  // was carried back to frame k-d against the unsaturated input: with the ZMP asked 0.27 m
  // behind the heel in a frame, the "corrected" estimate of the frame before had its ZMP
  // 0.27 m in front of the measured one, a bogus innovation every held frame. On the LIPM robot
  // with 1 or 3 frames of sensor delay every one of 44 pushes of 1 to 3.5 N s then fell
  // (docs/engine.md, "Sensor delay").
  delay.record(
      {controller_frame.axes[0].error + absorbed[0], controller_frame.axes[1].error + absorbed[1]});
}

void WalkingEngine::Impl::orient(FrameScratch& s) noexcept {
  // Section V-C: the swing foot rotated about the support foot by the measured tilt; after
  // touchdown the landed foot erects with gamma1; the CoM lowered by gamma2. Then the sole
  // poses in the world: feet on the ground carry phi_df (the body erects gradually), the swing
  // foot the tilt compensation.
  const EngineParameters& p = parameters;
  const Side support = s.stance.support;
  OrientationInput oi;
  oi.foot_in_air = s.in_air;
  oi.body_angle = p.orientation_control ? measured.body_angle : Eigen::Vector2d::Zero();
  oi.support_world = s.foot[index(support)].position_world;
  oi.swing_target_world = s.foot[index(other(support))].position_world;
  oi.swing_yaw_world = s.foot[index(other(support))].yaw_world;
  oi.com_height = p.preview.zc;
  s.orientation = orientation.update(oi);
  const OrientationOutput& oo = s.orientation;
  Eigen::Matrix3d ground_tilt = Eigen::Matrix3d::Identity();
  if (p.orientation_control) ground_tilt = bodyRotation(oo.landed_foot_angle).transpose();
  for (Side side : {Side::kLeft, Side::kRight}) {
    Eigen::Isometry3d& t = s.sole_world[index(side)];
    t = Eigen::Isometry3d::Identity();
    const FootPose& f = s.foot[index(side)];
    if (s.in_air && side != support && p.orientation_control) {
      t.linear() = oo.swing.rotation_world;
      t.translation() = oo.swing.position_world;
    } else {
      t.linear() = ground_tilt * yawRotation(f.yaw_world);
      t.translation() = f.position_world;
    }
  }
  const double zc = p.orientation_control ? oo.com_height : p.preview.zc;
  s.com_target = {controller_frame.axes[0].targetCom(), controller_frame.axes[1].targetCom(), zc};
}

void WalkingEngine::Impl::guardFall(const FrameScratch& s) noexcept {
  // A tilt beyond any walking posture, or an estimate that has left the feet.
  const FallParameters& f = parameters.fall;
  if (!f.enabled) return;
  const Eigen::Vector2d com_observed{controller_frame.axes[0].observed(0),
                                     controller_frame.axes[1].observed(0)};
  const double outside = distanceOutside(s.polygon(), com_observed);
  if (measured.body_angle.allFinite() && measured.body_angle.norm() > f.max_tilt) {
    fallen = FallCause::kTilt;
  } else if (!com_observed.allFinite() || !(outside <= f.max_com_distance)) {
    fallen = FallCause::kComOutside;
  }
  if (fallen != FallCause::kNone) {
    signals.fall = fallen;
    signals.fall_time = static_cast<double>(s.k) * parameters.preview.dt;
    signals.flags |= kEngineFallen;
  }
}

void WalkingEngine::Impl::solveJoints(FrameScratch& s) noexcept {
  // Section V-D's coordinate conversion and the inverse kinematics of both legs (in double
  // support the foot that carries the weight, nearer the ZMP, is solved exactly), arms, head.
  // Anything non-finite keeps the last command.
  const ControllerFrame& cf = controller_frame;
  s.yaw = meanYaw(s.foot[0].yaw_world, s.foot[1].yaw_world);
  Side ik_support = s.stance.support;
  if (s.stance.phase != Phase::kSingleSupport) {
    const Eigen::Vector2d z{cf.axes[0].next(2), cf.axes[1].next(2)};
    const double dl = (s.foot[0].position_world.head<2>() - z).squaredNorm();
    const double dr = (s.foot[1].position_world.head<2>() - z).squaredNorm();
    ik_support = dl <= dr ? Side::kLeft : Side::kRight;
  }
  JointAngles angles = command.angles;
  const Eigen::Vector3d com_before = com_in_torso;
  const bool inputs_finite = finite(s.com_target) && s.sole_world[0].matrix().allFinite() &&
                             s.sole_world[1].matrix().allFinite();
  LegsIkResult legs;
  const bool run_ik = inputs_finite && fallen == FallCause::kNone;
  if (run_ik) legs = convert(s.sole_world, s.com_target, s.yaw, ik_support, angles, s.torso);
  s.ok = run_ik && finite(s.torso) && finite(com_in_torso);
  for (double a : angles) s.ok = s.ok && std::isfinite(a);
  if (s.ok) {
    angles[index(Joint::kHeadYaw)] = 0;
    angles[index(Joint::kHeadPitch)] = 0;
    command.angles = angles;
    command.flags = kEngineOk;
    for (Side side : {Side::kLeft, Side::kRight}) {
      const LegIkResult& leg = legs[side];
      signals.clamped_joints[index(side)] = leg.clamped;
      if (leg.clamped != 0) signals.flags |= kEngineIkClamped;
      if (leg.out_of_reach) signals.flags |= kEngineOutOfReach;
    }
  } else {
    com_in_torso = com_before;  // keep the last command and its CoM
    if (fallen == FallCause::kNone) signals.flags |= kEngineNonFinite;
  }
  command.flags = signals.flags;
}

void WalkingEngine::Impl::publish(const FrameScratch& s) noexcept {
  // What the sensors of the next frame are compared with, and the signals of this frame.
  const ControllerFrame& cf = controller_frame;
  const Stance& stance = s.stance;
  const Side support = stance.support;
  context.foot_world = s.foot;
  context.loaded = {stance.phase != Phase::kSingleSupport || support == Side::kLeft,
                    stance.phase != Phase::kSingleSupport || support == Side::kRight};
  context.target_com_world = s.com_target;
  context.expected_zmp_world = {cf.axes[0].next(2), cf.axes[1].next(2)};
  context.target_com_velocity_world = {cf.axes[0].next(1), cf.axes[1].next(1)};

  signals.frame = s.k;
  signals.time = static_cast<double>(s.k) * parameters.preview.dt;
  signals.state = plan.state();
  signals.phase = stance.phase;
  signals.support = support;
  signals.commanded_speed = plan.commandedSpeed();
  for (int axis = 0; axis < 2; ++axis) {
    const AxisFrame& a = cf.axes[static_cast<std::size_t>(axis)];
    signals.zmp_reference(axis) = a.reference_zmp;
    signals.zmp_observed(axis) = a.observed(2);
    signals.zmp_command(axis) = a.next(2);
    signals.zmp_rate(axis) = a.u;
    signals.com_observed(axis) = a.observed(0);
    signals.com_velocity_observed(axis) = a.observed(1);
    signals.observer_error[static_cast<std::size_t>(axis)] = a.error;
  }
  signals.zmp_measured = measured.zmp_world;
  signals.com_measured = measured.com_world;
  signals.com_velocity_measured = measured.com_velocity_world;
  signals.com_target = s.com_target;
  signals.com_target_velocity = context.target_com_velocity_world;
  signals.measurement_used = s.use_measurement;
  signals.foot = s.foot;
  signals.swing_target = s.swing_target;
  signals.body_angle = measured.body_angle;
  signals.landed_foot_angle = s.orientation.landed_foot_angle;
  if (s.ok) {
    signals.torso_position = s.torso;
    signals.torso_yaw = s.yaw;
  }
  signals.com_in_torso = com_in_torso;
  signals.controller_status = cf.status;
  signals.sensor_flags = measured.flags;
}

}  // namespace rstep
