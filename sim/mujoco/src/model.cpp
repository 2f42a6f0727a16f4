#include "rstep/mujoco/model.hpp"

#include <mujoco/mujoco.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <numbers>
#include <sstream>
#include <string_view>
#include <utility>
#include <vector>

#include "rstep/core/robot/nao_kinematics.hpp"

namespace rstep::mujoco {
namespace {

using Eigen::Vector3d;

/// Exact decimal text of a double (MJCF is parsed with strtod: 17 digits round-trip).
std::string num(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

std::string vec(const Vector3d& v) { return num(v.x()) + " " + num(v.y()) + " " + num(v.z()); }

/// Diagonal inertia of a uniform box of full sides `size` and mass `mass`.
Vector3d boxInertia(double mass, const Vector3d& size) {
  const Vector3d s2 = size.cwiseProduct(size);
  return mass / 12.0 * Vector3d(s2.y() + s2.z(), s2.x() + s2.z(), s2.x() + s2.y());
}

// Collision classes: robot geoms collide with the floor, the beam and the pendulum, never with
// each other (contype 1, conaffinity 0 against the environment's contype 0, conaffinity 1).
constexpr const char* kRobotGeom = R"( contype="1" conaffinity="0")";
constexpr const char* kWorldGeom = R"( contype="0" conaffinity="1")";

class Writer {
 public:
  Writer(const RobotDescription& d, const ModelOptions& o, const JointServos& servos)
      : d_(d), o_(o), servos_(servos) {}

  std::string write() {
    out_ << "<mujoco model=\"rstep_nao\">\n";
    // autolimits: MuJoCo 2.2.2 refuses a joint range without it.
    out_ << "  <compiler angle=\"radian\" autolimits=\"true\"/>\n";
    // Euler treats joint damping implicitly, which is what the servo damping needs; the
    // velocity servos' gain needs the implicit integrator (it treats actuator damping so).
    const bool velocity = o_.servo == ServoModel::kVelocity;
    out_ << "  <option timestep=\"" << num(o_.timestep)
         << "\" gravity=\"0 0 -9.80665\" integrator=\"" << (velocity ? "implicit" : "Euler")
         << "\" cone=\"pyramidal\""
            " solver=\"Newton\" iterations=\"50\" tolerance=\"1e-10\"/>\n";
    // 2.2.2 has fixed-size contact buffers: their sizes must be set explicitly.
    out_ << "  <size njmax=\"1000\" nconmax=\"200\"/>\n";
    out_ << "  <visual><global offwidth=\"1920\" offheight=\"1080\"/></visual>\n";
    out_ << "  <default>\n"
         << "    <joint damping=\"" << num(o_.damping) << "\" armature=\"" << num(o_.armature)
         << "\" frictionloss=\"" << num(o_.frictionloss) << "\"/>\n"
         << "    <geom rgba=\"0.85 0.85 0.9 1\" friction=\"" << num(o_.foot_friction)
         << " 0.005 0.0001\" solref=\"" << num(o_.contact_time_constant) << " "
         << num(o_.contact_damping_ratio) << "\"/>\n"
         << "    <site size=\"0.004\" rgba=\"1 0.2 0.2 1\"/>\n"
         << "  </default>\n";
    out_ << "  <asset>\n"
            "    <texture name=\"grid\" type=\"2d\" builtin=\"checker\" width=\"512\" "
            "height=\"512\" rgb1=\"0.3 0.35 0.4\" rgb2=\"0.4 0.45 0.5\"/>\n"
            "    <material name=\"grid\" texture=\"grid\" texrepeat=\"8 8\" reflectance=\"0.1\"/>\n"
            "  </asset>\n";
    out_ << "  <worldbody>\n";
    out_ << "    <light name=\"sun\" pos=\"0 0 3\" dir=\"0 0 -1\" directional=\"true\"/>\n";
    out_ << "    <geom name=\"floor\" type=\"plane\" size=\"10 10 0.1\" material=\"grid\""
         << kWorldGeom << "/>\n";
    if (o_.beam) writeBeam(*o_.beam);
    writeRobot();
    if (o_.pendulum) writePendulum(*o_.pendulum);
    out_ << "  </worldbody>\n";
    writeEquality();
    writeActuators();
    writeSensors();
    out_ << "</mujoco>\n";
    return out_.str();
  }

 private:
  void writeBeam(const BeamOptions& b) {
    // The bar's axis is world y rotated by yaw; it lies on the floor.
    const double half = 0.5 * b.width;
    out_ << "    <geom name=\"beam\" type=\"box\" size=\"" << num(half) << " "
         << num(0.5 * b.length) << " " << num(half) << "\" pos=\"" << num(b.center_world.x()) << " "
         << num(b.center_world.y()) << " " << num(half) << "\" euler=\"0 0 " << num(b.yaw)
         << "\" rgba=\"0.8 0.5 0.2 1\"" << kWorldGeom << "/>\n";
  }

  void writePendulum(const PendulumOptions& p) {
    // A mocap pivot (placed at release), a hinge about the pivot's y axis, the bob at -z.
    out_ << "    <body name=\"pendulum_pivot\" mocap=\"true\" pos=\"0 3 " << num(p.length + 1.0)
         << "\">\n"
         << "      <body name=\"pendulum\">\n"
         << "        <joint name=\"pendulum_hinge\" type=\"hinge\" axis=\"0 1 0\" damping=\"0\""
            " armature=\"0\" frictionloss=\"0\"/>\n"
         << "        <inertial pos=\"0 0 " << num(-p.length) << "\" mass=\"" << num(p.mass)
         << "\" diaginertia=\"" << vec(Vector3d::Constant(0.4 * p.mass * p.radius * p.radius))
         << "\"/>\n"
         << "        <geom name=\"pendulum_rod\" type=\"capsule\" fromto=\"0 0 0 0 0 "
         << num(-p.length + p.radius)
         << "\" size=\"0.004\" contype=\"0\" conaffinity=\"0\""
            " mass=\"0\" rgba=\"0.3 0.3 0.3 1\"/>\n"
         << "        <geom name=\"pendulum_bob\" type=\"sphere\" size=\"" << num(p.radius)
         << "\" pos=\"0 0 " << num(-p.length) << "\" friction=\"0.3 0.005 0.0001\""
         << " rgba=\"0.8 0.1 0.1 1\"" << kWorldGeom << "/>\n"
         << "      </body>\n"
         << "    </body>\n";
  }

  void inertial(std::string_view link, const LinkMass& m, int indent) {
    const Vector3d inertia = boxInertia(m.mass, linkBoxSize(link));
    out_ << std::string(static_cast<std::size_t>(indent), ' ') << "<inertial pos=\"" << vec(m.com)
         << "\" mass=\"" << num(m.mass) << "\" diaginertia=\"" << vec(inertia) << "\"/>\n";
  }

  void joint(std::string_view name, const JointDescription& j, int indent) {
    out_ << std::string(static_cast<std::size_t>(indent), ' ') << "<joint name=\"" << name
         << "\" type=\"hinge\" axis=\"" << vec(j.axis.normalized()) << "\" range=\"" << num(j.min)
         << " " << num(j.max) << "\"";
    if (o_.servo != ServoModel::kPosition) {
      for (std::size_t i = 0; i < kJointCount; ++i) {
        if (kJointNames[i] == name) out_ << " damping=\"" << num(servos_[i].damping) << "\"";
      }
    }
    out_ << "/>\n";
  }

  void open(const std::string& name, const Vector3d& pos, int indent) {
    out_ << std::string(static_cast<std::size_t>(indent), ' ') << "<body name=\"" << name
         << "\" pos=\"" << vec(pos) << "\">\n";
  }
  void close(int indent) {
    out_ << std::string(static_cast<std::size_t>(indent), ' ') << "</body>\n";
  }

  void capsule(const Vector3d& from, const Vector3d& to, double radius, int indent) {
    out_ << std::string(static_cast<std::size_t>(indent), ' ') << "<geom type=\"capsule\" fromto=\""
         << vec(from) << " " << vec(to) << "\" size=\"" << num(radius) << "\" mass=\"0\""
         << kRobotGeom << "/>\n";
  }
  void box(const std::string& name, const Vector3d& center, const Vector3d& half, int indent,
           const char* extra = "") {
    out_ << std::string(static_cast<std::size_t>(indent), ' ') << "<geom";
    if (!name.empty()) out_ << " name=\"" << name << "\"";
    out_ << " type=\"box\" pos=\"" << vec(center) << "\" size=\"" << vec(half) << "\" mass=\"0\""
         << extra << kRobotGeom << "/>\n";
  }

  void writeRobot() {
    const auto& t = d_.torso;
    open("torso", Vector3d::Zero(), 4);  // reset() places it
    out_ << "      <freejoint name=\"root\"/>\n";
    inertial("torso", t, 6);
    box("torso_geom", kTorsoBoxCenter, kTorsoBoxHalf, 6);
    out_ << "      <site name=\"imu\" pos=\"" << vec(d_.imu.position) << "\"/>\n";
    // Head.
    const HeadDescription& h = d_.head;
    open("neck", h.neck_offset, 6);
    joint(kJointNames[index(Joint::kHeadYaw)], h.joints[index(HeadJoint::kHeadYaw)], 8);
    inertial("neck", h.links[index(HeadJoint::kHeadYaw)], 8);
    open("head", Vector3d::Zero(), 8);
    joint(kJointNames[index(Joint::kHeadPitch)], h.joints[index(HeadJoint::kHeadPitch)], 10);
    inertial("head", h.links[index(HeadJoint::kHeadPitch)], 10);
    out_ << "          <geom name=\"head_geom\" type=\"sphere\" pos=\"0 0 0.055\" size=\"0.065\""
            " mass=\"0\""
         << kRobotGeom << "/>\n";
    close(8);
    close(6);
    for (const Side side : {Side::kLeft, Side::kRight}) writeLeg(side);
    for (const Side side : {Side::kLeft, Side::kRight}) writeArm(side);
    close(4);
  }

  static std::string prefix(Side side) { return side == Side::kLeft ? "L_" : "R_"; }

  /// A serial chain of bodies from the torso: body i at offsets[i] in body i-1, with joint i
  /// and link i (right side mirrored); `geoms(link, indent)` adds the link's geoms.
  template <std::size_t N, class JointOf, class Geoms>
  void writeChain(Side side, const std::array<Vector3d, N>& offsets,
                  const std::array<JointDescription, N>& joints,
                  const std::array<LinkMass, N>& links,
                  const std::array<std::string_view, N>& link_names, JointOf joint_of,
                  Geoms geoms) {
    const bool right = side == Side::kRight;
    int indent = 6;
    for (std::size_t i = 0; i < N; ++i) {
      open(prefix(side) + std::string(link_names[i]), offsets[i], indent);
      indent += 2;
      joint(kJointNames[index(joint_of(i))], right ? mirrored(joints[i]) : joints[i], indent);
      inertial(link_names[i], right ? mirrored(links[i]) : links[i], indent);
      geoms(link_names[i], indent);
    }
    for (std::size_t i = 0; i < N; ++i) {
      indent -= 2;
      close(indent);
    }
  }

  void writeLeg(Side side) {
    const LegDescription& leg = d_.legs;
    const Vector3d hip = side == Side::kRight ? mirrored(leg.hip_offset) : leg.hip_offset;
    const std::array<Vector3d, kLegJointCount> offsets{hip,
                                                       Vector3d::Zero(),
                                                       Vector3d::Zero(),
                                                       Vector3d(0, 0, -leg.thigh_length),
                                                       Vector3d(0, 0, -leg.tibia_length),
                                                       Vector3d::Zero()};
    const auto joint_of = [&](std::size_t i) {
      return rstep::joint(side, static_cast<LegJoint>(i));
    };
    writeChain(side, offsets, leg.joints, leg.links, kLegLinkNames, joint_of,
               [&](std::string_view link, int indent) {
                 if (link == "thigh") {
                   capsule(Vector3d(0, 0, -0.02), Vector3d(0, 0, -leg.thigh_length + 0.02), 0.03,
                           indent);
                 } else if (link == "tibia") {
                   capsule(Vector3d(0, 0, -0.015), Vector3d(0, 0, -leg.tibia_length + 0.03), 0.027,
                           indent);
                 } else if (link == "foot") {
                   writeFoot(side, indent);
                 }
               });
  }

  void writeFoot(Side side, int indent) {
    const bool right = side == Side::kRight;
    const FootOutline& f = d_.feet.outline;
    const double h = d_.legs.foot_height;
    const std::string pad(static_cast<std::size_t>(indent), ' ');
    // The sole: a box of the real outline, kSoleThickness thick, its bottom face at the sole.
    const double y_center = 0.5 * (f.outer - f.inner) * (right ? -1.0 : 1.0);
    const Vector3d center(0.5 * (f.front - f.back), y_center, -h + 0.5 * kSoleThickness);
    const Vector3d half(0.5 * (f.front + f.back), 0.5 * (f.outer + f.inner), 0.5 * kSoleThickness);
    box(prefix(side) + "sole_geom", center, half, indent, " rgba=\"0.3 0.3 0.35 1\"");
    out_ << pad << "<site name=\"" << prefix(side) << "sole\" pos=\"0 0 " << num(-h)
         << "\" size=\"0.003\"/>\n";
    for (std::size_t k = 0; k < kFsrCount; ++k) {
      const Eigen::Vector2d r = right ? mirrored(d_.feet.fsr[k]) : d_.feet.fsr[k];
      out_ << pad << "<site name=\"" << prefix(side) << "fsr_" << kFsrNames[k] << "\" pos=\""
           << num(r.x()) << " " << num(r.y()) << " " << num(-h) << "\" rgba=\"0.2 0.8 0.2 1\"/>\n";
    }
  }

  void writeArm(Side side) {
    const ArmDescription& arm = d_.arms;
    const auto place = [&](const Vector3d& v) { return side == Side::kRight ? mirrored(v) : v; };
    const Vector3d elbow = place(Vector3d(arm.upper_arm_length, arm.elbow_offset_y, 0));
    const std::array<Vector3d, kArmJointCount> offsets{place(arm.shoulder_offset), Vector3d::Zero(),
                                                       elbow, Vector3d::Zero(),
                                                       Vector3d(arm.lower_arm_length, 0, 0)};
    const auto joint_of = [&](std::size_t i) {
      return rstep::joint(side, static_cast<ArmJoint>(i));
    };
    writeChain(side, offsets, arm.joints, arm.links, kArmLinkNames, joint_of,
               [&](std::string_view link, int indent) {
                 if (link == "biceps") {
                   capsule(Vector3d(0.01, 0, 0), elbow - Vector3d(0.01, 0, 0), 0.025, indent);
                 } else if (link == "forearm") {
                   capsule(Vector3d::Zero(), Vector3d(arm.lower_arm_length, 0, 0), 0.022, indent);
                 } else if (link == "hand") {
                   capsule(Vector3d::Zero(), place(arm.hand_offset), 0.02, indent);
                 }
               });
  }

  void writeEquality() {
    // One motor drives both HipYawPitch joints: RHipYawPitch = 0 + 1 * LHipYawPitch.
    out_ << "  <equality>\n"
            "    <joint name=\"hip_yaw_pitch_coupling\" joint1=\"RHipYawPitch\""
            " joint2=\"LHipYawPitch\" polycoef=\"0 1 0 0 0\" solref=\"0.005 1\"/>\n"
            "  </equality>\n";
  }

  void writeActuators() {
    out_ << "  <actuator>\n";
    for (std::size_t i = 0; i < kJointCount; ++i) {
      const Joint jt = static_cast<Joint>(i);
      if (jt == Joint::kLHand || jt == Joint::kRHand || jt == Joint::kRHipYawPitch) continue;
      const JointDescription j = jointOf(jt);
      const double torque = servos_[i].torque_limit;
      // A velocity servo's control is the target speed (NaoSimulation computes it).
      if (o_.servo == ServoModel::kVelocity) {
        out_ << "    <velocity name=\"" << kJointNames[i] << "\" joint=\"" << kJointNames[i]
             << "\" kv=\"" << num(o_.velocity_servo_damping) << "\"";
      } else {
        out_ << "    <position name=\"" << kJointNames[i] << "\" joint=\"" << kJointNames[i]
             << "\" kp=\"" << num(servos_[i].kp) << "\" ctrlrange=\"" << num(j.min) << " "
             << num(j.max) << "\"";
      }
      out_ << " forcerange=\"" << num(-torque) << " " << num(torque) << "\"/>\n";
    }
    out_ << "  </actuator>\n";
  }

  /// The description of any joint (right side mirrored).
  JointDescription jointOf(Joint jt) const {
    for (const Side side : {Side::kLeft, Side::kRight}) {
      const bool right = side == Side::kRight;
      for (std::size_t i = 0; i < kLegJointCount; ++i) {
        if (rstep::joint(side, static_cast<LegJoint>(i)) == jt) {
          return right ? mirrored(d_.legs.joints[i]) : d_.legs.joints[i];
        }
      }
      for (std::size_t i = 0; i < kArmJointCount; ++i) {
        if (rstep::joint(side, static_cast<ArmJoint>(i)) == jt) {
          return right ? mirrored(d_.arms.joints[i]) : d_.arms.joints[i];
        }
      }
    }
    return jt == Joint::kHeadYaw ? d_.head.joints[0] : d_.head.joints[1];
  }

  void writeSensors() {
    out_ << "  <sensor>\n"
            "    <accelerometer name=\"accelerometer\" site=\"imu\"/>\n"
            "    <gyro name=\"gyro\" site=\"imu\"/>\n"
            "    <framequat name=\"orientation\" objtype=\"site\" objname=\"imu\"/>\n"
            "    <subtreelinvel name=\"com_velocity\" body=\"torso\"/>\n"
            "  </sensor>\n";
  }

  static constexpr double kSoleThickness = 0.015;

  const RobotDescription& d_;
  const ModelOptions& o_;
  const JointServos& servos_;
  std::ostringstream out_;
};

}  // namespace

Vector3d linkBoxSize(std::string_view link) {
  // Outer sizes of the Nao's links (rounded, from its public drawings): full x, y, z [m].
  if (link == "torso") return {0.10, 0.14, 0.18};
  if (link == "neck") return {0.03, 0.03, 0.06};
  if (link == "head") return {0.13, 0.13, 0.13};
  if (link == "pelvis") return {0.04, 0.04, 0.04};
  if (link == "hip") return {0.05, 0.05, 0.05};
  if (link == "thigh") return {0.06, 0.06, 0.10};
  if (link == "tibia") return {0.055, 0.055, 0.10};
  if (link == "ankle") return {0.04, 0.04, 0.04};
  if (link == "foot") return {0.16, 0.09, 0.04};
  if (link == "shoulder") return {0.04, 0.04, 0.04};
  if (link == "biceps") return {0.10, 0.05, 0.05};
  if (link == "elbow") return {0.04, 0.04, 0.04};
  if (link == "forearm") return {0.06, 0.045, 0.045};
  if (link == "hand") return {0.07, 0.04, 0.04};
  return {0.05, 0.05, 0.05};
}

std::optional<Error> validate(const ModelOptions& o) {
  if (auto e = checkDeclared(o, "mujoco")) return e;
  if (o.beam) {
    if (auto e = checkDeclared(*o.beam, "mujoco.beam")) return e;
  }
  if (o.pendulum) return checkDeclared(*o.pendulum, "mujoco.pendulum");
  return std::nullopt;
}

namespace {

/// The description of a joint by its index (right side mirrored), and whether it is a leg
/// pitch joint (HipPitch, KneePitch, AnklePitch: the 130.85 gear).
struct MotorOf {
  const JointDescription* joint = nullptr;
  bool pitch = false;
};

MotorOf motorOf(const RobotDescription& d, Joint jt) {
  for (const Side side : {Side::kLeft, Side::kRight}) {
    for (std::size_t i = 0; i < kLegJointCount; ++i) {
      if (rstep::joint(side, static_cast<LegJoint>(i)) != jt) continue;
      const auto lj = static_cast<LegJoint>(i);
      return {&d.legs.joints[i], lj == LegJoint::kHipPitch || lj == LegJoint::kKneePitch ||
                                     lj == LegJoint::kAnklePitch};
    }
  }
  return {};
}

/// q'' = a (target - q) - b q' fitted by least squares to a joint's response to a step of its
/// target, the torso held in the air without gravity, the other joints holding theirs.
struct Response {
  double a = 0;  ///< [1/s^2]
  double b = 0;  ///< [1/s]
};

Response identify(const mjModel* m, mjData* d, int joint, int actuator) {
  constexpr double kStep = 0.05;      // [rad]: far from every torque limit
  constexpr double kDuration = 0.25;  // [s]
  mj_resetData(m, d);
  const int qa = m->jnt_qposadr[joint];
  const int va = m->jnt_dofadr[joint];
  Eigen::Matrix2d normal = Eigen::Matrix2d::Zero();
  Eigen::Vector2d rhs = Eigen::Vector2d::Zero();
  const int steps = static_cast<int>(std::lround(kDuration / m->opt.timestep));
  for (int k = 0; k < steps; ++k) {
    for (int i = 0; i < 7; ++i) d->qpos[i] = (i == 2 || i == 3) ? 1.0 : 0.0;
    for (int i = 0; i < 6; ++i) d->qvel[i] = 0;
    d->ctrl[actuator] = kStep;
    mj_forward(m, d);
    const Eigen::Vector2d x(kStep - d->qpos[qa], -d->qvel[va]);
    normal += x * x.transpose();
    rhs += x * d->qacc[va];
    mj_step(m, d);
  }
  const Eigen::Vector2d ab = normal.ldlt().solve(rhs);
  return {ab(0), ab(1)};
}

/// kSecondOrder's fit. The joint's inertia I = kp / a of the identified response; kp = I / T^2
/// and the damping corrected until the response is the target's (a = 1 / T^2, b = 2 zeta / T):
/// a few rounds, as the joints' gains interact. Leg joints are fitted on the left leg and
/// mirrored; arm and head joints take the mass matrix's diagonal (links + armature).
JointServos fitSecondOrder(const RobotDescription& d, const ModelOptions& o) {
  ModelOptions base = o;
  base.servo = ServoModel::kPosition;
  base.beam.reset();
  base.pendulum.reset();
  JointServos servos{};
  for (JointServo& s : servos) s = JointServo{base.kp, base.damping, 1e3, 0.0};
  auto model = loadMjcf(Writer(d, base, servos).write());
  if (!model) return servos;  // cannot happen for a validated description and options
  mjModel* m = model->get();
  m->opt.gravity[2] = 0;
  DataPtr data = makeData(m);
  mj_forward(m, data.get());  // qpos0: the zero pose; computes qM
  const double t = o.servo_time_constant;
  const auto set = [&](std::size_t i, double kp, double damping) {
    servos[i].kp = kp;
    servos[i].damping = damping;
    const int j = mj_name2id(m, mjOBJ_JOINT, std::string(kJointNames[i]).c_str());
    m->dof_damping[m->jnt_dofadr[j]] = damping;
    const int a = mj_name2id(m, mjOBJ_ACTUATOR, std::string(kJointNames[i]).c_str());
    if (a >= 0) {
      m->actuator_gainprm[a * mjNGAIN] = kp;
      m->actuator_biasprm[a * mjNBIAS + 1] = -kp;
    }
  };
  for (std::size_t i = 0; i < kJointCount; ++i) {
    const int j = mj_name2id(m, mjOBJ_JOINT, std::string(kJointNames[i]).c_str());
    if (j < 0) continue;
    const double inertia = data->qM[m->dof_Madr[m->jnt_dofadr[j]]];
    servos[i].inertia = inertia;
    set(i, inertia / (t * t), 2 * o.servo_damping_ratio * inertia / t);
  }
  const std::size_t l_hyp = index(Joint::kLHipYawPitch);
  const std::size_t r_hyp = index(Joint::kRHipYawPitch);
  set(l_hyp, (servos[l_hyp].inertia + servos[r_hyp].inertia) / (t * t), servos[l_hyp].damping);
  for (int round = 0; round < 4; ++round) {
    for (std::size_t k = 0; k < kLegJointCount; ++k) {
      const std::size_t left = index(rstep::joint(Side::kLeft, static_cast<LegJoint>(k)));
      const std::size_t right = index(rstep::joint(Side::kRight, static_cast<LegJoint>(k)));
      const int j = mj_name2id(m, mjOBJ_JOINT, std::string(kJointNames[left]).c_str());
      const int a = mj_name2id(m, mjOBJ_ACTUATOR, std::string(kJointNames[left]).c_str());
      const Response r = identify(m, data.get(), j, a);
      const double inertia = servos[left].kp / r.a;
      const double kp = inertia / (t * t);
      // The damping the response lacks (or has too much of), in torque per speed.
      const double correction = (2 * o.servo_damping_ratio / t - r.b) * inertia;
      const double share = left == l_hyp ? 0.5 : 1.0;  // one motor, two joints
      for (const std::size_t i : {left, right}) {
        servos[i].inertia = inertia * share;
        const double damping = std::max(0.0, servos[i].damping + share * correction);
        set(i, i == r_hyp ? 0.0 : kp, damping);
      }
    }
  }
  return servos;
}

/// fitSecondOrder, computed once per description and options (it simulates).
JointServos fittedSecondOrder(const RobotDescription& d, const ModelOptions& o) {
  static std::mutex mutex;
  static std::vector<std::pair<std::string, JointServos>> cache;
  ModelOptions key_options = o;
  key_options.beam.reset();
  key_options.pendulum.reset();
  JointServos none{};
  const std::string key = Writer(d, key_options, none).write() + num(o.servo_time_constant) +
                          num(o.servo_damping_ratio);
  const std::lock_guard<std::mutex> lock(mutex);
  for (const auto& [k, servos] : cache) {
    if (k == key) return servos;
  }
  cache.emplace_back(key, fitSecondOrder(d, o));
  return cache.back().second;
}

}  // namespace

JointServos jointServos(const RobotDescription& d, const ModelOptions& o) {
  JointServos servos{};
  if (o.servo == ServoModel::kSecondOrder) servos = fittedSecondOrder(d, o);
  for (std::size_t i = 0; i < kJointCount; ++i) {
    const MotorOf motor = motorOf(d, static_cast<Joint>(i));
    const JointDescription* j = motor.joint;
    JointServo& s = servos[i];
    switch (o.servo) {
      case ServoModel::kPosition:
        s.kp = o.kp;
        s.damping = o.damping;
        s.torque_limit =
            j && j->max_torque ? *j->max_torque * o.torque_scale : o.arm_head_max_torque;
        break;
      case ServoModel::kSecondOrder:
        s.torque_limit = j && j->stall_torque ? o.stiffness * *j->stall_torque
                         : j && j->max_torque ? *j->max_torque * o.torque_scale
                                              : o.arm_head_max_torque;
        break;
      case ServoModel::kVelocity:
        s.kp = o.velocity_servo_gain * o.velocity_servo_damping;
        s.damping = o.damping;
        s.torque_limit = !j            ? o.arm_head_max_torque
                         : motor.pitch ? o.velocity_servo_pitch_cap
                                       : o.velocity_servo_roll_cap;
        break;
    }
  }
  return servos;
}

std::string naoMjcf(const RobotDescription& description, const ModelOptions& options) {
  const JointServos servos = jointServos(description, options);
  return Writer(description, options, servos).write();
}

void ModelDeleter::operator()(mjModel_* model) const noexcept { mj_deleteModel(model); }
void DataDeleter::operator()(mjData_* data) const noexcept { mj_deleteData(data); }

Expected<ModelPtr> loadMjcf(const std::string& xml) {
  // mjVFS holds 2000 file names of 1000 bytes in 2.2.2: on the heap, not the stack.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  constexpr const char* kName = "rstep_nao.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), kName, static_cast<int>(xml.size())) != 0) {
    return Error{"mujoco.model", "(virtual file)", "could not be created"};
  }
  const int file = mj_findFileVFS(vfs.get(), kName);
  std::memcpy(vfs->filedata[file], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* model = mj_loadXML(kName, vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (model == nullptr) {
    return Error{"mujoco.model", "(generated MJCF)",
                 std::string("MuJoCo ") + mj_versionString() + " refused it: " + error};
  }
  return ModelPtr(model);
}

DataPtr makeData(const mjModel_* model) { return DataPtr(mj_makeData(model)); }

}  // namespace rstep::mujoco
