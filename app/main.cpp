// rstep: the command-line program of the reference implementation of Urbann and Hofmann,
// "A Reactive Stepping Algorithm Based on Preview Controller with Observer for Biped Robots"
// (IROS 2016). Every command, flag, output and exit code: docs/commands.md.
#include <cstdio>
#include <exception>
#include <vector>

#include "commands.hpp"
#include "rstep/experiments/process_group.hpp"
#include "rstep/experiments/report.hpp"

namespace rstep::app {

int fail(const CLI::App& command, const std::string& message, int code) {
  // The command's full name below the program: "walk", "experiment push".
  std::string name = command.get_name();
  for (const CLI::App* p = command.get_parent(); p != nullptr && p->get_parent() != nullptr;
       p = p->get_parent()) {
    name = p->get_name() + " " + name;
  }
  std::fprintf(stderr, "rstep %s: %s\n", name.c_str(), message.c_str());
  return code;
}

std::optional<std::filesystem::path> findGnuplotOrWarn() {
  auto gnuplot = experiments::findProgram("gnuplot");
  if (!gnuplot) std::fprintf(stderr, "%s\n", experiments::gnuplotMissingWarning().c_str());
  return gnuplot;
}

namespace {

int run(int argc, char** argv) {
  CLI::App app{
      "rstep: a ZMP preview controller with observer and reactive stepping (Urbann and Hofmann, "
      "IROS 2016): gains, the paper's LIPM example and a demo report.",
      "rstep"};
  app.set_version_flag("--version", "rstep " RSTEP_VERSION);
  app.require_subcommand(0, 1);
  app.footer("Every flag, output and exit code: docs/commands.md");
  std::vector<Command> commands{addGainsCommand(app), addLipmExampleCommand(app),
                                addDemoCommand(app), addWalkCommand(app), addConfigCommand(app)};
  commands.push_back(addExperimentCommand(app));
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);  // --help, --help-all, --version: printed on stdout, exit code 0
  } catch (const CLI::ParseError& e) {
    // CLI11's own codes differ by error kind; every bad command line is kExitUsage here, with
    // one line on stderr.
    std::string where = "rstep";
    for (const Command& c : commands) {
      if (c.app->parsed()) where += " " + c.app->get_name();
    }
    std::fprintf(stderr, "%s: %s (see %s --help)\n", where.c_str(), e.what(), where.c_str());
    return kExitUsage;
  }
  for (const Command& c : commands) {
    if (c.app->parsed()) return c.run();
  }
  std::fputs(app.help().c_str(), stderr);  // no command: say what there is
  return kExitUsage;
}

}  // namespace
}  // namespace rstep::app

int main(int argc, char** argv) {
  // Started by mpirun: this process is one rank of the experiments' campaigns.
  rstep::experiments::ProcessGroup::initialize(&argc, &argv);
  int code = rstep::app::kExitFailure;
  try {
    code = rstep::app::run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rstep: internal error: %s\n", e.what());
  }
  rstep::experiments::ProcessGroup::finalize();
  return code;
}
