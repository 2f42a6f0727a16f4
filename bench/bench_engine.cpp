// One whole walking-engine frame: WalkRequest and SensorFrame in, 26 joint
// angles out: pattern generator, ZMP generator, sensor processing, controller and observer,
// Algorithm 1 with kinematic and IK vetoes, swing leg, orientation controller, coordinate
// conversion (com_iterations passes of leg IK + whole-body CoM), arms.
//
// The sensor frames are recorded once from the engine in closed loop with the LIPM robot
// (walking at 0.1 m/s, turning after 6 s, pushed at 3 s and 9 s so that steps are modified),
// then replayed into a fresh engine: the replay reproduces the recorded run exactly and times
// only WalkingEngine::step(). Per-frame times are taken with steady_clock around each call; the
// counters give the median and the 99th percentile over all replayed frames. The floor to quote
// it against is BM_Floor/100 (the two bare preview dot products of eq. 5).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <string>
#include <vector>

#include "rstep/config/engine_loader.hpp"
#include "rstep/config/robot_loader.hpp"
#include "rstep/core/engine/walking_engine.hpp"
#include "rstep/sim/lipm_robot.hpp"

namespace {

using Clock = std::chrono::steady_clock;

struct Recording {
  std::vector<rstep::WalkRequest> requests;
  std::vector<rstep::SensorFrame> sensors;
};

rstep::EngineParameters engineParameters() {
  rstep::EngineParameters p;
  p.sensors.delay_frames = 0;
  return p;
}

const rstep::RobotDescription* robot() {
  static const auto loaded =
      rstep::config::loadRobotDescription(RSTEP_SOURCE_DIR "/data/robots/nao_v5.yaml");
  return loaded ? &*loaded : nullptr;
}

const Recording* recording() {
  static const Recording recorded = [] {
    Recording r;
    if (robot() == nullptr) return r;
    auto engine = rstep::WalkingEngine::create(*robot(), engineParameters());
    rstep::sim::LipmPlantParameters plant;
    plant.mass = rstep::totalMass(*robot());
    plant.fall_criterion = rstep::sim::FallCriterion::kCapturePoint;
    const std::array<rstep::sim::Push, 2> pushes{
        rstep::sim::Push{rstep::sim::PushKind::kForce, 3.0, {4.0, 0.0}, 0.1},
        rstep::sim::Push{rstep::sim::PushKind::kForce, 9.0, {-4.0, 0.0}, 0.1}};
    auto lipm = rstep::sim::LipmRobot::create(plant, robot()->feet, pushes);
    if (!engine || !lipm) return r;
    lipm->reset(*engine);
    const int frames = 1200;
    for (int k = 0; k < frames; ++k) {
      const rstep::WalkRequest request{0.1, 0.0, k > 600 ? 0.3 : 0.0, k >= 20};
      r.requests.push_back(request);
      r.sensors.push_back(lipm->sensors());
      engine->step(request, lipm->sensors());
      lipm->advance(*engine);
    }
    return r;
  }();
  return recorded.requests.empty() ? nullptr : &recorded;
}

double percentile(std::vector<double>& v, double q) {
  if (v.empty()) return 0;
  const auto i = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(i), v.end());
  return v[i];
}

/// Replays the recording into a fresh engine, pass after pass while the benchmark runs;
/// frame(engine, request, sensors) runs one frame (the reset between passes is not timed).
/// False (and the benchmark skipped) if the robot or the engine could not be made.
template <class Frame>
bool replay(benchmark::State& state, const rstep::EngineParameters& parameters, bool stage_timing,
            Frame&& frame) {
  const Recording* r = recording();
  if (r == nullptr) {
    state.SkipWithError("data/robots/nao_v5.yaml not loadable");
    return false;
  }
  auto engine = rstep::WalkingEngine::create(*robot(), parameters);
  if (!engine) {
    state.SkipWithError("engine");
    return false;
  }
  engine->setStageTiming(stage_timing);
  std::size_t i = 0;
  for (auto _ : state) {
    if (i == r->requests.size()) {
      state.PauseTiming();
      engine->reset();
      i = 0;
      state.ResumeTiming();
    }
    frame(*engine, r->requests[i], r->sensors[i]);
    ++i;
  }
  return true;
}

void timeFrames(benchmark::State& state, const rstep::EngineParameters& parameters) {
  std::vector<double> ns;
  ns.reserve(1 << 20);
  std::int64_t modifications = 0;
  std::int64_t fallen = 0;  // frames the fall guard held (0: every frame did the full work)
  const bool ran =
      replay(state, parameters, false,
             [&](rstep::WalkingEngine& engine, const rstep::WalkRequest& request,
                 const rstep::SensorFrame& sensors) {
               const auto t0 = Clock::now();
               benchmark::DoNotOptimize(engine.step(request, sensors));
               const auto t1 = Clock::now();
               modifications += engine.signals().modification_count;
               if ((engine.signals().flags & rstep::kEngineFallen) != 0) ++fallen;
               if (ns.size() < ns.capacity()) {
                 ns.push_back(static_cast<double>(
                     std::chrono::duration_cast<std::chrono::nanoseconds>(t1 - t0).count()));
               }
             });
  if (!ran || ns.empty()) return;
  state.counters["frame_med_us"] = percentile(ns, 0.5) * 1e-3;
  state.counters["frame_p99_us"] = percentile(ns, 0.99) * 1e-3;
  state.counters["frame_max_us"] = *std::max_element(ns.begin(), ns.end()) * 1e-3;
  state.counters["modifications"] = static_cast<double>(modifications);
  state.counters["fallen_frames"] = static_cast<double>(fallen);
}

void BM_EngineFrame(benchmark::State& state) {
  rstep::EngineParameters parameters = engineParameters();
  parameters.com_iterations = static_cast<int>(state.range(0));
  timeFrames(state, parameters);
}
BENCHMARK(BM_EngineFrame)->ArgName("com_iterations")->Arg(1)->Arg(2);

// The same replay with rstep's velocity feedback (a 3x3 observer gain, the gyro's CoM velocity).
void BM_EngineFrameVelocityFeedback(benchmark::State& state) {
  rstep::EngineParameters parameters = engineParameters();
  parameters.feedback = rstep::FeedbackStructure::kVelocity;
  timeFrames(state, parameters);
}
BENCHMARK(BM_EngineFrameVelocityFeedback);

// The same with the CoM from the legs as its velocity source (mujoco_real_nao_legs.yaml's
// structure: the whole-body CoM and a sole pose from the measured angles every frame).
void BM_EngineFrameLegsCom(benchmark::State& state) {
  rstep::EngineParameters parameters = engineParameters();
  parameters.feedback = rstep::FeedbackStructure::kVelocity;
  parameters.sensors.com_source = rstep::ComSource::kKinematics;
  timeFrames(state, parameters);
}
BENCHMARK(BM_EngineFrameLegsCom);

// The same replay with the simulated Nao's parameter set (data/engine/mujoco.yaml: the sole's
// tilt from the leg's forward kinematics each frame, residual filters, Algorithm 1's dead band).
void BM_EngineFrameMujocoParameters(benchmark::State& state) {
  auto loaded = rstep::config::loadEngineParameters(RSTEP_SOURCE_DIR "/data/engine/mujoco.yaml");
  if (!loaded) {
    state.SkipWithError("data/engine/mujoco.yaml not loadable");
    return;
  }
  rstep::EngineParameters parameters = *loaded;
  parameters.sensors.delay_frames = 0;  // as the recording
  timeFrames(state, parameters);
}
BENCHMARK(BM_EngineFrameMujocoParameters);

// Where the frame's time goes: the same replay with stage timing on, each stage's median and
// 99th percentile over all frames (counters <stage>_med_us, <stage>_p99_us). The clock reads
// themselves add about 10 x 20 ns to the frame.
void BM_EngineFrameStages(benchmark::State& state) {
  std::array<std::vector<double>, rstep::kEngineStageCount> ns;
  for (auto& v : ns) v.reserve(1 << 18);
  const bool ran = replay(state, engineParameters(), true,
                          [&](rstep::WalkingEngine& engine, const rstep::WalkRequest& request,
                              const rstep::SensorFrame& sensors) {
                            benchmark::DoNotOptimize(engine.step(request, sensors));
                            const auto& stage = engine.stageNanoseconds();
                            for (std::size_t j = 0; j < stage.size(); ++j) {
                              if (ns[j].size() < ns[j].capacity()) {
                                ns[j].push_back(static_cast<double>(stage[j]));
                              }
                            }
                          });
  if (!ran || ns[0].empty()) return;
  for (std::size_t j = 0; j < ns.size(); ++j) {
    const std::string name(rstep::kEngineStageNames[j]);
    state.counters[name + "_med_us"] = percentile(ns[j], 0.5) * 1e-3;
    state.counters[name + "_p99_us"] = percentile(ns[j], 0.99) * 1e-3;
  }
}
BENCHMARK(BM_EngineFrameStages);

}  // namespace
