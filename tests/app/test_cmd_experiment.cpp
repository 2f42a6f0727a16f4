// `rstep experiment push|pendulum|beam` end to end (app/cmd_experiment.cpp,
// app/cmd_experiment_trials.cpp): the trials, results and plots on the MuJoCo Nao, the
// configurations compared, bad arguments refused.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <utility>
#include <vector>

#include "cli_support.hpp"

namespace {

using namespace rstep::test;  // NOLINT(google-build-using-namespace): the helpers of cli_support
using rstep::test::rstep;     // hides the namespace rstep for unqualified calls

#ifdef RSTEP_HAVE_MUJOCO
TEST(CliExperiment, TheTrialExperimentsCompareTheConfigurationsTheyAreGiven) {
  TempDir dir;
  const fs::path out = dir.path() / "push";
  const Outcome r = rstep(
      "experiment push --configurations no_observer,capture_point --trials 1 --time 1 "
      "--duration 2 --jobs 2 --out " +
          quote(out),
      kNoGnuplot);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("Fisher's exact test (no_observer vs capture_point"), std::string::npos)
      << r.out;
  const Json results = parseJson(readFile(out / "results.json"));
  const Json& configurations = *results.find("configurations");
  ASSERT_EQ(configurations.items.size(), 2u);
  EXPECT_EQ(configurations.items[0].find("name")->string, "no_observer");
  EXPECT_EQ(configurations.items[1].find("name")->string, "capture_point");
  // Each trial walked its configuration's engine.
  const Json open_loop = parseJson(readFile(out / "trial_no_observer" / "summary.json"));
  EXPECT_EQ(open_loop.find("observer")->number, 0);
  const Json capture = parseJson(readFile(out / "trial_capture_point" / "summary.json"));
  EXPECT_EQ(capture.find("observer")->number, 1);
  EXPECT_EQ(capture.find("reactive")->number, 1);
  const Outcome bad = rstep("experiment pendulum --configurations reactive,moon --out " +
                            quote(dir.path() / "bad"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--configurations"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir.path() / "bad"));
}

// Without --config a MuJoCo run takes its robot profile's parameter set (docs/simulation.md,
// "Robot profiles"); --config replaces it.
TEST(CliExperiment, EachRobotProfileWalksWithItsOwnParameterSetByDefault) {
  TempDir dir;
  const std::pair<const char*, const char*> sets[] = {
      {"stiff", "data/engine/mujoco_stiff.yaml"},
      {"real_nao", "data/engine/mujoco_real_nao.yaml"},
      {"simrobot2016", "data/engine/mujoco_simrobot2016.yaml"},
      {"simrobot2016 --config " RSTEP_SOURCE_DIR "/data/engine/mujoco.yaml",
       RSTEP_SOURCE_DIR "/data/engine/mujoco.yaml"}};
  int run = 0;
  for (const auto& [profile, set] : sets) {
    const fs::path out = dir.path() / std::to_string(run++);
    const Outcome r = rstep(std::string("experiment push --configurations reactive --trials 1 "
                                        "--time 1 --duration 1.5 --jobs 1 --profile ") +
                                profile + " --out " + quote(out),
                            kNoGnuplot);
    ASSERT_EQ(r.exit_code, 0) << profile << ": " << r.err;
    const std::string results = readFile(out / "results.md");
    EXPECT_NE(results.find(std::string("engine parameters: `") + set), std::string::npos)
        << profile << "\n"
        << results;
  }
}

TEST(CliExperiment, APushExperimentWritesTrialsResultsAndPlots) {
  TempDir dir;
  const fs::path out = dir.path() / "push";
  const Outcome r = rstep(
      "experiment push --trials 1 --time 1 --duration 2 --jobs 2 --seed 5 "
      "--out " +
          quote(out),
      kNoGnuplot);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Progress: one line a trial (stderr is not a terminal here).
  EXPECT_TRUE(std::regex_search(r.err, std::regex(R"(trial 2/2 \(#\d (no_)?reactive\))"))) << r.err;
  EXPECT_NE(r.out.find("Fisher"), std::string::npos) << r.out;
  const Json results = parseJson(readFile(out / "results.json"));
  ASSERT_EQ(results.kind, Json::kObject);
  EXPECT_EQ(results.keys, (std::vector<std::string>{"experiment", "configurations", "fisher_p"}));
  EXPECT_EQ(results.find("experiment")->string, "push");
  const Json& configurations = *results.find("configurations");
  ASSERT_EQ(configurations.items.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const Json& c = configurations.items[i];
    EXPECT_EQ(c.keys, (std::vector<std::string>{"name", "trials", "falls", "fall_rate_ci95"}));
    EXPECT_EQ(c.find("name")->string, i == 0 ? "reactive" : "no_reactive");
    EXPECT_EQ(c.find("trials")->number, 1);
    EXPECT_EQ(c.find("fall_rate_ci95")->items.size(), 2u);
  }
  EXPECT_GT(results.find("fisher_p")->number, 0.0);
  const std::vector<std::string> trials = lines(readFile(out / "trials.csv"));
  ASSERT_EQ(trials.size(), 3u);
  EXPECT_EQ(trials[1].rfind("0,reactive,", 0), 0u) << trials[1];
  EXPECT_EQ(trials[2].rfind("1,no_reactive,", 0), 0u) << trials[2];
  EXPECT_NE(readFile(out / "results.md").find("| configuration | trials | falls |"),
            std::string::npos);
  EXPECT_TRUE(fs::exists(out / "fig9_reactive.gp"));
  EXPECT_TRUE(fs::exists(out / "trial_no_reactive" / "log.csv"));
  // Nothing of the staging directory is left beside --out.
  for (const auto& entry : fs::directory_iterator(dir.path())) {
    EXPECT_EQ(entry.path().filename(), "push") << entry.path();
  }
  // The same with one job: the same trials.
  const Outcome one = rstep(
      "experiment push --trials 1 --time 1 --duration 2 --jobs 1 --seed 5 "
      "--out " +
          quote(dir.path() / "one"),
      kNoGnuplot);
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(readFile(dir.path() / "one" / "trials.csv"), readFile(out / "trials.csv"));
}

TEST(CliExperiment, BadArgumentsExitTwoAndWriteNothing) {
  TempDir dir;
  const fs::path out = dir.path() / "e";
  const std::vector<std::pair<std::string, std::string>> cases{
      {"moon", "experiment = 'moon': must be one of"},
      {"", "an experiment is required"},
      {"push --trials 0", "--trials = 0"},
      {"push --trials -2", "--trials = -2"},
      {"push --jobs 0", "--jobs = 0: must be an integer in [1, 64]"},
      {"push --jobs 65", "--jobs = 65"},
      {"push --push-force 0", "--push-force = 0"},
      {"push --time 9 --duration 5", "--time = 9"},
      {"push --bogus", "--bogus"},
      {"pendulum --momentum 50", "--momentum = 50"},
      {"pendulum --azimuth 500", "--azimuth = 500"},
      {"beam --layout diagonal", "--layout = 'diagonal'"},
      {"beam --beam-length -1", "--beam-length = -1"},
      {"beam --speed 0", "--speed = 0"},
      {"push --config /nonexistent.yaml", "nonexistent"},
      {"push --robot /nonexistent.yaml", "nonexistent"}};
  expectRefused("experiment", cases, out);
  // A broken config file: its line named, nothing written.
  const fs::path broken = dir.path() / "broken.yaml";
  std::ofstream(broken) << "engine:\n  observer_feedback: [1\n";
  const Outcome b = rstep("experiment push --config " + quote(broken) + " --out " + quote(out));
  EXPECT_EQ(b.exit_code, 2) << b.err;
  EXPECT_NE(b.err.find("broken.yaml"), std::string::npos) << b.err;
  EXPECT_FALSE(fs::exists(out));
  const Outcome v = rstep("experiment push --video --out " + quote(out), "DISPLAY= ");
  EXPECT_EQ(v.exit_code, 2) << v.err;
  EXPECT_NE(v.err.find("xvfb-run -a"), std::string::npos) << v.err;
  EXPECT_FALSE(fs::exists(out));
  for (const auto& entry : fs::directory_iterator(dir.path())) {
    EXPECT_EQ(entry.path().filename(), "broken.yaml") << entry.path();
  }
}
#endif

}  // namespace
