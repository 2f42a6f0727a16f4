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

HeldFrame stepTowardsAStep(LipmDiscretization discretization = LipmDiscretization::kEuler) {
  PreviewParameters parameters = test::nao2012();
  parameters.discretization = discretization;
  auto created = PreviewController::create(parameters, StepModifierParameters{});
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

TEST(PreviewController, HoldingTheWholeStateEndsTheFramesInputAtTheHeldZmp) {
  // The state eq. (8) gives with the u that ends at the held ZMP: the CoM and its velocity
  // differ from the ZMP-only hold by b (u_held - u), and the ZMP is the held one. (With the
  // exact discretisation, the engine's: in the paper's Euler step b = (0, 0, dt), the input
  // reaches the CoM only in the next frame and the two holds agree.)
  HeldFrame only_zmp = stepTowardsAStep(LipmDiscretization::kExact);
  HeldFrame whole = stepTowardsAStep(LipmDiscretization::kExact);
  const Eigen::Vector3d before = whole.controller.axis(0).observedState();
  const double u = whole.frame.axes[0].u;
  const Eigen::Vector2d held(whole.unheld - 0.01, whole.frame.axes[1].next(2));
  only_zmp.controller.holdZmp(held, AntiWindup::kFreeze, only_zmp.frame);
  EXPECT_EQ(whole.controller.holdZmp(held, AntiWindup::kFreeze, whole.frame, true), 1u);
  const Eigen::Vector3d& b = whole.controller.gains().model.b;
  const double du = -0.01 / b(2);
  const Eigen::Vector3d expected = before + b * du;
  const Eigen::Vector3d& xh = whole.controller.axis(0).observedState();
  EXPECT_NEAR(xh(0), expected(0), 1e-15);
  EXPECT_NEAR(xh(1), expected(1), 1e-15);
  EXPECT_EQ(xh(2), held.x());
  EXPECT_NEAR(whole.frame.axes[0].u, u + du, 1e-12);
  EXPECT_EQ(whole.frame.axes[0].next, xh);
  // Less ZMP ahead means less of the CoM's acceleration forwards than the ZMP-only hold keeps.
  EXPECT_GT(xh(1), only_zmp.controller.axis(0).observedState()(1));
  EXPECT_EQ(whole.controller.axis(1).observedState(), only_zmp.controller.axis(1).observedState())
      << "y was not held";
}

}  // namespace
}  // namespace rstep
