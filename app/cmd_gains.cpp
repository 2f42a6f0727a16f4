// rstep gains: computes every gain of the preview controller, observer and step modification
// from the parameters given as flags and prints them as JSON.
#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "rstep/experiments/report.hpp"

namespace rstep::app {
namespace {

namespace ex = rstep::experiments;

std::string vectorJson(const Eigen::VectorXd& v) {
  return ex::jsonArray(std::span<const double>(v.data(), static_cast<std::size_t>(v.size())));
}

// An array of rows; long tables (Ge, L) one row a line.
std::string matrixJson(const Eigen::MatrixXd& m, bool row_per_line) {
  const char* separator = row_per_line ? ",\n  " : ", ";
  std::string out = row_per_line ? "[\n  " : "[";
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    if (i) out += separator;
    out += vectorJson(m.row(i).transpose());
  }
  out += row_per_line ? "\n]" : "]";
  return out;
}

}  // namespace

std::string gainsJson(const PreviewGains& gains) {
  const PreviewParameters& p = gains.parameters;
  ex::JsonObject parameters;
  parameters.add("g", p.g)
      .add("zc", p.zc)
      .add("dt", p.dt)
      .add("preview", p.preview)
      .add("qe", p.qe)
      .add("qx", p.qx)
      .add("r", p.r)
      .add("ql", matrixJson(p.ql, false))
      .add("ro", matrixJson(p.ro, false));
  // The first six keys are the interface (docs/commands.md); the rest are diagnostics.
  return ex::JsonObject()
             .add("Gi", gains.gi)
             .add("Gx", vectorJson(gains.gx.transpose()))
             .add("Gd", vectorJson(gains.gd))
             .add("L", matrixJson(gains.l, true))
             .add("Ge", matrixJson(gains.ge_table, true))  // row t0 - 2 is Ge(t0), t0 = 2..N+1
             .add("residual", gains.residual)
             .add("spectral_radius", gains.spectral_radius)
             .add("observer_residual", gains.observer_residual)
             .add("observer_spectral_radius", gains.observer_spectral_radius)
             .add("parameters", parameters.text())
             .text() +
         "\n";
}

Command addGainsCommand(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand(
      "gains", "Compute every gain (Gi, Gx, Gd, L, Ge) and print it as JSON in full precision");
  auto p = std::make_shared<PreviewParameters>();  // defaults: the Nao2012 set
  app->add_option("--g", p->g, "gravity [m/s^2]")->capture_default_str();
  app->add_option("--zc", p->zc, "CoM height of the LIPM [m]")->capture_default_str();
  app->add_option("--dt", p->dt, "control period [s]")->capture_default_str();
  app->add_option("--preview", p->preview, "preview length N [frames]")->capture_default_str();
  app->add_option("--qe", p->qe, "weight on the integrated ZMP error")->capture_default_str();
  app->add_option("--qx", p->qx, "weight on the ZMP increment")->capture_default_str();
  app->add_option("--r", p->r, "weight on the input (ZMP rate)")->capture_default_str();
  app->footer("Observer weights: Ql = I (3x3), RO = I (2x2). Output: docs/commands.md.");
  return {app, [app, p]() -> int {
            auto gains = computePreviewGains(*p);
            if (!gains) return fail(*app, gains.error(), kExitUsage);
            std::fputs(gainsJson(*gains).c_str(), stdout);
            return kExitOk;
          }};
}

}  // namespace rstep::app
