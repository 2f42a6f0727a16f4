#include "rstep/mujoco/simulation.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace rstep::mujoco {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kGravity = 9.80665;  // the model's <option gravity>
/// The pendulum's lowest point lies this far inside the chest, so that it hits just before
/// the bottom of its swing (at sin(theta) = kPendulumOverlap / length).
constexpr double kPendulumOverlap = 0.01;  // [m]
constexpr int kMaxPushes = 64;
/// The pendulum is caught this long after its last contact with the robot [s].
constexpr double kPendulumCatchDelay = 0.05;
/// ... and at the latest this long after its first contact [s].
constexpr double kPendulumMaxContact = 0.2;

std::optional<Error> checkPush(const Push& p, const std::string& name) {
  if (auto e = checkDeclared(p, "mujoco." + name)) return e;
  const double f = p.force_world.norm();
  if (!std::isfinite(f) || f > 1000) {
    return Error{"mujoco." + name + ".force", formatValue(f), "|F| must be finite, <= 1000 (N)"};
  }
  return std::nullopt;
}

/// Largest bob speed at the hit for a release from the top (theta0 = pi) [m/s].
double maxPendulumSpeed(const PendulumOptions& p) {
  const double cos_hit = std::sqrt(1 - std::pow(kPendulumOverlap / p.length, 2));
  return std::sqrt(2 * kGravity * p.length * (1 + cos_hit));
}

Matrix3d mat(const mjtNum* m) {
  Matrix3d r;
  r << m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8];
  return r;
}

Eigen::Isometry3d pose(const mjtNum* pos, const mjtNum* xmat) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = mat(xmat);
  t.translation() = Vector3d(pos[0], pos[1], pos[2]);
  return t;
}

/// World force of a contact acting on geom2 (MuJoCo's contact frame: normal from geom1 to
/// geom2, rows of `frame`).
Vector3d contactForceOnGeom2(const mjModel* m, const mjData* d, int i) {
  mjtNum f[6];
  mj_contactForce(m, d, i, f);
  const mjtNum* fr = d->contact[i].frame;
  return f[0] * Vector3d(fr[0], fr[1], fr[2]) + f[1] * Vector3d(fr[3], fr[4], fr[5]) +
         f[2] * Vector3d(fr[6], fr[7], fr[8]);
}

/// Bilinear weights of the point c over the quadrilateral a, b, cc, dd (cyclic order), with
/// the parameters clamped to [0, 1]: weights >= 0 summing to 1 whose combination is c when c
/// lies inside.
std::array<double, 4> bilinearWeights(const std::array<Vector2d, 4>& q, const Vector2d& c) {
  double u = 0.5;
  double v = 0.5;
  for (int it = 0; it < 10; ++it) {
    const Vector2d p =
        (1 - u) * (1 - v) * q[0] + u * (1 - v) * q[1] + u * v * q[2] + (1 - u) * v * q[3];
    Eigen::Matrix2d j;
    j.col(0) = (1 - v) * (q[1] - q[0]) + v * (q[2] - q[3]);
    j.col(1) = (1 - u) * (q[3] - q[0]) + u * (q[2] - q[1]);
    const Vector2d step = j.partialPivLu().solve(c - p);
    u = std::clamp(u + step.x(), 0.0, 1.0);
    v = std::clamp(v + step.y(), 0.0, 1.0);
  }
  return {(1 - u) * (1 - v), u * (1 - v), u * v, (1 - u) * v};
}

}  // namespace

std::string describe(const Push& push) {
  constexpr double kDeg = 180.0 / std::numbers::pi;
  const double az = push.azimuth() * kDeg;
  const char* from = "";
  if (std::abs(std::abs(az) - 180) < 22.5) from = " (from the front)";
  if (std::abs(az) < 22.5) from = " (from behind)";
  if (std::abs(az - 90) < 22.5) from = " (from the right)";
  if (std::abs(az + 90) < 22.5) from = " (from the left)";
  char buffer[200];
  std::snprintf(buffer, sizeof buffer,
                "%.4g N for %.4g s at t = %.4g s towards azimuth %.1f deg%s: impulse %.4g N s",
                push.force_world.norm(), push.duration, push.start, az, from,
                push.impulseWorld().norm());
  return buffer;
}

std::optional<Error> validate(const SimulationOptions& o) {
  if (auto e = validate(o.model)) return e;
  if (auto e = checkDeclared(o, "mujoco")) return e;
  if (o.pushes.size() > kMaxPushes) {
    return Error{"mujoco.pushes", std::to_string(o.pushes.size()) + " pushes", "at most 64"};
  }
  for (std::size_t i = 0; i < o.pushes.size(); ++i) {
    if (auto e = checkPush(o.pushes[i], "pushes[" + std::to_string(i) + "]")) return e;
  }
  if (!o.pendulum_release) return std::nullopt;
  const PendulumRelease& r = *o.pendulum_release;
  if (!o.model.pendulum) {
    return Error{"mujoco.pendulum_release", "set", "needs model.pendulum (the pendulum body)"};
  }
  if (auto e = checkDeclared(r, "mujoco.pendulum_release")) return e;
  const double max_momentum = o.model.pendulum->mass * maxPendulumSpeed(*o.model.pendulum);
  return checkNumber(
      "mujoco.pendulum_release.momentum", r.momentum,
      Range::leftOpen(0, max_momentum, "the largest a release from the top gives this pendulum"),
      "N s");
}

std::string_view name(FallReason reason) {
  switch (reason) {
    case FallReason::kTilt:
      return "tilt";
    case FallReason::kBodyContact:
      return "body_contact";
    case FallReason::kNone:
      break;
  }
  return "";
}

std::string_view name(RobotProfile profile) {
  switch (profile) {
    case RobotProfile::kStiff:
      return "stiff";
    case RobotProfile::kRealNao:
      return "real_nao";
    case RobotProfile::kSimRobot2016:
      return "simrobot2016";
  }
  return "stiff";
}

Expected<RobotProfile> parseRobotProfile(std::string_view text) {
  for (const RobotProfile p : kRobotProfiles) {
    if (name(p) == text) return p;
  }
  return Error{"mujoco.profile", std::string(text), "must be one of stiff, real_nao, simrobot2016"};
}

SimulationOptions profileOptions(RobotProfile profile) {
  SimulationOptions o;
  switch (profile) {
    case RobotProfile::kStiff:
      o.delay_frames = 3;  // what the engine compensates by default (sensors.delay_frames)
      break;
    case RobotProfile::kRealNao:
      // The identified joints (second order, T 19 to 31 ms, damping ratio 0.64 to 0.97): the
      // middle of both ranges; torque limit 80 % of the stall torque (the authors walk at 70
      // to 90 % stiffness); about 3 frames between a request and its execution, 2 of them a
      // pure delay (the servo's own lag is the third); sensor noise of B-Human's simulator's
      // table; 3 frames of sensor delay. The armature stands for the motor's dynamics beyond
      // the rotor: with the rotor's 0.003 kg m^2 the fitted kp (8 N m/rad at the knee) cannot
      // hold the robot up; 0.02 gives kp 36 to 64 N m/rad, B-Human's MuJoCo Nao's 40.
      o.model.servo = ServoModel::kSecondOrder;
      o.model.servo_time_constant = 0.025;
      o.model.servo_damping_ratio = 0.8;
      o.model.stiffness = 0.8;
      o.model.armature = 0.02;
      o.command_delay_frames = 2;
      o.delay_frames = 3;
      o.joint_noise = 0.001;
      o.body_angle_noise = 0.001;
      o.gyro_noise = 0.0035;
      o.accelerometer_noise = 0.03;
      o.fsr_noise = 0.005 * kGravity;  // 0.005 kg per FSR
      break;
    case RobotProfile::kSimRobot2016:
      // ODE velocity motors (speed 20 x error, 16 / 24 N m), soft contacts, exact sensors
      // without delay, no FSR data. SimRobot took one 10 ms ODE step per frame, its motors
      // constraints solved with the contacts; MuJoCo's velocity actuators at 10 ms chatter
      // against the floor (standing, the sole force's std is 18 N of 52, the feet leave the
      // ground), at 2 ms they do not (docs/simulation.md, "Robot profiles").
      o.model.servo = ServoModel::kVelocity;
      o.model.timestep = 0.002;
      o.model.velocity_servo_gain = 20;
      o.model.velocity_servo_pitch_cap = 16;
      o.model.velocity_servo_roll_cap = 24;
      // No joint damping but the motor's; the rotor's armature stays.
      o.model.damping = 0;
      o.fsr = false;
      break;
  }
  return o;
}

NaoSimulation::NaoSimulation(NaoKinematics kinematics, const SimulationOptions& options)
    : kinematics_(std::move(kinematics)), options_(options) {}
NaoSimulation::NaoSimulation(NaoSimulation&&) noexcept = default;
NaoSimulation& NaoSimulation::operator=(NaoSimulation&&) noexcept = default;
NaoSimulation::~NaoSimulation() = default;

Expected<NaoSimulation> NaoSimulation::create(const RobotDescription& description,
                                              const SimulationOptions& options) {
  auto kinematics = NaoKinematics::create(description);
  if (!kinematics) return kinematics.error();
  if (auto e = validate(options)) return *e;
  const double ratio = description.control_period / options.model.timestep;
  if (std::abs(ratio - std::round(ratio)) > 1e-6) {
    return Error{"mujoco.timestep", formatValue(options.model.timestep),
                 "must divide control_period = " + formatValue(description.control_period) +
                     " s into a whole number of physics steps"};
  }
  NaoSimulation sim(std::move(*kinematics), options);
  sim.substeps_ = static_cast<int>(std::lround(ratio));
  if (auto e = sim.build()) return *e;
  sim.reset(JointAngles{});
  return sim;
}

std::optional<Error> NaoSimulation::build() {
  auto loaded = loadMjcf(naoMjcf(kinematics_.description(), options_.model));
  if (!loaded) return loaded.error();
  model_ = std::move(*loaded);
  data_ = makeData(model_.get());
  const mjModel* m = model_.get();
  const auto id = [&](mjtObj type, const std::string& name) {
    return mj_name2id(m, type, name.c_str());
  };
  torso_body_ = id(mjOBJ_BODY, "torso");
  for (std::size_t i = 0; i < kJointCount; ++i) {
    const int j = id(mjOBJ_JOINT, std::string(kJointNames[i]));
    qpos_adr_[i] = j < 0 ? -1 : m->jnt_qposadr[j];
    dof_adr_[i] = j < 0 ? -1 : m->jnt_dofadr[j];
    actuator_[i] = id(mjOBJ_ACTUATOR, std::string(kJointNames[i]));
    joint_id_[i] = j;
    max_step_[i] = std::numeric_limits<double>::infinity();
  }
  if (options_.limit_speed) {
    for (const Side side : {Side::kLeft, Side::kRight}) {
      for (std::size_t i = 0; i < kLegJointCount; ++i) {
        const auto& jd = kinematics_.legJoint(side, static_cast<LegJoint>(i));
        if (jd.max_speed) {
          max_step_[index(joint(side, static_cast<LegJoint>(i)))] =
              *jd.max_speed * options_.model.timestep;
        }
      }
    }
  }
  for (const Side side : {Side::kLeft, Side::kRight}) {
    const std::string p = side == Side::kLeft ? "L_" : "R_";
    sole_geom_[index(side)] = id(mjOBJ_GEOM, p + "sole_geom");
    sole_site_[index(side)] = id(mjOBJ_SITE, p + "sole");
  }
  imu_site_ = id(mjOBJ_SITE, "imu");
  const auto sensor = [&](const char* name) { return m->sensor_adr[id(mjOBJ_SENSOR, name)]; };
  accelerometer_adr_ = sensor("accelerometer");
  gyro_adr_ = sensor("gyro");
  orientation_adr_ = sensor("orientation");
  com_velocity_adr_ = sensor("com_velocity");
  floor_geom_ = id(mjOBJ_GEOM, "floor");
  beam_geom_ = id(mjOBJ_GEOM, "beam");
  bob_geom_ = id(mjOBJ_GEOM, "pendulum_bob");
  if (options_.model.pendulum) {
    const int hinge = id(mjOBJ_JOINT, "pendulum_hinge");
    pendulum_qpos_ = m->jnt_qposadr[hinge];
    pendulum_dof_ = m->jnt_dofadr[hinge];
    pendulum_mocap_ = m->body_mocapid[id(mjOBJ_BODY, "pendulum_pivot")];
  }
  history_.assign(static_cast<std::size_t>(options_.delay_frames + 1), SensorFrame{});
  commands_.assign(static_cast<std::size_t>(options_.command_delay_frames + 1), JointAngles{});
  return std::nullopt;
}

bool NaoSimulation::isRobotGeom(int geom) const noexcept {
  const mjModel* m = model_.get();
  return m->body_rootid[m->geom_bodyid[geom]] == torso_body_;
}

bool NaoSimulation::isGround(int geom) const noexcept {
  return geom == floor_geom_ || (beam_geom_ >= 0 && geom == beam_geom_);
}

void NaoSimulation::reset(const JointAngles& joint_angles) {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  mj_resetData(m, d);
  JointAngles q = joint_angles;
  q[index(Joint::kRHipYawPitch)] = q[index(Joint::kLHipYawPitch)];
  for (std::size_t i = 0; i < kJointCount; ++i) {
    if (qpos_adr_[i] < 0) continue;
    const int j = mj_name2id(m, mjOBJ_JOINT, std::string(kJointNames[i]).c_str());
    q[i] = std::clamp(q[i], m->jnt_range[2 * j], m->jnt_range[2 * j + 1]);
    d->qpos[qpos_adr_[i]] = q[i];
  }
  // Soles in the torso frame (torso at the origin), then the torso pose that puts the lower
  // sole flat on the floor with yaw 0 and the soles' midpoint above the origin.
  d->qpos[0] = d->qpos[1] = d->qpos[2] = 0;
  d->qpos[3] = 1;
  d->qpos[4] = d->qpos[5] = d->qpos[6] = 0;
  mj_kinematics(m, d);
  const Eigen::Isometry3d left = soleWorld(Side::kLeft);
  const Eigen::Isometry3d right = soleWorld(Side::kRight);
  const Eigen::Isometry3d& lower = left.translation().z() <= right.translation().z() ? left : right;
  const Matrix3d r_torso = lower.linear().transpose();
  const Vector3d mid = r_torso * (0.5 * (left.translation() + right.translation()));
  const Vector3d p_torso(-mid.x(), -mid.y(), -(r_torso * lower.translation()).z());
  const Eigen::Quaterniond quat(r_torso);
  d->qpos[0] = p_torso.x();
  d->qpos[1] = p_torso.y();
  d->qpos[2] = p_torso.z();
  d->qpos[3] = quat.w();
  d->qpos[4] = quat.x();
  d->qpos[5] = quat.y();
  d->qpos[6] = quat.z();

  command_ = q;
  target_ = q;
  std::fill(commands_.begin(), commands_.end(), q);
  commands_next_ = 0;
  for (std::size_t i = 0; i < kJointCount; ++i) {
    if (actuator_[i] >= 0) d->ctrl[actuator_[i]] = servoControl(i);
  }
  step_count_ = 0;
  pushes_ = options_.pushes;
  applied_impulse_.setZero();
  fall_time_.reset();
  fall_reason_ = FallReason::kNone;
  fall_body_.clear();
  pendulum_report_ = PendulumReport{};
  pendulum_state_ = options_.pendulum_release ? PendulumState::kHeld : PendulumState::kIdle;
  pendulum_hold_angle_ = 0;
  pendulum_last_contact_ = 0;
  pendulum_speed_before_ = 0;
  pendulum_release_angle_ = 0;
  pendulum_impulse_.setZero();
  if (pendulum_qpos_ >= 0) {
    d->qpos[pendulum_qpos_] = 0;  // hanging at its parking place, far from the robot
  }
  mj_forward(m, d);

  rng_.seed(options_.seed);
  history_next_ = 0;
  history_count_ = 0;
  // The robot has stood still in this state before time 0: the frames of the delay line are
  // this one, timestamped -delay_frames * period, ..., 0 (timestamps keep increasing).
  const SensorFrame now = measure();
  const double period = static_cast<double>(substeps_) * m->opt.timestep;
  for (int k = options_.delay_frames; k >= 0; --k) {
    SensorFrame past = now;
    past.timestamp = -static_cast<double>(k) * period;
    record(past);
  }
}

void NaoSimulation::record(const SensorFrame& frame) {
  history_[static_cast<std::size_t>(history_next_)] = frame;
  history_next_ = (history_next_ + 1) % static_cast<int>(history_.size());
  history_count_ = std::min(history_count_ + 1, static_cast<int>(history_.size()));
}

const SensorFrame& NaoSimulation::sensors() const noexcept {
  const int size = static_cast<int>(history_.size());
  // The newest frame is at next - 1; the one delay_frames older (or the oldest stored).
  const int back = std::min(options_.delay_frames, history_count_ - 1);
  return history_[static_cast<std::size_t>(((history_next_ - 1 - back) % size + size) % size)];
}

void NaoSimulation::step(const JointAngles& command) {
  const mjModel* m = model_.get();
  // The command enters the delay line; the servos follow the one command_delay_frames old. A
  // non-finite angle keeps the previous command's (a copy: with no delay it is the same slot).
  const int size = static_cast<int>(commands_.size());
  const JointAngles previous =
      commands_[static_cast<std::size_t>((commands_next_ + size - 1) % size)];
  JointAngles& entered = commands_[static_cast<std::size_t>(commands_next_)];
  entered = command;
  for (std::size_t i = 0; i < kJointCount; ++i) {
    if (actuator_[i] < 0) continue;
    const int j = joint_id_[i];
    const double c = std::isfinite(command[i]) ? command[i] : previous[i];
    entered[i] = std::clamp(c, m->jnt_range[2 * j], m->jnt_range[2 * j + 1]);
  }
  entered[index(Joint::kRHipYawPitch)] = entered[index(Joint::kLHipYawPitch)];
  commands_next_ = (commands_next_ + 1) % size;
  command_ = commands_[static_cast<std::size_t>(commands_next_)];
  for (int s = 0; s < substeps_; ++s) physicsStep();
  // mj_step leaves the derived quantities (positions of bodies, contacts, sensors) of the state
  // before its integration: one mj_forward makes them those of the current state.
  mj_forward(m, data_.get());
  record(measure());
}

void NaoSimulation::physicsStep() {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  for (std::size_t i = 0; i < kJointCount; ++i) {
    if (actuator_[i] < 0) continue;
    target_[i] += std::clamp(command_[i] - target_[i], -max_step_[i], max_step_[i]);
    d->ctrl[actuator_[i]] = servoControl(i);
  }
  // Pushes act over [start, start + duration), on whole physics steps (times from the step
  // counter, not the accumulated mjData::time).
  const double dt = m->opt.timestep;
  const double t = static_cast<double>(step_count_) * dt;
  constexpr double kEps = 1e-9;
  Vector3d force = Vector3d::Zero();
  for (const Push& p : pushes_) {
    if (p.start <= t + kEps && t + kEps < p.start + p.duration) force += p.force_world;
  }
  mjtNum* xfrc = d->xfrc_applied + 6 * torso_body_;
  for (int k = 0; k < 6; ++k) xfrc[k] = 0;
  // Applied at the torso link's centre of mass (xfrc_applied acts at the body's CoM).
  xfrc[0] = force.x();
  xfrc[1] = force.y();
  xfrc[2] = force.z();
  applied_impulse_ += force * dt;

  updatePendulum(t);
  mj_step(m, d);
  ++step_count_;
  if (!fall_time_) checkFall();
}

double NaoSimulation::servoControl(std::size_t joint) const noexcept {
  const ModelOptions& o = options_.model;
  if (o.servo != ServoModel::kVelocity) return target_[joint];
  // The velocity servo's target speed, from the error of this physics step.
  return o.velocity_servo_gain * (target_[joint] - data_->qpos[qpos_adr_[joint]]);
}

void NaoSimulation::updatePendulum(double t) {
  if (pendulum_state_ == PendulumState::kIdle) return;
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  const PendulumOptions& p = *options_.model.pendulum;
  const PendulumRelease& r = *options_.pendulum_release;
  const auto hold = [&](double angle) {
    d->qpos[pendulum_qpos_] = angle;
    d->qvel[pendulum_dof_] = 0;
  };
  switch (pendulum_state_) {
    case PendulumState::kHeld:
      if (t + 1e-9 < r.time) {
        hold(0);
        return;
      }
      release();
      pendulum_state_ = PendulumState::kSwinging;
      return;
    case PendulumState::kSwinging: {
      // Contacts of the bob with the robot (from the previous mj_step's collision pass).
      bool contact = false;
      Vector3d force_on_robot = Vector3d::Zero();
      for (int i = 0; i < d->ncon; ++i) {
        const mjContact& c = d->contact[i];
        if (c.geom1 != bob_geom_ && c.geom2 != bob_geom_) continue;
        const int other = c.geom1 == bob_geom_ ? c.geom2 : c.geom1;
        if (!isRobotGeom(other)) continue;
        contact = true;
        const Vector3d f2 = contactForceOnGeom2(m, d, i);
        force_on_robot += c.geom2 == bob_geom_ ? -f2 : f2;
      }
      if (contact && !pendulum_report_.hit_time) {
        pendulum_report_.hit_time = t;
        // The speed before the physics step whose collision pass found the contact (that
        // step's contact force has already slowed the bob down).
        pendulum_report_.momentum_at_hit = p.mass * p.length * pendulum_speed_before_;
      }
      pendulum_speed_before_ = std::abs(d->qvel[pendulum_dof_]);
      if (contact) {
        pendulum_impulse_ += force_on_robot * m->opt.timestep;
        pendulum_last_contact_ = t;
      }
      pendulum_report_.impulse_on_robot = pendulum_impulse_.norm();
      // Caught (and parked where it was released, as the experimenter does) once it has left
      // the robot for kPendulumCatchDelay, so that it hits only once; or kPendulumMaxContact
      // after the hit, so that a slow bob cannot lean on the robot.
      if (pendulum_report_.hit_time && (t - pendulum_last_contact_ > kPendulumCatchDelay ||
                                        t - *pendulum_report_.hit_time > kPendulumMaxContact)) {
        pendulum_hold_angle_ = pendulum_release_angle_;
        pendulum_state_ = PendulumState::kCaught;
      }
      return;
    }
    case PendulumState::kCaught:
      hold(pendulum_hold_angle_);
      return;
    case PendulumState::kIdle:
      return;
  }
}

void NaoSimulation::release() {
  mjData* d = data_.get();
  const PendulumOptions& p = *options_.model.pendulum;
  const PendulumRelease& r = *options_.pendulum_release;
  // The hit point: on the torso box's surface facing the incoming bob, at hit_height, seen
  // from the box's vertical centre line, in the torso's current pose.
  const Eigen::Isometry3d torso = torsoWorld();
  const Vector3d dir_world(std::cos(r.azimuth), std::sin(r.azimuth), 0);
  Vector3d dir_torso = torso.linear().transpose() * dir_world;
  dir_torso.z() = 0;
  dir_torso.normalize();
  const double tx = std::abs(dir_torso.x()) > 1e-9 ? kTorsoBoxHalf.x() / std::abs(dir_torso.x())
                                                   : std::numeric_limits<double>::infinity();
  const double ty = std::abs(dir_torso.y()) > 1e-9 ? kTorsoBoxHalf.y() / std::abs(dir_torso.y())
                                                   : std::numeric_limits<double>::infinity();
  const Vector3d hit_torso = Vector3d(kTorsoBoxCenter.x(), kTorsoBoxCenter.y(), r.hit_height) -
                             std::min(tx, ty) * dir_torso;
  const Vector3d hit_world = torso * hit_torso;
  // Lowest bob centre: one radius out from the surface, kPendulumOverlap inside it.
  const Vector3d bottom = hit_world - (p.radius - kPendulumOverlap) * dir_world;
  const Vector3d pivot = bottom + Vector3d(0, 0, p.length);
  // Pivot frame: x along the hit direction, hinge about its y; the bob hangs at -z and sits
  // at -x (behind the hit direction) for positive angles.
  const Eigen::Quaterniond q(Eigen::AngleAxisd(r.azimuth, Vector3d::UnitZ()));
  for (int k = 0; k < 3; ++k) d->mocap_pos[3 * pendulum_mocap_ + k] = pivot[k];
  d->mocap_quat[4 * pendulum_mocap_ + 0] = q.w();
  d->mocap_quat[4 * pendulum_mocap_ + 1] = q.x();
  d->mocap_quat[4 * pendulum_mocap_ + 2] = q.y();
  d->mocap_quat[4 * pendulum_mocap_ + 3] = q.z();
  // Energy: v_hit^2 = 2 g L (cos(theta_hit) - cos(theta0)).
  const double v = r.momentum / p.mass;
  const double cos_hit = std::sqrt(1 - std::pow(kPendulumOverlap / p.length, 2));
  const double cos0 = std::clamp(cos_hit - v * v / (2 * kGravity * p.length), -1.0, 1.0);
  pendulum_release_angle_ = std::acos(cos0);
  d->qpos[pendulum_qpos_] = pendulum_release_angle_;
  d->qvel[pendulum_dof_] = 0;
  pendulum_report_.released = true;
}

void NaoSimulation::checkFall() {
  const mjModel* m = model_.get();
  const mjData* d = data_.get();
  const double t = static_cast<double>(step_count_) * m->opt.timestep;
  if (torsoTilt() > options_.fall_tilt) {
    fall_time_ = t;
    fall_reason_ = FallReason::kTilt;
    return;
  }
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    int robot = -1;
    if (isGround(c.geom1) && isRobotGeom(c.geom2)) robot = c.geom2;
    if (isGround(c.geom2) && isRobotGeom(c.geom1)) robot = c.geom1;
    if (robot < 0 || robot == sole_geom_[0] || robot == sole_geom_[1]) continue;
    fall_time_ = t;
    fall_reason_ = FallReason::kBodyContact;
    fall_body_ = mj_id2name(m, mjOBJ_BODY, m->geom_bodyid[robot]);
    return;
  }
}

double NaoSimulation::torsoTilt() const noexcept {
  const double zz = data_->xmat[9 * torso_body_ + 8];
  return std::acos(std::clamp(zz, -1.0, 1.0));
}

void NaoSimulation::soleLoad(Side side, double& force, Vector2d& cop_sole) const noexcept {
  const mjModel* m = model_.get();
  const mjData* d = data_.get();
  const int geom = sole_geom_[index(side)];
  const Eigen::Isometry3d sole = soleWorld(side);
  const Vector3d normal = sole.linear().col(2);
  force = 0;
  Vector2d moment = Vector2d::Zero();
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    if (c.geom1 != geom && c.geom2 != geom) continue;
    const Vector3d f2 = contactForceOnGeom2(m, d, i);
    const double fn = (c.geom2 == geom ? f2 : Vector3d(-f2)).dot(normal);
    const Vector3d p = sole.inverse() * Vector3d(c.pos[0], c.pos[1], c.pos[2]);
    force += fn;
    moment += fn * p.head<2>();
  }
  cop_sole = force > 1e-9 ? Vector2d(moment / force) : Vector2d::Zero();
}

SensorFrame NaoSimulation::measure() {
  const mjModel* m = model_.get();
  const mjData* d = data_.get();
  std::normal_distribution<double> normal(0.0, 1.0);
  SensorFrame f;
  const double res = kinematics_.description().encoder_resolution;
  for (std::size_t i = 0; i < kJointCount; ++i) {
    const double noise = options_.joint_noise * normal(rng_);  // drawn for every joint
    if (qpos_adr_[i] < 0) {
      f.joint_angles[i] = command_[i];  // hands: no joint in the model
      continue;
    }
    const double q = d->qpos[qpos_adr_[i]] + noise;
    f.joint_angles[i] = std::round(q / res) * res;
  }
  // One motor, one encoder: both HipYawPitch read the left joint.
  f.joint_angles[index(Joint::kRHipYawPitch)] = f.joint_angles[index(Joint::kLHipYawPitch)];

  const mjtNum* q = d->sensordata + orientation_adr_;
  const Matrix3d r = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  const double roll = std::atan2(r(2, 1), r(2, 2));
  const double pitch = std::atan2(-r(2, 0), std::hypot(r(2, 1), r(2, 2)));
  f.body_angle = Vector2d(roll, pitch);
  for (int k = 0; k < 2; ++k) f.body_angle[k] += options_.body_angle_noise * normal(rng_);
  for (int k = 0; k < 3; ++k) {
    f.gyro_torso[k] = d->sensordata[gyro_adr_ + k] + options_.gyro_noise * normal(rng_);
  }
  for (int k = 0; k < 3; ++k) {
    f.accelerometer_torso[k] =
        d->sensordata[accelerometer_adr_ + k] + options_.accelerometer_noise * normal(rng_);
  }
  for (const Side side : {Side::kLeft, Side::kRight}) {
    double force = 0;
    Vector2d cop = Vector2d::Zero();
    soleLoad(side, force, cop);
    const auto fsr = [&](Fsr k) {
      const Vector2d& left = kinematics_.description().feet.fsr[index(k)];
      return side == Side::kLeft ? left : mirrored(left);
    };
    // Cyclic order around the quadrilateral: rear right, front right, front left, rear left.
    const std::array<Fsr, 4> order{Fsr::kRearRight, Fsr::kFrontRight, Fsr::kFrontLeft,
                                   Fsr::kRearLeft};
    const std::array<Vector2d, 4> quad{fsr(order[0]), fsr(order[1]), fsr(order[2]), fsr(order[3])};
    const std::array<double, 4> w =
        force > 0 ? bilinearWeights(quad, cop) : std::array<double, 4>{0, 0, 0, 0};
    for (std::size_t k = 0; k < 4; ++k) {
      f.fsr_force[index(side)][index(order[k])] = std::max(0.0, force) * w[k];
    }
    for (std::size_t k = 0; k < kFsrCount; ++k) {
      double& value = f.fsr_force[index(side)][k];
      value = std::max(0.0, value + options_.fsr_noise * normal(rng_));
      if (!options_.fsr) value = 0;  // drawn all the same: the noise stream stays aligned
    }
  }
  f.timestamp = static_cast<double>(step_count_) * m->opt.timestep;
  return f;
}

// --- Ground truth --------------------------------------------------------------------------------

double NaoSimulation::time() const noexcept {
  return static_cast<double>(step_count_) * model_->opt.timestep;
}

Vector3d NaoSimulation::comWorld() const noexcept {
  const mjtNum* c = data_->subtree_com + 3 * torso_body_;
  return {c[0], c[1], c[2]};
}

Vector3d NaoSimulation::comVelocityWorld() const noexcept {
  const mjtNum* v = data_->sensordata + com_velocity_adr_;
  return {v[0], v[1], v[2]};
}

Eigen::Isometry3d NaoSimulation::torsoWorld() const noexcept {
  return pose(data_->xpos + 3 * torso_body_, data_->xmat + 9 * torso_body_);
}

Eigen::Isometry3d NaoSimulation::soleWorld(Side side) const noexcept {
  const int s = sole_site_[index(side)];
  return pose(data_->site_xpos + 3 * s, data_->site_xmat + 9 * s);
}

JointAngles NaoSimulation::jointAngles() const noexcept {
  JointAngles q = command_;
  for (std::size_t i = 0; i < kJointCount; ++i) {
    if (qpos_adr_[i] >= 0) q[i] = data_->qpos[qpos_adr_[i]];
  }
  return q;
}

std::array<double, kSideCount> NaoSimulation::soleForce() const noexcept {
  std::array<double, kSideCount> out{};
  for (const Side side : {Side::kLeft, Side::kRight}) {
    Vector2d cop;
    soleLoad(side, out[index(side)], cop);
  }
  return out;
}

std::optional<Vector3d> NaoSimulation::copWorld() const noexcept {
  double total = 0;
  Vector3d moment = Vector3d::Zero();
  for (const Side side : {Side::kLeft, Side::kRight}) {
    double force = 0;
    Vector2d cop;
    soleLoad(side, force, cop);
    if (force <= 0) continue;
    total += force;
    moment += force * (soleWorld(side) * Vector3d(cop.x(), cop.y(), 0));
  }
  if (total <= 1e-9) return std::nullopt;
  return Vector3d(moment / total);
}

std::vector<std::string> NaoSimulation::bodiesOnGround() const {
  const mjModel* m = model_.get();
  const mjData* d = data_.get();
  std::vector<std::string> names;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    int robot = -1;
    if (isGround(c.geom1) && isRobotGeom(c.geom2)) robot = c.geom2;
    if (isGround(c.geom2) && isRobotGeom(c.geom1)) robot = c.geom1;
    if (robot < 0) continue;
    std::string name = mj_id2name(m, mjOBJ_BODY, m->geom_bodyid[robot]);
    if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  }
  return names;
}

std::optional<Error> NaoSimulation::addPush(const Push& push) {
  if (pushes_.size() >= kMaxPushes) {
    return Error{"mujoco.pushes", std::to_string(pushes_.size() + 1) + " pushes", "at most 64"};
  }
  if (auto e = checkPush(push, "push")) return e;
  pushes_.push_back(push);
  return std::nullopt;
}

}  // namespace rstep::mujoco
