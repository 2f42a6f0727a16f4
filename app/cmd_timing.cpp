// rstep experiment timing: the paper's timing comparison (section VI-B, Figs. 7 and 8) on this
// machine: the preview walking engine's frame against the MPC baseline with automatic footstep
// placement at 10 Hz and 100 Hz (docs/mpc.md, docs/commands.md).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "rstep/config/robot_loader.hpp"
#include "rstep/mpc/timing_experiment.hpp"

namespace rstep::app {

namespace fs = std::filesystem;

Command addExperimentTimingCommand(CLI::App& experiment) {
  struct Options {
    std::string out = "out/timing";
    std::string robot;
    double duration = 4.0;
    bool no_cold = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* app = experiment.add_subcommand(
      "timing",
      "Per-frame computation time of the preview walking engine and of the MPC baseline "
      "(Herdt et al. 2010) at 10 Hz and 100 Hz, both size policies, warm and cold, during a "
      "pushed walk on the LIPM plant (paper VI-B, Figs. 7 and 8).");
  app->add_option("--out", o->out, "output directory (timing.json, timing.md, timing.csv, plots)")
      ->capture_default_str();
  app->add_option("--robot", o->robot, "robot description (default data/robots/nao_v5.yaml)");
  app->add_option("--duration", o->duration, "walk duration [s]")->capture_default_str();
  app->add_flag("--no-cold", o->no_cold, "skip the cold-started MPC configurations");
  return {app, [app, o] {
            mpc::TimingOptions options;
            options.duration = o->duration;
            options.cold = !o->no_cold;
            const fs::path robot_file = o->robot.empty() ? defaultRobotFile() : fs::path(o->robot);
            auto robot = config::loadRobotDescription(robot_file);
            if (!robot) return fail(*app, robot.error(), kExitUsage);
            options.robot = *robot;
            std::string last;
            options.on_progress = [&last](const std::string& name, double fraction) {
              if (name != last && !last.empty()) std::fprintf(stderr, "\n");
              last = name;
              std::fprintf(stderr, "\rtiming: %-28s %3.0f %%", name.c_str(), 100.0 * fraction);
              std::fflush(stderr);
            };
            auto result = mpc::runTimingExperiment(options);
            std::fprintf(stderr, "\n");
            if (!result) return fail(*app, result.error(), kExitUsage);
            auto outputs = mpc::writeTimingOutputs(*result, o->out, findGnuplotOrWarn());
            if (!outputs) return fail(*app, outputs.error(), kExitFailure);
            std::printf("%s\n", mpc::timingTable(*result).c_str());
            std::printf("wrote %s/: timing.json, timing.md, timing.csv, fig7_preview, fig8_mpc%s\n",
                        o->out.c_str(),
                        outputs->plots_rendered ? "" : " (PNG skipped: no gnuplot)");
            return static_cast<int>(kExitOk);
          }};
}

}  // namespace rstep::app
