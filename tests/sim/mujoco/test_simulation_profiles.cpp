// Robot profiles of the simulated Nao: the real_nao servos' measured step response matches the
// identified second-order joints, the simrobot2016 velocity servos lag as SimRobot's, the
// command delay and the missing FSRs behave as documented, and every profile stands.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "mujoco_test_support.hpp"
#include "rstep/mujoco/model.hpp"
#include "rstep/mujoco/simulation.hpp"

namespace rstep::test {
namespace {

using mujoco::JointServos;
using mujoco::ModelOptions;
using mujoco::NaoSimulation;
using mujoco::RobotProfile;
using mujoco::ServoModel;

/// One joint's response to a step of its target, the torso held in the air, no gravity: the
/// identification setting of kSecondOrder.
struct StepResponse {
  std::vector<double> time, q, velocity, acceleration;
  double target = 0;
};

StepResponse stepResponse(const ModelOptions& options, Joint joint, double step, double duration) {
  auto loaded = mujoco::loadMjcf(mujoco::naoMjcf(naoV5(), options));
  EXPECT_TRUE(loaded) << loaded.error().message();
  mjModel* m = loaded->get();
  m->opt.gravity[2] = 0;
  mujoco::DataPtr data = mujoco::makeData(m);
  mjData* d = data.get();
  d->qpos[2] = 1.0;  // far above the floor
  const std::string name(kJointNames[index(joint)]);
  const int j = mj_name2id(m, mjOBJ_JOINT, name.c_str());
  const int a = mj_name2id(m, mjOBJ_ACTUATOR, name.c_str());
  const int qa = m->jnt_qposadr[j];
  const int va = m->jnt_dofadr[j];
  StepResponse r;
  r.target = step;
  const int steps = static_cast<int>(std::lround(duration / m->opt.timestep));
  for (int k = 0; k < steps; ++k) {
    // Hold the torso: pose and velocity of the free joint reset every step.
    for (int i = 0; i < 7; ++i) d->qpos[i] = i == 2 ? 1.0 : (i == 3 ? 1.0 : 0.0);
    for (int i = 0; i < 6; ++i) d->qvel[i] = 0;
    d->ctrl[a] = options.servo == ServoModel::kVelocity
                     ? options.velocity_servo_gain * (step - d->qpos[qa])
                     : step;
    mj_forward(m, d);
    r.time.push_back(d->time);
    r.q.push_back(d->qpos[qa]);
    r.velocity.push_back(d->qvel[va]);
    r.acceleration.push_back(d->qacc[va]);
    mj_step(m, d);
  }
  return r;
}

/// Least squares q'' = a (target - q) - b q': T = 1 / sqrt(a), zeta = b / (2 sqrt(a)).
struct SecondOrderFit {
  double time_constant = 0;
  double damping_ratio = 0;
};

SecondOrderFit fitSecondOrder(const StepResponse& r) {
  const auto n = static_cast<Eigen::Index>(r.q.size());
  Eigen::MatrixXd x(n, 2);
  Eigen::VectorXd y(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    x(i, 0) = r.target - r.q[k];
    x(i, 1) = -r.velocity[k];
    y(i) = r.acceleration[k];
  }
  const Eigen::Vector2d ab = x.colPivHouseholderQr().solve(y);
  return {1.0 / std::sqrt(ab(0)), ab(1) / (2 * std::sqrt(ab(0)))};
}

/// The ideal unit step response of 1 / (T^2 s^2 + 2 zeta T s + 1), integrated finely.
double idealStep(double t_query, double time_constant, double zeta) {
  double q = 0, v = 0;
  const double dt = 1e-5;
  for (double t = 0; t < t_query; t += dt) {
    const double a = (1 - q - 2 * zeta * time_constant * v) / (time_constant * time_constant);
    v += a * dt;
    q += v * dt;
  }
  return q;
}

TEST(MujocoProfiles, TheNamesRoundTripAndUnknownOnesAreRefusedByName) {
  for (const RobotProfile p : mujoco::kRobotProfiles) {
    auto parsed = mujoco::parseRobotProfile(mujoco::name(p));
    ASSERT_TRUE(parsed);
    EXPECT_EQ(*parsed, p);
  }
  auto bad = mujoco::parseRobotProfile("nao");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().message(),
            "mujoco.profile = nao: must be one of stiff, real_nao, simrobot2016");
  // stiff is the default options with the engine's default delay.
  const mujoco::SimulationOptions stiff = mujoco::profileOptions(RobotProfile::kStiff);
  EXPECT_EQ(stiff.model.servo, ServoModel::kPosition);
  EXPECT_EQ(stiff.model.kp, ModelOptions{}.kp);
  EXPECT_EQ(stiff.delay_frames, EngineParameters{}.sensors.delay_frames);
  EXPECT_EQ(stiff.command_delay_frames, 0);
  EXPECT_TRUE(stiff.fsr);
}

TEST(MujocoProfiles, RealNaoServosAreFittedToTheirJointsInertiaAndStallTorque) {
  // kp = I / T^2 with I the joint's identified inertia; torque limit = stiffness x stall.
  const ModelOptions o = mujoco::profileOptions(RobotProfile::kRealNao).model;
  const JointServos servos = mujoco::jointServos(naoV5(), o);
  const double t = o.servo_time_constant;
  for (const Side side : {Side::kLeft, Side::kRight}) {
    for (std::size_t i = 0; i < kLegJointCount; ++i) {
      const Joint jt = joint(side, static_cast<LegJoint>(i));
      const mujoco::JointServo& s = servos[index(jt)];
      ASSERT_GT(s.inertia, o.armature) << kJointNames[index(jt)];
      EXPECT_GT(s.damping, 0.0);
      if (jt != Joint::kLHipYawPitch && jt != Joint::kRHipYawPitch) {
        EXPECT_NEAR(s.kp, s.inertia / (t * t), 1e-9);
      }
      EXPECT_DOUBLE_EQ(s.torque_limit, o.stiffness * *naoV5().legs.joints[i].stall_torque);
    }
  }
  // One motor moves both HipYawPitch joints.
  const mujoco::JointServo& l = servos[index(Joint::kLHipYawPitch)];
  const mujoco::JointServo& r = servos[index(Joint::kRHipYawPitch)];
  EXPECT_NEAR(l.kp, (l.inertia + r.inertia) / (t * t), 1e-9);
  // The knee moves the shank and foot: heavier than the ankle's foot, lighter than the hip's
  // whole leg.
  const double knee = servos[index(Joint::kLKneePitch)].inertia;
  EXPECT_LT(servos[index(Joint::kLAnklePitch)].inertia, knee);
  EXPECT_LT(knee, servos[index(Joint::kLHipPitch)].inertia);
}

TEST(MujocoProfiles, RealNaoLegJointsFollowAStepAsTheIdentifiedSecondOrderModel) {
  // The real Nao's identified joints: T 19 to 31 ms, damping ratio 0.64 to 0.97.
  const ModelOptions o = mujoco::profileOptions(RobotProfile::kRealNao).model;
  for (const Joint jt : {Joint::kLHipRoll, Joint::kLHipPitch, Joint::kLKneePitch,
                         Joint::kLAnklePitch, Joint::kRAnkleRoll}) {
    // 0.05 rad: far from the torque limit (kp 0.05 < stiffness x stall torque).
    const StepResponse r = stepResponse(o, jt, 0.05, 0.25);
    const SecondOrderFit fit = fitSecondOrder(r);
    const std::string name(kJointNames[index(jt)]);
    EXPECT_GE(fit.time_constant, 0.019) << name;
    EXPECT_LE(fit.time_constant, 0.031) << name;
    EXPECT_NEAR(fit.time_constant, o.servo_time_constant, 0.1 * o.servo_time_constant) << name;
    EXPECT_GE(fit.damping_ratio, 0.64) << name;
    EXPECT_LE(fit.damping_ratio, 0.97) << name;
    EXPECT_NEAR(fit.damping_ratio, o.servo_damping_ratio, 0.1 * o.servo_damping_ratio) << name;
    // The trajectory itself: within 5 % of the step of the ideal response at 10 ... 100 ms.
    for (const double when : {0.01, 0.025, 0.05, 0.1}) {
      const auto k = static_cast<std::size_t>(std::lround(when / o.timestep));
      EXPECT_NEAR(r.q[k] / r.target,
                  idealStep(r.time[k], o.servo_time_constant, o.servo_damping_ratio), 0.05)
          << name << " at " << when << " s";
    }
  }
}

TEST(MujocoProfiles, SimRobotVelocityServosLagAsAFirstOrderSystemOfTheirGain) {
  const ModelOptions o = mujoco::profileOptions(RobotProfile::kSimRobot2016).model;
  EXPECT_EQ(o.timestep, 0.002);
  const mujoco::JointServos servos = mujoco::jointServos(naoV5(), o);
  EXPECT_EQ(servos[index(Joint::kLKneePitch)].torque_limit, 16.0);
  EXPECT_EQ(servos[index(Joint::kLHipRoll)].torque_limit, 24.0);
  // speed = 20 (target - q): a first-order lag of 1/20 s = 50 ms.
  const StepResponse r = stepResponse(o, Joint::kLKneePitch, 0.05, 0.3);
  const double tau = 1.0 / o.velocity_servo_gain;
  for (const double when : {0.05, 0.1, 0.2}) {
    const auto k = static_cast<std::size_t>(std::lround(when / o.timestep));
    EXPECT_NEAR(r.q[k] / r.target, 1 - std::pow(1 - o.timestep / tau, static_cast<double>(k)), 0.05)
        << "at " << r.time[k] << " s";
  }
}

TEST(MujocoProfiles, TheCommandReachesTheServosCommandDelayFramesLate) {
  mujoco::SimulationOptions o;
  o.command_delay_frames = 2;
  o.limit_speed = false;
  NaoSimulation sim = standingSimulation(o);
  const mjModel* m = sim.model();
  const int a = mj_name2id(m, mjOBJ_ACTUATOR, "LShoulderPitch");
  JointAngles command = sim.jointAngles();
  const double start = sim.data()->ctrl[a];
  command[index(Joint::kLShoulderPitch)] = start + 0.3;
  sim.step(command);
  EXPECT_DOUBLE_EQ(sim.data()->ctrl[a], start);
  sim.step(command);
  EXPECT_DOUBLE_EQ(sim.data()->ctrl[a], start);
  sim.step(command);
  EXPECT_DOUBLE_EQ(sim.data()->ctrl[a], start + 0.3);
}

TEST(MujocoProfiles, ANonFiniteCommandKeepsThePreviousOneWithAndWithoutDelay) {
  for (const int delay : {0, 2}) {
    mujoco::SimulationOptions o;
    o.command_delay_frames = delay;
    o.limit_speed = false;
    NaoSimulation sim = standingSimulation(o);
    const int a = mj_name2id(sim.model(), mjOBJ_ACTUATOR, "LShoulderPitch");
    JointAngles command = sim.jointAngles();
    command[index(Joint::kLShoulderPitch)] = 0.5;
    sim.step(command);
    command[index(Joint::kLShoulderPitch)] = std::nan("");
    for (int k = 0; k < delay + 2; ++k) sim.step(command);
    EXPECT_DOUBLE_EQ(sim.data()->ctrl[a], 0.5) << "delay " << delay;
  }
}

TEST(MujocoProfiles, WithoutFsrDataTheFsrsReadZero) {
  mujoco::SimulationOptions o;
  o.fsr = false;
  o.fsr_noise = 0.5;
  NaoSimulation sim = standingSimulation(o);
  sim.step(sim.jointAngles());
  for (const auto& foot : sim.sensors().fsr_force) {
    for (const double f : foot) EXPECT_EQ(f, 0.0);
  }
}

TEST(MujocoProfiles, EveryProfileStandsForTwoSecondsHoldingItsPose) {
  for (const RobotProfile p : mujoco::kRobotProfiles) {
    mujoco::SimulationOptions o = mujoco::profileOptions(p);
    NaoSimulation sim = standingSimulation(o);
    const JointAngles pose = sim.jointAngles();
    const int frames = 200;
    // The soles carry the weight steadily: no servo chattering against the floor (simrobot2016's
    // velocity servos did at a 10 ms physics step: the feet left the ground).
    const double weight = totalMass(naoV5()) * 9.80665;
    double lightest = weight;
    double heaviest = 0;
    for (int k = 0; k < frames; ++k) {
      sim.step(pose);
      const std::array<double, kSideCount> f = sim.soleForce();
      if (k >= frames / 2) {
        lightest = std::min(lightest, f[0] + f[1]);
        heaviest = std::max(heaviest, f[0] + f[1]);
      }
    }
    EXPECT_GT(lightest, 0.8 * weight) << mujoco::name(p);
    EXPECT_LT(heaviest, 1.2 * weight) << mujoco::name(p);
    EXPECT_FALSE(sim.fallen()) << mujoco::name(p);
    EXPECT_LT(sim.torsoTilt(), 0.1) << mujoco::name(p);
    // A profile with FSR data reads the robot's weight on them.
    double total = 0;
    for (const auto& foot : sim.sensors().fsr_force) {
      for (const double f : foot) total += f;
    }
    if (o.fsr) {
      EXPECT_NEAR(total, weight, 5.0) << mujoco::name(p);
    } else {
      EXPECT_EQ(total, 0.0) << mujoco::name(p);
    }
  }
}

}  // namespace
}  // namespace rstep::test
