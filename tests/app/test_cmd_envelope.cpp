// `rstep experiment envelope` end to end on the LIPM robot (app/cmd_envelope.cpp): a threshold
// is survived and two steps more fell the robot in `rstep walk`, the MPC on a tiny grid, one
// and three jobs write the same files, bad arguments refused naming the flag.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "cli_support.hpp"
#include "rstep/experiments/report.hpp"

namespace {

using namespace rstep::test;  // NOLINT(google-build-using-namespace): the helpers of cli_support
using rstep::test::rstep;     // hides the namespace rstep for unqualified calls

std::map<std::string, std::string> csvRow(const std::string& header, const std::string& row) {
  std::map<std::string, std::string> out;
  std::stringstream h(header), r(row);
  for (std::string k, v; std::getline(h, k, ',');) {
    std::getline(r, v, ',');
    out[k] = v;
  }
  return out;
}

/// `rstep experiment envelope --plant lipm ARGUMENTS --out DIR/env`.
Outcome lipmEnvelope(const TempDir& dir, const std::string& arguments) {
  return rstep(
      "experiment envelope --plant lipm " + arguments + " --out " + quote((dir / "env").string()),
      kNoGnuplot);
}

TEST(CliEnvelope, AThresholdIsSurvivedAndTwoStepsMoreFallTheRobotInRstepWalk) {
  const TempDir dir;
  const Outcome r = lipmEnvelope(dir,
                                 "--directions 2 --phases 2 --resolution 0.1 "
                                 "--configurations reactive,no_reactive --jobs 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* file : {"envelope.csv", "envelope.json", "envelope.md", "polar.gp",
                           "heatmap_reactive.gp", "heatmap_no_reactive.gp"}) {
    EXPECT_TRUE(fs::exists(dir / "env" / file)) << file;
  }
  const Json json = parseJson(readFile(dir / "env" / "envelope.json"));
  EXPECT_EQ(json["plant"].string, "lipm");
  const double duration = json["walk_duration"].number;
  const std::vector<std::string> csv = lines(readFile(dir / "env" / "envelope.csv"));
  ASSERT_EQ(csv.size(), 1u + 8u);
  int rechecked = 0;
  for (std::size_t i = 1; i < csv.size(); i += 2) {  // every other cell
    auto cell = csvRow(csv[0], csv[i]);
    ASSERT_EQ(cell["censored"], "0") << csv[i];
    const double threshold = std::stod(cell["threshold_ns"]);
    const double azimuth = std::stod(cell["azimuth_deg"]) * std::numbers::pi / 180.0;
    for (const double impulse : {threshold, threshold + 2 * 0.1}) {
      if (impulse <= 0) continue;
      const double force = impulse / 0.1;
      const std::string push = cell["push_time_s"] + ":" +
                               rstep::experiments::formatExact(force * std::cos(azimuth)) + "," +
                               rstep::experiments::formatExact(force * std::sin(azimuth)) + ":0.1";
      const Outcome walk = rstep("walk --plant lipm --duration " +
                                     rstep::experiments::formatExact(duration) + " --push " + push +
                                     (cell["configuration"] == "reactive" ? "" : " --no-reactive") +
                                     " --out " + quote((dir / "walk").string()),
                                 kNoGnuplot);
      ASSERT_EQ(walk.exit_code, 0) << walk.err;
      const bool fell =
          readFile(dir / "walk" / "summary.json").find("\"fell\": true") != std::string::npos;
      EXPECT_EQ(fell, impulse > threshold) << csv[i] << " at " << impulse << " N s: " << walk.out;
      ++rechecked;
    }
  }
  EXPECT_GE(rechecked, 7);
  EXPECT_NE(r.err.find("items"), std::string::npos);  // the progress
}

#ifdef RSTEP_HAVE_MPC
TEST(CliEnvelope, TheMpcIsMeasuredOnATinyGridOfTheLipmRobot) {
  const TempDir dir;
  const Outcome r = lipmEnvelope(
      dir, "--directions 2 --phases 1 --resolution 0.5 --configurations mpc,no_reactive");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> csv = lines(readFile(dir / "env" / "envelope.csv"));
  ASSERT_EQ(csv.size(), 1u + 4u);
  int mpc_cells = 0;
  for (std::size_t i = 1; i < csv.size(); ++i) {
    auto cell = csvRow(csv[0], csv[i]);
    if (cell["configuration"] != "mpc") continue;
    ++mpc_cells;
    // The MPC survives a push on the LIPM robot from either direction (0.5 N s grid).
    EXPECT_GE(std::stod(cell["threshold_ns"]), 0.5) << csv[i];
  }
  EXPECT_EQ(mpc_cells, 2);
  EXPECT_NE(readFile(dir / "env" / "envelope.md").find("mpc median"), std::string::npos);
}
#endif

TEST(CliEnvelope, OneJobAndThreeJobsWriteTheSameFilesOnTheLipmRobot) {
  const TempDir dir;
  const std::string common =
      "experiment envelope --plant lipm --directions 3 --phases 2 --resolution 0.1 --scan 1 "
      "--configurations reactive,capture_point --out ";
  for (const char* jobs : {"1", "3"}) {
    const Outcome r = rstep(common + quote((dir / jobs).string()) + " --jobs " + jobs, kNoGnuplot);
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  for (const char* file : {"envelope.csv", "envelope.json", "envelope.md", "scan.csv", "polar.dat",
                           "heatmap_capture_point.dat"}) {
    const std::string one = readFile(dir / "1" / file);
    EXPECT_FALSE(one.empty()) << file;
    EXPECT_EQ(one, readFile(dir / "3" / file)) << file;
  }
}

TEST(CliEnvelope, BadArgumentsExitTwoNamingTheFlag) {
  const TempDir dir;
  const std::string out = " --out " + quote((dir / "env").string());
  for (const auto& [arguments, flag] : std::vector<std::pair<std::string, std::string>>{
           {"--directions 0", "--directions"},
           {"--directions -2", "--directions"},
           {"--phases 0", "--phases"},
           {"--resolution 0", "--resolution"},
           {"--resolution 10", "--resolution"},
           {"--impulse-max 0", "--impulse-max"},
           {"--impulse-max -1 --resolution 0.1", "--impulse-max"},
           {"--configurations reactive,mcp", "--configurations"},
           {"--plant moon", "--plant"},
           {"--speed 1,2", "--speed"},
           {"--jobs 0", "--jobs"}}) {
    const Outcome r = rstep("experiment envelope " + arguments + out);
    EXPECT_EQ(r.exit_code, 2) << arguments << ": " << r.err;
    EXPECT_NE(r.err.find(flag), std::string::npos) << arguments << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir / "env")) << arguments;
  }
}

}  // namespace
