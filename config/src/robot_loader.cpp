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

namespace rstep::config {
namespace {

// Thrown by the parser on the first problem, caught in parseRobotDescription: the loader runs
// at initialisation only, where exceptions are fine; nothing escapes this file.
struct Failure {
  Error error;
};

std::string dotted(const std::string& prefix, std::string_view key) {
  std::string out = prefix;
  if (!out.empty()) out += '.';
  out += key;
  return out;
}

class Source {
 public:
  explicit Source(std::string_view name) : name_(name) {}

  /// "<source> line N" for a node read from the text.
  [[nodiscard]] std::string where(const YAML::Node& node) const {
    const YAML::Mark mark = node.Mark();
    if (mark.is_null() || mark.line < 0) return name_;
    return name_ + " line " + std::to_string(mark.line + 1);
  }

  /// The scalar (or a short form of the node) and where it is, for messages.
  [[nodiscard]] std::string shown(const YAML::Node& node) const {
    std::string text;
    if (node.IsScalar()) {
      text = "'" + node.Scalar() + "'";
    } else if (node.IsSequence()) {
      text = "a list of " + std::to_string(node.size());
    } else if (node.IsMap()) {
      text = "a map";
    } else {
      text = "(empty)";
    }
    return text + " (" + where(node) + ")";
  }

 private:
  std::string name_;
};

/// Reads one YAML map; remembers the keys read so that finish() can refuse unknown ones.
class MapReader {
 public:
  MapReader(const Source& source, YAML::Node node, std::string name)
      : source_(source), node_(std::move(node)), name_(std::move(name)) {
    if (!node_.IsMap()) {
      throw Failure{Error{name_.empty() ? "file" : name_, source_.shown(node_),
                          "must be a map of keys (docs/robot.md)"}};
    }
  }

  [[nodiscard]] const std::string& name() const { return name_; }

  /// The value of a required key.
  YAML::Node required(std::string_view key, std::string_view what) {
    seen_.emplace_back(key);
    const YAML::Node& map = node_;  // const: a lookup must never insert
    YAML::Node child = map[std::string(key)];
    if (!child.IsDefined()) {
      const std::string parent = name_.empty() ? "the top level" : name_;
      throw Failure{Error{dotted(name_, key), "(missing)",
                          "required: " + std::string(what) + "; missing from " + parent + " (" +
                              source_.where(node_) + ")"}};
    }
    return child;
  }

  /// The value of an optional key (undefined if absent).
  YAML::Node optional(std::string_view key) {
    seen_.emplace_back(key);
    const YAML::Node& map = node_;
    return map[std::string(key)];
  }

  MapReader map(std::string_view key) {
    return MapReader(source_, required(key, "a map"), dotted(name_, key));
  }

  double number(std::string_view key, std::string_view unit) {
    return toNumber(required(key, "a number (" + std::string(unit) + ")"), dotted(name_, key),
                    unit);
  }

  std::optional<double> optionalNumber(std::string_view key, std::string_view unit) {
    const YAML::Node child = optional(key);
    if (!child.IsDefined()) return std::nullopt;
    return toNumber(child, dotted(name_, key), unit);
  }

  template <int N>
  Eigen::Matrix<double, N, 1> vector(std::string_view key, std::string_view unit) {
    const std::string what =
        "a list of " + std::to_string(N) + " numbers (" + std::string(unit) + ")";
    const YAML::Node child = required(key, what);
    const std::string name = dotted(name_, key);
    if (!child.IsSequence() || child.size() != static_cast<std::size_t>(N)) {
      throw Failure{Error{name, source_.shown(child), "must be " + what}};
    }
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) {
      v[i] =
          toNumber(child[static_cast<std::size_t>(i)], name + "[" + std::to_string(i) + "]", unit);
    }
    return v;
  }

  std::string text(std::string_view key) {
    const YAML::Node child = required(key, "a text");
    if (!child.IsScalar()) {
      throw Failure{Error{dotted(name_, key), source_.shown(child), "must be a text"}};
    }
    return child.Scalar();
  }

  /// Refuses keys that were not read.
  void finish() const {
    for (const auto& entry : node_) {
      const std::string key = entry.first.Scalar();
      bool known = false;
      for (const std::string& s : seen_) known = known || s == key;
      if (known) continue;
      std::string allowed = "unknown key; allowed here: ";
      for (std::size_t i = 0; i < seen_.size(); ++i) allowed += (i ? ", " : "") + seen_[i];
      throw Failure{Error{dotted(name_, key), "(" + source_.where(entry.first) + ")", allowed}};
    }
  }

 private:
  double toNumber(const YAML::Node& node, const std::string& name, std::string_view unit) const {
    if (node.IsScalar()) {
      std::string text = node.Scalar();
      if (!text.empty() && text.front() == '+') text.erase(0, 1);
      double value = 0;
      const char* end = text.data() + text.size();
      const auto [ptr, ec] = std::from_chars(text.data(), end, value);
      if (ec == std::errc() && ptr == end && !text.empty()) return value;
    }
    throw Failure{Error{name, source_.shown(node), "must be a number (" + std::string(unit) + ")"}};
  }

  const Source& source_;
  YAML::Node node_;
  std::string name_;
  std::vector<std::string> seen_;
};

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

/// The node of a dotted name (as far as it exists), for the line of a validation error.
// (YAML::Node assignment writes through to the referenced node: reset() rebinds instead.)
YAML::Node nodeOf(const YAML::Node& root, const std::string& name) {
  YAML::Node node;
  node.reset(root);
  std::size_t begin = 0;
  while (begin < name.size()) {
    std::size_t end = name.find('.', begin);
    if (end == std::string::npos) end = name.size();
    const std::string key = name.substr(begin, end - begin);
    const YAML::Node& map = node;
    if (!map.IsMap() || !map[key].IsDefined()) break;
    node.reset(map[key]);
    begin = end + 1;
  }
  return node;
}

}  // namespace

Expected<RobotDescription> parseRobotDescription(std::string_view yaml, std::string_view source) {
  const Source src(source);
  YAML::Node root;
  try {
    root.reset(YAML::Load(std::string(yaml)));
  } catch (const YAML::Exception& e) {
    std::string where(source);
    if (!e.mark.is_null()) {
      where += " line " + std::to_string(e.mark.line + 1) + ", column " +
               std::to_string(e.mark.column + 1);
    }
    return Error{"file", where, "must be valid YAML (" + e.msg + ")"};
  }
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
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int code = errno;
    return Error{"file", path.string(),
                 std::string("must be a readable file (") +
                     (code ? std::strerror(code) : "cannot open") + ")"};
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return Error{"file", path.string(), "must be a readable file (read error)"};
  return parseRobotDescription(text.str(), path.string());
}

}  // namespace rstep::config
