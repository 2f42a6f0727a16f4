// `rstep gains` end to end (app/cmd_gains.cpp): every gain as JSON in full precision, every
// parameter a flag, bad values and flags refused naming them.
#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "cli_support.hpp"

namespace {

using namespace rstep::test;  // NOLINT(google-build-using-namespace): the helpers of cli_support
using rstep::test::rstep;     // hides the namespace rstep for unqualified calls

TEST(CliGains, PrintsEveryGainAsJsonInFullPrecision) {
  const Outcome r = rstep("gains");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = parseJson(r.out);
  ASSERT_EQ(j.kind, Json::kObject);
  const std::vector<std::string> first_six(j.keys.begin(), j.keys.begin() + 6);
  EXPECT_EQ(first_six, (std::vector<std::string>{"Gi", "Gx", "Gd", "L", "Ge", "residual"}));

  // The reference gains of the paper's published example (section VI-A).
  EXPECT_NEAR(j["Gi"].number, -94.215686369793, 1e-9 * 94.215686369793);
  ASSERT_EQ(j["Gx"].items.size(), 3u);
  EXPECT_NEAR(j["Gx"].items[0].number, -3563.7824510997, 1e-9 * 3563.7824510997);
  ASSERT_EQ(j["Gd"].items.size(), 100u);
  EXPECT_NEAR(j["Gd"].items[99].number, 0.5327157772, 1e-8 * 0.5327157772);
  expectRowsOf(j["L"], 3, 2, "L");
  EXPECT_NEAR(j["L"].items[0].items[0].number, 0.631164332, 1e-8);
  expectRowsOf(j["Ge"], 100, 3, "Ge");  // t0 = 2..101
  EXPECT_NEAR(j["Ge"].items[0].items[0].number, 1.0968973877, 1e-9 * 1.0968973877);
  EXPECT_NEAR(j["Ge"].items[99].items[0].number, 6689.8383786, 1e-9 * 6689.8383786);
  EXPECT_LT(j["residual"].number, 1e-12);

  // Full precision: 17 significant digits, so the text reads back as the same double.
  EXPECT_NE(r.out.find("\"Gi\": -94.2156863697"), std::string::npos);
}

TEST(CliGains, EveryParameterIsAFlag) {
  const Outcome r = rstep("gains --preview 50 --g 9.81 --zc 0.3 --dt 0.005 --qe 1 --qx 0 --r 1e-6");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = parseJson(r.out);
  EXPECT_EQ(j["Gd"].items.size(), 50u);
  expectRowsOf(j["Ge"], 50, 3, "Ge");
  const Json& p = j["parameters"];
  EXPECT_EQ(p["preview"].number, 50);
  EXPECT_EQ(p["g"].number, 9.81);
  EXPECT_EQ(p["zc"].number, 0.3);
  EXPECT_EQ(p["dt"].number, 0.005);
  EXPECT_EQ(p["qe"].number, 1);
  EXPECT_EQ(p["qx"].number, 0);
  EXPECT_EQ(p["r"].number, 1e-6);
}

TEST(CliGains, InvalidValuesExit2NamingTheParameter) {
  const std::pair<const char*, const char*> cases[] = {
      {"--zc -1", "preview.zc"}, {"--zc=-1", "preview.zc"},     {"--preview 1", "preview.preview"},
      {"--r 0", "preview.r"},    {"--qe nan", "preview.qe"},    {"--dt inf", "preview.dt"},
      {"--g 0", "preview.g"},    {"--qx -1e-10", "preview.qx"},
  };
  for (const auto& [flags, parameter] : cases) {
    const Outcome r = rstep(std::string("gains ") + flags);
    EXPECT_EQ(r.exit_code, 2) << flags;
    EXPECT_TRUE(r.out.empty()) << flags;
    EXPECT_NE(r.err.find(parameter), std::string::npos) << flags << ": " << r.err;
    EXPECT_NE(r.err.find("must be"), std::string::npos) << flags << ": " << r.err;
    EXPECT_EQ(lines(r.err).size(), 1u) << r.err;
  }
}

TEST(CliGains, BadFlagsExit2WithOneLine) {
  const std::pair<const char*, const char*> cases[] = {
      {"--foo 1", "--foo"}, {"--zc abc", "--zc"}, {"--preview 1.5", "--preview"},
      {"--zc", "--zc"},     {"stray", "stray"},
  };
  for (const auto& [flags, named] : cases) {
    const Outcome r = rstep(std::string("gains ") + flags);
    EXPECT_EQ(r.exit_code, 2) << flags;
    EXPECT_NE(r.err.find(named), std::string::npos) << flags << ": " << r.err;
    EXPECT_EQ(lines(r.err).size(), 1u) << r.err;
  }
}

TEST(CliGains, HelpExits0AndListsTheFlags) {
  const Outcome r = rstep("gains --help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* flag : {"--g", "--zc", "--dt", "--preview", "--qe", "--qx", "--r"}) {
    EXPECT_NE(r.out.find(flag), std::string::npos) << flag;
  }
}

}  // namespace
