#include <gtest/gtest.h>

#include <cmath>

#include "clickgo/nav/pose_history.hpp"

namespace clickgo::nav {
namespace {

TEST(PoseHistory, InterpolatesPositionAndYawBetweenSamples) {
  PoseHistory h;
  ASSERT_TRUE(h.add(1.0, {0.0, 0.0, 0.0}));
  ASSERT_TRUE(h.add(2.0, {1.0, 2.0, 0.5}));
  const auto p = h.at(1.25);
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->x_m, 0.25, 1e-12);
  EXPECT_NEAR(p->y_m, 0.5, 1e-12);
  EXPECT_NEAR(p->yaw_rad, 0.125, 1e-12);
}

TEST(PoseHistory, YawTakesTheShortArcAcrossPi) {
  PoseHistory h;
  h.add(0.0, {0.0, 0.0, 3.0});
  h.add(1.0, {0.0, 0.0, -3.0});  // 0.283 rad further CCW, through pi
  const auto p = h.at(0.5);
  ASSERT_TRUE(p);
  EXPECT_NEAR(std::abs(p->yaw_rad), core::kPi, 1e-9);
}

TEST(PoseHistory, RefusesStampsItDoesNotCover) {
  PoseHistory h(10.0, 0.2);
  EXPECT_FALSE(h.at(0.0));
  h.add(5.0, {1.0, 0.0, 0.0});
  h.add(6.0, {2.0, 0.0, 0.0});
  EXPECT_FALSE(h.at(4.9));   // before the oldest
  EXPECT_FALSE(h.at(6.5));   // beyond the extrapolation limit
  const auto e = h.at(6.1);  // short extrapolation along the last motion
  ASSERT_TRUE(e);
  EXPECT_NEAR(e->x_m, 2.1, 1e-9);
  EXPECT_FALSE(h.at(std::nan("")));
}

TEST(PoseHistory, IgnoresOutOfOrderAndNonFiniteSamplesAndDropsOldOnes) {
  PoseHistory h(1.0);
  h.add(0.0, {0.0, 0.0, 0.0});
  h.add(1.0, {1.0, 0.0, 0.0});
  EXPECT_FALSE(h.add(0.5, {9.0, 9.0, 0.0}));
  EXPECT_FALSE(h.add(2.0, {std::nan(""), 0.0, 0.0}));
  EXPECT_NEAR(h.at(0.5)->x_m, 0.5, 1e-12);
  for (int i = 2; i <= 30; ++i)
    h.add(i * 0.1 + 1.0, {1.0 + i * 0.1, 0.0, 0.0});
  ASSERT_TRUE(h.oldestStamp());
  EXPECT_GE(*h.oldestStamp(), 4.0 - 1.0 - 0.1 - 1e-9);
  EXPECT_FALSE(h.at(0.5));
}

}  // namespace
}  // namespace clickgo::nav
