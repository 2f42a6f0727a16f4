// The smallest use of the core library: a 2D preview controller with observer and reactive
// stepping, closed around a LIPM that is pushed once. Built with the project (target
// rstep_example_minimal) so that the README's example always compiles.
#include <array>
#include <cstdio>

#include "rstep/core/control/preview_controller.hpp"

int main() {
  // Gains are computed here, from the parameters (defaults: the paper's Nao2012 set).
  auto created =
      rstep::PreviewController::create(rstep::PreviewParameters{}, rstep::StepModifierParameters{});
  if (!created) {
    std::fprintf(stderr, "%s\n", created.error().message().c_str());
    return 2;
  }
  rstep::PreviewController controller = std::move(created).value();
  const rstep::PreviewGains& gains = controller.gains();
  const int n = gains.preview();

  // Reference ZMP: stand at the origin. Fill p_ref[1..N] before frame 0.
  controller.reset(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0);
  for (int i = 0; i < n; ++i) controller.pushReference(0.0, 0.0);

  // A "true" LIPM per axis, pushed at frame 100 (CoM velocity +0.05 m/s in x).
  std::array<Eigen::Vector3d, 2> plant{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  // The next two steps, as the step modifier sees them (a walking engine plans these).
  std::array<rstep::PlannedStep, 2> steps{{{1, 130, {false, false}}, {2, 155, {false, false}}}};

  // The plan's total shift per axis: the step modifier moved the steps, so every reference
  // sample generated from now on includes it (the buffered ones were shifted by step()).
  std::array<double, 2> shift{0.0, 0.0};
  rstep::ControllerFrame out;
  for (int k = 0; k < 300; ++k) {
    if (k == 100) plant[0](1) += 0.05;
    const std::array<rstep::AxisMeasurement, 2> measured{
        {{plant[0](0), plant[0](2)}, {plant[1](0), plant[1](2)}}};
    controller.step(&measured, steps, out);  // no allocation, no exception
    for (int i = 0; i < 2; ++i)
      plant[i] = gains.model.a0 * plant[i] + gains.model.b * out.axes[i].u;
    for (int i = 0; i < out.decision.count; ++i) {
      const rstep::Modification& m = out.decision.items[i];
      shift[m.axis] += m.amount;
      std::printf("frame %d: step %lld moves by %+.4f m in %c\n", k,
                  static_cast<long long>(m.step_id), m.amount, m.axis == 0 ? 'x' : 'y');
    }
    controller.pushReference(shift[0], shift[1]);  // a walking engine pushes its plan here
  }
  std::printf("steps moved by %.4f m in x; CoM x after 3 s: %.4f m\n", shift[0], plant[0](0));
  return 0;
}
