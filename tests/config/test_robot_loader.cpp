// The robot description's loader and writer: errors for bad files named by the key as the file
// spells it, every declared key refused under its own name, the written text reading back as the
// same description, and the docs' tables generated from the declaration.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "kinematics_test_support.hpp"
#include "rstep/config/robot_loader.hpp"

namespace rstep {
namespace {

using test::naoV5;

// --- Loader errors -------------------------------------------------------------------------

/// The Nao V5 text with the first occurrence of `from` replaced by `to` (which must exist).
std::string edited(const std::string& from, const std::string& to) {
  std::string text = test::naoV5Text();
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

/// 1-based line of the first occurrence of `text` in the Nao V5 file.
int lineOf(const std::string& text) {
  const std::string file = test::naoV5Text();
  const std::size_t at = file.find(text);
  EXPECT_NE(at, std::string::npos) << text;
  return 1 + static_cast<int>(std::count(file.begin(), file.begin() + static_cast<long>(at), '\n'));
}

Error errorOf(const std::string& yaml) {
  const auto loaded = config::parseRobotDescription(yaml, "bad.yaml");
  EXPECT_FALSE(loaded);
  return loaded ? Error{} : loaded.error();
}

TEST(RobotLoader, MissingFile) {
  const auto loaded = config::loadRobotDescription("/nonexistent/robot.yaml");
  ASSERT_FALSE(loaded);
  EXPECT_EQ(loaded.error().parameter, "file");
  EXPECT_EQ(loaded.error().value, "/nonexistent/robot.yaml");
  EXPECT_NE(loaded.error().allowed.find("No such file"), std::string::npos)
      << loaded.error().message();
}

TEST(RobotLoader, SyntaxErrorGivesTheLine) {
  const std::string line = "  tibia_length: 0.1029";
  const Error e = errorOf(edited(line, line + ": 2"));  // "a: b: c" is illegal
  EXPECT_EQ(e.parameter, "file");
  EXPECT_EQ(e.value.rfind("bad.yaml line " + std::to_string(lineOf(line)) + ", column ", 0), 0U)
      << e.message();
  EXPECT_NE(e.allowed.find("must be valid YAML"), std::string::npos) << e.message();
}

TEST(RobotLoader, MissingKeyIsNamed) {
  const Error e = errorOf(edited("  thigh_length: 0.100", "  thigh_lengt: 0.100"));
  EXPECT_EQ(e.parameter, "legs.thigh_length") << e.message();
  EXPECT_EQ(e.value, "(missing)");
  EXPECT_NE(e.allowed.find("a number (m)"), std::string::npos) << e.message();
}

TEST(RobotLoader, MissingJointIsNamed) {
  const Error e = errorOf(edited("    KneePitch:", "    Knee:"));
  EXPECT_EQ(e.parameter, "legs.joints.KneePitch") << e.message();
  EXPECT_EQ(e.value, "(missing)");
}

TEST(RobotLoader, WrongTypeIsNamedWithItsLine) {
  const Error e = errorOf(edited("  tibia_length: 0.1029", "  tibia_length: long"));
  EXPECT_EQ(e.parameter, "legs.tibia_length") << e.message();
  EXPECT_EQ(e.value, "'long' (bad.yaml line " + std::to_string(lineOf("  tibia_length")) + ")");
  EXPECT_NE(e.allowed.find("must be a number"), std::string::npos) << e.message();
}

TEST(RobotLoader, WrongVectorLengthIsNamed) {
  const Error e = errorOf(edited("com: [-0.00413, 0, 0.04342]", "com: [-0.00413, 0]"));
  EXPECT_EQ(e.parameter, "torso.com") << e.message();
  EXPECT_NE(e.allowed.find("a list of 3 numbers"), std::string::npos) << e.message();
}

TEST(RobotLoader, MapWhereANumberBelongs) {
  const Error e = errorOf(edited("  foot_height: 0.04519", "  foot_height: {value: 0.04519}"));
  EXPECT_EQ(e.parameter, "legs.foot_height") << e.message();
  EXPECT_NE(e.value.find("a map"), std::string::npos) << e.message();
}

TEST(RobotLoader, NegativeMassIsRefusedByName) {
  const Error e = errorOf(edited("thigh:  {mass: 0.38968", "thigh:  {mass: -0.38968"));
  EXPECT_EQ(e.parameter, "legs.links.thigh.mass") << e.message();
  EXPECT_EQ(e.value.rfind("-0.38968 (bad.yaml line ", 0), 0U) << e.message();
  EXPECT_NE(e.allowed.find("> 0 (kg)"), std::string::npos) << e.message();
}

TEST(RobotLoader, MinAboveMaxIsRefusedByName) {
  const Error e = errorOf(edited("min: -0.379435", "min: 0.9"));
  EXPECT_EQ(e.parameter, "legs.joints.HipRoll.min") << e.message();
  EXPECT_EQ(e.value.rfind("0.9 ", 0), 0U) << e.message();
  EXPECT_NE(e.allowed.find("< max = 0.79046"), std::string::npos) << e.message();
}

TEST(RobotLoader, UnknownKeyIsRefused) {
  const Error e = errorOf(edited("  thigh_length: 0.100", "  thigh_length: 0.100\n  shin: 0.1"));
  EXPECT_EQ(e.parameter, "legs.shin") << e.message();
  EXPECT_NE(e.allowed.find("unknown key"), std::string::npos) << e.message();
  EXPECT_NE(e.allowed.find("thigh_length"), std::string::npos) << e.message();
}

TEST(RobotLoader, LegMotorFiguresAreRequired) {
  const Error e = errorOf(edited(", max_torque: 3.023, max_speed: 6.40, stall_torque: 7.78}", "}"));
  EXPECT_EQ(e.parameter, "legs.joints.HipPitch.max_torque") << e.message();
  EXPECT_EQ(e.value.rfind("(missing)", 0), 0U) << e.message();
}

TEST(RobotLoader, StallTorqueIsOptionalButPositive) {
  auto without = config::parseRobotDescription(edited(", stall_torque: 7.78}", "}"), "ok.yaml");
  ASSERT_TRUE(without) << without.error().message();
  EXPECT_FALSE(without->legs.joints[index(LegJoint::kHipPitch)].stall_torque);
  EXPECT_EQ(*without->legs.joints[index(LegJoint::kKneePitch)].stall_torque, 7.78);
  const Error e = errorOf(edited("stall_torque: 7.78}", "stall_torque: -1}"));
  EXPECT_EQ(e.parameter, "legs.joints.HipPitch.stall_torque") << e.message();
}

TEST(RobotLoader, NotAMap) {
  const Error e = errorOf("- 1\n- 2\n");
  EXPECT_EQ(e.parameter, "file") << e.message();
  EXPECT_NE(e.allowed.find("must be a map"), std::string::npos) << e.message();
}

TEST(RobotLoader, NonFiniteNumberIsRefusedByValidate) {
  const Error e = errorOf(edited("  thigh_length: 0.100", "  thigh_length: nan"));
  EXPECT_EQ(e.parameter, "legs.thigh_length") << e.message();
}

TEST(RobotLoader, ABadValueIsRefusedWithItsKeyValueLineAndRange) {
  const std::string figures = "max: 0.48398, max_torque: 3.023";  // HipPitch's
  const Error e = errorOf(edited(figures, "max: 0.48398, max_torque: -3"));
  EXPECT_EQ(e.message(), "legs.joints.HipPitch.max_torque = -3 (bad.yaml line " +
                             std::to_string(lineOf(figures)) + "): must be finite and > 0 (N m)");
}

TEST(RobotLoader, AJointOutsideMinusPiToPiIsRefused) {
  const Error e = errorOf(edited("max: 2.11255", "max: 4"));
  EXPECT_EQ(e.parameter, "legs.joints.KneePitch.max") << e.message();
  EXPECT_NE(e.allowed.find("in [-3.141592654, 3.141592654] (rad; -pi to pi)"), std::string::npos)
      << e.message();
}

TEST(RobotLoader, TheWrittenDescriptionReadsBackEqual) {
  const std::string text = config::robotDescriptionYaml(naoV5());
  const auto read = config::parseRobotDescription(text, "written.yaml");
  ASSERT_TRUE(read) << read.error().message() << "\n" << text;
  EXPECT_TRUE(*read == naoV5());
  EXPECT_EQ(config::robotDescriptionYaml(*read), text);
  // The absent motor figures of the arms stay absent; a changed value is no longer equal.
  EXPECT_FALSE(read->arms.joints[0].max_torque);
  RobotDescription changed = *read;
  changed.legs.links[index(LegJoint::kKneePitch)].com.z() += 1e-12;
  EXPECT_FALSE(changed == naoV5());
}

TEST(RobotLoader, ANameWithQuotesSurvivesWriting) {
  RobotDescription d = naoV5();
  d.name = "Nao \"blue\": #2 \\ spare";
  const auto read = config::parseRobotDescription(config::robotDescriptionYaml(d));
  ASSERT_TRUE(read) << read.error().message();
  EXPECT_EQ(read->name, d.name);
}

/// Every declared number of a description (a point's first coordinate for a point, the
/// optional ones that are present), with its dotted key and range.
struct DeclaredNumbers {
  struct Entry {
    std::string key;
    double* value;
    Range range;
  };
  template <class F>
  void section(std::string_view key, std::string_view, F&& f) {
    path.emplace_back(key);
    f();
    path.pop_back();
  }
  void number(const Field& f, double& v) { add(f, &v); }
  void point(const Field& f, Numbers v) { add(f, v.data); }
  void optionalNumber(const Field& f, std::optional<double>& v) {
    if (v) add(f, &*v);
  }
  void text(std::string_view, std::string_view, std::string&) {}
  void add(const Field& f, double* v) {
    std::string key;
    for (const std::string& part : path) key.append(part).append(".");
    entries.push_back({key.append(f.key), v, f.range});
  }
  std::vector<std::string> path;
  std::vector<Entry> entries;
};

/// A value outside the range: below its lower bound, else above its upper one, else NaN.
double outside(const Range& r) {
  if (std::isfinite(r.lo)) return r.lo_open ? r.lo : r.lo - 1;
  if (std::isfinite(r.hi)) return r.hi_open ? r.hi : r.hi + 1;
  return std::nan("");
}

TEST(RobotLoader, EveryDeclaredKeyIsRefusedUnderItsOwnName) {
  RobotDescription d = naoV5();
  DeclaredNumbers declared;
  visit(d, declared);
  EXPECT_EQ(declared.entries.size(), 108u);  // every number of data/robots/nao_v5.yaml
  for (const auto& entry : declared.entries) {
    d = naoV5();  // the entries point into d
    *entry.value = outside(entry.range);
    const auto read = config::parseRobotDescription(config::robotDescriptionYaml(d), "w.yaml");
    ASSERT_FALSE(read) << entry.key;
    EXPECT_EQ(read.error().parameter, entry.key) << read.error().message();
    EXPECT_NE(read.error().value.find(formatValue(*entry.value)), std::string::npos)
        << read.error().message();
    EXPECT_NE(read.error().value.find("(w.yaml line "), std::string::npos)
        << read.error().message();
  }
}

TEST(RobotLoader, TheRobotDocsHoldTheGeneratedTables) {
  std::ifstream in(RSTEP_SOURCE_DIR "/docs/robot.md");
  std::ostringstream docs;
  docs << in.rdbuf();
  const std::string tables = config::robotDescriptionMarkdown();
  EXPECT_NE(docs.str().find(tables), std::string::npos)
      << "regenerate the field tables of docs/robot.md: rstep config --markdown\n"
      << tables;
  // One table for all the joints of a chain, every key of the file in one of them.
  EXPECT_NE(tables.find("### `legs.joints.<Joint>`"), std::string::npos);
  EXPECT_NE(tables.find("| `legs.joints.<Joint>.max_torque` |"), std::string::npos);
  EXPECT_EQ(tables.find("HipRoll.min"), std::string::npos);
}

}  // namespace
}  // namespace rstep
