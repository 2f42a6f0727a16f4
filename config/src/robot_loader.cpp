#include "rstep/config/robot_loader.hpp"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "yaml_reader.hpp"

namespace rstep::config {
namespace {

using detail::dotted;
using detail::Failure;
using detail::MapReader;
using detail::nodeOf;
using detail::Source;

LinkMass readLink(MapReader m) {
  LinkMass link;
  link.mass = m.number("mass", "kg");
  link.com = m.vector<3>("com", "m, link frame");
  m.finish();
  return link;
}

JointDescription readJoint(MapReader m) {
  JointDescription joint;
  joint.axis = m.vector<3>("axis", "unit vector");
  joint.min = m.number("min", "rad");
  joint.max = m.number("max", "rad");
  joint.max_torque = m.optionalNumber("max_torque", "N m");
  joint.max_speed = m.optionalNumber("max_speed", "rad/s");
  joint.stall_torque = m.optionalNumber("stall_torque", "N m");
  m.finish();
  return joint;
}

template <std::size_t N>
void readJointsAndLinks(MapReader& chain, const std::array<std::string_view, N>& joint_names,
                        const std::array<std::string_view, N>& link_names,
                        std::array<JointDescription, N>& joints, std::array<LinkMass, N>& links) {
  MapReader joint_map = chain.map("joints");
  for (std::size_t i = 0; i < N; ++i) joints[i] = readJoint(joint_map.map(joint_names[i]));
  joint_map.finish();
  MapReader link_map = chain.map("links");
  for (std::size_t i = 0; i < N; ++i) links[i] = readLink(link_map.map(link_names[i]));
  link_map.finish();
}

RobotDescription readDescription(MapReader root) {
  RobotDescription d;
  d.name = root.text("name");
  d.control_period = root.number("control_period", "s");
  d.encoder_resolution = root.number("encoder_resolution", "rad");
  d.torso = readLink(root.map("torso"));

  MapReader legs = root.map("legs");
  d.legs.hip_offset = legs.vector<3>("hip_offset", "m, torso frame");
  d.legs.thigh_length = legs.number("thigh_length", "m");
  d.legs.tibia_length = legs.number("tibia_length", "m");
  d.legs.foot_height = legs.number("foot_height", "m");
  readJointsAndLinks(legs, kLegJointNames, kLegLinkNames, d.legs.joints, d.legs.links);
  legs.finish();

  MapReader arms = root.map("arms");
  d.arms.shoulder_offset = arms.vector<3>("shoulder_offset", "m, torso frame");
  d.arms.upper_arm_length = arms.number("upper_arm_length", "m");
  d.arms.elbow_offset_y = arms.number("elbow_offset_y", "m");
  d.arms.lower_arm_length = arms.number("lower_arm_length", "m");
  d.arms.hand_offset = arms.vector<3>("hand_offset", "m");
  readJointsAndLinks(arms, kArmJointNames, kArmLinkNames, d.arms.joints, d.arms.links);
  arms.finish();

  MapReader head = root.map("head");
  d.head.neck_offset = head.vector<3>("neck_offset", "m, torso frame");
  readJointsAndLinks(head, kHeadJointNames, kHeadLinkNames, d.head.joints, d.head.links);
  head.finish();

  MapReader feet = root.map("feet");
  MapReader outline = feet.map("outline");
  d.feet.outline.front = outline.number("front", "m");
  d.feet.outline.back = outline.number("back", "m");
  d.feet.outline.inner = outline.number("inner", "m");
  d.feet.outline.outer = outline.number("outer", "m");
  outline.finish();
  MapReader fsr = feet.map("fsr");
  for (std::size_t i = 0; i < kFsrCount; ++i) {
    d.feet.fsr[i] = fsr.vector<2>(kFsrNames[i], "m, left sole frame");
  }
  fsr.finish();
  feet.finish();

  MapReader imu = root.map("imu");
  d.imu.position = imu.vector<3>("position", "m, torso frame");
  d.imu.accelerometer_range = imu.number("accelerometer_range", "m/s^2");
  d.imu.gyroscope_range = imu.number("gyroscope_range", "rad/s");
  imu.finish();

  root.finish();
  return d;
}

}  // namespace

Expected<RobotDescription> parseRobotDescription(std::string_view yaml, std::string_view source) {
  const Source src(source);
  YAML::Node root;
  if (auto e = detail::loadYaml(yaml, source, root)) return *e;
  try {
    RobotDescription description = readDescription(MapReader(src, root, ""));
    if (auto e = validate(description)) {
      e->value += " (" + src.where(nodeOf(root, e->parameter)) + ")";
      return *e;
    }
    return description;
  } catch (const Failure& failure) {
    return failure.error;
  } catch (const YAML::Exception& e) {
    return Error{"file", std::string(source),
                 "could not be read as a robot description (" + e.msg + ")"};
  }
}

Expected<RobotDescription> loadRobotDescription(const std::filesystem::path& path) {
  auto text = detail::readTextFile(path);
  if (!text) return text.error();
  return parseRobotDescription(*text, path.string());
}

}  // namespace rstep::config
