// Speed of the simulated Nao (rstep_mujoco), rendering off. docs/simulation.md has the figures
// and the command.
//
//   BM_ControlPeriod/dt_us   NaoSimulation::step: one 10 ms control period (physics steps of
//                            dt_us microseconds, servo targets, pushes, fall check, one
//                            mj_forward, the sensors) of the robot standing with bent knees.
//                            Counter sim_s_per_s = simulated seconds per wall-clock second (the
//                            real-time factor); the target is >= 10 on one core.
//   BM_ControlPeriodNoisy    the same with sensor noise, a 3-frame delay, a pendulum and a beam
//                            in the model (the experiments' configuration).
//   BM_MjStep/dt_us          mj_step alone on the same model and state: the floor.
//   BM_BuildModel            naoMjcf + mj_loadXML + the first reset (once per trial).
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include <cstdlib>
#include <string>

#include "rstep/config/robot_loader.hpp"
#include "rstep/mujoco/simulation.hpp"
#include "rstep/mujoco/stance.hpp"

namespace {

using rstep::JointAngles;
using rstep::RobotDescription;
using rstep::mujoco::NaoSimulation;
using rstep::mujoco::SimulationOptions;

const RobotDescription& nao() {
  static const RobotDescription d = [] {
    auto loaded = rstep::config::loadRobotDescription(std::string(RSTEP_SOURCE_DIR) +
                                                      "/data/robots/nao_v5.yaml");
    if (!loaded) std::abort();
    return *loaded;
  }();
  return d;
}

const JointAngles& stance() {
  static const JointAngles q = [] {
    auto k = rstep::NaoKinematics::create(nao());
    if (!k) std::abort();
    auto pose = rstep::mujoco::standingPose(*k);
    if (!pose) std::abort();
    return *pose;
  }();
  return q;
}

NaoSimulation make(const SimulationOptions& o) {
  auto sim = NaoSimulation::create(nao(), o);
  if (!sim) std::abort();
  NaoSimulation s = std::move(sim).value();
  s.reset(stance());
  // Past the settling of the first second, as in a run.
  for (int i = 0; i < 100; ++i) s.step(stance());
  return s;
}

void run(benchmark::State& state, NaoSimulation& sim) {
  for (auto _ : state) {
    sim.step(stance());
    benchmark::DoNotOptimize(sim.sensors());
  }
  state.counters["sim_s_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * nao().control_period, benchmark::Counter::kIsRate);
  if (sim.fallen()) state.SkipWithError("the robot fell");
}

void BM_ControlPeriod(benchmark::State& state) {
  SimulationOptions o;
  o.model.timestep = static_cast<double>(state.range(0)) * 1e-6;
  NaoSimulation sim = make(o);
  run(state, sim);
}
BENCHMARK(BM_ControlPeriod)->Arg(1000)->Arg(2000)->Arg(500)->Unit(benchmark::kMicrosecond);

void BM_ControlPeriodNoisy(benchmark::State& state) {
  SimulationOptions o;
  o.delay_frames = 3;
  o.joint_noise = 0.001;
  o.body_angle_noise = 0.005;
  o.gyro_noise = 0.01;
  o.accelerometer_noise = 0.05;
  o.fsr_noise = 0.2;
  o.model.pendulum = rstep::mujoco::PendulumOptions{};
  o.model.beam = rstep::mujoco::BeamOptions{};
  o.model.beam->center_world = Eigen::Vector2d(0.5, 0.0);
  NaoSimulation sim = make(o);
  run(state, sim);
}
BENCHMARK(BM_ControlPeriodNoisy)->Unit(benchmark::kMicrosecond);

void BM_MjStep(benchmark::State& state) {
  SimulationOptions o;
  o.model.timestep = static_cast<double>(state.range(0)) * 1e-6;
  NaoSimulation sim = make(o);
  // A copy of the model and data: mj_step on the simulation's state without its loop.
  mjModel* m = mj_copyModel(nullptr, sim.model());
  mjData* d = mj_copyData(nullptr, m, sim.data());
  for (auto _ : state) mj_step(m, d);
  state.counters["sim_s_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * m->opt.timestep, benchmark::Counter::kIsRate);
  mj_deleteData(d);
  mj_deleteModel(m);
}
BENCHMARK(BM_MjStep)->Arg(1000)->Arg(2000)->Unit(benchmark::kMicrosecond);

void BM_BuildModel(benchmark::State& state) {
  for (auto _ : state) {
    auto sim = NaoSimulation::create(nao(), SimulationOptions{});
    if (!sim) std::abort();
    benchmark::DoNotOptimize(sim->time());
  }
}
BENCHMARK(BM_BuildModel)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
