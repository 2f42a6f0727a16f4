// The declarations' ranges and their wording: every refusal of a declared field reads
// "<name> = <value>: must be finite and <range> (<unit>; <note>)".
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "rstep/core/common/parameter_declaration.hpp"
#include "rstep/core/engine/walking_engine.hpp"

namespace rstep {
namespace {

TEST(ParameterDeclaration, RangesHoldTheirValuesAndRefuseNonFinite) {
  EXPECT_TRUE(Range::positive().contains(1e-300));
  EXPECT_FALSE(Range::positive().contains(0.0));
  EXPECT_TRUE(Range::nonNegative().contains(0.0));
  EXPECT_TRUE(Range::closed(0, 1).contains(1.0));
  EXPECT_FALSE(Range::leftOpen(0, 1).contains(0.0));
  EXPECT_TRUE(Range::leftOpen(0, 1).contains(1.0));
  EXPECT_FALSE(Range::open(0, 1).contains(1.0));
  EXPECT_FALSE(Range::finite().contains(std::nan("")));
  EXPECT_FALSE(Range::finite().contains(INFINITY));
}

TEST(ParameterDeclaration, RefusalsNameTheValueTheRangeAndTheUnit) {
  EXPECT_EQ(checkNumber("a.b", -1, Range::closed(0.05, 2), "s")->message(),
            "a.b = -1: must be finite and in [0.05, 2] (s)");
  EXPECT_EQ(checkNumber("a.b", 0, Range::positive(), "m")->message(),
            "a.b = 0: must be finite and > 0 (m)");
  EXPECT_EQ(checkNumber("a.b", 2, Range::leftOpen(0, 1.5, "upper bound pi/2"), "rad")->message(),
            "a.b = 2: must be finite and in (0, 1.5] (rad; upper bound pi/2)");
  EXPECT_EQ(checkNumber("a.n", 0, Range::closed(1, 16), "steps", true)->message(),
            "a.n = 0: must be an integer in 1..16 (steps)");
  EXPECT_EQ(checkNumber("a.n", -1, Range::nonNegative(), "frames", true)->message(),
            "a.n = -1: must be an integer >= 0 (frames)");
  EXPECT_EQ(checkNumber("a.r", 1.5, Range::closed(0, 1), "")->message(),
            "a.r = 1.5: must be finite and in [0, 1]");
  EXPECT_FALSE(checkNumber("a.b", 0.5, Range::closed(0, 1), ""));
}

// A struct of each kind of field, declared as the library's are.
enum class Mode : unsigned char { kA, kB };
constexpr std::array<std::string_view, 2> kModeNames{"a", "b"};
struct Example {
  double x = 1;
  int n = 2;
  std::array<double, 2> list{0.5, 0.5};
  Mode mode = Mode::kA;
};
template <class V>
void visit(Example& p, V& v) {
  v.number({"x", "m", Range::positive(), "a length"}, p.x);
  v.integer({"n", "", Range::closed(1, 3), "a count"}, p.n);
  v.numbers({"list", "", Range::closed(0, 1), "shares"}, numbersOf(p.list));
  v.choice("mode", "a mode", p.mode, kModeNames);
}

TEST(ParameterDeclaration, TheCheckVisitorNamesTheFirstRefusedFieldWithItsPrefix) {
  Example e;
  EXPECT_FALSE(checkDeclared(e, "part"));
  e.list[1] = 2;
  EXPECT_EQ(checkDeclared(e, "part")->message(), "part.list[1] = 2: must be finite and in [0, 1]");
  e.n = 0;  // the earlier field is reported first
  EXPECT_EQ(checkDeclared(e, "part")->parameter, "part.n");
  e = Example{};
  e.mode = static_cast<Mode>(5);
  EXPECT_EQ(checkDeclared(e, "part")->message(), "part.mode = 5: must be one of a, b");
}

// The kinds the robot description uses: a point, an optional number, a repeated section.
struct Part {
  Eigen::Vector3d at = Eigen::Vector3d::Zero();
  std::optional<double> limit;
};
struct Body {
  std::string name = "body";
  std::array<Part, 2> parts{};
};
constexpr std::array<std::string_view, 2> kPartNames{"first", "second"};
template <class V>
void visit(Part& p, V& v) {
  v.point({"at", "m", Range::closed(-1, 1), "a point"}, numbersOf(p.at));
  v.optionalNumber({"limit", "N m", Range::positive(), "a limit"}, p.limit);
}
template <class V>
void visit(Body& b, V& v) {
  v.text("name", "a name", b.name);
  visitEach(v, "parts", "the parts", kPartNames, "<part>",
            [&](std::size_t i) { visit(b.parts[i], v); });
}

/// Records the dotted name of every section the visitor enters.
struct SectionNames {
  template <class F>
  void section(std::string_view key, std::string_view, F&& f) {
    path.emplace_back(key);
    std::string name;
    for (const std::string& part : path) name.append(name.empty() ? "" : ".").append(part);
    names.push_back(name);
    f();
    path.pop_back();
  }
  void point(const Field&, Numbers) {}
  void optionalNumber(const Field&, std::optional<double>&) {}
  void text(std::string_view, std::string_view, std::string&) {}
  std::vector<std::string> path;
  std::vector<std::string> names;
};

TEST(ParameterDeclaration, ARepeatedSectionIsASectionPerName) {
  Body b;
  SectionNames visitor;
  visit(b, visitor);
  EXPECT_EQ(visitor.names, (std::vector<std::string>{"parts", "parts.first", "parts.second"}));
}

TEST(ParameterDeclaration, PointsAreRefusedWholeAndAbsentOptionalsPass) {
  Body b;
  EXPECT_FALSE(checkDeclared(b, ""));
  b.parts[1].at.y() = 2;
  EXPECT_EQ(checkDeclared(b, "")->message(),
            "parts.second.at = (0, 2, 0): must be finite and in [-1, 1] (m)");
  b = Body{};
  b.parts[0].limit = 0;
  EXPECT_EQ(checkDeclared(b, "body")->message(),
            "body.parts.first.limit = 0: must be finite and > 0 (N m)");
  b.parts[0].limit.reset();
  EXPECT_FALSE(checkDeclared(b, "body"));
}

TEST(ParameterDeclaration, DiagonalsAreVisitedInPlace) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Constant(7.0);
  Numbers d = diagonalOf(m);
  ASSERT_EQ(d.size, 3);
  d[0] = 1;
  d[1] = 2;
  d[2] = 3;
  EXPECT_EQ(m(0, 0), 1);
  EXPECT_EQ(m(1, 1), 2);
  EXPECT_EQ(m(2, 2), 3);
  EXPECT_EQ(m(0, 1), 7);  // off-diagonal untouched
}

TEST(ParameterDeclaration, TheLibraryDefaultsPassEveryDeclaredRange) {
  EXPECT_FALSE(checkDeclared(EngineParameters{}, ""));
  EXPECT_FALSE(validate(EngineParameters{}));
}

}  // namespace
}  // namespace rstep
