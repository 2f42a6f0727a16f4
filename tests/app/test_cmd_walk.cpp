// `rstep walk` end to end (app/cmd_walk.cpp): on the LIPM robot and on the MuJoCo Nao, with the
// preview engine and the MPC: log, summary and plots written, bad arguments refused, a model
// file's options.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "cli_support.hpp"

namespace {

using namespace rstep::test;  // NOLINT(google-build-using-namespace): the helpers of cli_support
using rstep::test::rstep;     // hides the namespace rstep for unqualified calls

TEST(CliWalk, WritesLogSummaryAndPlots) {
  TempDir dir;
  const fs::path out = dir.path() / "walk";
  const Outcome r =
      rstep("walk --plant lipm --speed 0.1,0,0 --duration 6 --push 3:-8,0 --out " + quote(out),
            kNoGnuplot);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string summary = readFile(out / "summary.json");
  for (const char* key : {"\"fell\": false", "\"fall_time\": null", "\"duration\":", "\"steps\":",
                          "\"modified_steps\":", "\"max_zmp_error\":"}) {
    EXPECT_NE(summary.find(key), std::string::npos) << key << "\n" << summary;
  }
  const std::string log = readFile(out / "log.csv");
  EXPECT_EQ(log.rfind("time,frame,", 0), 0u);
  EXPECT_NE(log.find("zmp_ref_x"), std::string::npos);
  EXPECT_NE(log.find("q_LKneePitch"), std::string::npos);
  EXPECT_EQ(lines(log).size(), 601u);  // header + 600 frames
  EXPECT_TRUE(fs::exists(out / "top.gp"));

  const Outcome n =
      rstep("walk --duration 6 --push 3.1:-20,0 --no-reactive --out " + quote(dir.path() / "n"),
            kNoGnuplot);
  ASSERT_EQ(n.exit_code, 0) << n.err;
  EXPECT_NE(readFile(dir.path() / "n" / "summary.json").find("\"fell\": true"), std::string::npos);

  // The shipped parameter file gives the library's defaults: the same walk.
  const Outcome c = rstep("walk --duration 6 --push 3:-8,0 --config " +
                              quote(fs::path(RSTEP_SOURCE_DIR) / "data/engine/default.yaml") +
                              " --out " + quote(dir.path() / "c"),
                          kNoGnuplot);
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_EQ(readFile(dir.path() / "c" / "log.csv"), log);
}

TEST(CliWalk, BadArgumentsExitTwoAndWriteNothing) {
  TempDir dir;
  const fs::path out = dir.path() / "walk";
  const std::vector<std::pair<std::string, std::string>> cases{
      {"--speed 0.1,0", "--speed"},
      {"--speed a,b,c", "--speed"},
      {"--duration -1", "--duration"},
      {"--push 3", "--push"},
      {"--push 3:1", "--push force"},
      {"--push 3:1,2:-1", "duration"},
      {"--push 99:1,2 --duration 5", "--push[0].time"},
      {"--plant moon", "--plant"},
      {"--robot /nonexistent.yaml", "nonexistent"},
      {"--delay 99", "--delay"},
      {"--config /nonexistent.yaml", "nonexistent"},
      {"--controller fuzzy", "--controller"}};
  expectRefused("walk", cases, out);
}

#ifdef RSTEP_HAVE_MPC
TEST(CliWalk, TheMpcWalksTheSamePlantFromTheSameRequest) {
  TempDir dir;
  const Outcome r =
      rstep("walk --controller mpc --duration 6 --push 3:-8,0 --out " + quote(dir.path() / "mpc"),
            kNoGnuplot);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string summary = readFile(dir.path() / "mpc" / "summary.json");
  for (const char* key : {"\"controller\": \"mpc\"", "\"fell\": false",
                          "\"steps\":", "\"modified_steps\": null", "\"solves\": 60"}) {
    EXPECT_NE(summary.find(key), std::string::npos) << key << "\n" << summary;
  }
  EXPECT_TRUE(fs::exists(dir.path() / "mpc" / "log.csv"));
  // Turning, with the structured solver: the feet follow the yaw request.
  const Outcome turning = rstep(
      "walk --controller mpc --solver riccati --speed 0.05,0,0.3 "
      "--duration 4 --out " +
          quote(dir.path() / "t"),
      kNoGnuplot);
  ASSERT_EQ(turning.exit_code, 0) << turning.err;
  const std::string turned = readFile(dir.path() / "t" / "summary.json");
  for (const char* key : {"\"solver\": \"riccati\"", "\"fell\": false", "\"failed_solves\": 0"}) {
    EXPECT_NE(turned.find(key), std::string::npos) << key << "\n" << turned;
  }
  EXPECT_NE(readFile(dir.path() / "t" / "log.csv").find("support_yaw"), std::string::npos);
  // --solver belongs to the MPC and has two values.
  for (const char* bad : {"walk --solver riccati", "walk --controller mpc --solver qpoases"}) {
    const Outcome refused = rstep(std::string(bad) + " --out " + quote(dir.path() / "bad"));
    EXPECT_EQ(refused.exit_code, 2) << bad;
    EXPECT_NE(refused.err.find("--solver"), std::string::npos) << refused.err;
    EXPECT_FALSE(fs::exists(dir.path() / "bad")) << bad;
  }
}
#endif

#ifdef RSTEP_HAVE_MUJOCO
// ---------------------------------------------------------------------------------------------
// rstep walk --plant mujoco, rstep experiment push|pendulum|beam

TEST(CliWalkMujoco, WritesLogSummaryAndPlots) {
  TempDir dir;
  const fs::path out = dir.path() / "walk";
  const Outcome r =
      rstep("walk --plant mujoco --duration 2 --push 1:-20,0 --pendulum 0.5 --out " + quote(out),
            kNoGnuplot);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("walk (mujoco):"), std::string::npos) << r.out;
  const std::string summary = readFile(out / "summary.json");
  for (const char* key : {"\"plant\": \"mujoco\"", "\"fell\":", "\"steps\":", "\"max_tilt\":",
                          "\"pendulum\": {", "\"push_descriptions\": [\"20 N for 0.1 s"}) {
    EXPECT_NE(summary.find(key), std::string::npos) << key << "\n" << summary;
  }
  const std::string log = readFile(out / "log.csv");
  EXPECT_EQ(log.rfind("time,frame,", 0), 0u);
  for (const char* column :
       {"com_true_z", "torso_tilt", "sole_force_l", "q_true_LKneePitch", "q_LKneePitch",
        "com_meas_x", "com_obs_x", "sole_true_l_x", "sole_true_r_pitch"}) {
    EXPECT_NE(log.find(column), std::string::npos) << column;
  }
  // One row a frame of the run (which ends a second after a fall).
  const Json json = parseJson(summary);
  const double duration = json.find("duration")->number;
  EXPECT_EQ(lines(log).size(), 1u + static_cast<std::size_t>(std::lround(duration / 0.01)));
  EXPECT_TRUE(fs::exists(out / "x.gp"));
}

#ifdef RSTEP_HAVE_MPC
TEST(CliWalkMujoco, TheMpcWalksAsTheEnginesBalanceControllerAndReportsItsSolves) {
  TempDir dir;
  const fs::path out = dir.path() / "walk";
  const Outcome r =
      rstep("walk --plant mujoco --controller mpc --duration 3 --out " + quote(out), kNoGnuplot);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("no fall"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("mpc (riccati, every frame): "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" 0 failed"), std::string::npos) << r.out;
  EXPECT_NE(readFile(out / "summary.json").find("\"plant\": \"mujoco\""), std::string::npos);
}
#endif

TEST(CliWalkMujoco, BadArgumentsExitTwoAndWriteNothing) {
  TempDir dir;
  const fs::path out = dir.path() / "walk";
  const std::vector<std::pair<std::string, std::string>> cases{
      {"--plant mujoco --pendulum 1:50", "momentum = 50"},
      {"--plant mujoco --pendulum x", "--pendulum time"},
      {"--plant mujoco --pendulum 20 --duration 5", "--pendulum.time = 20"},
      {"--plant mujoco --beam 1,2,3,4", "--beam"},
      {"--plant mujoco --beam 0.2 --beam-length 0", "--beam.length = 0"},
      {"--plant mujoco --push 1:5000,0", "--push"},
      {"--plant mujoco --fsr-noise 9", "--fsr-noise = 9"},
      {"--plant mujoco --com-noise 0.01", "--com-noise"},
      {"--plant mujoco --controller mpc --solver qpoases", "--solver = 'qpoases'"},
      {"--plant mujoco --config /nonexistent.yaml", "nonexistent"},
      {"--plant mujoco --torque-scale 20", "mujoco.torque_scale = 20"},
      {"--torque-scale 2", "--plant mujoco"},
      {"--pendulum 1", "--plant mujoco"},
      {"--plant moon", "lipm or mujoco"}};
  expectRefused("walk", cases, out);
  // A video needs a display: without one the message says how to get one.
  const Outcome v =
      rstep("walk --plant mujoco --video " + quote(dir.path() / "v.mp4") + " --out " + quote(out),
            "DISPLAY= ");
  EXPECT_EQ(v.exit_code, 2) << v.err;
  EXPECT_NE(v.err.find("xvfb-run -a"), std::string::npos) << v.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(dir.path() / "v.mp4"));
}

TEST(CliWalkMujoco, AModelFileSetsTheProfilesOptionsAndItsErrorsNameTheKey) {
  TempDir dir;
  // A profile's options, printed as a model file, walk exactly as the profile does.
  const Outcome printed = rstep("config --print-model real_nao");
  ASSERT_EQ(printed.exit_code, 0) << printed.err;
  EXPECT_NE(printed.out.find("  servo: second_order"), std::string::npos) << printed.out;
  EXPECT_NE(printed.out.find("  command_delay_frames: 2"), std::string::npos) << printed.out;
  const fs::path same = dir.path() / "real_nao.yaml";
  std::ofstream(same) << printed.out;
  const std::string walk = "walk --plant mujoco --duration 1.5 --profile real_nao --config " +
                           std::string(RSTEP_SOURCE_DIR "/data/engine/mujoco_real_nao.yaml");
  ASSERT_EQ(rstep(walk + " --out " + quote(dir.path() / "a")).exit_code, 0);
  ASSERT_EQ(rstep(walk + " --model " + quote(same) + " --out " + quote(dir.path() / "b")).exit_code,
            0);
  EXPECT_EQ(readFile(dir.path() / "a" / "log.csv"), readFile(dir.path() / "b" / "log.csv"));
  // One key changed: a different robot.
  const fs::path faster = dir.path() / "faster.yaml";
  std::ofstream(faster) << "mujoco:\n  servo_time_constant: 0.019\n";
  ASSERT_EQ(
      rstep(walk + " --model " + quote(faster) + " --out " + quote(dir.path() / "c")).exit_code, 0);
  EXPECT_NE(readFile(dir.path() / "a" / "log.csv"), readFile(dir.path() / "c" / "log.csv"));

  const fs::path bad = dir.path() / "bad.yaml";
  std::ofstream(bad) << "mujoco:\n  joint_noise: 0\n  delay_frames: 40\n";
  const Outcome refused =
      rstep(walk + " --model " + quote(bad) + " --out " + quote(dir.path() / "d"));
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("mujoco.delay_frames = 40 (" + bad.string() + " line 3)"),
            std::string::npos)
      << refused.err;
  EXPECT_FALSE(fs::exists(dir.path() / "d"));
  EXPECT_EQ(rstep("walk --model " + quote(same) + " --out " + quote(dir.path() / "e")).exit_code,
            2);
  EXPECT_EQ(rstep("config --print-model moon").exit_code, 2);
}

#endif

}  // namespace
