// rstep lipm-example: the paper's LIPM example (section VI-A, Figs. 2 and 6): undisturbed,
// disturbed and reactive runs, written as CSV, plots and a summary.
#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "rstep/experiments/lipm_example_output.hpp"

namespace rstep::app {

namespace ex = rstep::experiments;

Expected<ex::LipmExampleResult> runLipmExampleWith(const std::string& zmp_ref_path) {
  ex::LipmExampleInput input;
  if (zmp_ref_path.empty()) {
    input.zmp_ref = ex::builtinWalkInPlaceReference();
  } else {
    auto zmp_ref = ex::readZmpReference(zmp_ref_path);
    if (!zmp_ref) return zmp_ref.error();
    input.zmp_ref = std::move(zmp_ref).value();
    input.zmp_ref_source = zmp_ref_path;
  }
  return ex::runLipmExample(input);
}

std::string describeOutputs(const ex::LipmOutputs& outputs) {
  std::string files = outputs.csv.filename().string() + ", " + outputs.summary.filename().string();
  for (const ex::RenderedPlot& plot : outputs.plots) {
    files += ", " + (plot.rendered ? plot.png : plot.script).filename().string();
  }
  return files + (outputs.plotsRendered() ? "" : " (PNG skipped: no gnuplot)");
}

Command addLipmExampleCommand(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand(
      "lipm-example",
      "The paper's LIPM example (section VI-A): undisturbed, disturbed and reactive runs; "
      "CSV, plots like Figs. 2 and 6, and summary figures");
  struct Options {
    std::string zmp_ref;
    std::string out = "out/lipm-example";
  };
  auto o = std::make_shared<Options>();
  app->add_option("--zmp-ref", o->zmp_ref,
                  "reference ZMP, one value a line [m], line f = frame f at 100 Hz (e.g. "
                  "../shared/data/lipm_example/zmp_ref.csv); default: the built-in walk in place")
      ->type_name("FILE");
  app->add_option("--out", o->out, "output directory (created)")
      ->capture_default_str()
      ->type_name("DIR");
  return {app, [app, o]() -> int {
            // Everything is read and computed before the first file is written: bad input
            // leaves no output behind.
            auto result = runLipmExampleWith(o->zmp_ref);
            if (!result) return fail(*app, result.error(), kExitUsage);
            auto outputs = ex::writeLipmExampleOutputs(*result, o->out, findGnuplotOrWarn());
            if (!outputs) return fail(*app, outputs.error(), kExitFailure);

            const ex::LipmExampleInput& in = result->input;
            std::printf("LIPM example: reference %s (%zu samples), %d frames of %g s\n",
                        in.zmp_ref_source.c_str(), in.zmp_ref.size(), in.frames, in.parameters.dt);
            std::fputs(ex::lipmFiguresTable(ex::lipmExampleFigures(*result)).c_str(), stdout);
            std::printf("wrote %s/: %s\n", o->out.c_str(), describeOutputs(*outputs).c_str());
            return kExitOk;
          }};
}

}  // namespace rstep::app
