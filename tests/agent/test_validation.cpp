// Validation of console messages: malformed input is refused, never acted on.
#include <gtest/gtest.h>

#include <limits>

#include "clickgo/service/validation.hpp"

namespace clickgo::service {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

transport::CmdGoal goodGoal() {
  transport::CmdGoal g;
  g.stamp_s = 1.0;
  g.goal_id = 3;
  g.frame_id = 10;
  g.u_px = 320;
  g.v_px = 400;
  return g;
}

TEST(Validation, Goals) {
  EXPECT_TRUE(validateGoal(goodGoal()).ok);
  auto g = goodGoal();
  g.u_px = kNaN;
  EXPECT_EQ(validateGoal(g).code, kInvalidMessage);
  g = goodGoal();
  g.v_px = kInf;
  EXPECT_EQ(validateGoal(g).code, kInvalidMessage);
  g = goodGoal();
  g.has_heading = true;
  g.heading_rad = kNaN;
  EXPECT_EQ(validateGoal(g).code, kInvalidMessage);
  g.has_heading = false;  // an unused heading is not looked at
  EXPECT_TRUE(validateGoal(g).ok);
  g = goodGoal();
  g.stamp_s = kNaN;
  EXPECT_FALSE(validateGoal(g).ok);
  g = goodGoal();
  g.goal_id = 0;
  EXPECT_EQ(validateGoal(g).code, "unknown_goal");
}

TEST(Validation, Velocities) {
  transport::CmdVelocity c;
  c.stamp_s = 1.0;
  c.v_mps = 0.3;
  c.w_radps = -0.5;
  EXPECT_TRUE(validateVelocity(c).ok);
  c.v_mps = 4.9;  // plausible: limited later by the governor
  EXPECT_TRUE(validateVelocity(c).ok);
  c.v_mps = 50.0;
  EXPECT_EQ(validateVelocity(c).code, kInvalidMessage);
  c.v_mps = 0.1;
  c.w_radps = kNaN;
  EXPECT_EQ(validateVelocity(c).code, kInvalidMessage);
  c.w_radps = -11.0;
  EXPECT_FALSE(validateVelocity(c).ok);
}

TEST(Validation, Controls) {
  core::RobotConfig robot;
  robot.joints_deg = {{"pan", 0.0}, {"tilt", 20.0}};
  transport::CmdControl c;
  c.stamp_s = 1.0;
  for (auto cmd : {transport::CmdControl::Command::stop, transport::CmdControl::Command::cancel,
                   transport::CmdControl::Command::resume}) {
    c.command = cmd;
    EXPECT_TRUE(validateControl(c, robot).ok);
  }
  c.command = transport::CmdControl::Command::set_mode;
  c.mode = "joystick";
  EXPECT_TRUE(validateControl(c, robot).ok);
  c.mode = "fly";
  EXPECT_EQ(validateControl(c, robot).code, kInvalidMessage);
  c.command = transport::CmdControl::Command::set_joints;
  c.joints_deg = {{"tilt", 30.0}};
  EXPECT_TRUE(validateControl(c, robot).ok);
  c.joints_deg = {{"zoom", 1.0}};
  EXPECT_EQ(validateControl(c, robot).code, kInvalidMessage);
  c.joints_deg = {{"tilt", kNaN}};
  EXPECT_FALSE(validateControl(c, robot).ok);
  c.joints_deg.clear();
  EXPECT_FALSE(validateControl(c, robot).ok);
  c.command = static_cast<transport::CmdControl::Command>(42);
  EXPECT_FALSE(validateControl(c, robot).ok);
}

}  // namespace
}  // namespace clickgo::service
