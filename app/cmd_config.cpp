// rstep config: the engine's parameters as the declarations give them (rstep/core/
// parameter_declaration.hpp): the library defaults as YAML, a file checked, a file's effective
// parameters, or the parameter tables of docs/parameters.md.
#include <cstdio>

#include "commands.hpp"
#include "rstep/config/engine_loader.hpp"
#include "rstep/config/parameter_text.hpp"
#ifdef RSTEP_HAVE_MUJOCO
#include "rstep/mujoco/model.hpp"
#endif

namespace rstep::app {

Command addConfigCommand(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand(
      "config",
      "The walking engine's parameters: print the defaults as YAML (= data/engine/default.yaml), "
      "check a parameter file, print the effective parameters of one, or the docs' tables.");
  auto defaults = std::make_shared<bool>(false);
  auto markdown = std::make_shared<bool>(false);
  auto check = std::make_shared<std::string>();
  auto print = std::make_shared<std::string>();
  app->add_flag("--defaults", *defaults, "print every parameter's library default as YAML");
  app->add_option("--check", *check,
                  "check an engine parameter file: 'ok' or the refused key, its "
                  "value, line and allowed range (exit code 2)");
  app->add_option("--print", *print,
                  "print the parameters a file gives (its values, the rest defaults)");
  app->add_flag("--markdown", *markdown, "print the parameter tables of docs/parameters.md");
  app->require_option(1);  // exactly one of them
  return {app, [app, defaults, markdown, check, print]() -> int {
            if (*defaults) {
              std::fputs(config::engineParametersYaml(EngineParameters{}).c_str(), stdout);
              return kExitOk;
            }
            if (*markdown) {
              std::fputs(config::engineParametersMarkdown().c_str(), stdout);
#ifdef RSTEP_HAVE_MUJOCO
              // docs/simulation.md's table of the MuJoCo model's options.
              std::fputs(config::declaredTable(mujoco::ModelOptions{}, "mujoco",
                                               mujoco::kModelOptionsMeaning)
                             .c_str(),
                         stdout);
#endif
              return kExitOk;
            }
            const std::string& file = check->empty() ? *print : *check;
            auto loaded = config::loadEngineParameters(file);
            if (!loaded) return fail(*app, loaded.error().message(), kExitUsage);
            if (!check->empty()) {
              std::printf("%s: ok\n", file.c_str());
            } else {
              std::fputs(config::engineParametersYaml(*loaded).c_str(), stdout);
            }
            return kExitOk;
          }};
}

}  // namespace rstep::app
