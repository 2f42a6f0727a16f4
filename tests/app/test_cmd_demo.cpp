// `rstep demo` end to end (app/cmd_demo.cpp): the report with its stages' progress, plots and
// tables.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "cli_support.hpp"

namespace {

using namespace rstep::test;  // NOLINT(google-build-using-namespace): the helpers of cli_support
using rstep::test::rstep;     // hides the namespace rstep for unqualified calls

// The cells of one CSV line.
std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream row(line);
  for (std::string cell; std::getline(row, cell, ',');) f.push_back(cell);
  return f;
}

// The sum of the thresholds at 180 deg (from the front) by configuration, from the lines of an
// envelope.csv (its header first).
std::map<std::string, double> thresholdsFromTheFront(const std::vector<std::string>& csv) {
  std::map<std::string, double> sums;
  for (std::size_t i = 1; i < csv.size(); ++i) {
    const std::vector<std::string> f = cells(csv[i]);
    if (f.size() > 7 && f[1] == "180") sums[f[0]] += std::stod(f[7]);  // threshold_ns
  }
  return sums;
}

// Falls by configuration, from the lines of a trials.csv (its header first).
std::map<std::string, int> fallsByConfiguration(const std::vector<std::string>& csv) {
  std::map<std::string, int> falls;
  std::size_t fell = 0;
  for (std::size_t i = 0; i < csv.size(); ++i) {
    const std::vector<std::string> f = cells(csv[i]);
    if (i == 0) {
      while (fell < f.size() && f[fell] != "fell") ++fell;
    } else if (fell < f.size()) {
      falls[f[1]] += f[fell] == "1" ? 1 : 0;
    }
  }
  return falls;
}

TEST(CliDemo, WritesTheReportWithProgress) {
  TempDir dir;
  const Outcome r = rstep("demo --out " + quote(dir.path()), kNoGnuplot);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("report.md"), std::string::npos) << r.out;
  const std::string report = readFile(dir / "report.md");
  // Progress: "[i/n] what" for every stage, the report last.
  for (const char* stage :
       {R"(\[1/\d+\] gains)", R"(\[2/\d+\] LIPM example)",
        R"(\[\d+/\d+\] walking engine on the LIPM robot)", R"(\[(\d+)/\1\] report)"}) {
    EXPECT_TRUE(std::regex_search(r.err, std::regex(stage))) << stage << "\n" << r.err;
  }
  // The walking engine's push, without and with reactive stepping.
  EXPECT_TRUE(fs::exists(dir / "walk-no-reactive" / "summary.json"));
  EXPECT_TRUE(fs::exists(dir / "walk-reactive" / "log.csv"));
  EXPECT_NE(report.find("| no reactive stepping | yes, at"), std::string::npos) << report;
  EXPECT_NE(report.find("| reactive stepping | no |"), std::string::npos) << report;
  EXPECT_NE(report.find("| Gi |"), std::string::npos);
  EXPECT_NE(report.find("sum of Gd"), std::string::npos);
  EXPECT_NE(report.find("spectral radius"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "gains.json"));
  EXPECT_TRUE(fs::exists(dir / "lipm-builtin" / "summary.json"));
  EXPECT_NE(report.find("gnuplot-nox"), std::string::npos);  // plots skipped, and said so
  // The LIPM envelope with the command's defaults and the capture-point baseline.
  EXPECT_TRUE(fs::exists(dir / "envelope-lipm" / "envelope.json"));
  EXPECT_EQ(lines(readFile(dir / "envelope-lipm" / "envelope.csv")).size(), 1u + 3u * 8u * 10u);
  EXPECT_NE(report.find("median ratio capture_point / no_reactive"), std::string::npos);
  EXPECT_NE(report.find("Push-recovery envelope on the LIPM robot"), std::string::npos);
  EXPECT_NE(report.find("median ratio reactive / no_reactive"), std::string::npos);
  // With sensor noise (data/engine/lipm_noise.yaml) reactive stepping raises the thresholds from
  // the front by far more than half (2.8 times the median, docs/engine.md).
  EXPECT_NE(report.find("Push-recovery envelope on the LIPM robot with sensor noise"),
            std::string::npos);
  const std::vector<std::string> noisy =
      lines(readFile(dir / "envelope-lipm-noise" / "envelope.csv"));
  EXPECT_EQ(noisy.size(), 1u + 4u * 8u * 10u);
  std::map<std::string, double> front = thresholdsFromTheFront(noisy);
  EXPECT_GT(front["reactive"], 1.5 * front["no_reactive"]);
  // The gyro's CoM velocity (engine.feedback: velocity) raises them by a quarter (1.27 times).
  EXPECT_GT(front["velocity"], 1.15 * front["reactive"]);
#ifdef RSTEP_HAVE_MPC
  // The MPC in the LIPM robot's envelope (coarse): from the front it survives more than the
  // preview engine without reactive stepping (3.15 against 2.05 N s on the full grid).
  EXPECT_NE(report.find("the MPC beside the preview engine"), std::string::npos) << report;
  const std::vector<std::string> mpc = lines(readFile(dir / "envelope-lipm-mpc" / "envelope.csv"));
  EXPECT_EQ(mpc.size(), 1u + 3u * 4u * 2u);
  std::map<std::string, double> mpc_front = thresholdsFromTheFront(mpc);
  EXPECT_GT(mpc_front["mpc"], 1.1 * mpc_front["no_reactive"]);
#endif
#if defined(RSTEP_HAVE_MUJOCO) && defined(RSTEP_HAVE_MPC)
  // The MPC on the MuJoCo Nao beside the preview engine: it walks the 10 s undisturbed.
  EXPECT_NE(report.find("The MPC on the MuJoCo Nao, beside the preview engine"), std::string::npos);
  EXPECT_NE(report.find("| mpc | no fall |"), std::string::npos) << report;
#endif
#ifdef RSTEP_HAVE_MUJOCO
  // One push trial on the MuJoCo Nao with and one without reactive stepping.
  EXPECT_TRUE(
      std::regex_search(r.err, std::regex(R"(\[\d+/\d+\] walking engine on the MuJoCo Nao)")))
      << r.err;
  EXPECT_TRUE(fs::exists(dir / "mujoco-push" / "results.json"));
  EXPECT_TRUE(fs::exists(dir / "mujoco-push" / "trials.csv"));
  EXPECT_NE(report.find("| reactive | 6."), std::string::npos) << report;
  EXPECT_NE(report.find("| no_reactive | 6."), std::string::npos) << report;
  // 1.6 N s from the front with the stiff profile's set: reactive stepping saves the robot
  // (30 trials each way: 1 against 18 falls; here 10 each way).
  std::map<std::string, int> from_front =
      fallsByConfiguration(lines(readFile(dir / "mujoco-push-front" / "trials.csv")));
  EXPECT_LT(from_front["reactive"], from_front["no_reactive"]);
  EXPECT_EQ(lines(readFile(dir / "envelope-mujoco" / "envelope.csv")).size(), 1u + 2u * 4u * 4u);
  // The robot profiles: stiff and real_nao walk 10 s with their parameter sets.
  EXPECT_NE(report.find("Robot profiles of the MuJoCo Nao"), std::string::npos);
  EXPECT_TRUE(std::regex_search(report, std::regex(R"(\| stiff \|[^\n]*\| no fall \|)"))) << report;
  EXPECT_TRUE(std::regex_search(report, std::regex(R"(\| real_nao \|[^\n]*\| no fall \|)")))
      << report;
  EXPECT_TRUE(std::regex_search(report, std::regex(R"(\| simrobot2016 \|[^\n]*\| no fall \|)")))
      << report;
  // The paper's simulator: reactive stepping saves the robot from the pendulum and on the beam
  // (30 trials each way: 0 against 10 to 13 pendulum falls, 0 against 10 of 10 on the beam).
  EXPECT_NE(report.find("The paper's simulator (simrobot2016)"), std::string::npos);
  std::map<std::string, int> pendulum =
      fallsByConfiguration(lines(readFile(dir / "simrobot2016-pendulum" / "trials.csv")));
  EXPECT_LT(pendulum["reactive"], pendulum["no_reactive"]);
  std::map<std::string, int> beam =
      fallsByConfiguration(lines(readFile(dir / "simrobot2016-beam" / "trials.csv")));
  EXPECT_LE(beam["reactive"], 2);
  EXPECT_GE(beam["no_reactive"], 8);
  EXPECT_GE(beam["no_observer"], 8);
  // Pushes from the front on real_nao: the legs' set with reactive stepping survives both, the
  // tilt model's set falls from both.
  EXPECT_TRUE(std::regex_search(
      report,
      std::regex(
          R"(\| `data/engine/mujoco_real_nao_legs.yaml` \| reactive \| no fall \| no fall \|)")))
      << report;
  EXPECT_TRUE(std::regex_search(
      report,
      std::regex(
          R"(\| `data/engine/mujoco_real_nao_steps.yaml` \| reactive \| no fall \| no fall \|)")))
      << report;
  EXPECT_TRUE(std::regex_search(
      report,
      std::regex(
          R"(\| `data/engine/mujoco_real_nao.yaml` \| reactive \| fell at [0-9.]+ s \| fell at [0-9.]+ s \|)")))
      << report;
#endif
  // rstep finds ../shared beside its source tree, as the test does.
  if (fs::exists(kPublishedFile)) {
    EXPECT_TRUE(fs::exists(dir / "lipm-published" / "summary.json"));
    EXPECT_NE(report.find("Every figure agrees with the published one"), std::string::npos)
        << report;
  }
}

}  // namespace
