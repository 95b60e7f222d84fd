/// @file test_camera.cpp
/// @brief The camera renders through the TRUE camera exactly where cv::projectPoints puts
/// things: floor marks at their pixels, sky above the horizon, walls, occlusion; frames at
/// 30 Hz carrying the configured joints.

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/calib3d.hpp>

#include "sim_test_support.hpp"

namespace clickgo::sim::test {
namespace {

cv::Vec3b at(const cv::Mat& img, const core::Pixel& p) {
  return img.at<cv::Vec3b>(static_cast<int>(std::lround(p.v)), static_cast<int>(std::lround(p.u)));
}

bool hasColour(const cv::Vec3b& bgr, const std::array<int, 3>& rgb) {
  return bgr[2] == rgb[0] && bgr[1] == rgb[1] && bgr[0] == rgb[2];
}

bool looksLikeSky(const cv::Vec3b& bgr) {
  return bgr[0] > bgr[2] + 30;
}
bool looksLikeFloor(const cv::Vec3b& bgr) {
  return std::abs(bgr[0] - bgr[2]) < 20 && std::abs(bgr[1] - (bgr[0] + bgr[2]) / 2) < 10;
}

/// cv::projectPoints of a 3-D world point through the simulator's true camera right now.
std::optional<core::Pixel> projectTrue(const Simulator& sim, const Eigen::Vector3d& p_world) {
  const core::Pose2D pose = sim.truePose();
  Eigen::Isometry3d world_T_base = Eigen::Isometry3d::Identity();
  world_T_base.linear() =
      Eigen::AngleAxisd(pose.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  world_T_base.translation() = Eigen::Vector3d(pose.x_m, pose.y_m, 0.0);
  const core::CameraRig rig = sim.trueRig();
  const Eigen::Isometry3d optical_T_world =
      (world_T_base * rig.baseToOptical(sim.trueJoints())).inverse();
  const Eigen::Vector3d pc = optical_T_world * p_world;
  if (pc.z() <= 0.0) {
    return std::nullopt;
  }
  const auto& k = rig.camera().intrinsics();
  const cv::Matx33d K(k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
  std::vector<double> D(k.distortion.begin(), k.distortion.end());
  std::vector<cv::Point3d> obj{{pc.x(), pc.y(), pc.z()}};
  std::vector<cv::Point2d> img;
  cv::projectPoints(obj, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D, img);
  if (img[0].x < 0 || img[0].y < 0 || img[0].x > k.width_px - 1 || img[0].y > k.height_px - 1) {
    return std::nullopt;
  }
  return core::Pixel{img[0].x, img[0].y};
}

std::vector<std::string> robotFiles() {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(resourceDir() + "/robots")) {
    const std::string p = e.path().string();
    if (e.path().extension() == ".yaml" && p.find("_camera") == std::string::npos) {
      try {
        core::loadRobotConfig(p);
        out.push_back(p);
      } catch (const core::ConfigError&) {
        // a calibration file or a deliberately odd preset: not a robot for this test
      }
    }
  }
  return out;
}

/// A grid of small coloured marks on the floor in view; each mark's centre pixel (from
/// cv::projectPoints through the true camera) must show exactly that mark's colour.
void expectMarksAtTheirPixels(const core::RobotConfig& robot, const SimOptions& o,
                              const std::string& label) {
  World w = emptyWorld(30.0);
  // First pass: which grid points are in view (truePixelOf, i.e. OpenCV's projection).
  std::vector<Eigen::Vector2d> points;
  {
    Simulator probe(w, robot, o);
    for (double x = 0.5; x <= 6.0; x += 0.5) {
      for (double y = -4.0; y <= 4.0; y += 0.5) {
        if (probe.truePixelOf({x, y})) {
          points.emplace_back(x, y);
        }
      }
    }
  }
  ASSERT_GE(points.size(), 10u) << label;
  for (std::size_t i = 0; i < points.size(); ++i) {
    FloorMark m;
    m.center_m = points[i];
    m.size_m = {0.25, 0.25};  // at grazing view 0.5 px of rounding is a few cm on the floor
    m.color_rgb = {200 + static_cast<int>(i % 50), static_cast<int>(i % 7) * 30,
                   static_cast<int>(i / 7 % 8) * 30};
    w.floor_marks.push_back(m);
  }
  Simulator sim(w, robot, o);
  const cv::Mat img = sim.renderNow();
  ASSERT_EQ(img.cols, robot.camera.width_px);
  ASSERT_EQ(img.rows, robot.camera.height_px);
  int checked = 0;
  for (const FloorMark& m : w.floor_marks) {
    const auto px = sim.truePixelOf(m.center_m);
    ASSERT_TRUE(px) << label;
    EXPECT_TRUE(hasColour(at(img, *px), m.color_rgb))
        << label << ": mark at (" << m.center_m.x() << ", " << m.center_m.y() << ") pixel ("
        << px->u << ", " << px->v << ")";
    ++checked;
  }
  EXPECT_GE(checked, 10);
}

TEST(Camera, FloorMarksAppearAtTheirOpenCvPixelsIdeal) {
  for (const std::string& file : robotFiles()) {
    expectMarksAtTheirPixels(core::loadRobotConfig(file), {}, file);
  }
}

TEST(Camera, FloorMarksAppearAtTheirOpenCvPixelsThroughThePerturbedCamera) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    SimOptions o;
    o.noise = NoiseKind::realistic;
    o.seed = seed;
    expectMarksAtTheirPixels(webot(), o, "webot seed " + std::to_string(seed));
  }
}

TEST(Camera, MarkEdgesAreWhereOpenCvPutsThem) {
  World w = emptyWorld(30.0);
  FloorMark m;
  m.center_m = {2.5, 0.4};
  m.size_m = {0.6, 0.4};
  m.yaw_deg = 20.0;
  m.color_rgb = {10, 200, 30};
  w.floor_marks.push_back(m);
  Simulator sim(w, webot(), {});
  const cv::Mat img = sim.renderNow();
  const double c = std::cos(core::degToRad(20.0));
  const double s = std::sin(core::degToRad(20.0));
  for (int corner = 0; corner < 4; ++corner) {
    const double lx = (corner & 1) ? 0.3 : -0.3;
    const double ly = (corner & 2) ? 0.2 : -0.2;
    // 3 cm inside and 3 cm outside the corner, along its diagonal.
    for (double f : {0.9, 1.1}) {
      const Eigen::Vector2d p =
          m.center_m + Eigen::Vector2d(c * lx * f - s * ly * f, s * lx * f + c * ly * f);
      const auto px = sim.truePixelOf(p);
      ASSERT_TRUE(px);
      EXPECT_EQ(hasColour(at(img, *px), m.color_rgb), f < 1.0)
          << "corner " << corner << " factor " << f;
    }
  }
}

TEST(Camera, SkyAboveTheHorizonFloorBelow) {
  Simulator sim(emptyWorld(1000.0), webot(), {});
  sim.commandJoints({{"tilt", 0.0}});  // look level so the horizon is mid-image
  const cv::Mat img = sim.renderNow();
  const auto sky = projectTrue(sim, {400.0, 0.0, 60.0});
  ASSERT_TRUE(sky);
  EXPECT_TRUE(looksLikeSky(at(img, *sky))) << at(img, *sky);
  const auto floor = projectTrue(sim, {20.0, 1.0, 0.0});
  ASSERT_TRUE(floor);
  EXPECT_TRUE(looksLikeFloor(at(img, *floor))) << at(img, *floor);
  // The top rows are all sky, the bottom rows all floor.
  for (int u = 0; u < img.cols; u += 40) {
    EXPECT_TRUE(looksLikeSky(img.at<cv::Vec3b>(0, u)));
    EXPECT_TRUE(looksLikeFloor(img.at<cv::Vec3b>(img.rows - 1, u)));
  }
}

TEST(Camera, BoundsWallsAreVisibleAndBlockTheSky) {
  Simulator sim(emptyWorld(4.0), webot(), {});
  sim.commandJoints({{"tilt", 0.0}});
  const cv::Mat img = sim.renderNow();
  const auto on_wall = projectTrue(sim, {4.0, 0.0, 1.5});
  ASSERT_TRUE(on_wall);
  const cv::Vec3b w = at(img, *on_wall);
  EXPECT_FALSE(looksLikeSky(w)) << w;
  EXPECT_FALSE(looksLikeFloor(w)) << w;
  EXPECT_GT(w[2], w[0]);  // warm wall paint
}

TEST(Camera, AnObstacleOccludesTheFloorBehindIt) {
  World w = emptyWorld(30.0);
  FloorMark m;
  m.center_m = {3.0, 0.0};
  m.size_m = {0.4, 0.4};
  World marked = w;
  marked.floor_marks.push_back(m);
  Simulator bare_sim(w, webot(), {});
  const auto px = bare_sim.truePixelOf(m.center_m);
  ASSERT_TRUE(px);
  const cv::Vec3b bare = at(bare_sim.renderNow(), *px);
  EXPECT_TRUE(hasColour(at(Simulator(marked, webot(), {}).renderNow(), *px), m.color_rgb));
  for (const Obstacle& o : {box(1.8, 0.0, 0.4, 0.4, 1.5), cylinder(1.8, 0.0, 0.2, 1.5),
                            wall(1.8, -1.0, 1.8, 1.0, 0.1, 2.0)}) {
    World blocked = w;
    blocked.obstacles.push_back(o);
    World blocked_marked = marked;
    blocked_marked.obstacles.push_back(o);
    const cv::Vec3b c = at(Simulator(blocked_marked, webot(), {}).renderNow(), *px);
    EXPECT_FALSE(hasColour(c, m.color_rgb)) << c;
    EXPECT_EQ(c, at(Simulator(blocked, webot(), {}).renderNow(), *px));  // mark has no effect
    EXPECT_NE(c, bare);  // and the floor is not what is seen
  }
}

TEST(Camera, FacesAreShadedByTheirNormal) {
  World w = emptyWorld(30.0);
  w.obstacles.push_back(box(3.0, 0.0, 1.0, 1.0, 0.8, 45.0));  // two side faces and the top
  Simulator sim(w, webot(), {});
  const cv::Mat img = sim.renderNow();
  const auto left = projectTrue(sim, {3.0 - 0.35, 0.35, 0.3});
  const auto right = projectTrue(sim, {3.0 - 0.35, -0.35, 0.3});
  const auto top = projectTrue(sim, {3.0, 0.0, 0.8});
  ASSERT_TRUE(left && right && top);
  const cv::Vec3b l = at(img, *left), r = at(img, *right), t = at(img, *top);
  EXPECT_NE(l, r);
  EXPECT_NE(l, t);
  EXPECT_NE(r, t);
}

TEST(Camera, FramesAtThirtyHertzWithTheConfiguredJoints) {
  SimOptions o;
  o.noise = NoiseKind::realistic;
  o.seed = 5;
  const core::RobotConfig robot = webot();
  Simulator sim(emptyWorld(10.0), robot, o);
  auto f0 = sim.takeFrame();
  ASSERT_TRUE(f0);
  EXPECT_EQ(f0->stamp_s, 0.0);
  EXPECT_EQ(f0->bgr.cols, robot.camera.width_px);
  EXPECT_EQ(f0->joints_deg, robot.joints_deg);    // what the agent believes
  EXPECT_NE(sim.trueJoints(), robot.joints_deg);  // what the camera really has
  EXPECT_FALSE(sim.takeFrame());
  std::uint64_t last_id = f0->frame_id;
  int count = 0;
  for (int i = 0; i < 100; ++i) {
    sim.step(0.01);
    if (auto f = sim.takeFrame()) {
      ++count;
      EXPECT_EQ(f->frame_id, last_id + 1);
      EXPECT_NEAR(f->stamp_s, static_cast<double>(f->frame_id) / 30.0, 1e-9);
      last_id = f->frame_id;
    }
  }
  EXPECT_EQ(count, 30);
  sim.commandJoints({{"tilt", 35.0}, {"pan", -500.0}, {"nonexistent", 3.0}});
  sim.step(1.0 / 30.0);
  const auto f = sim.takeFrame();
  ASSERT_TRUE(f);
  EXPECT_DOUBLE_EQ(f->joints_deg.at("tilt"), 35.0);
  EXPECT_DOUBLE_EQ(f->joints_deg.at("pan"), robot.joint_limits_deg.at("pan").first);  // clamped
  EXPECT_EQ(f->joints_deg.count("nonexistent"), 0u);
  EXPECT_NEAR(sim.trueJoints().at("tilt") - 35.0, sim.noise().joint_offsets_deg.at("tilt"), 1e-12);
}

TEST(Camera, AFrameShowsTheWorldAtItsCaptureTimeNotWhenTaken) {
  World w = emptyWorld(10.0);
  w.obstacles.push_back(box(3.0, 0.5, 0.5, 0.5, 1.0));
  Simulator sim(w, webot(), {});
  Simulator twin(w, webot(), {});
  for (Simulator* s : {&sim, &twin}) {
    s->commandVelocity(0.4, 0.5);
    s->step(1.0);  // frame 30 is captured at exactly 1.0 s
  }
  sim.step(0.02);  // moving on; the next capture is at 31 / 30 s
  const auto f = sim.takeFrame();
  ASSERT_TRUE(f);
  EXPECT_EQ(f->frame_id, 30u);
  EXPECT_DOUBLE_EQ(f->stamp_s, 1.0);
  const cv::Mat at_capture = twin.renderNow();
  EXPECT_EQ(cv::norm(f->bgr, at_capture, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(f->bgr, sim.renderNow(), cv::NORM_L1), 0.0);  // the robot has moved on
}

TEST(Camera, RenderingCanBeSwitchedOff) {
  SimOptions o;
  o.render_camera = false;
  Simulator sim(emptyWorld(10.0), webot(), o);
  sim.step(0.1);
  const auto f = sim.takeFrame();
  ASSERT_TRUE(f);
  EXPECT_TRUE(f->bgr.empty());
  EXPECT_EQ(f->frame_id, 3u);
  EXPECT_FALSE(sim.renderNow().empty());  // still available on demand
}

}  // namespace
}  // namespace clickgo::sim::test
