// Wilson score intervals and Fisher's exact test (trial_statistics.hpp) against values computed
// independently: by hand from the hypergeometric formula, and the paper's figures
// (docs/experiments.md, "Statistics": 11/30 against 0/30, p about 3e-4; Wilson [21.9 %, 54.5 %] and
// [0 %, 11.4 %]).
#include <gtest/gtest.h>

#include <cmath>

#include "rstep/experiments/trial_statistics.hpp"

namespace rstep::experiments {
namespace {

TEST(TrialStatistics, WilsonIntervalsOfThePapersPendulumTrials) {
  const auto with = wilsonInterval(11, 30);
  EXPECT_NEAR(with[0], 0.219, 5e-4);
  EXPECT_NEAR(with[1], 0.545, 5e-4);
  // The closed form evaluated in Python (z = 1.959963984540054).
  EXPECT_NEAR(with[0], 0.21873920806100708, 1e-12);
  EXPECT_NEAR(with[1], 0.5448643634520511, 1e-12);
  const auto none = wilsonInterval(0, 30);
  EXPECT_NEAR(none[0], 0.0, 1e-15);
  EXPECT_NEAR(none[1], 0.114, 5e-4);
  EXPECT_NEAR(none[1], 0.11351339317396875, 1e-12);
}

TEST(TrialStatistics, WilsonIntervalProperties) {
  for (int n : {1, 2, 5, 10, 30, 100}) {
    for (int k = 0; k <= n; ++k) {
      const auto ci = wilsonInterval(k, n);
      const double rate = static_cast<double>(k) / n;
      EXPECT_GE(ci[0], 0.0);
      EXPECT_LE(ci[1], 1.0);
      EXPECT_LE(ci[0], rate + 1e-15) << k << "/" << n;
      EXPECT_GE(ci[1], rate - 1e-15) << k << "/" << n;
      // Symmetric: the interval of the complement is the mirror image.
      const auto mirror = wilsonInterval(n - k, n);
      EXPECT_NEAR(ci[0], 1.0 - mirror[1], 1e-12);
    }
  }
  // The 90 % interval lies inside the 95 % one.
  const auto ci90 = wilsonInterval(11, 30, 1.6448536269514722);
  const auto ci95 = wilsonInterval(11, 30);
  EXPECT_GT(ci90[0], ci95[0]);
  EXPECT_LT(ci90[1], ci95[1]);
  const auto empty = wilsonInterval(0, 0);
  EXPECT_EQ(empty[0], 0.0);
  EXPECT_EQ(empty[1], 1.0);
}

TEST(TrialStatistics, FisherExactTestOfThePapersPendulumTrials) {
  // 11 falls of 30 against 0 of 30: margins 11 and 49 of 60. Only the two extreme tables (11 in
  // one group, none in the other) are as improbable as the observed one, so
  // p = 2 C(30, 11) / C(60, 11) = 2 * 54627300 / 342700125300 = 3.18805e-4 (the paper's
  // "about 3e-4").
  const double expected = 2.0 * 54627300.0 / 342700125300.0;
  EXPECT_NEAR(fisherExactTwoSided(11, 30, 0, 30), expected, 1e-12);
  EXPECT_NEAR(fisherExactTwoSided(0, 30, 11, 30), expected, 1e-12);
  EXPECT_NEAR(expected, 3.188e-4, 1e-7);
}

TEST(TrialStatistics, FisherExactTestAgainstHandComputedTables) {
  // 3/10 against 7/10: margins 10 and 10 of 20; P(x) = C(10, x) C(10, 10 - x) / C(20, 10).
  // Tables at least as extreme: x <= 3 and x >= 7, so
  // p = 2 (1 + 100 + 2025 + 14400) / 184756 = 0.17889...
  EXPECT_NEAR(fisherExactTwoSided(3, 10, 7, 10), 2.0 * (1 + 100 + 2025 + 14400) / 184756.0, 1e-12);
  // 1/5 against 4/6: margins 5 (events) of 11; C(11, 5) = 462. P(x) for x = 0..5:
  // C(5,x) C(6,5-x): 6, 75, 200, 150, 30, 1. Observed x = 1 (75): tables with P <= 75/462 are
  // x = 0, 1, 4, 5: p = (6 + 75 + 30 + 1) / 462.
  EXPECT_NEAR(fisherExactTwoSided(1, 5, 4, 6), 112.0 / 462.0, 1e-12);
  // Equal rates: p = 1; an empty margin: 1.
  EXPECT_NEAR(fisherExactTwoSided(5, 10, 5, 10), 1.0, 1e-12);
  EXPECT_EQ(fisherExactTwoSided(0, 10, 0, 10), 1.0);
  EXPECT_EQ(fisherExactTwoSided(10, 10, 10, 10), 1.0);
  // 10/10 against 0/10: 2 / C(20, 10).
  EXPECT_NEAR(fisherExactTwoSided(10, 10, 0, 10), 2.0 / 184756.0, 1e-15);
}

}  // namespace
}  // namespace rstep::experiments
