// rstep_bench_mpc_100hz: the dense and the structured (Riccati interior-point) MPC solve on the
// same instances, in the same run, per solve (docs/mpc.md, "The structured solver"):
//
//   rstep_bench_mpc_100hz [--rounds R] [--solves S]
//
// The instances: a walk at 0.1 m/s from standing, the CoM kicked by 0.1 m/s forward at 1.6 s,
// following the dense MPC's own plan; its states are replayed, S solves (default 400: 4 s, five
// stance changes) per round, R rounds (default 3), the two solvers alternating solve by solve
// so that both see the same machine load. Both size policies' default (kFixed); the dense solver
// warm-started from the previous active set (as in the walk; its best case), the structured one
// cold. The same at 10 Hz (T = 0.1 s, N = 16), for the "no slower at 10 Hz" check. Prints, per
// configuration, the mean, median, p99 (nearest rank) and max wall time of HerdtMpc::solve
// (build + solve) in microseconds, and the dense / structured ratios of the median and p99; and
// the same of the thread's CPU time (CLOCK_THREAD_CPUTIME_ID), which time slices given to other
// processes during a solve do not inflate (on a shared machine they dominate the wall p99).
#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#include "rstep/mpc/herdt_mpc.hpp"

namespace {

using rstep::mpc::HerdtMpc;
using rstep::mpc::MpcParameters;
using rstep::mpc::MpcSolver;

struct Instance {
  double time;
  Eigen::Vector3d sx, sy;
};

MpcParameters parameters(bool fine, MpcSolver solver) {
  MpcParameters p;
  if (fine) {
    p.sampling_period = 0.01;
    p.horizon = 160;
  }
  p.solver = solver;
  return p;
}

std::vector<Instance> record(bool fine, int solves) {
  const MpcParameters p = parameters(fine, MpcSolver::kDense);
  HerdtMpc mpc = HerdtMpc::create(p).value();
  std::vector<Instance> r;
  Eigen::Vector3d sx = Eigen::Vector3d::Zero();
  Eigen::Vector3d sy = Eigen::Vector3d::Zero();
  const double t_s = p.sampling_period;
  for (int k = 0; k < solves; ++k) {
    const double t = k * t_s;
    r.push_back({t, sx, sy});
    mpc.solve(t, sx, sy, {0.1, 0.0}, true);
    const Eigen::Vector2d jerk = mpc.jerkAt(t);
    sx = rstep::mpc::integrateJerk(sx, jerk.x(), t_s);
    sy = rstep::mpc::integrateJerk(sy, jerk.y(), t_s);
    if (std::abs(t + t_s - 1.6) < 1e-9) sx(1) += 0.1;
  }
  return r;
}

double cpuNowUs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e6 * static_cast<double>(ts.tv_sec) + 1e-3 * static_cast<double>(ts.tv_nsec);
}

struct Stats {
  double mean = 0, median = 0, p99 = 0, max = 0;
  int failed = 0;
  double iterations = 0;  // mean
};

Stats stats(std::vector<double> us, int failed, double iterations) {
  Stats s;
  std::sort(us.begin(), us.end());
  const auto n = us.size();
  for (const double v : us) s.mean += v / static_cast<double>(n);
  s.median = n % 2 == 1 ? us[n / 2] : 0.5 * (us[n / 2 - 1] + us[n / 2]);
  const auto rank = static_cast<std::size_t>(std::ceil(0.99 * static_cast<double>(n)));
  s.p99 = us[std::max<std::size_t>(rank, 1) - 1];
  s.max = us.back();
  s.failed = failed;
  s.iterations = iterations / static_cast<double>(n);
  return s;
}

void run(bool fine, int rounds, int solves) {
  const std::vector<Instance> walk = record(fine, solves);
  HerdtMpc dense = HerdtMpc::create(parameters(fine, MpcSolver::kDense)).value();
  HerdtMpc riccati = HerdtMpc::create(parameters(fine, MpcSolver::kRiccati)).value();
  std::vector<double> t_dense;
  std::vector<double> t_riccati;
  std::vector<double> c_dense;
  std::vector<double> c_riccati;
  int failed_dense = 0;
  int failed_riccati = 0;
  double it_dense = 0;
  double it_riccati = 0;
  const Eigen::Vector2d vref(0.1, 0.0);
  for (int r = 0; r < rounds; ++r) {
    dense.reset();
    riccati.reset();
    for (const Instance& in : walk) {
      double cpu = cpuNowUs();
      auto start = std::chrono::steady_clock::now();
      const auto a = dense.solve(in.time, in.sx, in.sy, vref, true);
      t_dense.push_back(
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start)
              .count());
      c_dense.push_back(cpuNowUs() - cpu);
      cpu = cpuNowUs();
      start = std::chrono::steady_clock::now();
      const auto b = riccati.solve(in.time, in.sx, in.sy, vref, true);
      t_riccati.push_back(
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start)
              .count());
      c_riccati.push_back(cpuNowUs() - cpu);
      failed_dense += a.qp.status == rstep::mpc::QpStatus::kOptimal ? 0 : 1;
      failed_riccati += b.qp.status == rstep::mpc::QpStatus::kOptimal ? 0 : 1;
      it_dense += a.qp.iterations;
      it_riccati += b.qp.iterations;
    }
  }
  const Stats d = stats(t_dense, failed_dense, it_dense);
  const Stats s = stats(t_riccati, failed_riccati, it_riccati);
  const Stats cd = stats(c_dense, failed_dense, it_dense);
  const Stats cs = stats(c_riccati, failed_riccati, it_riccati);
  const MpcParameters p = parameters(fine, MpcSolver::kDense);
  std::printf("%s (T = %g s, N = %d): %d solves x %d rounds\n", fine ? "100 Hz" : "10 Hz",
              p.sampling_period, p.horizon, solves, rounds);
  std::printf("  %-22s %10s %10s %10s %10s %8s %8s\n", "solver", "mean_us", "median_us", "p99_us",
              "max_us", "iters", "failed");
  using Row = std::pair<const char*, const Stats&>;
  for (const auto& [name, st] : {Row{"dense (warm)", d}, Row{"riccati_ipm (cold)", s},
                                 Row{"dense, CPU time", cd}, Row{"riccati_ipm, CPU time", cs}}) {
    std::printf("  %-22s %10.1f %10.1f %10.1f %10.1f %8.1f %8d\n", name, st.mean, st.median, st.p99,
                st.max, st.iterations, st.failed);
  }
  std::printf("  ratio dense / riccati: median %.2f, p99 %.2f (CPU time: %.2f, %.2f)\n",
              d.median / s.median, d.p99 / s.p99, cd.median / cs.median, cd.p99 / cs.p99);
}

}  // namespace

int main(int argc, char** argv) {
  int rounds = 3;
  int solves = 400;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--rounds") == 0) rounds = std::max(1, std::atoi(argv[i + 1]));
    if (std::strcmp(argv[i], "--solves") == 0) solves = std::max(2, std::atoi(argv[i + 1]));
  }
  run(true, rounds, solves);
  // 10 Hz: the same 4 s walk has solves / 10 solves; more rounds for as many samples.
  run(false, rounds * 10, std::max(2, solves / 10));
  return 0;
}
