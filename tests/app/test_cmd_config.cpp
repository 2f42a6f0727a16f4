// `rstep config` end to end (app/cmd_config.cpp): the defaults are the shipped file, engine
// parameter files and robot descriptions are checked and printed as read.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "cli_support.hpp"

namespace {

using namespace rstep::test;  // NOLINT(google-build-using-namespace): the helpers of cli_support
using rstep::test::rstep;     // hides the namespace rstep for unqualified calls

TEST(CliConfig, DefaultsAreTheShippedDefaultFile) {
  const Outcome r = rstep("config --defaults");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, readFile(RSTEP_SOURCE_DIR "/data/engine/default.yaml"));
}

TEST(CliConfig, ChecksAFileAndPrintsItsEffectiveParameters) {
  const std::string shipped = RSTEP_SOURCE_DIR "/data/engine/mujoco.yaml";
  const Outcome ok = rstep("config --check " + shipped);
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_EQ(ok.out, shipped + ": ok\n");
  const Outcome printed = rstep("config --print " + shipped);
  EXPECT_EQ(printed.exit_code, 0) << printed.err;
  EXPECT_NE(printed.out.find("dead_band: 0.01"), std::string::npos) << printed.out;

  TempDir dir;
  const std::string bad = (dir.path() / "bad.yaml").string();
  std::ofstream(bad) << "preview:\n  zc: 0.26\nsensors:\n  delay_frames: 40\n";
  const Outcome refused = rstep("config --check " + bad);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_EQ(refused.out, "");
  EXPECT_EQ(refused.err, "rstep config: sensors.delay_frames = 40 (" + bad +
                             " line 4): must be an integer in 0..32 (frames)\n");
  EXPECT_EQ(rstep("config").exit_code, 2);
  EXPECT_EQ(rstep("config --defaults --markdown").exit_code, 2);
}

TEST(CliConfig, ChecksAndPrintsARobotDescription) {
  const std::string shipped = RSTEP_SOURCE_DIR "/data/robots/nao_v5.yaml";
  const Outcome ok = rstep("config --check-robot " + shipped);
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_EQ(ok.out, shipped + ": ok\n");

  TempDir dir;
  const std::string printed = (dir.path() / "printed.yaml").string();
  const Outcome print = rstep("config --print-robot " + shipped);
  EXPECT_EQ(print.exit_code, 0) << print.err;
  EXPECT_NE(print.out.find("      max_torque: 3.023"), std::string::npos) << print.out;
  std::ofstream(printed) << print.out;
  const Outcome again = rstep("config --print-robot " + printed);  // the printed file reads back
  EXPECT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(again.out, print.out);

  const std::string bad = (dir.path() / "bad.yaml").string();
  std::string text = readFile(shipped);
  text.replace(text.find("control_period: 0.01"), 20, "control_period: 0");
  std::ofstream(bad) << text;
  const Outcome refused = rstep("config --check-robot " + bad);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_EQ(refused.out, "");
  EXPECT_EQ(refused.err,
            "rstep config: control_period = 0 (" + bad + " line 10): must be finite and > 0 (s)\n");
  EXPECT_EQ(rstep("config --check-robot " + shipped + " --print-robot " + shipped).exit_code, 2);
}

}  // namespace
