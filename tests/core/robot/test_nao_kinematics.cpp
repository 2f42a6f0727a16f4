// Nao kinematics: forward kinematics and the CoM against an independent chain built here from
// the Nao's public figures, mirror symmetry, inverse kinematics round trips over the walking
// workspace, the shared HipYawPitch of the two-leg solution, clamping and reporting.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "kinematics_test_support.hpp"

namespace rstep {
namespace {

using Eigen::AngleAxisd;
using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Translation3d;
using Eigen::Vector3d;
using test::naoV5;
using test::naoV5Kinematics;
using test::pose;

constexpr double kExact = 1e-9;  // FK(IK) tolerance [m] and [rad]
constexpr Side kSides[] = {Side::kLeft, Side::kRight};

// --- An independent reference chain --------------------------------------------------------
//
// Built from the description's left figures and the Nao's convention for the right side
// (right HipYawPitch axis (0, 0.7071, 0.7071); every other right joint keeps its axis), with
// Eigen transforms composed one by one, without the library's mirroring code.

Vector3d rightOf(const Vector3d& v) { return {v.x(), -v.y(), v.z()}; }

Vector3d referenceAxis(Side side, const JointDescription& left, bool hip_yaw_pitch) {
  if (side == Side::kRight && hip_yaw_pitch) return Vector3d(0, 1, 1).normalized();
  return left.axis.normalized();
}

struct ReferenceLink {
  Isometry3d frame;  // link frame in the torso frame
  LinkMass mass;     // CoM in the link frame
};

/// Frames of the six leg links, then the sole frame.
std::array<ReferenceLink, 7> referenceLeg(Side side, const LegAngles& q) {
  const LegDescription& leg = naoV5().legs;
  const bool right = side == Side::kRight;
  const Vector3d offsets[6] = {right ? rightOf(leg.hip_offset) : leg.hip_offset,
                               Vector3d::Zero(),
                               Vector3d::Zero(),
                               {0, 0, -leg.thigh_length},
                               {0, 0, -leg.tibia_length},
                               Vector3d::Zero()};
  std::array<ReferenceLink, 7> links{};
  Isometry3d t = Isometry3d::Identity();
  for (std::size_t i = 0; i < 6; ++i) {
    const Vector3d axis = referenceAxis(side, leg.joints[i], i == 0);
    t = t * Translation3d(offsets[i]) * AngleAxisd(q[i], axis);
    LinkMass m = leg.links[i];
    if (right) m.com = rightOf(m.com);
    links[i] = {t, m};
  }
  links[6] = {t * Translation3d(0, 0, -leg.foot_height), {}};
  return links;
}

Isometry3d referenceSole(Side side, const LegAngles& q) { return referenceLeg(side, q)[6].frame; }

Vector3d referenceCom(const JointAngles& q) {
  const RobotDescription& d = naoV5();
  Vector3d moment = d.torso.mass * d.torso.com;
  double mass = d.torso.mass;
  const auto add = [&](const Isometry3d& frame, const LinkMass& link) {
    moment += link.mass * (frame * link.com);
    mass += link.mass;
  };
  // Head: HeadYaw about z at the neck, HeadPitch about y.
  Isometry3d t = Isometry3d::Identity();
  for (std::size_t i = 0; i < 2; ++i) {
    const Vector3d offset = i == 0 ? d.head.neck_offset : Vector3d::Zero();
    t = t * Translation3d(offset) *
        AngleAxisd(q[index(joint(static_cast<HeadJoint>(i)))], d.head.joints[i].axis.normalized());
    add(t, d.head.links[i]);
  }
  for (const Side side : kSides) {
    const bool right = side == Side::kRight;
    const std::array<ReferenceLink, 7> leg = referenceLeg(side, legAngles(q, side));
    for (std::size_t i = 0; i < 6; ++i) add(leg[i].frame, leg[i].mass);
    // Arm: every right joint keeps the left axis (all are pure x, y or z axes).
    const ArmDescription& arm = d.arms;
    const Vector3d offsets[5] = {arm.shoulder_offset,
                                 Vector3d::Zero(),
                                 {arm.upper_arm_length, arm.elbow_offset_y, 0},
                                 Vector3d::Zero(),
                                 {arm.lower_arm_length, 0, 0}};
    t = Isometry3d::Identity();
    for (std::size_t i = 0; i < 5; ++i) {
      const Vector3d offset = right ? rightOf(offsets[i]) : offsets[i];
      t = t * Translation3d(offset) *
          AngleAxisd(q[index(joint(side, static_cast<ArmJoint>(i)))], arm.joints[i].axis);
      LinkMass m = arm.links[i];
      if (right) m.com = rightOf(m.com);
      add(t, m);
    }
  }
  return moment / mass;
}

// --- Sampling -------------------------------------------------------------------------------

double uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

/// Random angles of one leg within its joint ranges.
LegAngles randomLegAngles(Side side, std::mt19937& rng) {
  const NaoKinematics& k = naoV5Kinematics();
  LegAngles q{};
  for (std::size_t i = 0; i < kLegJointCount; ++i) {
    const JointDescription& j = k.legJoint(side, static_cast<LegJoint>(i));
    q[i] = uniform(rng, j.min, j.max);
  }
  return q;
}

/// Random angles of every joint within its range (hands 0).
JointAngles randomJointAngles(std::mt19937& rng) {
  JointAngles q{};
  const RobotDescription& d = naoV5();
  for (const Side side : kSides) {
    setLegAngles(q, side, randomLegAngles(side, rng));
    for (std::size_t i = 0; i < kArmJointCount; ++i) {
      const JointDescription j =
          side == Side::kLeft ? d.arms.joints[i] : mirrored(d.arms.joints[i]);
      q[index(joint(side, static_cast<ArmJoint>(i)))] = uniform(rng, j.min, j.max);
    }
  }
  for (std::size_t i = 0; i < kHeadJointCount; ++i) {
    const JointDescription& j = d.head.joints[i];
    q[index(joint(static_cast<HeadJoint>(i)))] = uniform(rng, j.min, j.max);
  }
  return q;
}

Matrix3d randomRotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0, 1);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  q.normalize();
  return q.toRotationMatrix();
}

void expectWithinLimits(Side side, const LegIkResult& r) {
  const NaoKinematics& k = naoV5Kinematics();
  for (std::size_t i = 0; i < kLegJointCount; ++i) {
    const JointDescription& j = k.legJoint(side, static_cast<LegJoint>(i));
    ASSERT_TRUE(std::isfinite(r.angles[i]));
    EXPECT_GE(r.angles[i], j.min) << kLegJointNames[i];
    EXPECT_LE(r.angles[i], j.max) << kLegJointNames[i];
    if (r.isClamped(static_cast<LegJoint>(i))) {
      EXPECT_TRUE(r.angles[i] == j.min || r.angles[i] == j.max) << kLegJointNames[i];
    }
  }
}

/// The reported errors are those of the returned angles.
void expectReportedErrors(Side side, const Isometry3d& target, const LegIkResult& r) {
  const Isometry3d achieved = naoV5Kinematics().soleInTorso(side, r.angles);
  EXPECT_NEAR(r.position_error, (achieved.translation() - target.translation()).norm(), 1e-12);
  EXPECT_NEAR(r.orientation_error, test::angleBetween(achieved.linear(), target.linear()), 1e-7);
}

// --- Forward kinematics ---------------------------------------------------------------------

TEST(NaoForwardKinematics, ZeroPose) {
  // The Nao's leg chain: the sole is 0.085 + 0.100 + 0.1029 + 0.04519 m below the torso origin.
  const NaoKinematics& k = naoV5Kinematics();
  for (const Side side : kSides) {
    const double y = side == Side::kLeft ? 0.05 : -0.05;
    const Isometry3d sole = k.soleInTorso(side, LegAngles{});
    EXPECT_NEAR((sole.translation() - Vector3d(0, y, -0.33309)).norm(), 0, 1e-15);
    EXPECT_NEAR((sole.linear() - Matrix3d::Identity()).norm(), 0, 1e-15);
    const Isometry3d ankle = k.ankleInTorso(side, LegAngles{});
    EXPECT_NEAR((ankle.translation() - Vector3d(0, y, -0.2879)).norm(), 0, 1e-15);
  }
}

TEST(NaoForwardKinematics, MatchesTheReferenceChain) {
  const NaoKinematics& k = naoV5Kinematics();
  std::mt19937 rng(11);
  for (int n = 0; n < 500; ++n) {
    for (const Side side : kSides) {
      const LegAngles q = randomLegAngles(side, rng);
      const Isometry3d sole = k.soleInTorso(side, q);
      const Isometry3d expected = referenceSole(side, q);
      ASSERT_LT((sole.matrix() - expected.matrix()).norm(), 1e-14);
    }
  }
}

TEST(NaoForwardKinematics, HipYawPitchTurnsAboutNaoMdsAxis) {
  const NaoKinematics& k = naoV5Kinematics();
  for (const Side side : kSides) {
    const Vector3d axis =
        side == Side::kLeft ? Vector3d(0, 1, -1).normalized() : Vector3d(0, 1, 1).normalized();
    const Vector3d hip = k.hipInTorso(side);
    const Vector3d sole0 = k.soleInTorso(side, LegAngles{}).translation();
    for (const double q0 : {-1.0, -0.3, 0.4, 0.7}) {
      const Isometry3d sole = k.soleInTorso(side, LegAngles{q0, 0, 0, 0, 0, 0});
      const AngleAxisd rotation(q0, axis);
      EXPECT_LT((sole.translation() - (hip + rotation * (sole0 - hip))).norm(), 1e-15);
      EXPECT_LT((sole.linear() - rotation.toRotationMatrix()).norm(), 1e-15);
    }
  }
}

TEST(NaoForwardKinematics, RightLegIsTheMirrorImage) {
  // The Nao convention: the right roll angles change sign, pitch and HipYawPitch do not.
  const NaoKinematics& k = naoV5Kinematics();
  const Matrix3d m = Vector3d(1, -1, 1).asDiagonal();
  std::mt19937 rng(12);
  for (int n = 0; n < 200; ++n) {
    const LegAngles q = randomLegAngles(Side::kLeft, rng);
    const LegAngles q_right{q[0], -q[1], q[2], q[3], q[4], -q[5]};
    const Isometry3d left = k.soleInTorso(Side::kLeft, q);
    const Isometry3d right = k.soleInTorso(Side::kRight, q_right);
    ASSERT_LT((right.translation() - m * left.translation()).norm(), 1e-15);
    ASSERT_LT((right.linear() - m * left.linear() * m).norm(), 1e-15);
  }
}

TEST(NaoCentreOfMass, MatchesTheReferenceSumOverAllLinks) {
  const NaoKinematics& k = naoV5Kinematics();
  std::mt19937 rng(13);
  for (int n = 0; n < 200; ++n) {
    const JointAngles q = randomJointAngles(rng);
    ASSERT_LT((k.comInTorso(q) - referenceCom(q)).norm(), 1e-15);
  }
}

TEST(NaoCentreOfMass, SymmetricPoseHasNoLateralOffset) {
  const NaoKinematics& k = naoV5Kinematics();
  JointAngles q{};
  setLegAngles(q, Side::kLeft, {0.1, 0.05, -0.4, 0.9, -0.5, -0.05});
  setLegAngles(q, Side::kRight, {0.1, -0.05, -0.4, 0.9, -0.5, 0.05});
  q[index(Joint::kLShoulderPitch)] = q[index(Joint::kRShoulderPitch)] = 1.4;
  q[index(Joint::kLShoulderRoll)] = 0.2;
  q[index(Joint::kRShoulderRoll)] = -0.2;
  EXPECT_NEAR(k.comInTorso(q).y(), 0, 1e-16);
  // Bent knees and hanging arms lower the CoM over the sole (about 0.2975 m with straight
  // legs; the paper walks at 0.26 m).
  const double height =
      k.comInTorso(q).z() - k.soleInTorso(Side::kLeft, legAngles(q, Side::kLeft)).translation().z();
  EXPECT_LT(height, 0.2975);
  EXPECT_GT(height, 0.2);
}

TEST(NaoKinematics, JointOrderHelpers) {
  EXPECT_EQ(kJointNames[index(joint(Side::kRight, LegJoint::kKneePitch))], "RKneePitch");
  EXPECT_EQ(kJointNames[index(joint(Side::kLeft, LegJoint::kHipYawPitch))], "LHipYawPitch");
  EXPECT_EQ(kJointNames[index(joint(Side::kLeft, ArmJoint::kWristYaw))], "LWristYaw");
  EXPECT_EQ(kJointNames[index(joint(Side::kRight, ArmJoint::kShoulderPitch))], "RShoulderPitch");
  EXPECT_EQ(kJointNames[index(joint(HeadJoint::kHeadPitch))], "HeadPitch");
  JointAngles q{};
  setLegAngles(q, Side::kRight, {1, 2, 3, 4, 5, 6});
  EXPECT_EQ(q[index(Joint::kRHipYawPitch)], 1);
  EXPECT_EQ(q[index(Joint::kRAnkleRoll)], 6);
  EXPECT_EQ(legAngles(q, Side::kRight)[index(LegJoint::kAnklePitch)], 5);
  EXPECT_EQ(legAngles(q, Side::kLeft), LegAngles{});
}

// --- Inverse kinematics of one leg ----------------------------------------------------------

TEST(NaoLegIk, RoundTripOverTheWalkingWorkspace) {
  // Feet within +-6/3/1.5 cm of the nominal stance (x, y, z), yaw +-0.3 rad, roll and pitch
  // +-0.05 rad: all reachable, FK(IK(pose)) = pose.
  const NaoKinematics& k = naoV5Kinematics();
  test::PoseBox box;
  box.max_yaw = 0.3;
  box.max_tilt = 0.05;
  std::mt19937 rng(21);
  for (const Side side : kSides) {
    for (int n = 0; n < 5000; ++n) {
      const Isometry3d target = box.sample(side, rng);
      const LegIkResult r = k.solveLeg(side, target);
      ASSERT_TRUE(r.reachable()) << "clamped " << int(r.clamped) << " n " << n;
      const Isometry3d achieved = k.soleInTorso(side, r.angles);
      ASSERT_LT((achieved.translation() - target.translation()).norm(), kExact);
      ASSERT_LT(test::angleBetween(achieved.linear(), target.linear()), kExact);
      ASSERT_LT(r.position_error, kExact);
      ASSERT_LT(r.orientation_error, kExact);
    }
  }
}

TEST(NaoLegIk, WideWorkspaceIsReachedOrReported) {
  // Yaw +-0.5 rad, roll and pitch +-0.1 rad: some inward yaws combined with large tilts or
  // feet far back need more HipYawPitch, HipPitch or AnkleRoll than the Nao has. Every pose is
  // either reached exactly or reported as clamped; more than 99 % are reached.
  const NaoKinematics& k = naoV5Kinematics();
  const test::PoseBox box;
  std::mt19937 rng(22);
  for (const Side side : kSides) {
    int reached = 0;
    const int samples = 5000;
    for (int n = 0; n < samples; ++n) {
      const Isometry3d target = box.sample(side, rng);
      const LegIkResult r = k.solveLeg(side, target);
      expectWithinLimits(side, r);
      expectReportedErrors(side, target, r);
      EXPECT_FALSE(r.out_of_reach);
      if (r.reachable()) {
        ++reached;
        ASSERT_LT(r.position_error, kExact);
        ASSERT_LT(r.orientation_error, kExact);
      } else {
        EXPECT_NE(r.clamped, 0);
      }
    }
    EXPECT_GT(reached, samples * 99 / 100);
  }
}

TEST(NaoLegIk, RecoversTheJointAngles) {
  // Angles within the ranges, knee bent, hip above the ankle (the walking branch): IK(FK(q))
  // gives q back, so the closed form picks the Nao's solution.
  const NaoKinematics& k = naoV5Kinematics();
  const double l1 = naoV5().legs.thigh_length;
  const double l2 = naoV5().legs.tibia_length;
  std::mt19937 rng(23);
  int tested = 0;
  while (tested < 2000) {
    const Side side = kSides[tested % 2];
    LegAngles q = randomLegAngles(side, rng);
    if (q[3] < 0.05) continue;
    // In the leg plane the ankle is below the hip, and seen from the foot the hip is above
    // the ankle (u_z > 0 in the header's derivation).
    const double below = l1 * std::cos(q[2]) + l2 * std::cos(q[2] + q[3]);
    const double wx = -l1 * std::sin(q[3]);
    const double wz = l1 * std::cos(q[3]) + l2;
    const double uz = std::sin(q[4]) * wx + std::cos(q[4]) * wz;
    if (below < 0.02 || uz < 0.02) continue;
    ++tested;
    const LegIkResult r = k.solveLeg(side, k.soleInTorso(side, q));
    ASSERT_TRUE(r.reachable());
    for (std::size_t i = 0; i < kLegJointCount; ++i) {
      ASSERT_NEAR(r.angles[i], q[i], 1e-8) << kLegJointNames[i] << " sample " << tested;
    }
  }
}

TEST(NaoLegIk, OutOfReachIsClampedTowardsTheTarget) {
  const NaoKinematics& k = naoV5Kinematics();
  const double reach = naoV5().legs.thigh_length + naoV5().legs.tibia_length;
  const double h = naoV5().legs.foot_height;
  for (const Side side : kSides) {
    const Vector3d hip = k.hipInTorso(side);
    // Straight down, 5 cm too far: the leg stretches (knee 0, not a limit clamp), the sole
    // orientation is exact and the sole stops 5 cm short.
    const Isometry3d target =
        pose(hip + Vector3d(0.02, 0, -(reach + h + 0.05)), Matrix3d::Identity());
    const LegIkResult r = k.solveLeg(side, target);
    EXPECT_TRUE(r.out_of_reach);
    EXPECT_FALSE(r.reachable());
    EXPECT_EQ(r.angles[index(LegJoint::kKneePitch)], 0);
    const double distance = (target.translation() + Vector3d(0, 0, h) - hip).norm();
    EXPECT_NEAR(r.position_error, distance - reach, 1e-12);
    EXPECT_LT(r.orientation_error, 1e-12);
    expectWithinLimits(side, r);
    expectReportedErrors(side, target, r);
  }
}

TEST(NaoLegIk, TooCloseIsClampedAndReported) {
  const NaoKinematics& k = naoV5Kinematics();
  const double h = naoV5().legs.foot_height;
  for (const Side side : kSides) {
    // The ankle on the hip point (distance 0 < |l1 - l2|), and nearly so.
    for (const double below : {0.0, 0.001, 0.02}) {
      const Isometry3d target =
          pose(k.hipInTorso(side) + Vector3d(0, 0, -below - h), Matrix3d::Identity());
      const LegIkResult r = k.solveLeg(side, target);
      EXPECT_FALSE(r.reachable());
      EXPECT_TRUE(r.isClamped(LegJoint::kKneePitch));
      expectWithinLimits(side, r);
      expectReportedErrors(side, target, r);
    }
  }
}

TEST(NaoLegIk, AnyPoseGivesAnglesWithinTheLimits) {
  // Positions anywhere within 0.5 m of the hip, any orientation: never NaN, always within the
  // ranges, the reported errors are those of the returned angles, exact whenever reachable.
  const NaoKinematics& k = naoV5Kinematics();
  std::mt19937 rng(24);
  for (int n = 0; n < 4000; ++n) {
    const Side side = kSides[n % 2];
    const Vector3d p =
        k.hipInTorso(side) +
        Vector3d(uniform(rng, -0.5, 0.5), uniform(rng, -0.5, 0.5), uniform(rng, -0.5, 0.5));
    const Isometry3d target = pose(p, randomRotation(rng));
    const LegIkResult r = k.solveLeg(side, target);
    expectWithinLimits(side, r);
    expectReportedErrors(side, target, r);
    ASSERT_TRUE(std::isfinite(r.position_error) && std::isfinite(r.orientation_error));
    if (r.reachable()) {
      EXPECT_LT(r.position_error, kExact);
      EXPECT_LT(r.orientation_error, kExact);
    }
  }
}

TEST(NaoLegIk, NonFiniteTargetIsRefused) {
  const NaoKinematics& k = naoV5Kinematics();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const Side side : kSides) {
    for (const Isometry3d& target : {pose(Vector3d(nan, 0.05, -0.3), Matrix3d::Identity()),
                                     pose(Vector3d(0, inf, -0.3), Matrix3d::Identity()),
                                     pose(Vector3d(0, 0.05, -0.3), Matrix3d::Constant(nan))}) {
      const LegIkResult r = k.solveLeg(side, target);
      EXPECT_TRUE(r.invalid_target);
      EXPECT_FALSE(r.reachable());
      EXPECT_EQ(r.angles, LegAngles{});
    }
    const LegIkResult r =
        k.solveLegWithHipYawPitch(side, pose(Vector3d(0, 0.05, -0.3), Matrix3d::Identity()), nan);
    EXPECT_TRUE(r.invalid_target);
    EXPECT_EQ(r.angles, LegAngles{});
  }
}

// --- Both legs, one HipYawPitch -------------------------------------------------------------

TEST(NaoLegsIk, SwingLegReusesTheSupportHipYawPitch) {
  // Independent targets for both feet (different yaws): the support leg is exact, the swing
  // leg shares its HipYawPitch, reaches its position and sole normal exactly, and reports the
  // remaining yaw error.
  const NaoKinematics& k = naoV5Kinematics();
  test::PoseBox box;
  box.max_yaw = 0.3;
  box.max_tilt = 0.05;
  std::mt19937 rng(31);
  int with_yaw_error = 0;
  for (int n = 0; n < 3000; ++n) {
    const Side support = kSides[n % 2];
    const Side swing = other(support);
    const Isometry3d left = box.sample(Side::kLeft, rng);
    const Isometry3d right = box.sample(Side::kRight, rng);
    const Isometry3d& swing_target = swing == Side::kLeft ? left : right;
    const LegsIkResult r = k.solveLegs(support, left, right);
    EXPECT_EQ(r.support, support);
    ASSERT_TRUE(r[support].reachable());
    EXPECT_FALSE(r[support].hip_yaw_pitch_given);
    EXPECT_LT(r[support].position_error, kExact);
    EXPECT_LT(r[support].orientation_error, kExact);

    const LegIkResult& s = r[swing];
    EXPECT_TRUE(s.hip_yaw_pitch_given);
    ASSERT_EQ(s.angles[index(LegJoint::kHipYawPitch)],
              r[support].angles[index(LegJoint::kHipYawPitch)]);
    expectWithinLimits(swing, s);
    expectReportedErrors(swing, swing_target, s);
    if (!s.reachable()) continue;  // a swing angle hit its range (rare in this box)
    const Isometry3d achieved = k.soleInTorso(swing, s.angles);
    ASSERT_LT((achieved.translation() - swing_target.translation()).norm(), kExact);
    const Vector3d normal = achieved.linear().col(2);
    const Vector3d wanted = swing_target.linear().col(2);
    ASSERT_LT(std::atan2(normal.cross(wanted).norm(), normal.dot(wanted)), kExact);
    with_yaw_error += s.orientation_error > 1e-3 ? 1 : 0;

    JointAngles q{};
    r.writeTo(q);
    EXPECT_EQ(q[index(Joint::kLHipYawPitch)], q[index(Joint::kRHipYawPitch)]);
    EXPECT_EQ(legAngles(q, swing), s.angles);
  }
  EXPECT_GT(with_yaw_error, 1000);  // independent yaws cannot all be met with one motor
}

TEST(NaoLegsIk, MirroredTargetsAreBothExact) {
  // Feet placed and turned symmetrically need the same HipYawPitch: nothing is lost.
  const NaoKinematics& k = naoV5Kinematics();
  const Matrix3d m = Vector3d(1, -1, 1).asDiagonal();
  test::PoseBox box;
  box.max_yaw = 0.3;
  box.max_tilt = 0.05;
  std::mt19937 rng(32);
  for (int n = 0; n < 1000; ++n) {
    const Isometry3d left = box.sample(Side::kLeft, rng);
    const Isometry3d right = pose(m * left.translation(), m * left.linear() * m);
    const LegsIkResult r = k.solveLegs(kSides[n % 2], left, right);
    for (const Side side : kSides) {
      ASSERT_TRUE(r[side].reachable());
      ASSERT_LT(r[side].position_error, kExact);
      ASSERT_LT(r[side].orientation_error, kExact);
    }
  }
}

TEST(NaoLegsIk, ClampedSupportHipYawPitchIsWhatTheSwingLegUses) {
  const NaoKinematics& k = naoV5Kinematics();
  // Left foot turned inwards by 1 rad: beyond the HipYawPitch range (max 0.740718).
  const Isometry3d left = pose(Vector3d(0, 0.05, -0.29), test::yawPitchRoll(-1.0, 0, 0));
  const Isometry3d right = pose(Vector3d(0.02, -0.05, -0.29), test::yawPitchRoll(0.2, 0, 0));
  const LegsIkResult r = k.solveLegs(Side::kLeft, left, right);
  EXPECT_TRUE(r[Side::kLeft].isClamped(LegJoint::kHipYawPitch));
  EXPECT_FALSE(r[Side::kLeft].reachable());
  EXPECT_EQ(r[Side::kLeft].angles[0], 0.740718);
  EXPECT_EQ(r[Side::kRight].angles[0], 0.740718);
  EXPECT_FALSE(r[Side::kRight].isClamped(LegJoint::kHipYawPitch));
  // With the HipYawPitch clamped, the other five angles are solved again for it: the support
  // foot still reaches its position, with the yaw error it cannot avoid.
  EXPECT_LT(r[Side::kLeft].position_error, kExact);
  EXPECT_GT(r[Side::kLeft].orientation_error, 0.1);
  EXPECT_LT(r[Side::kRight].position_error, kExact);
}

TEST(NaoLegsIk, ImposedHipYawPitchOutOfRangeIsClamped) {
  const NaoKinematics& k = naoV5Kinematics();
  const Isometry3d target = pose(Vector3d(0, -0.05, -0.29), Matrix3d::Identity());
  const LegIkResult r = k.solveLegWithHipYawPitch(Side::kRight, target, -2.0);
  EXPECT_TRUE(r.isClamped(LegJoint::kHipYawPitch));
  EXPECT_EQ(r.angles[0], -1.14529);
  expectWithinLimits(Side::kRight, r);
  expectReportedErrors(Side::kRight, target, r);
}

}  // namespace
}  // namespace rstep
