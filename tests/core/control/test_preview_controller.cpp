// PreviewController: the ZMP hold and the integral's anti-windup after a frame.
#include <gtest/gtest.h>

#include <Eigen/Core>

#include "rstep/core/control/preview_controller.hpp"
#include "test_support.hpp"

namespace rstep {
namespace {

// One frame towards a reference 5 cm ahead in x (the controller asks for a ZMP rate), then the
// next ZMP held 1 cm short of what step() gave in x and where it is in y.
struct HeldFrame {
  PreviewController controller;
  ControllerFrame frame;
  double v_before = 0;   // v[k]
  double unheld = 0;     // x of the ZMP step() gave
  double reference = 0;  // p_ref[k+1] in x
};

HeldFrame stepTowardsAStep() {
  auto created = PreviewController::create(test::nao2012(), StepModifierParameters{});
  EXPECT_TRUE(created) << created.error().message();
  HeldFrame h{std::move(created).value(), {}, 0, 0, 0};
  h.controller.reset(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0);
  for (int j = 1; j <= h.controller.gains().preview(); ++j) {
    EXPECT_TRUE(h.controller.pushReference(j > 10 ? 0.05 : 0.0, 0.0));
  }
  for (int k = 0; k < 12; ++k) {
    h.v_before = h.controller.axis(0).integratedError();
    h.controller.step(nullptr, {}, h.frame);
    h.controller.pushReference(0.05, 0.0);
  }
  h.unheld = h.frame.axes[0].next(2);
  h.reference = h.frame.axes[0].reference_zmp;
  EXPECT_GT(std::abs(h.unheld), 1e-4);
  return h;
}

TEST(PreviewController, HoldZmpSetsTheObservedZmpAndAdjustsTheIntegralByTheRule) {
  for (const AntiWindup rule : {AntiWindup::kNone, AntiWindup::kHeldError, AntiWindup::kFreeze}) {
    HeldFrame h = stepTowardsAStep();
    const double v_after_step = h.controller.axis(0).integratedError();
    const double v_y = h.controller.axis(1).integratedError();
    const Eigen::Vector2d held(h.unheld - 0.01, h.frame.axes[1].next(2));
    const unsigned axes = h.controller.holdZmp(held, rule, h.frame);
    EXPECT_EQ(axes, 1u) << "only x was held";
    EXPECT_EQ(h.controller.axis(0).observedState()(2), held.x());
    EXPECT_EQ(h.frame.axes[0].next(2), held.x());
    const double v = h.controller.axis(0).integratedError();
    EXPECT_EQ(h.frame.axes[0].integrated_error, v);
    switch (rule) {
      case AntiWindup::kNone:  // the paper's equations: v integrates the unsaturated ZMP
        EXPECT_EQ(v, v_after_step);
        break;
      case AntiWindup::kHeldError:  // v integrates the held ZMP's error
        EXPECT_NEAR(v, h.v_before + held.x() - h.reference, 1e-15);
        break;
      case AntiWindup::kFreeze:  // v does not change in a held frame
        EXPECT_NEAR(v, h.v_before, 1e-15);
        break;
    }
    EXPECT_EQ(h.controller.axis(1).integratedError(), v_y) << "y was not held";
  }
}

}  // namespace
}  // namespace rstep
