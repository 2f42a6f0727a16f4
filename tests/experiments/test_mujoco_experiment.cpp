// The trial experiments (runTrialExperiment): alternation of the configurations, draws from
// (seed, index), results independent of the number of threads, the outputs' exact format,
// bad options, and the staging directory.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "kinematics_test_support.hpp"
#include "rstep/experiments/mujoco_experiment.hpp"
#include "rstep/experiments/report.hpp"
#include "rstep/experiments/trial_statistics.hpp"
#include "temp_dir.hpp"

namespace rstep::test {
namespace {

namespace ex = rstep::experiments;
namespace fs = std::filesystem;

/// Short push trials: 1 s of standing and walking, the push in [1.0, 1.5) s, 2 s in all.
ex::TrialExperimentOptions shortPush(int trials, int jobs) {
  ex::TrialExperimentOptions o;
  o.experiment = ex::TrialExperiment::kPush;
  o.trials = trials;
  o.jobs = jobs;
  o.seed = 3;
  o.push_time = 1.0;
  o.duration = 2.0;
  return o;
}

TEST(TrialExperiment, TrialsAlternateAndDrawFromTheSeedAndTheirIndex) {
  const EngineParameters parameters;
  for (ex::TrialExperiment kind :
       {ex::TrialExperiment::kPush, ex::TrialExperiment::kPendulum, ex::TrialExperiment::kBeam}) {
    ex::TrialExperimentOptions o;
    o.experiment = kind;
    const ex::TrialExperimentOptions r = ex::resolveDefaults(o, parameters);
    const auto configurations = ex::trialConfigurations(kind);
    ASSERT_EQ(configurations.size(), kind == ex::TrialExperiment::kBeam ? 3u : 2u);
    EXPECT_EQ(configurations[0].name, "reactive");
    EXPECT_EQ(configurations[1].name, "no_reactive");
    const double window = 2.0 * parameters.walking.step_duration;
    ASSERT_TRUE(r.window.has_value());
    EXPECT_EQ(*r.window, window);
    std::set<double> draws;
    for (int i = 0; i < 12; ++i) {
      double u = -1;
      const ex::MujocoWalkOptions w = ex::trialWalkOptions(r, i, &u);
      const ex::TrialConfiguration& c =
          configurations[static_cast<std::size_t>(i) % configurations.size()];
      EXPECT_EQ(w.reactive, c.reactive) << i;
      EXPECT_EQ(w.observer, c.observer) << i;
      EXPECT_GE(u, 0.0);
      EXPECT_LT(u, 1.0);
      draws.insert(u);
      // The same (seed, index): the same walk; another seed: another draw.
      double again = -1;
      const ex::MujocoWalkOptions same = ex::trialWalkOptions(r, i, &again);
      EXPECT_EQ(again, u);
      EXPECT_EQ(same.seed, w.seed);
      ex::TrialExperimentOptions other = r;
      other.seed = r.seed + 1;
      double different = -1;
      (void)ex::trialWalkOptions(other, i, &different);
      EXPECT_NE(different, u);
      switch (kind) {
        case ex::TrialExperiment::kPush:
          ASSERT_EQ(w.pushes.size(), 1u);
          EXPECT_NEAR(w.pushes[0].start, 6.5 + u * window, 1e-12);
          EXPECT_NEAR(w.pushes[0].impulseWorld().x(), -2.0, 1e-12);  // 2 N s from the front
          EXPECT_NEAR(w.pushes[0].impulseWorld().y(), 0.0, 1e-12);
          EXPECT_EQ(w.speed.x(), 0.1);
          break;
        case ex::TrialExperiment::kPendulum:
          ASSERT_TRUE(w.pendulum.has_value());
          EXPECT_NEAR(w.pendulum->time, 4.0 + u * window, 1e-12);
          EXPECT_EQ(w.pendulum->momentum, 1.13);
          EXPECT_NEAR(std::abs(w.pendulum->azimuth), std::numbers::pi, 1e-12);
          EXPECT_EQ(w.speed.norm(), 0.0);  // walking in place
          break;
        case ex::TrialExperiment::kBeam:
          ASSERT_TRUE(w.beam.has_value());
          EXPECT_NEAR(w.beam->center_world.x(), 0.25 + u * window * 0.05, 1e-12);
          // One-foot layout: a short bar on the left ankle's line.
          EXPECT_EQ(w.beam->center_world.y(), parameters.walking.lateral_distance);
          EXPECT_EQ(w.beam->length, 0.06);
          EXPECT_EQ(w.speed.x(), 0.05);
          break;
      }
    }
    EXPECT_EQ(draws.size(), 12u);  // every trial its own draw
  }
  ex::TrialExperimentOptions both;
  both.experiment = ex::TrialExperiment::kBeam;
  both.beam_layout = ex::BeamLayout::kBothFeet;
  const ex::MujocoWalkOptions w = ex::trialWalkOptions(ex::resolveDefaults(both, parameters), 0);
  EXPECT_EQ(w.beam->center_world.y(), 0.0);
  EXPECT_EQ(w.beam->length, 1.0);
}

TEST(TrialExperiment, ResultsDoNotDependOnTheNumberOfJobs) {
  const EngineParameters parameters;
  int calls = 0;
  auto one = ex::runTrialExperiment(naoV5(), parameters, shortPush(2, 1),
                                    [&calls](const ex::TrialResult&, int finished, int total) {
                                      ++calls;
                                      EXPECT_EQ(total, 4);
                                      EXPECT_EQ(finished, calls);
                                    });
  ASSERT_TRUE(one) << one.error().message();
  EXPECT_EQ(calls, 4);
  auto two = ex::runTrialExperiment(naoV5(), parameters, shortPush(2, 2));
  ASSERT_TRUE(two) << two.error().message();
  const std::string csv = ex::trialsCsv(*one);
  EXPECT_EQ(csv, ex::trialsCsv(*two));
  EXPECT_EQ(ex::resultsJson(*one), ex::resultsJson(*two));
  // One row a trial, in index order, alternating.
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line.rfind("index,configuration,seed,draw,disturbance_time,hit_time,impulse,", 0), 0u)
      << line;
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(std::getline(lines, line));
    EXPECT_EQ(line.rfind(std::to_string(i) + (i % 2 ? ",no_reactive," : ",reactive,"), 0), 0u)
        << line;
  }
  // The logged trials (the first of each configuration) are the same frame by frame.
  for (int c = 0; c < 2; ++c) {
    const auto& a = one->trials[static_cast<std::size_t>(c)];
    const auto& b = two->trials[static_cast<std::size_t>(c)];
    ASSERT_TRUE(a.log && b.log);
    ASSERT_EQ(a.log->rows.size(), b.log->rows.size());
    for (std::size_t k = 0; k < a.log->rows.size(); ++k) {
      ASSERT_EQ(a.log->rows[k].com_true, b.log->rows[k].com_true) << k;
      ASSERT_EQ(a.log->rows[k].signals.com_observed, b.log->rows[k].signals.com_observed) << k;
    }
  }
  EXPECT_FALSE(one->trials[2].log.has_value());
  // The outcome counts what the trials say.
  for (const ex::ConfigurationOutcome& o : one->outcomes) {
    EXPECT_EQ(o.trials, 2);
    int falls = 0;
    for (const ex::TrialResult& t : one->trials) {
      if (one->configurations[static_cast<std::size_t>(t.configuration)].name ==
              o.configuration.name &&
          t.summary.walk.fell) {
        ++falls;
      }
    }
    EXPECT_EQ(o.falls, falls);
    EXPECT_EQ(o.fall_rate_ci95, ex::wilsonInterval(falls, 2));
  }
  // A push trial that ran past its push applied all of it.
  for (const ex::TrialResult& t : one->trials) {
    if (t.summary.walk.duration > t.hit_time + 0.1 + 0.01) {
      EXPECT_NEAR(t.impulse, 2.0, 1e-9);
    }
  }

  // Outputs (no gnuplot: scripts only).
  const TempDir dir;
  auto written = ex::writeTrialOutputs(*one, dir.path(), std::nullopt);
  ASSERT_TRUE(written) << written.error().message();
  EXPECT_FALSE(written->plots_rendered);
  EXPECT_EQ(readTextFile(dir / "trials.csv"), csv);
  for (const char* file : {"results.json", "results.md", "fig9_reactive.gp", "fig9_no_reactive.gp",
                           "trial_reactive/log.csv", "trial_no_reactive/summary.json"}) {
    EXPECT_TRUE(fs::exists(dir / file)) << file;
  }
  const std::string md = readTextFile(dir / "results.md");
  EXPECT_NE(md.find("| reactive | 2 |"), std::string::npos) << md;
  EXPECT_NE(md.find("Fisher"), std::string::npos) << md;
}

TEST(TrialExperiment, ResultsJsonHasExactlyTheDocumentedShape) {
  ex::TrialExperimentResult r;
  r.options.experiment = ex::TrialExperiment::kPendulum;
  r.configurations = ex::trialConfigurations(ex::TrialExperiment::kPendulum);
  r.outcomes = {{r.configurations[0], 30, 0, ex::wilsonInterval(0, 30)},
                {r.configurations[1], 30, 11, ex::wilsonInterval(11, 30)}};
  r.fisher_p = ex::fisherExactTwoSided(0, 30, 11, 30);
  const auto n = [](double v) { return ex::formatExact(v); };
  const std::string expected =
      "{\n  \"experiment\": \"pendulum\",\n  \"configurations\": [{\"name\": \"reactive\", "
      "\"trials\": 30, \"falls\": 0, \"fall_rate_ci95\": [" +
      n(r.outcomes[0].fall_rate_ci95[0]) + ", " + n(r.outcomes[0].fall_rate_ci95[1]) +
      "]}, {\"name\": \"no_reactive\", \"trials\": 30, \"falls\": 11, \"fall_rate_ci95\": [" +
      n(r.outcomes[1].fall_rate_ci95[0]) + ", " + n(r.outcomes[1].fall_rate_ci95[1]) +
      "]}],\n  \"fisher_p\": " + n(r.fisher_p) + "\n}\n";
  EXPECT_EQ(ex::resultsJson(r), expected);
  EXPECT_NEAR(r.fisher_p, 3.188e-4, 1e-7);
}

TEST(TrialExperiment, BadOptionsNameTheFlagTheValueAndTheRange) {
  const EngineParameters parameters;
  const auto error = [&](const ex::TrialExperimentOptions& o) {
    auto e = ex::validate(o, parameters);
    return e ? e->message() : std::string();
  };
  const auto with = [](ex::TrialExperiment kind, auto change) {
    ex::TrialExperimentOptions o;
    o.experiment = kind;
    change(o);
    return o;
  };
  using K = ex::TrialExperiment;
  const std::vector<std::pair<ex::TrialExperimentOptions, std::string>> cases{
      {with(K::kPush, [](auto& o) { o.trials = 0; }),
       "--trials = 0: must be an integer in [1, 10000]"},
      {with(K::kPush, [](auto& o) { o.jobs = 0; }), "--jobs = 0: must be an integer in [1, 64]"},
      {with(K::kPush, [](auto& o) { o.jobs = 65; }), "--jobs = 65"},
      {with(K::kPush, [](auto& o) { o.duration = 0.0; }), "--duration = 0"},
      {with(K::kPush, [](auto& o) { o.push_force = -20; }), "--push-force = -20"},
      {with(K::kPush, [](auto& o) { o.push_duration = 0; }), "--push-duration = 0"},
      {with(K::kPush, [](auto& o) { o.duration = 5.0; }), "--time = 6.5"},
      {with(K::kPush, [](auto& o) { o.window = -1.0; }), "--window = -1"},
      {with(K::kPendulum, [](auto& o) { o.pendulum_momentum = 9; }), "--momentum = 9"},
      {with(K::kPendulum, [](auto& o) { o.pendulum_momentum = 0; }), "--momentum = 0"},
      {with(K::kPendulum, [](auto& o) { o.pendulum_azimuth_deg = 400; }), "--azimuth = 400"},
      {with(K::kBeam, [](auto& o) { o.beam_length = 0.0; }), "--beam-length = 0"},
      {with(K::kBeam, [](auto& o) { o.beam_speed = 0; }), "--speed = 0"},
      {with(K::kBeam, [](auto& o) { o.beam_x = 20; }), "--beam-x = 20"}};
  for (const auto& [options, named] : cases) {
    const std::string message = error(options);
    EXPECT_NE(message.find(named), std::string::npos) << named << ": " << message;
    EXPECT_FALSE(ex::runTrialExperiment(naoV5(), parameters, options)) << named;
  }
  for (K kind : {K::kPush, K::kPendulum, K::kBeam}) {
    EXPECT_EQ(error(with(kind, [](auto&) {})), "") << ex::trialExperimentName(kind);
  }
  EngineParameters bad;
  bad.preview.zc = -1;
  EXPECT_NE(ex::validate(ex::TrialExperimentOptions{}, bad)->message().find("preview.zc"),
            std::string::npos);
}

TEST(TrialExperiment, NamesRoundTrip) {
  for (auto kind :
       {ex::TrialExperiment::kPush, ex::TrialExperiment::kPendulum, ex::TrialExperiment::kBeam}) {
    EXPECT_EQ(ex::parseTrialExperiment(ex::trialExperimentName(kind)), kind);
  }
  EXPECT_FALSE(ex::parseTrialExperiment("moon"));
}

TEST(TrialExperiment, PublishingMovesEveryEntryAndReplacesOldOnes) {
  const TempDir tmp;
  const fs::path staging = tmp / "staging", out = tmp / "out";
  fs::create_directories(staging / "trial_reactive");
  fs::create_directories(out / "trial_reactive");
  {
    std::ofstream(staging / "results.json") << "new";
    std::ofstream(staging / "trial_reactive" / "log.csv") << "new log";
    std::ofstream(out / "results.json") << "old";
    std::ofstream(out / "trial_reactive" / "stale.csv") << "stale";
    std::ofstream(out / "keep.txt") << "kept";
  }
  EXPECT_FALSE(ex::publishDirectory(staging, out).has_value());
  EXPECT_FALSE(fs::exists(staging));
  EXPECT_EQ(readTextFile(out / "results.json"), "new");
  EXPECT_EQ(readTextFile(out / "trial_reactive" / "log.csv"), "new log");
  EXPECT_FALSE(fs::exists(out / "trial_reactive" / "stale.csv"));
  EXPECT_EQ(readTextFile(out / "keep.txt"), "kept");
}

}  // namespace
}  // namespace rstep::test
