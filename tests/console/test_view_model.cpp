// The view-model alone: hover checks, clicks, link and video loss, heading by drag or by the
// floor cursor's turn keys, overlays.
#include <gtest/gtest.h>

#include <QSignalSpy>
#include <cmath>

#include "console_test_util.hpp"

using namespace clickgo;
using namespace clickgo::console;
using clickgo::console::test::Rig;

TEST(ViewModel, HoverAcceptsNearFloor) {
  Rig r;
  r.vm.hoverAt(r.pixelOf(1.5, 0.2));
  ASSERT_TRUE(r.vm.hover().active);
  EXPECT_EQ(r.vm.hover().hit.refusal, core::Refusal::none);
  EXPECT_NEAR(r.vm.hover().hit.point_m.x(), 1.5, 1e-3);
  EXPECT_NEAR(r.vm.hover().hit.point_m.y(), 0.2, 1e-3);
  const auto o = r.vm.videoOverlays();
  EXPECT_TRUE(o.hover_ok);
  EXPECT_FALSE(o.hover_footprint.empty());
}

TEST(ViewModel, HoverRefusesSkyFarFloorAndObstacle) {
  Rig r;
  // Sky: the top row of the picture looks above the horizon (camera 20 deg down, ~23 deg
  // half vertical field of view).
  r.vm.hoverAt({320.0, 0.0});
  EXPECT_EQ(r.vm.hover().hit.refusal, core::Refusal::above_horizon);
  // Far floor: visible in the picture but beyond the robot's click range.
  const double far_m = r.robot.max_range_m + 1.0;
  const auto far_px = r.projector().floorToPixel({far_m, 0.0});
  ASSERT_TRUE(far_px.ok()) << "the far floor point should be in the picture";
  r.vm.hoverAt(far_px.pixel);
  EXPECT_EQ(r.vm.hover().hit.refusal, core::Refusal::beyond_range);
  EXPECT_NE(r.vm.videoOverlays().hover_text.find("Too far"), std::string::npos);
  // Obstacle: a wall at 2 m; floor behind it at 3 m is refused, floor before it is fine.
  r.vm.onScan(r.wallScan(2.0));
  r.vm.hoverAt(r.pixelOf(3.0, 0.0));
  EXPECT_EQ(r.vm.hover().hit.refusal, core::Refusal::on_obstacle);
  EXPECT_FALSE(r.vm.videoOverlays().hover_ok);
  EXPECT_FALSE(r.vm.videoOverlays().hover_footprint.empty());  // red footprint still drawn
  r.vm.hoverAt(r.pixelOf(1.6, 0.0));
  EXPECT_EQ(r.vm.hover().hit.refusal, core::Refusal::none);
}

TEST(ViewModel, ScanIsReexpressedInTheShownFramesBase) {
  Rig r;
  // The frame was taken 1 m back along x; the scan now sees a wall 2 m ahead of the robot,
  // i.e. 3 m ahead of the shown frame's base. A floor point 2.5 m ahead in the frame is
  // before the wall, 3.5 m is behind it.
  r.vm.onFrame(test::makeFrame(r.robot, 2, r.t_s, core::Pose2D{-1.0, 0.0, 0.0}));
  auto scan = r.wallScan(2.0);
  scan.odom_pose = core::Pose2D{0.0, 0.0, 0.0};
  r.vm.onScan(scan);
  r.vm.hoverAt(r.pixelOf(2.5, 0.0));
  EXPECT_EQ(r.vm.hover().hit.refusal, core::Refusal::none);
  r.vm.hoverAt(r.pixelOf(3.5, 0.0));
  EXPECT_EQ(r.vm.hover().hit.refusal, core::Refusal::on_obstacle);
}

TEST(ViewModel, ClickSendsTheGoalOnTheShownFrame) {
  Rig r;
  QSignalSpy goals(&r.vm, &ConsoleViewModel::goalCommand);
  const core::Pixel px = r.pixelOf(2.0, -0.3);
  EXPECT_TRUE(r.vm.clickAt(px));
  ASSERT_EQ(goals.count(), 1);
  const auto g = goals.at(0).at(0).value<transport::CmdGoal>();
  EXPECT_EQ(g.frame_id, r.vm.frame().meta.frame_id);
  EXPECT_DOUBLE_EQ(g.u_px, px.u);
  EXPECT_DOUBLE_EQ(g.v_px, px.v);
  EXPECT_FALSE(g.has_heading);
  // A refused click sends nothing and says why.
  EXPECT_FALSE(r.vm.clickAt({320.0, 0.0}));
  EXPECT_EQ(goals.count(), 1);
  EXPECT_TRUE(r.vm.lastNotice().contains("horizon"));
}

TEST(ViewModel, DragSetsTheFinalHeading) {
  Rig r;
  QSignalSpy goals(&r.vm, &ConsoleViewModel::goalCommand);
  r.vm.pressAt(r.pixelOf(2.0, 0.0));
  r.vm.dragTo(r.pixelOf(2.0, 0.8));  // towards the left: heading +90 deg
  EXPECT_FALSE(r.vm.videoOverlays().drag_arrow.empty());
  ASSERT_TRUE(r.vm.videoOverlays().heading_turn_deg);  // for "Final heading: turned 90° left"
  EXPECT_NEAR(*r.vm.videoOverlays().heading_turn_deg, 90.0, 1.0);
  EXPECT_TRUE(r.vm.releaseAt(r.pixelOf(2.0, 0.8)));
  ASSERT_EQ(goals.count(), 1);
  const auto g = goals.at(0).at(0).value<transport::CmdGoal>();
  EXPECT_TRUE(g.has_heading);
  EXPECT_NEAR(g.heading_rad, core::kPi / 2.0, 0.02);
  const auto px = r.pixelOf(2.0, 0.0);
  EXPECT_NEAR(g.u_px, px.u, 1e-9);  // the goal is where the press was
  // A short drag is a plain click.
  r.vm.pressAt(r.pixelOf(1.5, 0.0));
  EXPECT_TRUE(r.vm.releaseAt(r.pixelOf(1.52, 0.0)));
  EXPECT_FALSE(goals.at(1).at(0).value<transport::CmdGoal>().has_heading);
}

TEST(ViewModel, LostLinkOrVideoRefusesClicksAndShowsBanner) {
  Rig r;
  EXPECT_TRUE(r.vm.bannerText().isEmpty());
  QSignalSpy goals(&r.vm, &ConsoleViewModel::goalCommand);
  const core::Pixel px = r.pixelOf(2.0, 0.0);
  // Video frozen for 2 s while the link lives.
  r.t_s += 2.0;
  r.vm.onHeartbeat(false, 0, 0);
  EXPECT_TRUE(r.vm.videoLost());
  EXPECT_TRUE(r.vm.bannerText().contains("Video lost"));
  EXPECT_FALSE(r.vm.clickAt(px));
  // Link silent too.
  r.t_s += 2.0;
  EXPECT_EQ(r.vm.linkState(), LinkState::lost);
  EXPECT_TRUE(r.vm.bannerText().contains("lost"));
  EXPECT_FALSE(r.vm.clickAt(px));
  EXPECT_TRUE(r.vm.lastNotice().contains("ignored"));
  EXPECT_EQ(goals.count(), 0);
  // Back: clicks work again.
  r.advance(0.1);
  EXPECT_EQ(r.vm.linkState(), LinkState::up);
  EXPECT_TRUE(r.vm.bannerText().isEmpty());
  EXPECT_TRUE(r.vm.clickAt(px));
}

TEST(ViewModel, AClickOnAPictureTooOldIsRefusedWithItsAge) {
  Rig r;
  QSignalSpy goals(&r.vm, &ConsoleViewModel::goalCommand);
  const core::Pixel px = r.pixelOf(2.0, 0.0);
  // The pictures keep coming, but each was captured 2 s before it arrived (a slow link).
  r.t_s += 0.1;
  r.vm.onHeartbeat(false, 0, 0);
  ShownFrame late = test::makeFrame(r.robot, 2, r.t_s - 2.0);
  late.receive_s = late.decoded_s = r.t_s;
  r.vm.onFrame(late);
  ASSERT_TRUE(r.vm.frameAgeS());
  EXPECT_NEAR(*r.vm.frameAgeS(), 2.0, 1e-9);
  EXPECT_FALSE(r.vm.videoLost()) << "the video is live, only late";
  EXPECT_FALSE(r.vm.clickAt(px));
  EXPECT_TRUE(r.vm.lastNotice().contains("2.0 s old")) << r.vm.lastNotice().toStdString();
  EXPECT_EQ(goals.count(), 0);
  // Fresh again: the click goes.
  r.advance(0.1);
  EXPECT_TRUE(r.vm.clickAt(r.pixelOf(2.0, 0.0)));
  EXPECT_EQ(goals.count(), 1);
}

TEST(ViewModel, VideoBitrateAndTheRobotsNoteAreShown) {
  Rig r;
  for (int i = 0; i < 30; ++i) {
    r.t_s += 1.0 / 30.0;
    ShownFrame f = test::makeFrame(r.robot, 10 + i, r.t_s);
    f.bytes = 4000;  // 30 a second: 960 kbit/s
    f.meta.video_note = "450 kbit/s, 20 fps, 640x480: loss 12 %";
    r.vm.onFrame(f);
  }
  EXPECT_NEAR(r.vm.videoKbps(), 480.0, 20.0) << "over the last two seconds";
  EXPECT_TRUE(r.vm.videoNote().contains("loss 12 %"));
}

TEST(ViewModel, JoystickKeysCancelAGoalAndSwitchMode) {
  Rig r;
  auto ns = test::drivingStatus(core::NavState::navigating);
  ns.goal = {2.0, 0.0, 0.0};
  ns.goal_id = 5;
  r.vm.onNavStatus(ns);
  QSignalSpy vel(&r.vm, &ConsoleViewModel::velocityCommand);
  QSignalSpy ctl(&r.vm, &ConsoleViewModel::controlCommand);
  r.vm.keyPressed(DriveKey::forward);
  EXPECT_EQ(r.vm.mode(), Mode::joystick);
  bool cancelled = false;
  bool mode_set = false;
  for (const auto& args : ctl) {
    const auto c = args.at(0).value<transport::CmdControl>();
    cancelled = cancelled || c.command == transport::CmdControl::Command::cancel;
    mode_set =
        mode_set || (c.command == transport::CmdControl::Command::set_mode && c.mode == "joystick");
  }
  EXPECT_TRUE(cancelled);
  EXPECT_TRUE(mode_set);
  ASSERT_EQ(vel.count(), 1);
  const auto v = vel.at(0).at(0).value<transport::CmdVelocity>();
  EXPECT_GT(v.v_mps, 0.0);
  EXPECT_LE(v.v_mps, r.robot.max_speed_mps);
  EXPECT_TRUE(v.deadman);
  // Steady rate on the model's tick: 20 Hz.
  for (int i = 0; i < 20; ++i) {
    r.t_s += 0.025;
    r.vm.tick();
  }
  EXPECT_EQ(vel.count(), 1 + 10);
  r.vm.keyReleased(DriveKey::forward);
  const auto z = vel.last().at(0).value<transport::CmdVelocity>();
  EXPECT_DOUBLE_EQ(z.v_mps, 0.0);
  EXPECT_FALSE(z.deadman);
  const int n = vel.count();
  r.t_s += 1.0;
  r.vm.tick();
  EXPECT_EQ(vel.count(), n);  // silence after the one zero command
}

TEST(ViewModel, OverlaysOfGoalPathAndLidar) {
  Rig r;
  auto ns = test::drivingStatus(core::NavState::navigating);
  ns.goal = {2.5, 0.5, 0.3};
  r.vm.onNavStatus(ns);
  transport::Path path;
  for (int i = 0; i <= 10; ++i) {
    path.poses.push_back({0.25 * i, 0.05 * i, 0.0});
  }
  r.vm.onPath(path);
  r.vm.onScan(r.wallScan(3.0));
  const auto o = r.vm.videoOverlays();
  EXPECT_FALSE(o.goal_footprint.empty());
  EXPECT_FALSE(o.goal_arrow.empty());
  EXPECT_FALSE(o.path_ribbon.empty());
  EXPECT_FALSE(o.lidar_px.empty());
  // The lidar points of the wall project onto the wall's floor line.
  const auto proj = r.projector();
  for (const auto& px : o.lidar_px) {
    const auto hit = proj.pixelToFloor(px);
    if (hit.ok()) {
      EXPECT_NEAR(hit.point_m.x(), 3.0, 0.01);
    }
  }
  const auto m = r.vm.mapContent();
  ASSERT_TRUE(m.goal);
  EXPECT_NEAR(m.goal->x_m, 2.5, 1e-9);
  EXPECT_EQ(m.path_m.size(), path.poses.size());
  EXPECT_FALSE(m.lidar_m.empty());
}

TEST(ViewModel, PathIsDrawnOnlyUpToTheGoal) {
  Rig r;
  auto ns = test::drivingStatus(core::NavState::navigating);
  ns.goal = {2.0, 0.0, 0.0};
  r.vm.onNavStatus(ns);
  transport::Path path;  // a trajectory running on to 4 m, then the goal appended
  for (int i = 0; i <= 16; ++i) {
    path.poses.push_back({0.25 * i, 0.01 * i, 0.0});
  }
  path.poses.push_back(ns.goal);
  r.vm.onPath(path);
  const auto m = r.vm.mapContent();
  ASSERT_FALSE(m.path_m.empty());
  for (const auto& p : m.path_m) {
    EXPECT_LE(p.x(), 2.0 + 1e-9);
  }
  EXPECT_NEAR(m.path_m.back().x(), 2.0, 1e-9);
}

TEST(ViewModel, ConnectsToTheFirstRobotDiscoveredAndSwitchesOnPick) {
  ConsoleViewModel vm([] { return 10.0; });
  QSignalSpy connect_to(&vm, &ConsoleViewModel::connectRobot);
  EXPECT_TRUE(vm.bannerText().contains("Looking"));
  transport::RobotAnnouncement a;
  a.robot_id = "alpha";
  a.name = "webot";
  vm.onRobotAnnounced(a);
  transport::RobotAnnouncement b = a;
  b.robot_id = "beta";
  vm.onRobotAnnounced(b);
  ASSERT_EQ(connect_to.count(), 1);  // the first one only
  EXPECT_EQ(connect_to.at(0).at(0).toString(), "alpha");
  EXPECT_EQ(vm.robots().size(), 2u);
  vm.selectRobot("beta");
  ASSERT_EQ(connect_to.count(), 2);
  EXPECT_EQ(vm.connectedRobotId(), "beta");
  vm.onRobotGone("alpha");
  ASSERT_EQ(vm.robots().size(), 1u);
  EXPECT_EQ(vm.robots()[0].robot_id, "beta");
}

TEST(ViewModel, LookDownFollowsEachRobotsTiltSign) {
  // Webot: + tilt looks down. Rover: + tilt looks up. Page Down must look down on both.
  for (const char* name : {"webot", "rover"}) {
    double t = 5.0;
    ConsoleViewModel vm([&t] { return t; });
    transport::RobotDescription d;
    d.robot =
        core::loadRobotConfig(std::string(CLICKGO_TEST_RESOURCE_DIR) + "/robots/" + name + ".yaml");
    vm.onRobotDescription(d);
    vm.setOwnParticipant("", test::kSelf);
    vm.onNavStatus(test::drivingStatus());
    QSignalSpy ctl(&vm, &ConsoleViewModel::controlCommand);
    vm.lookDown(+1);
    ASSERT_EQ(ctl.count(), 1) << name;
    const auto joints = ctl.at(0).at(0).value<transport::CmdControl>().joints_deg;
    const auto rig = d.robot.rig();
    const double z_before = rig.baseToOptical(d.robot.joints_deg).linear().col(2).z();
    const double z_after = rig.baseToOptical(joints).linear().col(2).z();
    EXPECT_LT(z_after, z_before) << name << ": the optical axis must point lower";
  }
}

TEST(ViewModel, KeyboardFloorCursorMovesOnTheFloorAndEnterSendsTheGoal) {
  Rig r;
  QSignalSpy goals(&r.vm, &ConsoleViewModel::goalCommand);
  EXPECT_FALSE(r.vm.floorCursor());
  // Enter alone only shows the cursor: it never sends the robot anywhere by itself.
  EXPECT_FALSE(r.vm.sendFloorCursorGoal());
  ASSERT_TRUE(r.vm.floorCursor());
  EXPECT_EQ(goals.count(), 0);
  EXPECT_NEAR(r.vm.floorCursor()->x(), 1.5, 1e-9);  // starts 1.5 m ahead
  EXPECT_NEAR(r.vm.floorCursor()->y(), 0.0, 1e-9);
  EXPECT_TRUE(r.vm.videoOverlays().keyboard_cursor);
  EXPECT_TRUE(r.vm.videoOverlays().hover_ok);
  // 5 steps ahead, 3 to the right: 10 cm each, on the floor.
  for (int i = 0; i < 5; ++i) {
    EXPECT_TRUE(r.vm.moveFloorCursor(1, 0));
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(r.vm.moveFloorCursor(0, -1));
  }
  EXPECT_NEAR(r.vm.floorCursor()->x(), 2.0, 1e-9);
  EXPECT_NEAR(r.vm.floorCursor()->y(), -0.3, 1e-9);
  // The preview is the footprint at the cursor, checked like a hover.
  EXPECT_NEAR(r.vm.hover().hit.point_m.x(), 2.0, 1e-6);
  EXPECT_NEAR(r.vm.hover().hit.point_m.y(), -0.3, 1e-6);
  EXPECT_TRUE(r.vm.sendFloorCursorGoal());
  ASSERT_EQ(goals.count(), 1);
  const auto g = goals.at(0).at(0).value<transport::CmdGoal>();
  const core::Pixel px = r.pixelOf(2.0, -0.3);  // what a mouse click there would send
  EXPECT_NEAR(g.u_px, px.u, 1e-6);
  EXPECT_NEAR(g.v_px, px.v, 1e-6);
  EXPECT_EQ(g.frame_id, r.vm.frame().meta.frame_id);
  EXPECT_FALSE(g.has_heading);
  EXPECT_TRUE(r.vm.lastNotice().contains("Goal sent: 2.0 m ahead, 0.3 m to the right"));
  EXPECT_FALSE(r.vm.floorCursor());  // done: the goal is drawn instead
  EXPECT_FALSE(r.vm.hover().active);
}

TEST(ViewModel, KeyboardFloorCursorIsRefusedLikeAClick) {
  Rig r;
  r.vm.onScan(r.wallScan(2.0));
  QSignalSpy goals(&r.vm, &ConsoleViewModel::goalCommand);
  ASSERT_TRUE(r.vm.moveFloorCursor(0, 0));
  for (int i = 0; i < 15; ++i) {  // 1.5 m -> 3.0 m: behind the wall
    ASSERT_TRUE(r.vm.moveFloorCursor(1, 0)) << i;
  }
  EXPECT_EQ(r.vm.hover().hit.refusal, core::Refusal::on_obstacle);
  EXPECT_FALSE(r.vm.videoOverlays().hover_ok);
  EXPECT_FALSE(r.vm.sendFloorCursorGoal());
  EXPECT_EQ(goals.count(), 0);
  EXPECT_TRUE(r.vm.lastNotice().contains("Not sent"));
  EXPECT_TRUE(r.vm.floorCursor());  // stays, to be moved back
  // With the link lost, Enter is refused like a click on a frozen picture.
  for (int i = 0; i < 15; ++i) {
    r.vm.moveFloorCursor(-1, 0);
  }
  r.t_s += 3.0;
  EXPECT_FALSE(r.vm.sendFloorCursorGoal());
  EXPECT_TRUE(r.vm.lastNotice().contains("ignored"));
  EXPECT_EQ(goals.count(), 0);
}

TEST(ViewModel, KeyboardFloorCursorStaysInThePictureAndInRange) {
  Rig r;
  ASSERT_TRUE(r.vm.moveFloorCursor(0, 0));
  // Backwards: the floor soon leaves the bottom of the picture; the cursor stops there.
  int back = 0;
  while (r.vm.moveFloorCursor(-1, 0) && back < 100) {
    ++back;
  }
  EXPECT_LT(back, 15);
  EXPECT_TRUE(r.vm.lastNotice().contains("edge of the picture"));
  const auto near_px = r.projector().floorToPixel(*r.vm.floorCursor());
  ASSERT_TRUE(near_px.ok());
  EXPECT_LE(near_px.pixel.v, r.robot.camera.height_px - 1.0);
  // Ahead: it stops one metre beyond the click range, where the preview says "Too far".
  int ahead = 0;
  while (r.vm.moveFloorCursor(1, 0) && ahead < 1000) {
    ++ahead;
  }
  EXPECT_LE(r.vm.floorCursor()->norm(), r.robot.max_range_m + 1.0 + 1e-9);
  EXPECT_GT(r.vm.floorCursor()->norm(), r.robot.max_range_m);
  EXPECT_EQ(r.vm.hover().hit.refusal, core::Refusal::beyond_range);
  // Sideways (back at 2 m) it stops at the picture's edge.
  while (r.vm.floorCursor()->x() > 2.0 + 1e-6) {
    ASSERT_TRUE(r.vm.moveFloorCursor(-1, 0));
  }
  int side = 0;
  while (r.vm.moveFloorCursor(0, 1) && side < 1000) {
    ++side;
  }
  EXPECT_LT(side, 1000);
  EXPECT_TRUE(r.vm.lastNotice().contains("edge of the picture"));
}

TEST(ViewModel, KeyboardFloorCursorBelongsToClickMode) {
  Rig r;
  QSignalSpy ctl(&r.vm, &ConsoleViewModel::controlCommand);
  r.vm.setMode(Mode::joystick);
  ASSERT_TRUE(r.vm.moveFloorCursor(0, 0));  // Shift + arrow goes back to click mode
  EXPECT_EQ(r.vm.mode(), Mode::click);
  r.vm.keyPressed(DriveKey::forward);  // driving keys still drive, and remove the cursor
  EXPECT_EQ(r.vm.mode(), Mode::joystick);
  EXPECT_FALSE(r.vm.floorCursor());
  r.vm.keyReleased(DriveKey::forward);
  // The mouse takes the preview over.
  ASSERT_TRUE(r.vm.moveFloorCursor(0, 0));
  r.vm.hoverAt(r.pixelOf(2.5, 0.5));
  EXPECT_FALSE(r.vm.floorCursor());
  EXPECT_FALSE(r.vm.videoOverlays().keyboard_cursor);
  // Esc removes the cursor and cancels the goal.
  ASSERT_TRUE(r.vm.moveFloorCursor(0, 0));
  ctl.clear();
  r.vm.escape();
  EXPECT_FALSE(r.vm.floorCursor());
  ASSERT_EQ(ctl.count(), 1);
  EXPECT_EQ(ctl.at(0).at(0).value<transport::CmdControl>().command,
            transport::CmdControl::Command::cancel);
  EXPECT_TRUE(r.vm.lastNotice().contains("Floor cursor removed"));
}

TEST(ViewModel, KeyboardFloorCursorFollowsTheCameraTilt) {
  // The cursor is a floor point: when the camera tilts, its pixel moves, the point does not.
  Rig r;
  ASSERT_TRUE(r.vm.moveFloorCursor(0, 0));
  const core::Pixel before = r.vm.hover().pixel;
  auto f = test::makeFrame(r.robot, 2, r.t_s);
  f.meta.joints_deg["tilt"] += 5.0;
  r.vm.onFrame(f);
  ASSERT_TRUE(r.vm.floorCursor());
  EXPECT_GT(std::abs(r.vm.hover().pixel.v - before.v), 5.0);
  EXPECT_NEAR(r.vm.hover().hit.point_m.x(), 1.5, 1e-6);
}

TEST(ViewModel, KeyboardFloorCursorTurnsTheFinalHeadingLikeADrag) {
  Rig r;
  // The robot has turned 0.3 rad since the shown frame: "no turn" is its heading now.
  transport::Odometry o;
  o.stamp_s = r.t_s;
  o.pose.yaw_rad = 0.3;
  r.vm.onOdometry(o);
  QSignalSpy goals(&r.vm, &ConsoleViewModel::goalCommand);
  ASSERT_TRUE(r.vm.moveFloorCursor(0, 0));
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(r.vm.moveFloorCursor(1, 0));  // 2.0 m ahead
  }
  EXPECT_DOUBLE_EQ(r.vm.floorCursorTurnDeg(), 0.0);  // a new cursor keeps the heading
  EXPECT_TRUE(r.vm.videoOverlays().drag_arrow.empty());
  EXPECT_FALSE(r.vm.videoOverlays().heading_turn_deg);
  const auto unturned = r.vm.videoOverlays().hover_footprint;
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(r.vm.turnFloorCursor(+1));  // 3 x 15 deg to the left
  }
  EXPECT_DOUBLE_EQ(r.vm.floorCursorTurnDeg(), 45.0);
  const double heading = 0.3 + core::kPi / 4.0;  // in the shown frame's base, as a drag's
  EXPECT_NEAR(r.vm.hover().yaw_rad, heading, 1e-9);
  EXPECT_TRUE(r.vm.lastNotice().contains(QString::fromUtf8("turned 45° left")));
  const auto o45 = r.vm.videoOverlays();
  EXPECT_TRUE(o45.hover_ok);
  EXPECT_FALSE(o45.drag_arrow.empty());  // the drag's arrow
  ASSERT_TRUE(o45.heading_turn_deg);
  EXPECT_NEAR(*o45.heading_turn_deg, 45.0, 1e-6);
  ASSERT_EQ(o45.hover_footprint.size(), unturned.size());
  EXPECT_GT(std::abs(o45.hover_footprint[0][0].u - unturned[0][0].u), 1.0);  // turned
  EXPECT_TRUE(r.vm.sendFloorCursorGoal());
  ASSERT_EQ(goals.count(), 1);
  const auto g = goals.at(0).at(0).value<transport::CmdGoal>();
  EXPECT_TRUE(g.has_heading);
  EXPECT_NEAR(g.heading_rad, heading, 1e-9);
  EXPECT_FALSE(r.vm.floorCursor());
  EXPECT_DOUBLE_EQ(r.vm.floorCursorTurnDeg(), 0.0);
  // The same goal as a click at the cursor dragged along that heading.
  const core::Pixel at = r.pixelOf(2.0, 0.0);
  r.vm.pressAt(at);
  r.vm.dragTo(r.pixelOf(2.0 + 0.6 * std::cos(heading), 0.6 * std::sin(heading)));
  ASSERT_TRUE(r.vm.releaseAt(r.pixelOf(2.0 + 0.6 * std::cos(heading), 0.6 * std::sin(heading))));
  ASSERT_EQ(goals.count(), 2);
  const auto d = goals.at(1).at(0).value<transport::CmdGoal>();
  EXPECT_TRUE(d.has_heading);
  EXPECT_NEAR(d.heading_rad, g.heading_rad, 1e-6);
  EXPECT_NEAR(d.u_px, g.u_px, 1e-6);
  EXPECT_NEAR(d.v_px, g.v_px, 1e-6);
}

TEST(ViewModel, FloorCursorTurnWrapsAndResets) {
  Rig r;
  QSignalSpy goals(&r.vm, &ConsoleViewModel::goalCommand);
  // Without a cursor, the first turn shows it (and turns it).
  ASSERT_TRUE(r.vm.turnFloorCursor(-1));
  ASSERT_TRUE(r.vm.floorCursor());
  EXPECT_DOUBLE_EQ(r.vm.floorCursorTurnDeg(), -15.0);
  for (int i = 0; i < 11; ++i) {
    ASSERT_TRUE(r.vm.turnFloorCursor(-1));
  }
  EXPECT_DOUBLE_EQ(r.vm.floorCursorTurnDeg(), 180.0);  // (-180, 180]
  EXPECT_TRUE(r.vm.lastNotice().contains("turned around"));
  ASSERT_TRUE(r.vm.turnFloorCursor(-1));
  EXPECT_DOUBLE_EQ(r.vm.floorCursorTurnDeg(), 165.0);
  // Esc: the cursor goes, and the next one keeps the robot's heading again.
  r.vm.escape();
  EXPECT_DOUBLE_EQ(r.vm.floorCursorTurnDeg(), 0.0);
  ASSERT_TRUE(r.vm.moveFloorCursor(0, 0));
  EXPECT_DOUBLE_EQ(r.vm.floorCursorTurnDeg(), 0.0);
  EXPECT_NEAR(r.vm.hover().yaw_rad, 0.0, 1e-12);
  // Turned and turned back: no heading, the robot keeps its own.
  ASSERT_TRUE(r.vm.turnFloorCursor(+1));
  ASSERT_TRUE(r.vm.turnFloorCursor(-1));
  EXPECT_TRUE(r.vm.lastNotice().contains("keeps its heading"));
  EXPECT_TRUE(r.vm.sendFloorCursorGoal());
  ASSERT_EQ(goals.count(), 1);
  EXPECT_FALSE(goals.at(0).at(0).value<transport::CmdGoal>().has_heading);
  // The pointer takes the preview over: the turn goes with the cursor.
  ASSERT_TRUE(r.vm.turnFloorCursor(+2));
  r.vm.hoverAt(r.pixelOf(2.5, 0.2));
  EXPECT_FALSE(r.vm.videoOverlays().heading_turn_deg);
  EXPECT_TRUE(r.vm.videoOverlays().drag_arrow.empty());
  EXPECT_NEAR(r.vm.hover().yaw_rad, 0.0, 1e-12);
}

TEST(ViewModel, PrefersTheLastRobotWhenItIsAnnouncedSoon) {
  double t = 10.0;
  ConsoleViewModel vm([&t] { return t; });
  QSignalSpy connect_to(&vm, &ConsoleViewModel::connectRobot);
  vm.setPreferredRobot("beta");
  transport::RobotAnnouncement a;
  a.robot_id = "alpha";
  vm.onRobotAnnounced(a);
  t += 1.0;
  vm.tick();
  EXPECT_EQ(connect_to.count(), 0);  // waiting for beta
  a.robot_id = "beta";
  t += 0.5;
  vm.onRobotAnnounced(a);
  ASSERT_EQ(connect_to.count(), 1);
  EXPECT_EQ(connect_to.at(0).at(0).toString(), "beta");
  t += 5.0;
  vm.tick();
  EXPECT_EQ(connect_to.count(), 1);
}

TEST(ViewModel, FallsBackToTheFirstRobotWhenTheLastOneStaysAway) {
  double t = 10.0;
  ConsoleViewModel vm([&t] { return t; });
  QSignalSpy connect_to(&vm, &ConsoleViewModel::connectRobot);
  vm.setPreferredRobot("gone");
  transport::RobotAnnouncement a;
  a.robot_id = "alpha";
  vm.onRobotAnnounced(a);
  a.robot_id = "beta";
  vm.onRobotAnnounced(a);
  t += 1.9;
  vm.tick();
  EXPECT_EQ(connect_to.count(), 0);
  t += 0.2;  // 2 s after the preference was set
  vm.tick();
  ASSERT_EQ(connect_to.count(), 1);
  EXPECT_EQ(connect_to.at(0).at(0).toString(), "alpha");  // the first discovered
  a.robot_id = "gone";  // too late: no switch behind the operator's back
  vm.onRobotAnnounced(a);
  vm.tick();
  EXPECT_EQ(connect_to.count(), 1);
  EXPECT_EQ(vm.connectedRobotId(), "alpha");
}

TEST(ViewModel, RobotIdFromTheCommandLineWinsOverTheLastRobot) {
  double t = 10.0;
  ConsoleViewModel vm([&t] { return t; });
  QSignalSpy connect_to(&vm, &ConsoleViewModel::connectRobot);
  vm.onConnected("cli-robot");  // what --robot-id does
  vm.setPreferredRobot("beta");
  transport::RobotAnnouncement a;
  a.robot_id = "beta";
  vm.onRobotAnnounced(a);
  t += 3.0;
  vm.tick();
  EXPECT_EQ(connect_to.count(), 0);
  EXPECT_EQ(vm.connectedRobotId(), "cli-robot");
  // Without a preference, the first robot announced is taken at once.
  ConsoleViewModel fresh([&t] { return t; });
  QSignalSpy fresh_connect(&fresh, &ConsoleViewModel::connectRobot);
  fresh.setPreferredRobot("");
  fresh.onRobotAnnounced(a);
  ASSERT_EQ(fresh_connect.count(), 1);
}
