// The generated MJCF model against the walking engine's model (NaoKinematics): it loads in
// MuJoCo 2.2.2, has the same mass and CoM, the same sole poses, and refuses bad options.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <fstream>
#include <random>
#include <sstream>

#include "mujoco_test_support.hpp"
#include "rstep/config/parameter_text.hpp"
#include "rstep/mujoco/declared_options.hpp"
#include "rstep/mujoco/model.hpp"

namespace rstep::test {
namespace {

using mujoco::ModelOptions;

struct Loaded {
  mujoco::ModelPtr model;
  mujoco::DataPtr data;
};

Loaded load(const ModelOptions& options = {}) {
  auto model = mujoco::loadMjcf(mujoco::naoMjcf(naoV5(), options));
  if (!model) {
    ADD_FAILURE() << model.error().message();
    std::abort();
  }
  Loaded l{std::move(*model), nullptr};
  l.data = mujoco::makeData(l.model.get());
  return l;
}

/// Puts the torso at the world origin (torso frame = world frame) with the given joint angles
/// and runs the position stages (kinematics and CoM).
void place(const mjModel* m, mjData* d, const JointAngles& q) {
  mj_resetData(m, d);
  d->qpos[3] = 1;
  for (std::size_t i = 0; i < kJointCount; ++i) {
    const int j = mj_name2id(m, mjOBJ_JOINT, std::string(kJointNames[i]).c_str());
    if (j >= 0) d->qpos[m->jnt_qposadr[j]] = q[i];
  }
  mj_kinematics(m, d);
  mj_comPos(m, d);
}

/// Random angles within every joint's range, RHipYawPitch = LHipYawPitch.
JointAngles randomAngles(std::mt19937_64& rng) {
  const NaoKinematics& k = naoV5Kinematics();
  JointAngles q{};
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto pick = [&](const JointDescription& j) { return j.min + unit(rng) * (j.max - j.min); };
  for (const Side side : {Side::kLeft, Side::kRight}) {
    for (std::size_t i = 0; i < kLegJointCount; ++i) {
      q[index(joint(side, static_cast<LegJoint>(i)))] =
          pick(k.legJoint(side, static_cast<LegJoint>(i)));
    }
    for (std::size_t i = 0; i < kArmJointCount; ++i) {
      const JointDescription& left = naoV5().arms.joints[i];
      q[index(joint(side, static_cast<ArmJoint>(i)))] =
          pick(side == Side::kLeft ? left : mirrored(left));
    }
  }
  for (std::size_t i = 0; i < kHeadJointCount; ++i) {
    q[index(joint(static_cast<HeadJoint>(i)))] = pick(naoV5().head.joints[i]);
  }
  q[index(Joint::kRHipYawPitch)] = q[index(Joint::kLHipYawPitch)];
  return q;
}

Eigen::Isometry3d sitePose(const mjModel* m, const mjData* d, const char* name) {
  const int s = mj_name2id(m, mjOBJ_SITE, name);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    t.translation()[r] = d->site_xpos[3 * s + r];
    for (int c = 0; c < 3; ++c) t.linear()(r, c) = d->site_xmat[9 * s + 3 * r + c];
  }
  return t;
}

double robotMass(const mjModel* m) {
  const int torso = mj_name2id(m, mjOBJ_BODY, "torso");
  return m->body_subtreemass[torso];
}

TEST(MujocoModel, LoadsInMujoco222WithTheNaosJointsAndActuators) {
  EXPECT_EQ(mj_version(), 222);
  ModelOptions options;
  options.beam = mujoco::BeamOptions{};
  options.pendulum = mujoco::PendulumOptions{};
  Loaded l = load(options);
  const mjModel* m = l.model.get();
  // 24 hinge joints (26 names minus the hands), the free joint, the pendulum's hinge.
  EXPECT_EQ(m->njnt, 24 + 1 + 1);
  EXPECT_EQ(m->nu, 23);  // one motor for both HipYawPitch
  EXPECT_EQ(mj_name2id(m, mjOBJ_ACTUATOR, "RHipYawPitch"), -1);
  EXPECT_GE(mj_name2id(m, mjOBJ_GEOM, "beam"), 0);
  EXPECT_EQ(m->neq, 1);
  for (std::size_t i = 0; i < kJointCount; ++i) {
    const Joint j = static_cast<Joint>(i);
    const int id = mj_name2id(m, mjOBJ_JOINT, std::string(kJointNames[i]).c_str());
    if (j == Joint::kLHand || j == Joint::kRHand) {
      EXPECT_EQ(id, -1);
    } else {
      EXPECT_GE(id, 0) << kJointNames[i];
    }
  }
  // Torque limits: the description's (nominal) torques of the leg joints times torque_scale.
  const int knee = mj_name2id(m, mjOBJ_ACTUATOR, "RKneePitch");
  EXPECT_DOUBLE_EQ(
      m->actuator_forcerange[2 * knee + 1],
      *naoV5().legs.joints[index(LegJoint::kKneePitch)].max_torque * options.torque_scale);
  // The right HipRoll range is the mirror image of the left one.
  const int rroll = mj_name2id(m, mjOBJ_JOINT, "RHipRoll");
  EXPECT_DOUBLE_EQ(m->jnt_range[2 * rroll], -naoV5().legs.joints[index(LegJoint::kHipRoll)].max);
}

TEST(MujocoModel, TotalMassAndZeroPoseComEqualTheKinematicsModel) {
  Loaded l = load();
  const NaoKinematics& k = naoV5Kinematics();
  EXPECT_NEAR(robotMass(l.model.get()), k.totalMass(), 1e-6);
  place(l.model.get(), l.data.get(), JointAngles{});
  const int torso = mj_name2id(l.model.get(), mjOBJ_BODY, "torso");
  const Eigen::Vector3d com(l.data->subtree_com + 3 * torso);
  EXPECT_LT((com - k.comInTorso(JointAngles{})).norm(), 1e-6);
  // And at random configurations.
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const JointAngles q = randomAngles(rng);
    place(l.model.get(), l.data.get(), q);
    const Eigen::Vector3d c(l.data->subtree_com + 3 * torso);
    EXPECT_LT((c - k.comInTorso(q)).norm(), 1e-6) << "trial " << trial;
  }
}

TEST(MujocoModel, SolePosesEqualTheKinematicsAtZeroAndRandomPoses) {
  Loaded l = load();
  const NaoKinematics& k = naoV5Kinematics();
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 21; ++trial) {
    const JointAngles q = trial == 0 ? JointAngles{} : randomAngles(rng);
    place(l.model.get(), l.data.get(), q);
    for (const Side side : {Side::kLeft, Side::kRight}) {
      const Eigen::Isometry3d expected = k.soleInTorso(side, legAngles(q, side));
      const Eigen::Isometry3d actual =
          sitePose(l.model.get(), l.data.get(), side == Side::kLeft ? "L_sole" : "R_sole");
      EXPECT_LT((actual.translation() - expected.translation()).norm(), 1e-9)
          << "trial " << trial << " side " << index(side);
      EXPECT_LT((actual.linear() - expected.linear()).norm(), 1e-9)
          << "trial " << trial << " side " << index(side);
    }
  }
}

TEST(MujocoModel, FsrSitesAndImuSiteAreWhereTheDescriptionSays) {
  Loaded l = load();
  place(l.model.get(), l.data.get(), JointAngles{});
  const NaoKinematics& k = naoV5Kinematics();
  for (const Side side : {Side::kLeft, Side::kRight}) {
    const Eigen::Isometry3d sole = k.soleInTorso(side, LegAngles{});
    for (std::size_t f = 0; f < kFsrCount; ++f) {
      const std::string name =
          std::string(side == Side::kLeft ? "L_fsr_" : "R_fsr_") + std::string(kFsrNames[f]);
      const Eigen::Vector2d r =
          side == Side::kLeft ? naoV5().feet.fsr[f] : mirrored(naoV5().feet.fsr[f]);
      const Eigen::Vector3d expected = sole * Eigen::Vector3d(r.x(), r.y(), 0);
      EXPECT_LT(
          (sitePose(l.model.get(), l.data.get(), name.c_str()).translation() - expected).norm(),
          1e-12)
          << name;
    }
  }
  EXPECT_LT(
      (sitePose(l.model.get(), l.data.get(), "imu").translation() - naoV5().imu.position).norm(),
      1e-12);
}

TEST(MujocoModel, BadOptionsAreRefusedWithTheirNameValueAndRange) {
  ModelOptions o;
  o.kp = -1;
  auto e = mujoco::validate(o);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->parameter, "mujoco.kp");
  EXPECT_EQ(e->value, "-1");
  EXPECT_NE(e->allowed.find("(0, 1000]"), std::string::npos) << e->message();

  o = ModelOptions{};
  o.timestep = 0.02;
  e = mujoco::validate(o);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->parameter, "mujoco.timestep");

  o = ModelOptions{};
  o.servo_damping_ratio = 3;
  e = mujoco::validate(o);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->message(), "mujoco.servo_damping_ratio = 3: must be finite and in [0.3, 2]");

  o = ModelOptions{};
  o.contact_time_constant = 0.001;  // below 2 timesteps
  e = mujoco::validate(o);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->parameter, "mujoco.contact_time_constant");

  o = ModelOptions{};
  o.torque_scale = 20;
  e = mujoco::validate(o);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->parameter, "mujoco.torque_scale");
  EXPECT_NE(e->allowed.find("[0.1, 10]"), std::string::npos) << e->message();

  o = ModelOptions{};
  o.beam = mujoco::BeamOptions{};
  o.beam->length = std::nan("");
  e = mujoco::validate(o);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->parameter, "mujoco.beam.length");
  EXPECT_EQ(e->value, "nan");
}

TEST(MujocoModel, BrokenMjcfGivesMujocosMessage) {
  auto m = mujoco::loadMjcf(
      "<mujoco><worldbody><body><joint type=\"nonsense\"/></body>"
      "</worldbody></mujoco>");
  ASSERT_FALSE(m);
  EXPECT_EQ(m.error().parameter, "mujoco.model");
  EXPECT_NE(m.error().allowed.find("nonsense"), std::string::npos) << m.error().message();
}

TEST(MujocoModel, TheDocsTablesOfTheOptionsAreTheirDeclarations) {
  std::ifstream in(RSTEP_SOURCE_DIR "/docs/simulation.md");
  std::ostringstream docs;
  docs << in.rdbuf();
  int tables = 0;
  mujoco::forEachDeclaredOptions([&](const auto& options, std::string_view prefix,
                                     std::string_view meaning) {
    ++tables;
    EXPECT_NE(docs.str().find(config::declaredTable(options, prefix, meaning)), std::string::npos)
        << "regenerate the table of " << meaning
        << " in docs/simulation.md: rstep config --markdown";
  });
  EXPECT_EQ(tables, 8);
}

TEST(MujocoModel, TheBeamAndThePendulumAreCheckedByTheirDeclarations) {
  ModelOptions o;
  o.beam = mujoco::BeamOptions{};
  o.beam->center_world.y() = 11;
  auto e = mujoco::validate(o);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->message(),
            "mujoco.beam.center_world = (0.15, 11): must be finite and in [-10, 10] (m)");
  o = ModelOptions{};
  o.pendulum = mujoco::PendulumOptions{};
  o.pendulum->radius = 0.3;
  e = mujoco::validate(o);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->message(), "mujoco.pendulum.radius = 0.3: must be finite and in [0.005, 0.2] (m)");
}

}  // namespace
}  // namespace rstep::test
