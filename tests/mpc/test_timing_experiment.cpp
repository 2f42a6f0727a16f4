// The timing experiment's statistics, its timing.json and its structured 100 Hz configuration
// (no timing is asserted).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "rstep/mpc/timing_experiment.hpp"

namespace rstep::mpc {
namespace {

TEST(TimingStats, MeanMedianNearestRankP99MaxAndStanceChanges) {
  std::vector<double> t;
  std::vector<bool> flags;
  for (int i = 1; i <= 200; ++i) {
    t.push_back(i);
    flags.push_back(i == 7 || i == 50);
  }
  const TimingStats s = timingStats(t, flags);
  EXPECT_DOUBLE_EQ(s.mean_us, 100.5);
  EXPECT_DOUBLE_EQ(s.median_us, 100.5);
  EXPECT_DOUBLE_EQ(s.p99_us, 198.0);  // the 198th of 200 sorted values
  EXPECT_DOUBLE_EQ(s.max_us, 200.0);
  EXPECT_DOUBLE_EQ(s.stance_change_max_us, 50.0);
  EXPECT_EQ(s.samples, 200);
  EXPECT_EQ(s.stance_changes, 2);
  const TimingStats none = timingStats({3.0}, {false});
  EXPECT_DOUBLE_EQ(none.median_us, 3.0);
  EXPECT_TRUE(std::isnan(none.stance_change_max_us));
}

TEST(TimingJson, MapsEveryConfigurationToItsStatistics) {
  TimingResult r;
  for (const char* name : {"preview_engine", "mpc_10hz_fixed"}) {
    TimingSeries s;
    s.name = name;
    s.compute_us = {1.0, 2.0, 3.0};
    s.stance_change = {false, true, false};
    s.stats = timingStats(s.compute_us, s.stance_change);
    r.series.push_back(s);
  }
  const std::string json = timingJson(r);
  for (const char* key :
       {"\"preview_engine\"", "\"mpc_10hz_fixed\"", "\"mean_us\"", "\"median_us\"", "\"p99_us\"",
        "\"max_us\"", "\"stance_change_max_us\""}) {
    EXPECT_NE(json.find(key), std::string::npos) << key << "\n" << json;
  }
  EXPECT_NE(timingTable(r).find("| mpc_10hz_fixed |"), std::string::npos);
}

TEST(TimingExperiment, RunsTheStructured100HzMpc) {
  TimingOptions o;
  o.duration = 1.0;  // past the first stance change
  o.cold = false;
  o.resolve = false;
  const auto r = runTimingExperiment(o);
  ASSERT_TRUE(r.hasValue()) << r.error().message();
  const TimingSeries* structured = nullptr;
  for (const TimingSeries& s : r->series) {
    if (s.name == "mpc_100hz_structured") structured = &s;
  }
  ASSERT_NE(structured, nullptr);
  EXPECT_FALSE(structured->fell);
  EXPECT_EQ(structured->failed_solves, 0);
  EXPECT_EQ(structured->stats.samples, 100);
  EXPECT_EQ(structured->variables, 324);
  // timing.json maps it to the keys of the other configurations; timing.md has its row.
  const std::string json = timingJson(*r);
  const std::size_t at = json.find("\"mpc_100hz_structured\"");
  ASSERT_NE(at, std::string::npos) << json;
  const std::string entry = json.substr(at, json.find('}', at) - at);
  for (const char* key : {"\"mean_us\"", "\"median_us\"", "\"p99_us\"", "\"max_us\"",
                          "\"stance_change_max_us\"", "\"samples\""}) {
    EXPECT_NE(entry.find(key), std::string::npos) << key << "\n" << entry;
  }
  EXPECT_NE(timingTable(*r).find("| mpc_100hz_structured | 324 x "), std::string::npos)
      << timingTable(*r);
}

}  // namespace
}  // namespace rstep::mpc
