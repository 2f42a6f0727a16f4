// Wilson interval and Fisher's exact test (trial_statistics.hpp).
#include "rstep/experiments/trial_statistics.hpp"

#include <algorithm>
#include <cmath>

namespace rstep::experiments {

std::array<double, 2> wilsonInterval(int k, int n, double z) {
  if (n <= 0) return {0.0, 1.0};
  const double nd = n, kd = k, z2 = z * z;
  const double centre = (kd + 0.5 * z2) / (nd + z2);
  const double half = z / (nd + z2) * std::sqrt(kd * (nd - kd) / nd + 0.25 * z2);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

namespace {

// log of C(n, k).
double logChoose(int n, int k) {
  return std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0);
}

}  // namespace

double fisherExactTwoSided(int k1, int n1, int k2, int n2) {
  const int events = k1 + k2;  // the first column's margin
  const int total = n1 + n2;
  if (n1 <= 0 || n2 <= 0 || events == 0 || events == total) return 1.0;
  // P(X = x): x events in group 1 with the margins fixed (hypergeometric).
  const double log_denominator = logChoose(total, events);
  const auto probability = [&](int x) {
    return std::exp(logChoose(n1, x) + logChoose(n2, events - x) - log_denominator);
  };
  const double observed = probability(k1);
  double p = 0;
  for (int x = std::max(0, events - n2); x <= std::min(events, n1); ++x) {
    const double px = probability(x);
    if (px <= observed * (1.0 + 1e-7)) p += px;
  }
  return std::min(1.0, p);
}

}  // namespace rstep::experiments
