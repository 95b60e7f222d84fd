// Projection of floor polygons and polylines into the image, for overlays.
#include <gtest/gtest.h>

#include <cmath>

#include "clickgo/core/projection.hpp"
#include "clickgo/core/robot_config.hpp"
#include "test_support.hpp"

namespace clickgo::test {
namespace {

using core::Pixel;
using core::Polygon2D;
using core::Projector;

class Overlay : public ::testing::Test {
 protected:
  Projector make(const std::string& file) {
    cfg_ = core::loadRobotConfig(robotFile(file));
    return Projector(core::CameraModel(cfg_.camera), cfg_.rig().baseToOptical(cfg_.joints_deg),
                     cfg_.max_range_m);
  }
  static Polygon2D square(double cx, double cy, double half) {
    return {{cx + half, cy + half},
            {cx - half, cy + half},
            {cx - half, cy - half},
            {cx + half, cy - half}};
  }
  static double distanceToPolyline(const std::vector<Pixel>& line, const Pixel& p) {
    double best = INFINITY;
    for (size_t i = 0; i + 1 < line.size(); ++i) {
      const Eigen::Vector2d a(line[i].u, line[i].v);
      const Eigen::Vector2d b(line[i + 1].u, line[i + 1].v);
      const Eigen::Vector2d q(p.u, p.v);
      const double t =
          std::clamp((q - a).dot(b - a) / std::max((b - a).squaredNorm(), 1e-18), 0.0, 1.0);
      best = std::min(best, (a + t * (b - a) - q).norm());
    }
    return best;
  }
  core::RobotConfig cfg_;
};

TEST_F(Overlay, VisiblePolygonIsOneClosedDensifiedRing) {
  const Projector pr = make("rover.yaml");
  const Polygon2D poly = square(0.9, 0.1, 0.3);
  const core::PixelPolylines pieces = pr.projectFloorPolyline(poly, true);
  ASSERT_EQ(pieces.size(), 1u);
  const auto& ring = pieces[0];
  EXPECT_GT(ring.size(), 4 * 29u);  // 0.6 m edges, 2 cm steps
  EXPECT_NEAR(ring.front().u, ring.back().u, 1e-9);
  EXPECT_NEAR(ring.front().v, ring.back().v, 1e-9);
  // Every vertex and every edge midpoint (bent by distortion) lies on the drawn ring.
  for (size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d mid = 0.5 * (poly[i] + poly[(i + 1) % poly.size()]);
    for (const Eigen::Vector2d& f : {poly[i], mid}) {
      const core::PixelHit hit = pr.floorToPixel(f);
      ASSERT_TRUE(hit.ok());
      EXPECT_LT(distanceToPolyline(ring, hit.pixel), 0.05);
    }
  }
}

TEST_F(Overlay, PolygonCutByTheImageBorderEndsOnTheBorder) {
  const Projector pr = make("webot.yaml");
  // A long rectangle from the left of the view to the right, crossing both side borders.
  const Polygon2D poly{{2.0, -4.0}, {2.6, -4.0}, {2.6, 4.0}, {2.0, 4.0}};
  const core::PixelPolylines pieces = pr.projectFloorPolyline(poly, true);
  ASSERT_EQ(pieces.size(), 2u);  // the near and the far long edges
  const double w = cfg_.camera.width_px;
  const double h = cfg_.camera.height_px;
  for (const auto& piece : pieces) {
    for (const Pixel& p : piece) {
      EXPECT_TRUE(pr.camera().contains(p)) << p.u << "," << p.v;
    }
    for (const Pixel& end : {piece.front(), piece.back()}) {
      const double to_border = std::min({end.u, w - end.u, end.v, h - end.v});
      EXPECT_LT(to_border, 0.01) << end.u << "," << end.v;
    }
  }
}

TEST_F(Overlay, FootprintAroundTheRobotIsClippedNotFolded) {
  // The robot's own footprint is mostly behind and under the camera.
  const Projector pr = make("rover.yaml");
  const Polygon2D big = square(0.0, 0.0, 1.5);
  for (const auto& piece : pr.projectFloorPolyline(big, true)) {
    ASSERT_GE(piece.size(), 2u);
    for (const Pixel& p : piece) {
      EXPECT_TRUE(pr.camera().contains(p));
    }
  }
  // A ring entirely behind the camera gives nothing.
  EXPECT_TRUE(pr.projectFloorPolyline(square(-3.0, 0.0, 0.5), true).empty());
}

TEST_F(Overlay, OpenPolylineAcrossTheNearPlaneIsSplit) {
  // A path that goes in front, behind the camera and in front again: two pieces.
  const Projector pr = make("webot.yaml");
  const Polygon2D path{{2.0, 0.3}, {-2.0, 0.3}, {-2.0, -0.3}, {2.0, -0.3}};
  const core::PixelPolylines pieces = pr.projectFloorPolyline(path, false);
  ASSERT_EQ(pieces.size(), 2u);
  for (const auto& piece : pieces) {
    for (const Pixel& p : piece) {
      EXPECT_TRUE(pr.camera().contains(p));
    }
  }
  const core::PixelHit start = pr.floorToPixel(path.front());
  const core::PixelHit end = pr.floorToPixel(path.back());
  EXPECT_NEAR(pieces.front().front().u, start.pixel.u, 1e-9);
  EXPECT_NEAR(pieces.back().back().v, end.pixel.v, 1e-9);
}

TEST_F(Overlay, DegenerateInputs) {
  const Projector pr = make("webot.yaml");
  EXPECT_TRUE(pr.projectFloorPolyline({}, true).empty());
  EXPECT_TRUE(pr.projectFloorPolyline({{2.0, 0.0}}, false).empty());
  const Polygon2D with_nan{{2.0, 0.0}, {std::nan(""), 0.0}, {2.5, 0.2}};
  EXPECT_NO_THROW(pr.projectFloorPolyline(with_nan, true));
}

}  // namespace
}  // namespace clickgo::test
