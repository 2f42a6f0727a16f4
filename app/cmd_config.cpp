// rstep config: the engine's parameters and robot descriptions as their declarations give them
// (rstep/core/common/parameter_declaration.hpp): the library defaults as YAML, a file checked, a
// file's effective parameters, or the parameter tables of the docs.
#include <cstdio>

#include "commands.hpp"
#include "rstep/config/engine_loader.hpp"
#include "rstep/config/parameter_text.hpp"
#include "rstep/config/robot_loader.hpp"
#ifdef RSTEP_HAVE_MUJOCO
#include "rstep/config/mujoco_loader.hpp"
#include "rstep/mujoco/declared_options.hpp"
#endif

namespace rstep::app {
namespace {

/// "<file>: ok", or the text a file gives, of a file `load` accepts.
template <class Load, class Write>
int checkOrPrint(CLI::App& app, const std::string& file, bool check, Load load, Write write) {
  auto loaded = load(file);
  if (!loaded) return fail(app, loaded.error().message(), kExitUsage);
  if (check) {
    std::printf("%s: ok\n", file.c_str());
  } else {
    std::fputs(write(*loaded).c_str(), stdout);
  }
  return kExitOk;
}

/// The tables of docs/parameters.md, docs/simulation.md (with MuJoCo) and docs/robot.md.
void printTables() {
  std::fputs(config::engineParametersMarkdown().c_str(), stdout);
#ifdef RSTEP_HAVE_MUJOCO
  mujoco::forEachDeclaredOptions(
      [](const auto& options, std::string_view prefix, std::string_view meaning) {
        std::fputs(config::declaredTable(options, prefix, meaning).c_str(), stdout);
      });
#endif
  std::fputs(config::robotDescriptionMarkdown().c_str(), stdout);
}

}  // namespace

Command addConfigCommand(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand(
      "config",
      "The walking engine's parameters and robot descriptions: print the engine defaults as YAML "
      "(= data/engine/default.yaml), check a parameter file or a robot description, print the "
      "effective values of one, or the docs' tables.");
  auto defaults = std::make_shared<bool>(false);
  auto markdown = std::make_shared<bool>(false);
  auto check = std::make_shared<std::string>();
  auto print = std::make_shared<std::string>();
  auto check_robot = std::make_shared<std::string>();
  auto print_robot = std::make_shared<std::string>();
  auto print_model = std::make_shared<std::string>();
  app->add_flag("--defaults", *defaults, "print every parameter's library default as YAML");
  app->add_option("--check", *check,
                  "check an engine parameter file: 'ok' or the refused key, its "
                  "value, line and allowed range (exit code 2)");
  app->add_option("--print", *print,
                  "print the parameters a file gives (its values, the rest defaults)");
  app->add_option("--check-robot", *check_robot,
                  "check a robot description (e.g. data/robots/nao_v5.yaml): 'ok' or the refused "
                  "key, its value, line and allowed range (exit code 2)");
  app->add_option("--print-robot", *print_robot,
                  "print a robot description as it was read, every key with unit and meaning");
#ifdef RSTEP_HAVE_MUJOCO
  app->add_option("--print-model", *print_model,
                  "print a MuJoCo robot profile's options (stiff, real_nao, simrobot2016) as a "
                  "--model file, every key with unit and meaning")
      ->type_name("PROFILE");
#endif
  app->add_flag("--markdown", *markdown,
                "print the tables of docs/parameters.md, docs/simulation.md and docs/robot.md");
  app->require_option(1);  // exactly one of them
  return {
      app, [app, defaults, markdown, check, print, check_robot, print_robot, print_model]() -> int {
        if (*defaults) {
          std::fputs(config::engineParametersYaml(EngineParameters{}).c_str(), stdout);
          return kExitOk;
        }
        if (*markdown) {
          printTables();
          return kExitOk;
        }
#ifdef RSTEP_HAVE_MUJOCO
        if (!print_model->empty()) {
          auto profile = profileFlag(*print_model);
          if (!profile) return fail(*app, profile.error().message(), kExitUsage);
          std::fputs(config::mujocoOptionsYaml(mujoco::profileOptions(*profile)).c_str(), stdout);
          return kExitOk;
        }
#endif
        const auto load_engine = [](const std::string& f) {
          return config::loadEngineParameters(f);
        };
        const auto load_robot = [](const std::string& f) {
          return config::loadRobotDescription(f);
        };
        if (!check->empty() || !print->empty()) {
          return checkOrPrint(*app, check->empty() ? *print : *check, !check->empty(), load_engine,
                              config::engineParametersYaml);
        }
        return checkOrPrint(*app, check_robot->empty() ? *print_robot : *check_robot,
                            !check_robot->empty(), load_robot, config::robotDescriptionYaml);
      }};
}

}  // namespace rstep::app
