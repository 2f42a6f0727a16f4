// The push-recovery envelope (rstep/experiments/envelope.hpp, `rstep experiment envelope`): the
// bisection against known thresholds, the campaign on a synthetic plant (job-count independence,
// the monotonicity scan). The command on the LIPM robot, re-checked with `rstep walk`, is tested
// in tests/app/test_cmd_envelope.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "cli_support.hpp"
#include "rstep/experiments/envelope.hpp"

namespace {

namespace ex = rstep::experiments;
using namespace rstep::test;  // NOLINT(google-build-using-namespace): the helpers of cli_support
using rstep::test::rstep;     // hides the namespace rstep for unqualified calls

// ---------------------------------------------------------------------------------------------
// The bisection

TEST(EnvelopeBisection, FindsTheThresholdOfAMonotonePredicateOnTheGrid) {
  for (const double truth : {0.0, 0.01, 0.05, 1.0, 2.37, 2.4, 5.96, 5.999}) {
    int calls = 0;
    auto search = ex::findThreshold(6.0, 0.05, [&](double impulse) -> rstep::Expected<bool> {
      ++calls;
      return impulse <= truth + 1e-12;
    });
    ASSERT_TRUE(search) << truth;
    EXPECT_DOUBLE_EQ(search->step, 0.05);
    EXPECT_FALSE(search->censored);
    // The largest grid impulse survived; the next one falls.
    EXPECT_LE(search->threshold, truth + 1e-12) << truth;
    EXPECT_GT(search->threshold + search->step, truth) << truth;
    EXPECT_NEAR(std::remainder(search->threshold, 0.05), 0.0, 1e-12);
    // impulse_max, then a bisection of 120 grid steps: 1 + 6 or 7 tests.
    EXPECT_GE(search->walks, 7) << truth;
    EXPECT_LE(search->walks, 8) << truth;
    EXPECT_EQ(calls, search->walks);
  }
}

TEST(EnvelopeBisection, ARobotThatSurvivesTheLargestImpulseIsCensored) {
  auto search = ex::findThreshold(3.0, 0.1, [](double) -> rstep::Expected<bool> { return true; });
  ASSERT_TRUE(search);
  EXPECT_TRUE(search->censored);
  EXPECT_DOUBLE_EQ(search->threshold, 3.0);
  EXPECT_EQ(search->walks, 1);
}

TEST(EnvelopeBisection, TheGridIsEvenWhenTheResolutionDoesNotDivideTheRange) {
  // 1 / 0.3: 4 steps of 0.25 (never coarser than asked).
  EXPECT_EQ(ex::impulseGridSize(1.0, 0.3), 4);
  EXPECT_EQ(ex::impulseGridSize(6.0, 0.05), 120);
  EXPECT_EQ(ex::impulseGridSize(1.0, 1.0), 1);
  auto search = ex::findThreshold(
      1.0, 0.3, [](double impulse) -> rstep::Expected<bool> { return impulse < 0.6; });
  ASSERT_TRUE(search);
  EXPECT_DOUBLE_EQ(search->step, 0.25);
  EXPECT_DOUBLE_EQ(search->threshold, 0.5);
}

TEST(EnvelopeBisection, AnErrorOfTheWalkIsReturned) {
  auto search = ex::findThreshold(6.0, 0.05, [](double impulse) -> rstep::Expected<bool> {
    if (impulse < 3) return rstep::Error{"walk", "x", "broken"};
    return false;
  });
  ASSERT_FALSE(search);
  EXPECT_EQ(search.error().parameter, "walk");
}

// ---------------------------------------------------------------------------------------------
// Options

TEST(EnvelopeOptions, BadValuesAreRefusedNamingTheFlag) {
  const auto refused = [](auto change) {
    ex::EnvelopeOptions o;
    change(o);
    auto e = ex::validate(o);
    return e ? e->parameter : std::string("accepted");
  };
  EXPECT_EQ(refused([](ex::EnvelopeOptions&) {}), "accepted");
  EXPECT_EQ(refused([](ex::EnvelopeOptions& o) { o.directions = 0; }), "--directions");
  EXPECT_EQ(refused([](ex::EnvelopeOptions& o) { o.directions = -3; }), "--directions");
  EXPECT_EQ(refused([](ex::EnvelopeOptions& o) { o.phases = 0; }), "--phases");
  EXPECT_EQ(refused([](ex::EnvelopeOptions& o) { o.resolution = 0; }), "--resolution");
  EXPECT_EQ(refused([](ex::EnvelopeOptions& o) { o.resolution = -0.1; }), "--resolution");
  EXPECT_EQ(refused([](ex::EnvelopeOptions& o) { o.resolution = 7; }), "--resolution");
  EXPECT_EQ(refused([](ex::EnvelopeOptions& o) { o.impulse_max = 0; }), "--impulse-max");
  EXPECT_EQ(refused([](ex::EnvelopeOptions& o) { o.impulse_max = -1; }), "--impulse-max");
  EXPECT_EQ(refused([](ex::EnvelopeOptions& o) { o.settle = 0; }), "--settle");
  EXPECT_EQ(refused([](ex::EnvelopeOptions& o) { o.push_duration = 0; }), "--push-duration");
  EXPECT_EQ(refused([](ex::EnvelopeOptions& o) { o.time = -1; }), "--time");
  EXPECT_EQ(refused([](ex::EnvelopeOptions& o) { o.jobs = 0; }), "--jobs");
  EXPECT_EQ(refused([](ex::EnvelopeOptions& o) { o.scan_cells = 81; }), "--scan");
  EXPECT_EQ(refused([](ex::EnvelopeOptions& o) { o.seeds = 0; }), "--seeds");
  EXPECT_EQ(refused([](ex::EnvelopeOptions& o) { o.seeds = 101; }), "--seeds");
  ex::EnvelopeOptions coarse;
  coarse.resolution = 7;
  EXPECT_NE(ex::validate(coarse)->message().find("coarser than the range"), std::string::npos);
}

TEST(EnvelopeOptions, ConfigurationsAreParsedByName) {
  auto two = ex::parseConfigurations("reactive,no_reactive", "--configurations");
  ASSERT_TRUE(two);
  ASSERT_EQ(two->size(), 2u);
  EXPECT_TRUE((*two)[0].reactive);
  EXPECT_FALSE((*two)[1].reactive);
  auto blind = ex::parseConfigurations("no_observer", "--configurations");
  ASSERT_TRUE(blind);
  EXPECT_FALSE((*blind)[0].observer);
  auto capture = ex::parseConfigurations("capture_point,no_reactive", "--configurations");
  ASSERT_TRUE(capture);
  EXPECT_EQ((*capture)[0].adjustment, rstep::StepAdjustment::kCapturePoint);
  EXPECT_EQ(ex::configured(rstep::EngineParameters{}, (*capture)[0]).step_adjustment,
            rstep::StepAdjustment::kCapturePoint);
  EXPECT_FALSE(ex::configured(rstep::EngineParameters{}, (*capture)[1]).modifier.enabled);
  for (const char* bad : {"", "reactive,mcp", "reactive,reactive", "reactive,"}) {
    auto e = ex::parseConfigurations(bad, "--configurations");
    ASSERT_FALSE(e) << bad;
    EXPECT_EQ(e.error().parameter, "--configurations") << bad;
  }
  EXPECT_NE(ex::parseConfigurations("mcp", "--configurations").error().allowed.find("no_observer"),
            std::string::npos);
}

TEST(EnvelopeOptions, MpcIsAConfigurationOnlyWhenTheBuildHasTheMpc) {
  auto parsed = ex::parseConfigurations("mpc,no_reactive", "--configurations");
#ifdef RSTEP_HAVE_MPC
  ASSERT_TRUE(parsed) << parsed.error().message();
  EXPECT_TRUE((*parsed)[0].mpc);
  EXPECT_FALSE((*parsed)[0].reactive);
  EXPECT_TRUE(ex::balanceFactory((*parsed)[0]));
  EXPECT_FALSE(ex::balanceFactory((*parsed)[1]));
  EXPECT_TRUE(ex::haveMpc());
#else
  ASSERT_FALSE(parsed);
  EXPECT_EQ(parsed.error().parameter, "--configurations");
  EXPECT_NE(parsed.error().allowed.find("RSTEP_BUILD_MPC=OFF"), std::string::npos);
#endif
}

// ---------------------------------------------------------------------------------------------
// The campaign on a synthetic plant: survival is a known function of the walk.

// The threshold of a synthetic robot: larger from behind, smaller from the front, a little
// larger with reactive stepping, depending on the moment of the push.
double syntheticThreshold(const ex::EnvelopeWalk& w) {
  const double from_front = 0.5 * (1.0 - std::cos(w.azimuth_deg * std::numbers::pi / 180.0));
  return 3.0 - 1.5 * from_front + (w.configuration.reactive ? 0.4 : 0.0) +
         0.3 * std::sin(w.push_time * 7.0);
}

ex::EnvelopePlant syntheticPlant(std::atomic<int>* walks, bool non_monotone = false) {
  ex::EnvelopePlant plant;
  plant.name = "synthetic";
  plant.control_period = 0.01;
  plant.step_duration = 0.25;
  plant.speed = {0.1, 0.0, 0.0};
  plant.walk =
      [walks, non_monotone](const ex::EnvelopeWalk& w) -> rstep::Expected<ex::EnvelopeWalkOutcome> {
    if (walks != nullptr) ++*walks;
    ex::EnvelopeWalkOutcome outcome;
    const double t = syntheticThreshold(w);
    outcome.fell = w.pushed && w.impulse > t;
    // A survived island above the threshold: [t + 0.5, t + 0.7].
    if (non_monotone && w.impulse > t + 0.5 && w.impulse < t + 0.7) outcome.fell = false;
    if (w.footsteps) {
      // Steps of 25 frames from frame 50, left foot first, 20 % double support.
      for (int i = 0; i < 40; ++i) {
        rstep::Footstep f;
        f.landing = true;
        f.side = i % 2 == 0 ? rstep::Side::kLeft : rstep::Side::kRight;
        f.begin_frame = 50 + 25 * i;
        f.ss_begin_frame = f.begin_frame + 5;
        f.end_frame = f.begin_frame + 25;
        outcome.footsteps.push_back(f);
      }
    }
    return outcome;
  };
  return plant;
}

ex::EnvelopeOptions smallCampaign() {
  ex::EnvelopeOptions o;
  o.directions = 4;
  o.phases = 3;
  o.resolution = 0.1;
  return o;
}

TEST(EnvelopeCampaign, EveryCellHoldsTheThresholdOfItsWalks) {
  std::atomic<int> walks{0};
  auto result = ex::runEnvelope(syntheticPlant(&walks), smallCampaign());
  ASSERT_TRUE(result) << result.error().message();
  ASSERT_EQ(result->cells.size(), 2u * 4u * 3u);
  EXPECT_EQ(result->walks, walks.load());
  EXPECT_DOUBLE_EQ(result->stride, 0.5);
  for (const ex::EnvelopeCell& c : result->cells) {
    ex::EnvelopeWalk w;
    w.configuration = result->options.configurations[static_cast<std::size_t>(c.configuration)];
    w.azimuth_deg = c.azimuth_deg;
    w.push_time = c.push_time;
    const double truth = syntheticThreshold(w);
    EXPECT_LE(c.search.threshold, truth + 1e-12);
    EXPECT_GT(c.search.threshold + c.search.step, truth);
    EXPECT_DOUBLE_EQ(c.azimuth_deg, 90.0 * c.direction);
    EXPECT_DOUBLE_EQ(c.push_time, 4.0 + 0.5 * c.phase / 3.0);
  }
  // The gait phase at 4.0 s: frame 400 = step 14 (left foot) at its start, double support.
  const ex::EnvelopeCell& first = result->cell(0, 0, 0);
  EXPECT_EQ(first.support, rstep::Side::kLeft);
  EXPECT_FALSE(first.single_support);
  EXPECT_DOUBLE_EQ(first.step_fraction, 0.0);
  const ex::EnvelopeCell& second = result->cell(0, 0, 1);  // 4.1667 s: frame 417
  EXPECT_TRUE(second.single_support);
  EXPECT_NEAR(second.step_fraction, 17.0 / 25.0, 1e-12);
  // Reactive (by construction) survives more in every direction.
  const auto reactive = ex::directionSummaries(*result, 0);
  const auto passive = ex::directionSummaries(*result, 1);
  for (std::size_t d = 0; d < reactive.size(); ++d) {
    EXPECT_GT(reactive[d].median, passive[d].median);
    EXPECT_LE(reactive[d].min, reactive[d].median);
  }
  EXPECT_LT(reactive[2].median, reactive[0].median);  // from the front < from behind
}

TEST(EnvelopeCampaign, TheResultsDoNotDependOnTheNumberOfJobs) {
  ex::EnvelopeOptions o = smallCampaign();
  o.scan_cells = 2;
  auto one = ex::runEnvelope(syntheticPlant(nullptr), o);
  o.jobs = 3;
  auto three = ex::runEnvelope(syntheticPlant(nullptr), o);
  ASSERT_TRUE(one && three);
  EXPECT_EQ(ex::envelopeCsv(*one), ex::envelopeCsv(*three));
  EXPECT_EQ(ex::envelopeJson(*one), ex::envelopeJson(*three));
  EXPECT_EQ(ex::envelopeScanCsv(*one), ex::envelopeScanCsv(*three));
  EXPECT_EQ(ex::envelopeMarkdown(*one, true), ex::envelopeMarkdown(*three, true));
}

TEST(EnvelopeCampaign, TheDenseScanFindsSurvivalThatIsNotMonotone) {
  ex::EnvelopeOptions o = smallCampaign();
  o.scan_cells = 3;
  auto monotone = ex::runEnvelope(syntheticPlant(nullptr), o);
  auto islands = ex::runEnvelope(syntheticPlant(nullptr, true), o);
  ASSERT_TRUE(monotone && islands);
  ASSERT_EQ(monotone->scans.size(), 6u);
  for (const ex::EnvelopeScan& s : monotone->scans) {
    EXPECT_TRUE(s.monotone());
    EXPECT_EQ(s.impulses.size(), 61u);
    // The lowest fall is one grid step above the bisection's threshold.
    const ex::EnvelopeCell& c = monotone->cells[static_cast<std::size_t>(s.cell)];
    EXPECT_NEAR(s.firstFall(), c.search.threshold + c.search.step, 1e-9);
  }
  for (const ex::EnvelopeScan& s : islands->scans) EXPECT_FALSE(s.monotone());
  EXPECT_NE(islands->walks, monotone->walks - 1);  // the scans' walks are counted
  EXPECT_NE(ex::envelopeJson(*islands).find("\"non_monotone_cells\": 6"), std::string::npos);
}

// The synthetic robot with noise: each seed moves its threshold by 0, 0.1, ..., 0.4 N s.
double seedShift(std::uint64_t seed) { return 0.1 * static_cast<double>(seed % 5); }

ex::EnvelopePlant noisyPlant() {
  ex::EnvelopePlant plant = syntheticPlant(nullptr);
  plant.walk = [inner = plant.walk](const ex::EnvelopeWalk& w) {
    ex::EnvelopeWalk shifted = w;
    shifted.impulse = w.impulse - seedShift(w.seed);
    return inner(shifted);
  };
  return plant;
}

TEST(EnvelopeCampaign, ACellsThresholdIsTheMedianOfItsNoiseRealisations) {
  ex::EnvelopeOptions o = smallCampaign();
  auto single = ex::runEnvelope(noisyPlant(), o);
  o.seeds = 3;
  auto repeated = ex::runEnvelope(noisyPlant(), o);
  ASSERT_TRUE(single && repeated);
  ASSERT_EQ(repeated->cells.size(), 3u * single->cells.size());
  std::map<std::uint64_t, int> seen;
  for (int c = 0; c < 2; ++c) {
    for (int d = 0; d < o.directions; ++d) {
      for (int p = 0; p < o.phases; ++p) {
        // The first realisation is the single-seed campaign's cell.
        const ex::EnvelopeCell& first = repeated->cell(c, d, p, 0);
        EXPECT_EQ(first.seed, single->cell(c, d, p).seed);
        EXPECT_DOUBLE_EQ(first.search.threshold, single->cell(c, d, p).search.threshold);
        std::vector<double> thresholds;
        for (int r = 0; r < 3; ++r) {
          const ex::EnvelopeCell& cell = repeated->cell(c, d, p, r);
          EXPECT_EQ(cell.realisation, r);
          EXPECT_EQ(cell.phase, p);
          if (c == 0) ++seen[cell.seed];
          // Every configuration walks the same noise.
          EXPECT_EQ(cell.seed, repeated->cell(1, d, p, r).seed);
          ex::EnvelopeWalk w;
          w.configuration = repeated->options.configurations[static_cast<std::size_t>(c)];
          w.azimuth_deg = cell.azimuth_deg;
          w.push_time = cell.push_time;
          const double truth = syntheticThreshold(w) + seedShift(cell.seed);
          EXPECT_LE(cell.search.threshold, truth + 1e-12);
          EXPECT_GT(cell.search.threshold + cell.search.step, truth);
          thresholds.push_back(cell.search.threshold);
        }
        std::sort(thresholds.begin(), thresholds.end());
        EXPECT_DOUBLE_EQ(repeated->threshold(c, d, p), thresholds[1]);
      }
    }
  }
  EXPECT_EQ(seen.size(), 3u * 4u * 3u);  // a seed of its own for every search of a configuration
  const auto summaries = ex::directionSummaries(*repeated, 0);
  ASSERT_EQ(summaries[1].thresholds.size(), 3u);  // one per phase
  EXPECT_DOUBLE_EQ(summaries[1].thresholds[2], repeated->threshold(0, 1, 2));
  EXPECT_EQ(lines(ex::envelopeCsv(*repeated)).size(), 1u + 72u);
  EXPECT_DOUBLE_EQ(parseJson(ex::envelopeJson(*repeated))["seeds"].number, 3.0);
  EXPECT_NE(ex::envelopeMarkdown(*repeated, true).find("3 realisations of the sensor noise"),
            std::string::npos);
  EXPECT_EQ(ex::envelopeMarkdown(*single, true).find("realisations"), std::string::npos);
}

TEST(EnvelopeCampaign, OutputsHoldEveryCellAndTheRatio) {
  auto result = ex::runEnvelope(syntheticPlant(nullptr), smallCampaign());
  ASSERT_TRUE(result);
  const std::vector<std::string> csv = lines(ex::envelopeCsv(*result));
  ASSERT_EQ(csv.size(), 1u + 24u);
  EXPECT_EQ(csv[0],
            "configuration,azimuth_deg,phase,push_time_s,support_foot,support_phase,"
            "step_fraction,threshold_ns,censored,walks,realisation,seed");
  EXPECT_EQ(csv[1].rfind("reactive,0,0,4,left,double,0,", 0), 0u) << csv[1];
  const Json json = parseJson(ex::envelopeJson(*result));
  EXPECT_EQ(json["plant"].string, "synthetic");
  ASSERT_EQ(json["speed"].items.size(), 3u);
  EXPECT_DOUBLE_EQ(json["speed"].items[0].number, 0.1);  // the plant's request
  EXPECT_DOUBLE_EQ(json["push_duration"].number, 0.1);
  const Json& configurations = json["configurations"];
  ASSERT_EQ(configurations.items.size(), 2u);
  EXPECT_EQ(configurations.items[1]["name"].string, "no_reactive");
  const Json& directions = configurations.items[0]["directions"];
  ASSERT_EQ(directions.items.size(), 4u);
  EXPECT_DOUBLE_EQ(directions.items[2]["azimuth_deg"].number, 180.0);
  EXPECT_EQ(directions.items[2]["thresholds_ns"].items.size(), 3u);
  EXPECT_DOUBLE_EQ(directions.items[2]["median_ns"].number,
                   ex::directionSummaries(*result, 0)[2].median);
  const std::string md = ex::envelopeMarkdown(*result, true);
  EXPECT_NE(md.find("median ratio reactive / no_reactive"), std::string::npos);
  EXPECT_NE(md.find("polar.png"), std::string::npos);
  EXPECT_NE(md.find("heatmap_no_reactive.png"), std::string::npos);
}
}  // namespace
