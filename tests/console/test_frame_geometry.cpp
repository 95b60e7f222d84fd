#include <gtest/gtest.h>

#include "clickgo/console/frame_geometry.hpp"

using clickgo::console::fitFrame;
using clickgo::console::frameToWidget;
using clickgo::console::widgetPixelCentre;
using clickgo::console::widgetToFrame;

TEST(FrameGeometry, FitsWholeAndKeepsAspect) {
  // Wide widget: full height, centred horizontally.
  auto l = fitFrame(1000, 300, 640, 480);
  EXPECT_DOUBLE_EQ(l.scale, 300.0 / 480.0);
  EXPECT_DOUBLE_EQ(l.y, 0.0);
  EXPECT_DOUBLE_EQ(l.x, (1000.0 - 640.0 * 300.0 / 480.0) / 2.0);
  // Tall widget: full width, centred vertically.
  l = fitFrame(320, 900, 640, 480);
  EXPECT_DOUBLE_EQ(l.scale, 0.5);
  EXPECT_DOUBLE_EQ(l.x, 0.0);
  EXPECT_DOUBLE_EQ(l.y, (900.0 - 240.0) / 2.0);
  EXPECT_FALSE(fitFrame(0, 100, 640, 480).valid());
  EXPECT_FALSE(fitFrame(100, 100, 0, 480).valid());
}

TEST(FrameGeometry, WidgetToFrameInvertsFrameToWidget) {
  for (auto [w, h] : {std::pair{800, 600}, {1234, 457}, {300, 1000}}) {
    const auto l = fitFrame(w, h, 640, 480);
    for (double u : {0.0, 10.25, 319.5, 639.0}) {
      for (double v : {0.0, 240.0, 479.0}) {
        const auto p = frameToWidget(l, {u, v});
        const auto back = widgetToFrame(l, p);
        ASSERT_TRUE(back) << w << "x" << h;
        EXPECT_NEAR(back->u, u, 1e-9);
        EXPECT_NEAR(back->v, v, 1e-9);
      }
    }
  }
}

TEST(FrameGeometry, OutsideTheDrawnFrameIsNoPixel) {
  const auto l = fitFrame(1000, 480, 640, 480);  // bars of 180 px left and right
  EXPECT_FALSE(widgetToFrame(l, widgetPixelCentre(10, 200)));
  EXPECT_FALSE(widgetToFrame(l, widgetPixelCentre(995, 200)));
  const auto in = widgetToFrame(l, widgetPixelCentre(180, 0));
  ASSERT_TRUE(in);
  EXPECT_DOUBLE_EQ(in->u, 0.0);  // the first widget pixel of the frame is frame pixel 0
  EXPECT_DOUBLE_EQ(in->v, 0.0);
}
