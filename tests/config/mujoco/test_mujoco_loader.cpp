// The MuJoCo options from YAML (rstep::config::parseMujocoOptions): keys on top of a profile's,
// refusals naming the key as the file spells it, and the writer reading back.
#include <gtest/gtest.h>

#include "rstep/config/mujoco_loader.hpp"

namespace rstep {
namespace {

TEST(MujocoLoader, AppliesTheFilesKeysOnTopOfTheProfileAndKeepsTheRest) {
  const mujoco::SimulationOptions base = mujoco::profileOptions(mujoco::RobotProfile::kRealNao);
  auto o = config::parseMujocoOptions(
      "mujoco:\n  servo_time_constant: 0.019\n  armature: 0.03\n  delay_frames: 2\n", base);
  ASSERT_TRUE(o) << o.error().message();
  EXPECT_DOUBLE_EQ(o->model.servo_time_constant, 0.019);
  EXPECT_DOUBLE_EQ(o->model.armature, 0.03);
  EXPECT_EQ(o->delay_frames, 2);
  // Untouched: the profile's.
  EXPECT_EQ(o->model.servo, mujoco::ServoModel::kSecondOrder);
  EXPECT_EQ(o->command_delay_frames, base.command_delay_frames);
  EXPECT_DOUBLE_EQ(o->gyro_noise, base.gyro_noise);
  // An empty file is the base.
  auto empty = config::parseMujocoOptions("", base);
  ASSERT_TRUE(empty);
  EXPECT_DOUBLE_EQ(empty->model.servo_time_constant, base.model.servo_time_constant);
}

TEST(MujocoLoader, RefusesBadValuesAndUnknownKeysNamingTheKeyAndItsLine) {
  const mujoco::SimulationOptions base;
  auto range = config::parseMujocoOptions("mujoco:\n  kp: -3\n", base, "m.yaml");
  ASSERT_FALSE(range);
  EXPECT_EQ(range.error().parameter, "mujoco.kp");
  EXPECT_NE(range.error().value.find("-3"), std::string::npos);
  EXPECT_NE(range.error().value.find("m.yaml line 2"), std::string::npos)
      << range.error().message();

  auto unknown = config::parseMujocoOptions("mujoco:\n  kpp: 3\n", base, "m.yaml");
  ASSERT_FALSE(unknown);
  EXPECT_EQ(unknown.error().parameter, "mujoco.kpp");
  EXPECT_NE(unknown.error().allowed.find("servo_time_constant"), std::string::npos);

  auto top = config::parseMujocoOptions("mujocoo:\n  kp: 3\n", base);
  ASSERT_FALSE(top);
  EXPECT_EQ(top.error().parameter, "mujocoo");

  auto servo = config::parseMujocoOptions("mujoco:\n  servo: torque\n", base);
  ASSERT_FALSE(servo);
  EXPECT_EQ(servo.error().parameter, "mujoco.servo");
  EXPECT_NE(servo.error().allowed.find("second_order"), std::string::npos);

  auto delay = config::parseMujocoOptions("mujoco:\n  delay_frames: 40\n", base, "m.yaml");
  ASSERT_FALSE(delay);
  EXPECT_EQ(delay.error().parameter, "mujoco.delay_frames");
  EXPECT_NE(delay.error().allowed.find("0..32"), std::string::npos) << delay.error().message();
}

TEST(MujocoLoader, WritesEveryKeyAndReadsItBack) {
  mujoco::SimulationOptions o = mujoco::profileOptions(mujoco::RobotProfile::kSimRobot2016);
  o.model.kp = 77;
  o.fsr_noise = 0.04;
  const std::string yaml = config::mujocoOptionsYaml(o);
  EXPECT_NE(yaml.find("servo_time_constant:"), std::string::npos);
  EXPECT_NE(yaml.find("command_delay_frames:"), std::string::npos);
  auto back = config::parseMujocoOptions(yaml, mujoco::SimulationOptions{});
  ASSERT_TRUE(back) << back.error().message();
  EXPECT_EQ(back->model.servo, mujoco::ServoModel::kVelocity);
  EXPECT_DOUBLE_EQ(back->model.kp, 77);
  EXPECT_DOUBLE_EQ(back->model.timestep, o.model.timestep);
  EXPECT_DOUBLE_EQ(back->fsr_noise, 0.04);
  EXPECT_EQ(back->fsr, false);
  EXPECT_EQ(back->delay_frames, o.delay_frames);
}

}  // namespace
}  // namespace rstep
