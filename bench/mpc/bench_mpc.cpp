// Benchmarks of the MPC baseline (docs/mpc.md, "Benchmarks"):
//
//   BM_QpSolve/fine/policy/warm  QpSolver::solve on recorded QPs of a walk (one QP per
//                                iteration, cycling): fine = 0 for T = 0.1 s, N = 16 (36
//                                variables, 76 rows), 1 for T = 0.01 s, N = 160 (324 x 652);
//                                policy = 0 fixed, 1 varying; warm = 1 starts from the QP's own
//                                optimal active set (the ideal hot start: no iteration left, the
//                                cost of rebuilding the factorisation), 0 cold.
//   BM_MpcStep/fine/policy/warm  HerdtMpc::solve (build the QP from the state + solve) along a
//                                recorded walk, warm = the previous solve's mapped active set.
//
// The walk: 0.1 m/s forward from standing, the MPC following its own plan exactly, the CoM
// velocity kicked by 0.1 m/s forward at 1.6 s.
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <vector>

#include "rstep/mpc/herdt_mpc.hpp"

namespace rstep::mpc {
namespace {

MpcParameters parameters(bool fine, bool varying) {
  MpcParameters p;
  if (fine) {
    p.sampling_period = 0.01;
    p.horizon = 160;
  }
  p.size_policy = varying ? SizePolicy::kVarying : SizePolicy::kFixed;
  return p;
}

struct Recording {
  std::vector<double> time;
  std::vector<Eigen::Vector3d> sx, sy;
  std::vector<QpProblem> problems;
};

/// `solves` solves of the walk, every sampling period.
Recording record(bool fine, bool varying, int solves) {
  const MpcParameters p = parameters(fine, varying);
  HerdtMpc mpc = HerdtMpc::create(p).value();
  Recording r;
  Eigen::Vector3d sx = Eigen::Vector3d::Zero();
  Eigen::Vector3d sy = Eigen::Vector3d::Zero();
  const double t_s = p.sampling_period;
  for (int k = 0; k < solves; ++k) {
    const double t = k * t_s;
    r.time.push_back(t);
    r.sx.push_back(sx);
    r.sy.push_back(sy);
    mpc.solve(t, sx, sy, {0.1, 0.0}, true);
    r.problems.push_back(mpc.problem());
    const Eigen::Vector2d jerk = mpc.jerkAt(t);
    sx = integrateJerk(sx, jerk.x(), t_s);
    sy = integrateJerk(sy, jerk.y(), t_s);
    if (std::abs(t + t_s - 1.6) < 1e-9) sx(1) += 0.1;
  }
  return r;
}

int solvesFor(bool fine) { return fine ? 200 : 80; }

void BM_QpSolve(benchmark::State& state) {
  const bool fine = state.range(0) != 0;
  const bool varying = state.range(1) != 0;
  const bool warm = state.range(2) != 0;
  const Recording r = record(fine, varying, solvesFor(fine));
  QpSolver solver;
  solver.reserve(r.problems[0].variables() + 8, 4, r.problems[0].inequalities() + 20);
  std::vector<std::vector<int>> active;
  for (const QpProblem& p : r.problems) {
    solver.solve(p);
    active.emplace_back(solver.activeSet().begin(), solver.activeSet().end());
  }
  std::size_t i = 0;
  int iterations = 0;
  for (auto _ : state) {
    const QpInfo info = solver.solve(
        r.problems[i], warm ? std::span<const int>(active[i]) : std::span<const int>{});
    iterations += info.iterations;
    benchmark::DoNotOptimize(info.objective);
    i = (i + 1) % r.problems.size();
  }
  state.counters["variables"] = r.problems[0].variables();
  state.counters["iterations"] = benchmark::Counter(iterations, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_QpSolve)
    ->ArgNames({"fine", "varying", "warm"})
    ->ArgsProduct({{0, 1}, {0, 1}, {0, 1}})
    ->Unit(benchmark::kMicrosecond);

void BM_MpcStep(benchmark::State& state) {
  const bool fine = state.range(0) != 0;
  const bool varying = state.range(1) != 0;
  const bool warm = state.range(2) != 0;
  const Recording r = record(fine, varying, solvesFor(fine));
  HerdtMpc mpc = HerdtMpc::create(parameters(fine, varying)).value();
  std::size_t i = 0;
  for (auto _ : state) {
    if (i == 0) {
      state.PauseTiming();
      mpc.reset();
      state.ResumeTiming();
    }
    const MpcSolveInfo info = mpc.solve(r.time[i], r.sx[i], r.sy[i], {0.1, 0.0}, warm);
    benchmark::DoNotOptimize(info.qp.objective);
    i = (i + 1) % r.time.size();
  }
}
BENCHMARK(BM_MpcStep)
    ->ArgNames({"fine", "varying", "warm"})
    ->ArgsProduct({{0, 1}, {0, 1}, {0, 1}})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace rstep::mpc

BENCHMARK_MAIN();
