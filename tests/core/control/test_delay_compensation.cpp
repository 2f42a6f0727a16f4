// The delay compensation: the observer's corrections carried back to the sensors' frame.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "rstep/core/control/delay_compensation.hpp"
#include "rstep/core/control/lipm.hpp"

namespace rstep {
namespace {

Eigen::Vector3d randomVector(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 0.01);
  return {n(rng), n(rng), n(rng)};
}

// The closed form: an estimate propagated by xh[j+1] = A0 xh[j] + e_j (no input) from frame
// k-d to k satisfies A0^-d xh[k] = xh[k-d] + since, for every delay and on both axes.
TEST(DelayCompensation, SinceIsTheCorrectionsCarriedBackToTheSensorsFrame) {
  const LipmModel model = LipmModel::make(9.8, 0.26, 0.01, LipmDiscretization::kExact);
  std::mt19937 rng(5);
  for (const int d : {1, 3, 5, DelayCompensation::kCapacity}) {
    DelayCompensation delay = DelayCompensation::create(model.a0, d).value();
    ASSERT_EQ(delay.delayFrames(), d);
    // Older corrections first (they must drop out of the sum), then a history of states.
    std::vector<std::array<Eigen::Vector3d, 2>> xh(1, {randomVector(rng), randomVector(rng)});
    for (int j = 0; j < 40; ++j) {
      const std::array<Eigen::Vector3d, 2> e{randomVector(rng), randomVector(rng)};
      delay.record(e);
      xh.push_back({model.a0 * xh.back()[0] + e[0], model.a0 * xh.back()[1] + e[1]});
    }
    Eigen::Matrix3d a0_inverse_d = Eigen::Matrix3d::Identity();
    for (int i = 0; i < d; ++i) a0_inverse_d = model.a0.inverse() * a0_inverse_d;
    const std::size_t k = xh.size() - 1;
    for (int axis = 0; axis < 2; ++axis) {
      const Eigen::Vector3d back = a0_inverse_d * xh[k][static_cast<std::size_t>(axis)];
      const Eigen::Vector3d expected =
          back - xh[k - static_cast<std::size_t>(d)][static_cast<std::size_t>(axis)];
      EXPECT_LT((delay.since(axis) - expected).norm(), 1e-12 * (1.0 + expected.norm()))
          << "d " << d << " axis " << axis;
    }
  }
}

TEST(DelayCompensation, NothingWithoutDelayOrAfterReset) {
  const LipmModel model = LipmModel::make(9.8, 0.26, 0.01, LipmDiscretization::kExact);
  DelayCompensation none = DelayCompensation::create(model.a0, 0).value();
  none.record({Eigen::Vector3d::Ones(), Eigen::Vector3d::Ones()});
  EXPECT_EQ(none.since(0), Eigen::Vector3d::Zero());
  DelayCompensation three = DelayCompensation::create(model.a0, 3).value();
  three.record({Eigen::Vector3d::Ones(), Eigen::Vector3d::Zero()});
  EXPECT_GT(three.since(0).norm(), 0.5);
  EXPECT_EQ(three.since(1), Eigen::Vector3d::Zero());
  three.reset();
  EXPECT_EQ(three.since(0), Eigen::Vector3d::Zero());
  // A default one compensates nothing.
  const DelayCompensation zero;
  EXPECT_EQ(zero.delayFrames(), 0);
  EXPECT_EQ(zero.since(1), Eigen::Vector3d::Zero());
}

TEST(DelayCompensation, ADelayBeyondTheRingOrASingularModelIsRefused) {
  const LipmModel model = LipmModel::make(9.8, 0.26, 0.01, LipmDiscretization::kExact);
  for (const int d : {-1, DelayCompensation::kCapacity + 1, 1000}) {
    auto refused = DelayCompensation::create(model.a0, d);
    ASSERT_FALSE(refused) << d;
    EXPECT_EQ(refused.error().parameter, "sensors.delay_frames");
  }
  auto singular = DelayCompensation::create(Eigen::Matrix3d::Zero(), 3);
  ASSERT_FALSE(singular);
  EXPECT_EQ(singular.error().parameter, "a0");
  Eigen::Matrix3d nan = model.a0;
  nan(0, 1) = std::nan("");
  EXPECT_FALSE(DelayCompensation::create(nan, 3));
}

}  // namespace
}  // namespace rstep
