// rstep demo: the paper's experiments on built-in defaults, with a markdown report. For now:
// the gains of the Nao2012 set and the LIPM example (section VI-A), with the built-in
// reference and, where ../shared is found, the published one compared with its figures.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <thread>
#include <utility>

#include "commands.hpp"
#include "rstep/config/robot_loader.hpp"
#include "rstep/experiments/envelope.hpp"
#include "rstep/experiments/lipm_example_output.hpp"
#include "rstep/experiments/walk.hpp"
#ifdef RSTEP_HAVE_MPC
#include "rstep/mpc/timing_experiment.hpp"
#endif
#ifdef RSTEP_HAVE_MUJOCO
#include "rstep/experiments/mujoco_envelope.hpp"
#include "rstep/experiments/mujoco_experiment.hpp"
#include "rstep/experiments/mujoco_walk.hpp"
#include "rstep/mujoco/model.hpp"
#endif

namespace rstep::app {
namespace {

namespace ex = rstep::experiments;
namespace fs = std::filesystem;

constexpr const char* kPublishedReference = "../shared/data/lipm_example/zmp_ref.csv";

// The published reference relative to the current directory, else to the source tree.
std::optional<fs::path> findPublishedReference() {
  for (const fs::path& candidate :
       {fs::path(kPublishedReference), (fs::path(RSTEP_SOURCE_DIR) / kPublishedReference)}) {
    std::error_code ec;
    if (fs::is_regular_file(candidate, ec)) return candidate.lexically_normal();
  }
  return std::nullopt;
}

std::string number(double value, int digits = 10) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, value);
  return buffer;
}

const ex::PublishedFigure* published(const std::string& key) {
  for (const ex::PublishedFigure& p : ex::kPublishedFigures) {
    if (p.key == key) return &p;
  }
  return nullptr;
}

// Progress on stderr, so that stdout stays the command's result.
void stage(int index, int count, const std::string& what) {
  std::fprintf(stderr, "[%d/%d] %s\n", index, count, what.c_str());
}

void reportGains(ex::MarkdownReport& md, const PreviewGains& g) {
  const PreviewParameters& p = g.parameters;
  const auto triple = [](const Eigen::RowVector3d& v) {
    return "(" + number(v(0), 14) + ", " + number(v(1), 14) + ", " + number(v(2), 14) + ")";
  };
  md.heading(2, "Gains (Nao2012 parameters)")
      .paragraph("g = " + number(p.g) + " m/s^2, zc = " + number(p.zc) +
                 " m, dt = " + number(p.dt) + " s, N = " + std::to_string(p.preview) +
                 ", Qe = " + number(p.qe) + ", Qx = " + number(p.qx) + ", R = " + number(p.r) +
                 ", Ql = I, RO = I. Every gain in full precision: [gains.json](gains.json) (the "
                 "output of `rstep gains`).")
      .table({"quantity", "rstep", "reference (the paper's published example)"},
             {{"Gi", number(g.gi, 14), "-94.215686369793"},
              {"Gx", triple(g.gx), "(-3563.7824510997, -580.4767387348, 306.1393378686)"},
              {"Gd_1", number(g.gd(0), 12), "94.2156863698"},
              {"sum of Gd", number(g.gd.sum(), 12), "3248.96612126"},
              {"spectral radius of Ac", number(g.spectral_radius, 6), "0.9422"},
              {"relative residual of the DARE", number(g.residual, 3), "0 in exact arithmetic"}});
}

// One LIPM example section: what it is, its figures (with the published ones when given),
// and its plots, all linked relative to the report.
void reportLipm(ex::MarkdownReport& md, const std::string& title, const std::string& subdir,
                const ex::LipmExampleResult& result, const ex::LipmOutputs& outputs, bool compare) {
  md.heading(2, title).paragraph("Reference ZMP: " + result.input.zmp_ref_source + " (" +
                                 std::to_string(result.input.zmp_ref.size()) +
                                 " samples). Data: [" + subdir + "/lipm_example.csv](" + subdir +
                                 "/lipm_example.csv), [" + subdir + "/summary.json](" + subdir +
                                 "/summary.json).");
  std::vector<std::vector<std::string>> rows;
  bool all_agree = true;
  for (const ex::LipmFigure& f : ex::lipmExampleFigures(result)) {
    std::vector<std::string> row{f.description, f.frames.text(), number(f.value, 12)};
    if (compare) {
      const ex::PublishedFigure* p = published(f.key);
      const double expected = p ? std::strtod(std::string(p->printed).c_str(), nullptr) : NAN;
      const bool agrees = p && ex::agreesToPrintedDigits(f.value, p->printed);
      all_agree = all_agree && agrees;
      row.push_back(p ? std::string(p->printed) : "-");
      row.push_back(p ? number(std::abs(f.value - expected) / std::abs(expected), 2) : "-");
      row.push_back(agrees ? "yes" : "NO");
    }
    rows.push_back(std::move(row));
  }
  std::vector<std::string> header{"figure", "frames", "rstep [m]"};
  if (compare) {
    header.insert(header.end(), {"published [m]", "relative difference", "to printed digits"});
  }
  md.table(header, rows);
  if (compare) {
    md.paragraph(all_agree ? "Every figure agrees with the published one to the digits printed."
                           : "**Some figures differ from the published ones.**");
  }
  for (const ex::RenderedPlot& plot : outputs.plots) {
    const std::string link = subdir + "/" + plot.png.filename().string();
    if (plot.rendered) {
      md.image(title + ": " + plot.png.stem().string(), link);
    } else {
      md.paragraph("Plot " + link +
                   " skipped: gnuplot is not installed (`apt-get install "
                   "gnuplot-nox`); its script is " +
                   subdir + "/" + plot.script.filename().string() + ".");
    }
  }
}

#ifdef RSTEP_HAVE_MUJOCO
// Pushes from the front on the real_nao profile: the CoM measured from the legs with its rate
// (mujoco_real_nao_legs.yaml), the same with steps that take a faster correction
// (mujoco_real_nao_steps.yaml), and the profile's set (the tilt model of Fig. 1), with and
// without reactive stepping (docs/engine.md, "The CoM from the legs").
int reportLegsComDemo(const CLI::App& app, ex::MarkdownReport& md, const RobotDescription& robot) {
  struct Set {
    const char* config;
    bool reactive;
  };
  const Set sets[] = {{"data/engine/mujoco_real_nao_legs.yaml", true},
                      {"data/engine/mujoco_real_nao_legs.yaml", false},
                      {"data/engine/mujoco_real_nao_steps.yaml", true},
                      {"data/engine/mujoco_real_nao.yaml", true},
                      {"data/engine/mujoco_real_nao.yaml", false}};
  const std::pair<double, double> pushes[] = {{4.0, 1.0}, {4.25, 1.3}};  // [s], [N s]
  std::vector<std::vector<std::string>> rows;
  for (const Set& set : sets) {
    auto parameters = loadEngineParametersOr("", shippedFile(set.config));
    if (!parameters) return fail(app, parameters.error(), kExitUsage);
    std::vector<std::string> row{std::string("`") + set.config + "`",
                                 set.reactive ? "reactive" : "no_reactive"};
    for (const auto& [time, impulse] : pushes) {
      ex::MujocoWalkOptions walk;
      walk.profile = mujoco::RobotProfile::kRealNao;
      walk.duration = 7.5;
      walk.pushes = {{time, {-impulse / 0.1, 0.0, 0.0}, 0.1}};
      walk.reactive = set.reactive;
      walk.log = false;
      auto walked = ex::runMujocoWalk(robot, *parameters, walk);
      if (!walked) return fail(app, walked.error(), kExitFailure);
      const ex::WalkSummary& w = walked->summary.walk;
      row.push_back(w.fell ? "fell at " + number(w.fall_time, 3) + " s" : "no fall");
    }
    rows.push_back(std::move(row));
  }
  md.heading(3, "real_nao: pushes from the front, the CoM from the legs")
      .paragraph(
          "`rstep walk --plant mujoco --profile real_nao --config C --duration 7.5 --push "
          "T:FX,0 [--no-reactive]`, 0.1 s pulses from the front. On this profile's soft servos "
          "a push first bends the joints: the CoM measured from the legs' joint angles with "
          "its rate as a third observer output sees it, the tilt model of the paper's Fig. 1 "
          "does not (docs/engine.md, \"The CoM from the legs\"). The steps' set lets only the "
          "steps take a faster observer's correction (engine.step_observer_ql; docs/engine.md, "
          "\"Steps that take a faster correction\"); without reactive stepping it is the "
          "legs' set.")
      .table({"engine parameters", "configuration", "1.0 N s at 4.0 s", "1.3 N s at 4.25 s"}, rows);
  return kExitOk;
}

#ifdef RSTEP_HAVE_MPC
// The MPC as the engine's balance controller beside the preview engine, on the stiff MuJoCo Nao
// with the paper's feedback (mujoco.yaml, as docs/mpc.md measured it): an undisturbed walk and
// two pushes.
int reportMpcMujocoDemo(const CLI::App& app, ex::MarkdownReport& md,
                        const RobotDescription& robot) {
  auto parameters = loadEngineParametersOr("", shippedFile("data/engine/mujoco.yaml"));
  if (!parameters) return fail(app, parameters.error(), kExitUsage);
  auto configurations = ex::parseConfigurations("reactive,no_reactive,mpc", "configurations");
  if (!configurations) return fail(app, configurations.error(), kExitFailure);
  const std::pair<double, double> pushes[] = {{0.0, 0.0}, {-10.0, 0.0}, {15.0, 0.0}};  // [N]
  std::vector<std::vector<std::string>> rows;
  for (const ex::EngineConfiguration& c : *configurations) {
    std::vector<std::string> row{c.name};
    for (const auto& [fx, fy] : pushes) {
      ex::MujocoWalkOptions walk;
      walk.duration = 10.0;
      if (fx != 0.0 || fy != 0.0) walk.pushes = {{3.0, {fx, fy, 0.0}, 0.1}};
      walk.balance = ex::balanceFactory(c);
      walk.log = false;
      auto walked = ex::runMujocoWalk(robot, ex::configured(*parameters, c), walk);
      if (!walked) return fail(app, walked.error(), kExitFailure);
      const ex::WalkSummary& w = walked->summary.walk;
      row.push_back(w.fell ? "fell at " + number(w.fall_time, 3) + " s" : "no fall");
      if (walk.pushes.empty()) {
        row.push_back(number(w.average_speed.x(), 3));
        row.push_back(number(100.0 * walked->summary.step_realisation.shortfall_mean, 2));
      }
    }
    rows.push_back(std::move(row));
  }
  md.heading(3, "The MPC on the MuJoCo Nao, beside the preview engine")
      .paragraph(
          "`rstep walk --plant mujoco --config data/engine/mujoco.yaml --duration 10 "
          "[--push 3:FX,0] [--no-reactive | --controller mpc]`, profile stiff, 0.1 m/s: the MPC "
          "with automatic footstep placement (Herdt et al. 2010) as the engine's balance "
          "controller, re-solved every frame by the structured solver on the engine's sensors "
          "and observer (docs/mpc.md, \"On the MuJoCo Nao\"). The shortfall is the mean "
          "difference between the commanded and the true steps (summary.json, "
          "`step_realisation`).")
      .table({"configuration", "10 s undisturbed", "average vx [m/s]", "step shortfall [cm]",
              "1 N s from the front", "1.5 N s from behind"},
             rows);
  return kExitOk;
}
#endif

// The MuJoCo Nao's robot profiles: their servos as the model has them, and a 10 s walk of each
// with its parameter set.
int reportProfilesDemo(const CLI::App& app, ex::MarkdownReport& md, const RobotDescription& robot) {
  std::vector<std::vector<std::string>> rows;
  for (const mujoco::RobotProfile profile : mujoco::kRobotProfiles) {
    const std::string config = mujocoEngineSet(mujoco::name(profile));
    auto parameters = loadEngineParametersOr("", shippedFile(config));
    if (!parameters) return fail(app, parameters.error(), kExitUsage);
    const mujoco::SimulationOptions so = mujoco::profileOptions(profile);
    const mujoco::JointServos servos = mujoco::jointServos(robot, so.model);
    const mujoco::JointServo& knee = servos[index(Joint::kLKneePitch)];
    const mujoco::JointServo& roll = servos[index(Joint::kLHipRoll)];
    ex::MujocoWalkOptions walk;
    walk.profile = profile;
    walk.log = false;
    auto walked = ex::runMujocoWalk(robot, *parameters, walk);
    if (!walked) return fail(app, walked.error(), kExitFailure);
    const ex::WalkSummary& w = walked->summary.walk;
    const bool velocity = so.model.servo == mujoco::ServoModel::kVelocity;
    rows.push_back(
        {std::string(mujoco::name(profile)),
         velocity ? "velocity, " + number(so.model.velocity_servo_gain, 3) + " 1/s x error"
                  : number(knee.kp, 3) + " / " + number(roll.kp, 3),
         number(knee.torque_limit, 3) + " / " + number(roll.torque_limit, 3),
         std::to_string(so.command_delay_frames) + " / " + std::to_string(so.delay_frames),
         so.fsr ? "yes" : "no", "`" + config + "`",
         w.fell ? "fell at " + number(w.fall_time, 3) + " s" : "no fall", std::to_string(w.steps),
         number(w.average_speed.x(), 3)});
  }
  md.heading(2, "Robot profiles of the MuJoCo Nao")
      .paragraph(
          "`rstep walk --plant mujoco --profile P --config C --duration 10`: the same engine on "
          "three simulated Naos (docs/simulation.md, \"Robot profiles\"): `stiff` (the first "
          "model), `real_nao` (servos fitted to the real Nao's identified joints: T 25 ms, "
          "damping ratio 0.8; 80 % of the stall torque; command latency, sensor delay and "
          "noise) and `simrobot2016` (the paper's simulator: velocity servos, no FSR data, exact "
          "sensors; its set has the authors' feedback structure). Servo gains of LKneePitch / "
          "LHipRoll.")
      .table({"profile", "kp [N m/rad]", "torque limit [N m]", "command / sensor delay [frames]",
              "FSRs", "engine parameters", "10 s at 0.1 m/s", "steps", "average vx [m/s]"},
             rows);
  if (const int code = reportLegsComDemo(app, md, robot)) return code;
#ifdef RSTEP_HAVE_MPC
  return reportMpcMujocoDemo(app, md, robot);
#else
  return kExitOk;
#endif
}

struct PushDemo {
  std::string title;
  std::string subdir;
  std::string text;
  ex::TrialExperimentOptions options;
};

// One push comparison of the demo: runs it, writes its outputs into dir/subdir and its section
// (the trials, with more than one a configuration also the falls with their Wilson intervals
// and Fisher's p, the Fig. 9-like plots) into the report. 0, or the exit code of a failure.
int reportPushDemo(const CLI::App& app, ex::MarkdownReport& md, const RobotDescription& robot,
                   const EngineParameters& parameters, const PushDemo& demo, const fs::path& dir,
                   const std::optional<fs::path>& gnuplot) {
  auto result = ex::runTrialExperiment(robot, parameters, demo.options);
  if (!result) return fail(app, result.error(), kExitFailure);
  auto outputs = ex::writeTrialOutputs(*result, dir / demo.subdir, gnuplot);
  if (!outputs) return fail(app, outputs.error(), kExitFailure);
  md.heading(3, demo.title)
      .paragraph(demo.text + " Data: [" + demo.subdir + "/trials.csv](" + demo.subdir +
                 "/trials.csv), [" + demo.subdir + "/results.md](" + demo.subdir + "/results.md).");
  std::vector<std::vector<std::string>> rows;
  for (const ex::TrialResult& t : result->trials) {
    const ex::WalkSummary& w = t.summary.walk;
    rows.push_back(
        {result->configurations[static_cast<std::size_t>(t.configuration)].name,
         number(t.hit_time, 4), number(t.impulse, 4),
         w.fell ? "yes, at " + number(w.fall_time, 4) + " s (" + w.fall_reason + ")" : "no",
         std::to_string(w.steps), std::to_string(w.modified_steps)});
  }
  md.table(
      {"configuration", "push at [s]", "impulse applied [N s]", "fell", "steps", "modified steps"},
      rows);
  if (result->trials.size() > result->configurations.size()) {
    std::vector<std::vector<std::string>> outcomes;
    for (const ex::ConfigurationOutcome& o : result->outcomes) {
      outcomes.push_back({o.configuration.name, std::to_string(o.trials), std::to_string(o.falls),
                          "[" + number(100.0 * o.fall_rate_ci95[0], 3) + " %, " +
                              number(100.0 * o.fall_rate_ci95[1], 3) + " %]"});
    }
    md.table({"configuration", "trials", "falls", "fall rate, 95 % Wilson interval"}, outcomes)
        .paragraph("Fisher's exact test, reactive against no_reactive (two-sided): p = " +
                   number(result->fisher_p, 3) + ".");
  }
  if (outputs->plots_rendered) {
    for (const ex::TrialConfiguration& c : result->configurations) {
      md.image(c.name + ": measured and observed CoM x (like Fig. 9)",
               demo.subdir + "/fig9_" + c.name + ".png");
    }
  }
  return 0;
}

// The paper's experiments D and E on the paper's simulator (profile simrobot2016) with its
// parameter set: the pendulum where the robot without reactive stepping falls in about a third
// of the trials, and both feet square on the beam.
int reportSimRobotDemo(const CLI::App& app, ex::MarkdownReport& md, const RobotDescription& robot,
                       const fs::path& dir, const std::optional<fs::path>& gnuplot) {
  const std::string file = mujocoEngineSet(mujoco::name(mujoco::RobotProfile::kSimRobot2016));
  auto parameters = loadEngineParametersOr("", shippedFile(file));
  if (!parameters) return fail(app, parameters.error(), kExitUsage);
  ex::TrialExperimentOptions pendulum;
  pendulum.experiment = ex::TrialExperiment::kPendulum;
  pendulum.profile = mujoco::RobotProfile::kSimRobot2016;
  pendulum.pendulum_momentum = 1.5;
  pendulum.trials = 10;
  pendulum.jobs = 2;
  pendulum.parameters_source = "`" + file + "`";
  ex::TrialExperimentOptions beam = pendulum;
  beam.experiment = ex::TrialExperiment::kBeam;
  beam.beam_layout = ex::BeamLayout::kBothFeet;
  const PushDemo demos[] = {
      {"Experiment D: the pendulum at 1.5 N s", "simrobot2016-pendulum",
       "`rstep experiment pendulum --profile simrobot2016 --config "
       "data/engine/mujoco_simrobot2016.yaml --momentum 1.5 --trials 10 --jobs 2`: walking in "
       "place, a 1 kg pendulum hits the chest from the front. The paper's 1.13 N s fells this "
       "robot in no trial either way; at 1.5 N s, in 30 trials each way at seeds 1, 2 and 3, "
       "0, 0 and 0 falls with reactive stepping against 13, 13 and 10 without (Fisher p 4.6e-5 "
       "to 8e-4; docs/experiments.md, \"The paper's simulator\").",
       pendulum},
      {"Experiment E: both feet square on the beam", "simrobot2016-beam",
       "`rstep experiment beam --layout both-feet --profile simrobot2016 --config "
       "data/engine/mujoco_simrobot2016.yaml --jobs 2`: walking at 0.05 m/s onto a 5 mm bar "
       "across the path. As in the paper, reactive stepping steps back off it; without it, and "
       "without the observer, the robot falls (seeds 1 and 2: 0/10 against 10/10 and 10/10).",
       beam},
  };
  md.heading(2, "The paper's simulator (simrobot2016): the pendulum and the beam")
      .paragraph(
          "The MuJoCo Nao with the profile of the paper's simulator (SimRobot 2016: velocity "
          "servos of 20 x error capped at 16 / 24 N m, soft contacts, exact sensors without "
          "delay, no FSR data; docs/simulation.md, \"Robot profiles\") and the engine with the "
          "authors' feedback structure (engine.feedback: authors; docs/engine.md). On this robot "
          "reactive stepping saves it where the paper says it does.");
  for (const PushDemo& demo : demos) {
    if (const int code = reportPushDemo(app, md, robot, *parameters, demo, dir, gnuplot)) {
      return code;
    }
  }
  return 0;
}
#endif

// One push-recovery envelope of the demo: runs it on `plant`, writes its outputs into
// dir/subdir and its section (the command, the table, the polar plot) into the report.
int reportEnvelopeDemo(const CLI::App& app, ex::MarkdownReport& md, const ex::EnvelopePlant& plant,
                       const ex::EnvelopeOptions& options, const std::string& title,
                       const std::string& subdir, const std::string& text, const fs::path& dir,
                       const std::optional<fs::path>& gnuplot) {
  auto result = ex::runEnvelope(plant, options);
  if (!result) return fail(app, result.error(), kExitFailure);
  auto outputs = ex::writeEnvelopeOutputs(*result, dir / subdir, gnuplot);
  if (!outputs) return fail(app, outputs.error(), kExitFailure);
  md.heading(2, title).paragraph(text + " " + std::to_string(result->walks) +
                                 " walks. Every cell: [" + subdir + "/envelope.csv](" + subdir +
                                 "/envelope.csv); the report: [" + subdir + "/envelope.md](" +
                                 subdir + "/envelope.md).");
  ex::addEnvelopeTable(md, *result);
  if (outputs->plots_rendered) {
    md.image("threshold impulse per direction (median and min over the phases)",
             subdir + "/polar.png");
    md.image("reactive: threshold impulse per direction and phase",
             subdir + "/heatmap_reactive.png");
  }
  return kExitOk;
}

// Runs every stage, writing into `dir`; returns the exit code.
int runDemo(const CLI::App& app, const fs::path& dir) {
  const std::optional<fs::path> reference = findPublishedReference();
  int count = 7;
#ifdef RSTEP_HAVE_MPC
  count += 2;
#endif
#ifdef RSTEP_HAVE_MUJOCO
  count += 4;
#endif
  const int jobs = std::clamp(static_cast<int>(std::thread::hardware_concurrency()), 1, 64);
  const auto gnuplot = findGnuplotOrWarn();
  ex::MarkdownReport md;
  md.heading(1, "rstep demo")
      .paragraph("rstep " RSTEP_VERSION
                 ", the reference implementation of Urbann and "
                 "Hofmann, \"A Reactive Stepping Algorithm Based on Preview "
                 "Controller with Observer for Biped Robots\" (IROS 2016).")
      .paragraph(
          "What was run: the gains of the Nao2012 parameter set, then the "
          "LIPM example of the paper's section VI-A (the authors' published script): "
          "three runs of 400 frames at 100 Hz on the lateral axis, undisturbed, "
          "disturbed by CoM measurement errors of -5 mm (frame 170), +3 mm "
          "(200) and -3 mm (205) without step modification (Fig. 2), and the "
          "same with the reference ZMP modified by Theorem 1 (eq. 26) at the "
          "steps of frames 195 and 230 (Fig. 6). Figures: max |p - p_ref| over "
          "frames 150..260 (100..400 undisturbed) and the total modification "
          "at each step.");

  stage(1, count, "gains: Nao2012 parameters (two DAREs, preview gains, Ge)");
  auto gains = computePreviewGains(PreviewParameters{});
  if (!gains) return fail(app, gains.error(), kExitFailure);
  if (auto e = ex::createOutputDirectory(dir)) return fail(app, *e, kExitFailure);
  if (auto e = ex::writeTextFile(dir / "gains.json", gainsJson(*gains))) {
    return fail(app, *e, kExitFailure);
  }
  reportGains(md, *gains);

  // One LIPM example run into dir/subdir, and its section of the report.
  const auto lipm = [&](int index, const std::string& title, const std::string& subdir,
                        const std::string& path) -> int {
    stage(index, count, title + (path.empty() ? "" : " (" + path + ")"));
    auto result = runLipmExampleWith(path);
    if (!result) return fail(app, result.error(), kExitUsage);
    auto outputs = ex::writeLipmExampleOutputs(*result, dir / subdir, gnuplot);
    if (!outputs) return fail(app, outputs.error(), kExitFailure);
    std::fprintf(stderr, "      wrote %s/: %s\n", (dir / subdir).c_str(),
                 describeOutputs(*outputs).c_str());
    reportLipm(md, title, subdir, *result, *outputs, !path.empty());
    return kExitOk;
  };
  if (int code = lipm(2, "LIPM example, built-in reference", "lipm-builtin", "")) {
    return code;
  }
  if (reference) {
    if (int code =
            lipm(3, "LIPM example, published reference", "lipm-published", reference->string())) {
      return code;
    }
  } else {
    const std::string why = std::string(kPublishedReference) +
                            " was found neither relative to the current directory "
                            "nor to the source tree (" RSTEP_SOURCE_DIR ")";
    stage(3, count, "LIPM example, published reference: skipped: " + why);
    md.heading(2, "LIPM example, published reference").paragraph("Skipped: " + why + ".");
  }

  // The walking engine on the LIPM robot: one push, once without and once with Algorithm 1.
  stage(4, count,
        "walking engine on the LIPM robot: a 2 Ns push from the front, without and with "
        "reactive stepping");
  {
    auto robot = config::loadRobotDescription(defaultRobotFile());
    if (!robot) return fail(app, robot.error(), kExitUsage);
    md.heading(2, "Walking engine on the LIPM robot: a push with and without reactive stepping")
        .paragraph(
            "`rstep walk --plant lipm --speed 0.1,0,0 --duration 8 --push 3.1:-20,0 "
            "[--no-reactive]`: "
            "the whole engine (pattern and ZMP generators, controller and observer, Algorithm 1, "
            "swing leg, orientation controller, coordinate conversion, inverse kinematics) in "
            "closed loop with the 3D-LIPM robot, whose ZMP saturates at its feet; a force of -20 N "
            "on the body for 0.1 s at t = 3.1 s (the paper's 2 N s from the front). A fall is the "
            "capture point outside the support "
            "polygon for 0.3 s (docs/engine.md).");
    std::vector<std::vector<std::string>> rows;
    for (bool reactive : {false, true}) {
      ex::WalkOptions options;
      options.duration = 8.0;
      options.pushes = {sim::Push{sim::PushKind::kForce, 3.1, {-20.0, 0.0}, 0.1}};
      options.reactive = reactive;
      auto result = ex::runLipmWalk(*robot, EngineParameters{}, options);
      if (!result) return fail(app, result.error(), kExitFailure);
      const std::string subdir = reactive ? "walk-reactive" : "walk-no-reactive";
      auto outputs = ex::writeWalkOutputs(*result, dir / subdir, gnuplot);
      if (!outputs) return fail(app, outputs.error(), kExitFailure);
      const ex::WalkSummary& w = result->summary;
      rows.push_back({reactive ? "reactive stepping" : "no reactive stepping",
                      w.fell ? "yes, at " + number(w.fall_time, 3) + " s" : "no",
                      std::to_string(w.steps), std::to_string(w.modified_steps),
                      number(w.max_zmp_error, 3),
                      "[" + subdir + "/summary.json](" + subdir + "/summary.json)"});
      for (const char* plot : {"top", "x"}) {
        const std::string link = subdir + "/" + plot + ".png";
        if (outputs->plots_rendered) md.image(std::string(rows.back()[0]) + ": " + plot, link);
      }
    }
    md.table({"configuration", "fell", "steps", "modified steps", "max |p - p_ref| [m]", "data"},
             rows);
  }

  // The push-recovery envelope on the LIPM robot with the defaults of the command.
  stage(5, count,
        "push-recovery envelope on the LIPM robot: 3 configurations x 8 directions x 10 "
        "phases, bisection to 0.05 N s");
  {
    auto robot = config::loadRobotDescription(defaultRobotFile());
    if (!robot) return fail(app, robot.error(), kExitUsage);
    ex::EnvelopeOptions options;
    options.jobs = jobs;
    auto configurations =
        ex::parseConfigurations("reactive,no_reactive,capture_point", "configurations");
    if (!configurations) return fail(app, configurations.error(), kExitFailure);
    options.configurations = *configurations;
    const ex::EnvelopePlant plant =
        ex::lipmEnvelopePlant(*robot, EngineParameters{}, ex::WalkOptions{});
    if (const int code = reportEnvelopeDemo(
            app, md, plant, options, "Push-recovery envelope on the LIPM robot", "envelope-lipm",
            "`rstep experiment envelope --plant lipm --configurations "
            "reactive,no_reactive,capture_point` (otherwise the defaults): walking at 0.1 m/s, a "
            "force pulse of 0.1 s from 8 directions (0 = pushed forwards, 180 = from the front) "
            "at 10 moments of one stride from 4 s; per cell the largest impulse the robot "
            "survives (bisection on a grid of 0.05 N s up to 6 N s), with reactive stepping by "
            "Algorithm 1 (reactive), without (no_reactive), and with the capture-point rule "
            "instead of Algorithm 1 (capture_point, a baseline: docs/engine.md, \"Step "
            "adjustment\"; docs/experiments.md, \"Envelope\").",
            dir, gnuplot)) {
      return code;
    }
  }

  // The same envelope with sensor noise and delay, with the parameter set for it.
  stage(6, count,
        "push-recovery envelope on the LIPM robot with 1 mm / 2 mm / 0.0035 rad/s of noise and "
        "3 frames of delay (data/engine/lipm_noise.yaml)");
  {
    auto robot = config::loadRobotDescription(defaultRobotFile());
    if (!robot) return fail(app, robot.error(), kExitUsage);
    auto parameters = loadEngineParametersOr("", shippedFile("data/engine/lipm_noise.yaml"));
    if (!parameters) return fail(app, parameters.error(), kExitUsage);
    ex::EnvelopeOptions options;
    options.jobs = jobs;
    options.parameters_source = "`data/engine/lipm_noise.yaml`";
    auto configurations =
        ex::parseConfigurations("reactive,no_reactive,capture_point,velocity", "configurations");
    if (!configurations) return fail(app, configurations.error(), kExitFailure);
    options.configurations = *configurations;
    ex::WalkOptions walk;
    walk.com_noise_std.setConstant(0.001);
    walk.zmp_noise_std.setConstant(0.002);
    walk.gyro_noise_std.setConstant(0.0035);
    walk.delay_frames = 3;
    const ex::EnvelopePlant plant = ex::lipmEnvelopePlant(*robot, *parameters, walk);
    if (const int code = reportEnvelopeDemo(
            app, md, plant, options, "Push-recovery envelope on the LIPM robot with sensor noise",
            "envelope-lipm-noise",
            "`rstep experiment envelope --plant lipm --config data/engine/lipm_noise.yaml "
            "--com-noise 0.001 --zmp-noise 0.002 --gyro-noise 0.0035 --delay 3 --configurations "
            "reactive,no_reactive,capture_point,velocity`: the campaign above with 1 mm of CoM, "
            "2 mm of ZMP and 0.0035 rad/s of gyro noise and 3 frames of sensor delay, with the "
            "parameter set for a noisy robot (observer measurement weights 30, Algorithm 1's "
            "bounds 20 cm / 15 cm; with the defaults every configuration falls undisturbed). Here "
            "reactive stepping saves the robot: from the front it survives 2.8 times the impulse "
            "it survives without (docs/engine.md, \"Sensor noise on the LIPM robot\"). "
            "`velocity` is rstep's feedback structure: the gyro's CoM velocity as a third "
            "observer output, with Algorithm 1; it raises the median threshold by 0.4 to 0.8 N s "
            "in every direction (docs/engine.md, \"A measured CoM velocity\").",
            dir, gnuplot)) {
      return code;
    }
  }

#ifdef RSTEP_HAVE_MPC
  // The paper's timing comparison (section VI-B): the preview engine's frame against the MPC
  // with automatic footstep placement, on the same machine in the same run.
  stage(7, count, "timing: preview engine frame vs MPC (10 Hz and 100 Hz, fixed and varying)");
  {
    auto robot = config::loadRobotDescription(defaultRobotFile());
    if (!robot) return fail(app, robot.error(), kExitUsage);
    mpc::TimingOptions options;
    options.robot = *robot;
    options.cold = false;  // the cold starts and the 100 Hz re-solves: rstep experiment timing
    options.resolve = false;
    auto result = mpc::runTimingExperiment(options);
    if (!result) return fail(app, result.error(), kExitFailure);
    auto outputs = mpc::writeTimingOutputs(*result, dir / "timing", gnuplot);
    if (!outputs) return fail(app, outputs.error(), kExitFailure);
    md.heading(2, "Timing: preview engine against the MPC (paper section VI-B)")
        .paragraph(
            "A walk at 0.1 m/s on the LIPM plant, pushed at 1.6 s (0.5 N s), with the "
            "whole preview walking-engine frame timed, and the MPC with automatic footstep "
            "placement (Herdt et al. 2010, docs/mpc.md) solved at 10 Hz and at 100 Hz, "
            "with a fixed and a varying problem size, warm started. Machine: " +
            result->machine +
            ". Data: [timing/timing.json](timing/timing.json). "
            "The cold starts and the re-solve configurations: `rstep experiment timing`.");
    md.paragraph(mpc::timingTable(*result));
    if (outputs->plots_rendered) {
      md.image("preview engine frame time (Fig. 7)", "timing/fig7_preview.png");
      md.image("MPC solve time (Fig. 8)", "timing/fig8_mpc.png");
    }
  }

  // The MPC beside the preview engine in the envelope of the LIPM robot, on a coarse grid (the
  // full grids of both plants: docs/experiments.md, "The MPC in the envelope").
  stage(8, count,
        "push-recovery envelope on the LIPM robot with the MPC (coarse: 4 directions x 2 phases, "
        "0.1 N s)");
  {
    auto robot = config::loadRobotDescription(defaultRobotFile());
    if (!robot) return fail(app, robot.error(), kExitUsage);
    ex::EnvelopeOptions options;
    options.directions = 4;
    options.phases = 2;
    options.resolution = 0.1;
    options.jobs = jobs;
    auto configurations = ex::parseConfigurations("reactive,no_reactive,mpc", "configurations");
    if (!configurations) return fail(app, configurations.error(), kExitFailure);
    options.configurations = *configurations;
    const ex::EnvelopePlant plant =
        ex::lipmEnvelopePlant(*robot, EngineParameters{}, ex::WalkOptions{});
    if (const int code = reportEnvelopeDemo(
            app, md, plant, options,
            "Push-recovery envelope on the LIPM robot: the MPC beside the preview engine",
            "envelope-lipm-mpc",
            "`rstep experiment envelope --plant lipm --configurations reactive,no_reactive,mpc "
            "--directions 4 --phases 2 --resolution 0.1`: the envelope of the LIPM robot on a "
            "coarse grid, with the MPC with automatic footstep placement (Herdt et al. 2010) as "
            "the engine's balance controller (`mpc`: the structured solver every frame, on the "
            "engine's sensors and observer, Algorithm 1 off; docs/mpc.md, \"On the MuJoCo "
            "Nao\"). On the full grids of both plants (docs/experiments.md, \"The MPC in the "
            "envelope\") the MPC survives more than the preview engine from the front of the "
            "LIPM robot and less sideways, and on the stiff MuJoCo Nao it is at or below the "
            "preview engine without reactive stepping in 7 of 8 directions.",
            dir, gnuplot)) {
      return code;
    }
  }
#endif

#ifdef RSTEP_HAVE_MUJOCO
  stage(count - 4, count,
        "robot profiles of the MuJoCo Nao: a 10 s walk on each, pushes from the front on "
        "real_nao, the MPC beside the preview engine");
  {
    auto robot = config::loadRobotDescription(defaultRobotFile());
    if (!robot) return fail(app, robot.error(), kExitUsage);
    if (const int code = reportProfilesDemo(app, md, *robot)) return code;
  }

  // Experiment C on the MuJoCo Nao with and without reactive stepping: the paper's push from the
  // front (one trial each way) and the weaker one from the front that the steps save (ten).
  stage(count - 3, count,
        "walking engine on the MuJoCo Nao: 2 N s and 1.6 N s from the front, with and without "
        "reactive stepping");
  {
    auto robot = config::loadRobotDescription(defaultRobotFile());
    if (!robot) return fail(app, robot.error(), kExitUsage);
    // The stiff profile's own set: the authors' feedback structure (docs/engine.md).
    const std::string set = mujocoEngineSet(mujoco::name(mujoco::RobotProfile::kStiff));
    auto parameters = loadEngineParametersOr("", shippedFile(set));
    if (!parameters) return fail(app, parameters.error(), kExitUsage);
    ex::TrialExperimentOptions front;
    front.experiment = ex::TrialExperiment::kPush;
    front.trials = 1;  // per configuration: trial 0 reactive, trial 1 not
    front.jobs = 2;
    front.parameters_source = "`" + set + "`";
    ex::TrialExperimentOptions weaker = front;
    weaker.push_force = 16.0;
    weaker.trials = 10;
    const PushDemo demos[] = {
        {"The paper's push: 2 N s from the front", "mujoco-push",
         "`rstep experiment push --trials 1`: a force of 20 N for 0.1 s (2 N s) on the torso "
         "from the front, starting in [6.5, 7.0) s (drawn per trial). In 30 trials each way "
         "this push fell the robot every time, with and without reactive stepping, and so it "
         "does on the paper's simulator, where it asks for steps of 15 to 20 cm within half a "
         "second, three to four times Algorithm 1's bound (docs/experiments.md, \"Results\" "
         "and \"The paper's simulator\").",
         front},
        {"1.6 N s from the front: reactive stepping saves the robot", "mujoco-push-front",
         "`rstep experiment push --trials 10 --jobs 2 --push-force 16`: 16 N for 0.1 s from "
         "the front, starting anywhere in a step cycle. In 30 trials each way it fell the "
         "robot 1 time with and 18 times without reactive stepping (seed 1, p = 2.6e-6; seed 2: "
         "1/30 against 20/30): Algorithm 1 moves the next landings back, each by up to its "
         "5 cm bound. With the paper's feedback (`--config data/engine/mujoco.yaml`) the same "
         "push fell it 15/30 with and 17/30 without (docs/experiments.md, \"From the front "
         "with the stiff profile's set\").",
         weaker},
    };
    md.heading(2, "Walking engine on the MuJoCo Nao: pushes with and without reactive stepping")
        .paragraph(
            "The paper's experiment C (docs/experiments.md): the walking engine with the stiff "
            "profile's set (" +
            set +
            ": the paper's controller and Algorithm 1 with the "
            "authors' feedback structure, docs/engine.md) in closed loop with the simulated "
            "Nao in MuJoCo 2.2.2, walking at 0.1 m/s. A fall is a torso tilt over 45 deg or a "
            "body other than a sole on the ground.");
    for (const PushDemo& demo : demos) {
      if (const int code = reportPushDemo(app, md, *robot, *parameters, demo, dir, gnuplot)) {
        return code;
      }
    }

    // The envelope on the MuJoCo Nao, coarser than the command's defaults so that it takes
    // well under a minute on two cores (the defaults: docs/experiments.md, "Envelope").
    stage(count - 2, count,
          "push-recovery envelope on the MuJoCo Nao (coarse: 4 directions x 4 phases, 0.25 N s)");
    ex::EnvelopeOptions options;
    options.directions = 4;
    options.phases = 4;
    options.resolution = 0.25;
    options.jobs = jobs;
    options.parameters_source = "`" + set + "`";
    const ex::EnvelopePlant plant =
        ex::mujocoEnvelopePlant(*robot, *parameters, ex::MujocoWalkOptions{});
    if (const int code = reportEnvelopeDemo(
            app, md, plant, options, "Push-recovery envelope on the MuJoCo Nao (coarse)",
            "envelope-mujoco",
            "`rstep experiment envelope --plant mujoco --directions 4 --phases 4 --resolution "
            "0.25`: the same campaign on the simulated Nao with its profile's set, "
            "coarser than the defaults (8 directions, 10 phases, 0.05 N s: about seven minutes "
            "on two cores) to keep the demo short.",
            dir, gnuplot)) {
      return code;
    }
    stage(count - 1, count,
          "the paper's simulator (simrobot2016): the pendulum and the beam, with and without "
          "reactive stepping");
    if (const int code = reportSimRobotDemo(app, md, *robot, dir, gnuplot)) return code;
  }
#endif

  stage(count, count, "report");
  const fs::path report = dir / "report.md";
  if (auto e = ex::writeTextFile(report, md.text())) return fail(app, *e, kExitFailure);
  std::printf("report: %s\n", report.c_str());
  return kExitOk;
}

}  // namespace

Command addDemoCommand(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand(
      "demo", "The paper's experiments on built-in defaults, with a markdown report (report.md)");
  auto out = std::make_shared<std::string>("out/demo");
  app->add_option("--out", *out, "output directory (created)")
      ->capture_default_str()
      ->type_name("DIR");
  return {app, [app, out]() -> int { return runDemo(*app, *out); }};
}

}  // namespace rstep::app
