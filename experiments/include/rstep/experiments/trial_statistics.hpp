// Statistics of repeated trials with a yes/no outcome (a fall): the Wilson score interval of a
// rate and Fisher's exact test of two rates, as the paper reports its pendulum trials (11/30
// against 0/30, p about 3e-4; docs/experiments.md, "Statistics").
#pragma once

#include <array>

namespace rstep::experiments {

/// z of a two-sided 95 % interval, the 0.975 quantile of the standard normal distribution.
inline constexpr double kZ95 = 1.959963984540054;

/// The Wilson score interval [lo, hi] of the rate k/n (Wilson 1927):
///   centre = (k + z^2/2) / (n + z^2),
///   half   = z / (n + z^2) * sqrt(k (n - k) / n + z^2 / 4),
/// clamped to [0, 1]. Preconditions: 0 <= k <= n, n > 0 (n = 0 gives [0, 1]).
std::array<double, 2> wilsonInterval(int k, int n, double z = kZ95);

/// Two-sided p of Fisher's exact test for the 2x2 table
///   group 1: k1 events of n1, group 2: k2 events of n2,
/// the sum of the hypergeometric probabilities (margins fixed) of every table no more probable
/// than the observed one (with a relative tolerance of 1e-7 for ties, as R's fisher.test).
/// Preconditions: 0 <= k1 <= n1, 0 <= k2 <= n2. Returns 1 when a margin is empty.
double fisherExactTwoSided(int k1, int n1, int k2, int n2);

}  // namespace rstep::experiments
