#include <gtest/gtest.h>

#include "clickgo/console/drive_input.hpp"

using clickgo::console::DriveInput;
using clickgo::console::DriveKey;
using clickgo::console::DriveLimits;

TEST(DriveInput, SteadyRateWhileHeldAndOneZeroOnRelease) {
  DriveLimits lim;
  lim.v_mps = 0.25;
  lim.w_radps = 0.8;
  lim.period_s = 0.05;
  DriveInput in(lim);
  EXPECT_FALSE(in.update(0.0));  // nothing held, nothing sent
  EXPECT_TRUE(in.press(DriveKey::forward));
  auto c = in.update(0.0);
  ASSERT_TRUE(c);  // at once on the press
  EXPECT_DOUBLE_EQ(c->v_mps, 0.25);
  EXPECT_DOUBLE_EQ(c->w_radps, 0.0);
  EXPECT_TRUE(c->deadman);
  EXPECT_FALSE(in.update(0.02));  // within the period
  int sent = 0;
  for (int i = 5; i <= 100; ++i) {
    if (in.update(i * 0.01)) {
      ++sent;
    }
  }
  EXPECT_EQ(sent, 20);                        // 20 Hz over 0.95 s of 10 ms ticks from t = 0.05
  EXPECT_FALSE(in.press(DriveKey::forward));  // auto-repeat style duplicate: no change
  EXPECT_TRUE(in.release(DriveKey::forward));
  c = in.update(1.001);
  ASSERT_TRUE(c);
  EXPECT_DOUBLE_EQ(c->v_mps, 0.0);
  EXPECT_DOUBLE_EQ(c->w_radps, 0.0);
  EXPECT_FALSE(c->deadman);
  EXPECT_FALSE(in.update(1.1));  // exactly one zero command
  EXPECT_FALSE(in.update(2.0));
}

TEST(DriveInput, KeysCombine) {
  DriveInput in;
  in.press(DriveKey::forward);
  in.press(DriveKey::left);
  auto c = in.command();
  EXPECT_GT(c.v_mps, 0.0);
  EXPECT_GT(c.w_radps, 0.0);  // left = counter-clockwise
  in.press(DriveKey::backward);
  in.release(DriveKey::left);
  in.press(DriveKey::right);
  c = in.command();
  EXPECT_DOUBLE_EQ(c.v_mps, 0.0);  // forward and backward cancel
  EXPECT_LT(c.w_radps, 0.0);
  in.releaseAll();
  EXPECT_FALSE(in.active());
}

TEST(DriveInput, GamepadNeedsTheDeadman) {
  DriveInput in;
  in.setGamepad(false, 0.0, 1.0);
  EXPECT_FALSE(in.active());
  EXPECT_FALSE(in.update(0.0));
  in.setGamepad(true, 0.05, 1.0);  // x inside the dead zone
  auto c = in.update(0.1);
  ASSERT_TRUE(c);
  EXPECT_DOUBLE_EQ(c->v_mps, in.limits().v_mps);
  EXPECT_DOUBLE_EQ(c->w_radps, 0.0);
  in.setGamepad(true, 1.0, 0.0);  // stick right: turn clockwise
  c = in.update(0.11);
  ASSERT_TRUE(c);
  EXPECT_LT(c->w_radps, 0.0);
  in.setGamepad(false, 1.0, 1.0);  // deadman let go while the stick is pushed
  c = in.update(0.12);
  ASSERT_TRUE(c);
  EXPECT_FALSE(c->deadman);
  EXPECT_DOUBLE_EQ(c->v_mps, 0.0);
}
