// The console as a user meets it: a real window under Xvfb, a real agent on the simulator,
// real X pointer and key events. Screenshots go to artefacts/ beside this test's binary.
//
// 1. Find the red floor mark on the screen, move the mouse onto its centre, click: the
//    robot arrives within 15 cm of the mark's centre (agent sim_truth).
//    Then Esc cancels a clicked goal, and a goal set with the keyboard alone (Shift+arrows
//    move the floor cursor, Shift+Page Up turns its heading, Enter) is accepted and cancelled.
// 2. Hold the Up key: the robot moves.
// 3. Kill the console while Up is held: the agent stops the robot within 0.5 s.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "clickgo/core/projection.hpp"
#include "clickgo/core/robot_config.hpp"
#include "e2e_util.hpp"

namespace {

using clickgo::e2e::Child;
using clickgo::e2e::JsonLogFollower;
using clickgo::e2e::nowS;
using clickgo::e2e::run;

const std::string kBin = CLICKGO_E2E_BIN_DIR;
const std::string kRes = CLICKGO_E2E_RESOURCE_DIR;
const std::string kArt = CLICKGO_E2E_ARTEFACT_DIR;

std::string agentPath() {
  const char* env = std::getenv("CLICKGO_AGENT");
  return env != nullptr ? env : kBin + "/clickgo-agent";
}

std::string worldName() {
  const char* env = std::getenv("CLICKGO_E2E_WORLD");
  return env != nullptr ? env : "open_space";
}

void sleepS(double s) {
  ::usleep(static_cast<useconds_t>(s * 1e6));
}

bool screenshot(const std::string& name) {
  int rc = 0;
  run("import -window root '" + kArt + "/" + name + "' 2>/dev/null", &rc);
  return rc == 0;
}

struct Mark {
  Eigen::Vector2d centre_world;
  clickgo::core::Polygon2D corners_world;
  clickgo::core::Pose2D start;
};

Mark loadMark(const std::string& world_file) {
  const YAML::Node w = YAML::LoadFile(world_file);
  Mark m;
  const auto fm = w["floor_marks"][0];
  const double cx = fm["center_m"][0].as<double>(), cy = fm["center_m"][1].as<double>();
  const double sx = fm["size_m"][0].as<double>(), sy = fm["size_m"][1].as<double>();
  const double yaw = clickgo::core::degToRad(fm["yaw_deg"] ? fm["yaw_deg"].as<double>() : 0.0);
  m.centre_world = {cx, cy};
  const clickgo::core::Pose2D mp{cx, cy, yaw};
  for (auto [a, b] : {std::pair{0.5, 0.5}, {-0.5, 0.5}, {-0.5, -0.5}, {0.5, -0.5}}) {
    m.corners_world.push_back(clickgo::core::transformPoint(mp, {a * sx, b * sy}));
  }
  const auto s = w["start"];
  m.start = {s["x_m"].as<double>(), s["y_m"].as<double>(),
             clickgo::core::degToRad(s["yaw_deg"].as<double>())};
  return m;
}

/// Where a frame pixel is on the screen: screen = offset + scale * (frame + 0.5).
struct ScreenMap {
  double ox = 0, oy = 0, scale = 0;
};

/// Finds the mark (largest red blob left of the side panel) on a screenshot and fits the
/// frame->screen map from its bounding box and the mark's projected bounding box.
std::optional<ScreenMap> locateMark(const std::string& png,
                                    const clickgo::core::PixelPolylines& mark_px,
                                    std::string* why) {
  const cv::Mat img = cv::imread(png, cv::IMREAD_COLOR);
  if (img.empty()) {
    *why = "cannot read " + png;
    return std::nullopt;
  }
  cv::Mat mask(img.rows, img.cols, CV_8U, cv::Scalar(0));
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) {
      const auto& p = img.at<cv::Vec3b>(y, x);  // BGR
      mask.at<uchar>(y, x) = (p[2] > 140 && p[1] < 90 && p[0] < 90 && p[2] > p[1] + 80) ? 255 : 0;
    }
  }
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids);
  int best = -1;
  for (int i = 1; i < n; ++i) {
    if (best < 0 || stats.at<int>(i, cv::CC_STAT_AREA) > stats.at<int>(best, cv::CC_STAT_AREA)) {
      best = i;
    }
  }
  if (best < 0 || stats.at<int>(best, cv::CC_STAT_AREA) < 100) {
    *why = "no red floor mark on the screen";
    return std::nullopt;
  }
  double u0 = 1e9, u1 = -1e9, v0 = 1e9, v1 = -1e9;
  for (const auto& piece : mark_px) {
    for (const auto& p : piece) {
      u0 = std::min(u0, p.u), u1 = std::max(u1, p.u), v0 = std::min(v0, p.v),
      v1 = std::max(v1, p.v);
    }
  }
  const double x0 = stats.at<int>(best, cv::CC_STAT_LEFT);
  const double y0 = stats.at<int>(best, cv::CC_STAT_TOP);
  const double w = stats.at<int>(best, cv::CC_STAT_WIDTH);
  const double h = stats.at<int>(best, cv::CC_STAT_HEIGHT);
  const double sx = w / (u1 - u0), sy = h / (v1 - v0);
  if (std::abs(sx - sy) > 0.15 * sx) {
    *why = "the red blob does not have the mark's shape (scale " + std::to_string(sx) + " vs " +
           std::to_string(sy) + ")";
    return std::nullopt;
  }
  ScreenMap m;
  m.scale = 0.5 * (sx + sy);
  m.ox = x0 - m.scale * (u0 + 0.5);
  m.oy = y0 - m.scale * (v0 + 0.5);
  return m;
}

double truthDistance(const clickgo::e2e::LogEvent& e, const Eigen::Vector2d& p) {
  return std::hypot(e.j.value("x", 0.0) - p.x(), e.j.value("y", 0.0) - p.y());
}

}  // namespace

TEST(ConsoleEndToEnd, ClickOnTheMarkArrivesKeysDriveKillStops) {
  ::mkdir(kArt.c_str(), 0755);
  const std::string world_file = kRes + "/worlds/" + worldName() + ".yaml";
  const std::string robot_file = kRes + "/robots/webot.yaml";
  const Mark mark = loadMark(world_file);
  const auto robot = clickgo::core::loadRobotConfig(robot_file);

  std::random_device rd;
  const int domain = 150 + static_cast<int>(rd() % 80);
  const std::string robot_id = "e2e-" + std::to_string(::getpid());
  char tmpl[] = "/tmp/clickgo-e2e-XXXXXX";
  const std::string tmp = ::mkdtemp(tmpl);

  for (const char* old : {"/agent.jsonl", "/agent.stderr", "/console.stdout", "/console.stderr"}) {
    ::unlink((kArt + old).c_str());  // logs of an earlier run
  }
  Child agent({agentPath(), "--robot", robot_file, "--world", world_file, "--domain",
               std::to_string(domain), "--robot-id", robot_id, "--log-json"},
              kArt + "/agent.jsonl", kArt + "/agent.stderr");
  JsonLogFollower log(kArt + "/agent.jsonl");
  auto console = std::make_unique<Child>(
      std::vector<std::string>{kBin + "/clickgo-console", "--domain", std::to_string(domain),
                               "--robot-id", robot_id},
      kArt + "/console.stdout", kArt + "/console.stderr",
      std::map<std::string, std::string>{{"XDG_CONFIG_HOME", tmp}});

  int rc = 0;
  const std::string wid =
      run("timeout 30 xdotool search --sync --onlyvisible --name '^ClickGo' | head -1", &rc);
  ASSERT_FALSE(wid.empty()) << "the console window did not appear";
  run("xdotool windowmove " + wid + " 0 0 windowsize " + wid + " 1400 900");
  run("xdotool mousemove 1395 895");  // out of the way while we look for the mark

  // Wait for live video with the mark visible.
  ASSERT_TRUE(log.waitFor("sim_truth", "", 0.0, 60.0)) << "the agent logs no sim_truth";
  clickgo::core::Projector proj(robot.rig().camera(), robot.rig().baseToOptical(robot.joints_deg),
                                robot.max_range_m);
  const clickgo::core::Pose2D base_T_world = clickgo::core::inverse(mark.start);
  clickgo::core::Polygon2D corners_base;
  for (const auto& c : mark.corners_world) {
    corners_base.push_back(clickgo::core::transformPoint(base_T_world, c));
  }
  const auto mark_px = proj.projectFloorPolyline(corners_base, true);
  const auto centre_px =
      proj.floorToPixel(clickgo::core::transformPoint(base_T_world, mark.centre_world));
  ASSERT_TRUE(centre_px.ok()) << "the mark's centre is not in the camera's view";
  std::optional<ScreenMap> map;
  std::string why;
  const double look_end = nowS() + 60.0;
  while (!map && nowS() < look_end) {
    sleepS(1.0);
    ASSERT_TRUE(screenshot("console_e2e_start.png"));
    map = locateMark(kArt + "/console_e2e_start.png", mark_px, &why);
  }
  ASSERT_TRUE(map) << why;
  const int sx = static_cast<int>(std::floor(map->ox + map->scale * (centre_px.pixel.u + 0.5)));
  const int sy = static_cast<int>(std::floor(map->oy + map->scale * (centre_px.pixel.v + 0.5)));

  auto toScreen = [&](const clickgo::core::Pixel& px) {
    return std::to_string(static_cast<int>(std::floor(map->ox + map->scale * (px.u + 0.5)))) + " " +
           std::to_string(static_cast<int>(std::floor(map->oy + map->scale * (px.v + 0.5))));
  };
  // Refused points first, for the screenshots: the wall above the floor, and the floor just
  // before the far wall (the robot would not fit there).
  run("xdotool mousemove " + toScreen({centre_px.pixel.u, 30.0}));
  sleepS(0.8);
  screenshot("console_e2e_refused_sky.png");
  const YAML::Node bounds = YAML::LoadFile(world_file)["bounds_m"];
  const Eigen::Vector2d near_wall_world(bounds[1].as<double>() - 0.12, mark.centre_world.y() + 0.6);
  const auto near_wall =
      proj.floorToPixel(clickgo::core::transformPoint(base_T_world, near_wall_world));
  if (near_wall.ok()) {
    run("xdotool mousemove " + toScreen(near_wall.pixel));
    sleepS(0.8);
    screenshot("console_e2e_refused.png");
  }

  // 1. Hover, click, arrive.
  run("xdotool mousemove " + std::to_string(sx) + " " + std::to_string(sy));
  sleepS(0.8);
  screenshot("console_e2e_hover.png");
  const double t_click = nowS();
  run("xdotool click 1");
  const auto accepted = log.waitFor("nav_state", "navigating", t_click, 30.0);
  ASSERT_TRUE(accepted) << "the goal was not accepted (see artefacts/agent.jsonl)";
  std::printf("[figure] click -> goal accepted (navigating logged): %.0f ms\n",
              (accepted->arrival_s - t_click) * 1000.0);
  run("xdotool mousemove 1395 895");
  sleepS(2.0);
  screenshot("console_e2e_driving.png");
  const auto arrived = log.waitFor("nav_state", "arrived", t_click, 150.0);
  ASSERT_TRUE(arrived) << "the robot did not arrive";
  std::printf("[figure] click -> arrived: %.1f s\n", arrived->arrival_s - t_click);
  sleepS(1.2);
  const auto at_goal = log.lastTruth();
  ASSERT_TRUE(at_goal);
  const double err = truthDistance(*at_goal, mark.centre_world);
  std::printf("[figure] final distance to the mark's centre: %.3f m\n", err);
  EXPECT_LE(err, 0.15);
  screenshot("console_e2e_arrived.png");

  // A second goal ahead and to the left, for the path screenshot; Esc cancels it.
  {
    const auto px = proj.floorToPixel({2.2, 0.9});  // in the robot's base frame
    if (!px.ok()) {
      std::printf("no path screenshot: (2.2, 0.9) is not in the picture\n");
    } else {
      run("xdotool mousemove " + toScreen(px.pixel));
      sleepS(0.5);
      const double t2 = nowS();
      run("xdotool click 1");
      if (log.waitFor("nav_state", "navigating", t2, 30.0)) {
        sleepS(1.2);
        screenshot("console_e2e_path.png");
        const double t_esc = nowS();
        run("xdotool key Escape");
        EXPECT_TRUE(log.waitFor("nav_state", "cancelled", t_esc, 15.0)) << "Esc did not cancel";
      }
    }
  }

  // Keyboard-only click-to-go: Shift+Up shows the floor cursor 1.5 m ahead, three more move
  // it to 1.8 m, Shift+Left 10 cm to the left, Shift+Page Up x3 turns its final heading 45°
  // to the left; Enter sends the goal (with that heading); Esc cancels it.
  {
    run("xdotool mousemove 1395 895");  // the pointer off the video: the keyboard leads
    sleepS(0.5);
    run("xdotool key shift+Up");
    sleepS(0.3);
    run("xdotool key shift+Up shift+Up shift+Up shift+Left");
    sleepS(0.3);
    run("xdotool key shift+Prior shift+Prior shift+Prior");
    sleepS(0.8);
    screenshot("console_e2e_keyboard.png");
    const double t_enter = nowS();
    run("xdotool key Return");
    const auto kb = log.waitFor("nav_state", "navigating", t_enter, 30.0);
    EXPECT_TRUE(kb) << "Enter on the floor cursor sent no accepted goal";
    if (kb) {
      std::printf("[figure] Enter -> goal accepted (navigating logged): %.0f ms\n",
                  (kb->arrival_s - t_enter) * 1000.0);
      sleepS(0.8);
      const double t_esc = nowS();
      run("xdotool key Escape");
      EXPECT_TRUE(log.waitFor("nav_state", "cancelled", t_esc, 15.0)) << "Esc did not cancel";
    }
  }

  // 2. Hold Up: the robot drives.
  run("xdotool mousemove " + std::to_string(sx) + " " + std::to_string(sy - 60));
  const auto before = log.lastTruth();
  run("xdotool keydown Up");
  sleepS(2.5);
  const auto during = log.lastTruth();
  run("xdotool keyup Up");
  ASSERT_TRUE(before && during);
  const double moved = std::hypot(during->j.value("x", 0.0) - before->j.value("x", 0.0),
                                  during->j.value("y", 0.0) - before->j.value("y", 0.0));
  std::printf("[figure] held Up for 2.5 s: moved %.2f m\n", moved);
  EXPECT_GT(moved, 0.1) << "holding Up did not drive the robot";
  sleepS(1.5);

  // 3. Kill the console while Up is held.
  run("xdotool keydown Up");
  sleepS(1.5);
  const double t_kill = nowS();
  console->signal(SIGKILL);
  console->stop(SIGKILL, 2.0);
  run("xdotool keyup Up");
  const auto stop = log.waitFor("stop", "", t_kill, 3.0);
  ASSERT_TRUE(stop) << "the agent logged no stop after the console was killed";
  std::printf("[figure] console killed -> agent stop: %.0f ms (%s)\n",
              (stop->arrival_s - t_kill) * 1000.0, stop->j.value("cause", "").c_str());
  EXPECT_LE(stop->arrival_s - t_kill, 0.5);
  sleepS(2.5);
  const auto a = log.lastTruth(nowS() - 1.1);
  const auto b = log.lastTruth();
  ASSERT_TRUE(a && b);
  EXPECT_LT(std::hypot(b->j.value("x", 0.0) - a->j.value("x", 0.0),
                       b->j.value("y", 0.0) - a->j.value("y", 0.0)),
            0.01)
      << "the robot still moves after the console died";
  agent.stop(SIGINT, 5.0);
  run("rm -rf '" + tmp + "'");
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (const auto skip = clickgo::e2e::whyNotRunnable(agentPath())) {
    std::printf("SKIPPED: %s\n", skip->c_str());
    return 77;
  }
  return RUN_ALL_TESTS();
}
