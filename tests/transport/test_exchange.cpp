/// @file test_exchange.cpp
/// @brief Two real participants exchange every message type; every field is compared.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "transport_test_util.hpp"

namespace clickgo::transport {
namespace {

using test::loopbackOptions;
using test::Mailbox;
using test::waitUntil;
using test::writeUntilReceived;

void expectPose(const core::Pose2D& a, const core::Pose2D& b) {
  EXPECT_DOUBLE_EQ(a.x_m, b.x_m);
  EXPECT_DOUBLE_EQ(a.y_m, b.y_m);
  EXPECT_DOUBLE_EQ(a.yaw_rad, b.yaw_rad);
}

/// Sends one message from `from` to `to` and returns what arrived.
template <class M>
M roundTrip(Node& from, Node& to, const M& sent) {
  Mailbox<M> box;
  auto reader = to.createReader<M>(box.callbacks());
  auto writer = from.createWriter<M>();
  EXPECT_TRUE(waitUntil([&] { return writer->matchedReaders() > 0; })) << topicName(TopicOf<M>::id);
  EXPECT_TRUE(writeUntilReceived(*writer, sent, box)) << topicName(TopicOf<M>::id);
  const auto got = box.samples();
  return got.empty() ? M{} : got.front();
}

/// One domain for the exchange tests; each test has its own robot partition, so tests run
/// in parallel do not see each other's samples.
std::string testRobotId() {
  return ::testing::UnitTest::GetInstance()->current_test_info()->name();
}

class Exchange : public ::testing::Test {
 protected:
  Node agent_{loopbackOptions(1, testRobotId(), "agent")};
  Node console_{loopbackOptions(1, testRobotId(), "console")};
};

TEST_F(Exchange, RobotAnnouncement) {
  RobotAnnouncement a{testRobotId(), "Webot one", "webot", {"click_goal", "joystick", "sim"}};
  const auto b = roundTrip(agent_, console_, a);
  EXPECT_EQ(b.robot_id, a.robot_id);
  EXPECT_EQ(b.name, a.name);
  EXPECT_EQ(b.model, a.model);
  EXPECT_EQ(b.capabilities, a.capabilities);
}

TEST_F(Exchange, VideoFrame) {
  VideoFrame a;
  a.frame_id = 0x1234567890ULL;
  a.stamp_s = 1765600000.125;
  a.width_px = 1280;
  a.height_px = 720;
  a.data = {0xff, 0xd8, 0x00, 0x7f, 0x80, 0xff, 0xd9};
  a.joints_deg = {{"pan", -12.5}, {"tilt", 20.25}};
  a.odom_pose = {1.5, -2.25, 0.75};
  const auto b = roundTrip(agent_, console_, a);
  EXPECT_EQ(b.frame_id, a.frame_id);
  EXPECT_DOUBLE_EQ(b.stamp_s, a.stamp_s);
  EXPECT_EQ(b.width_px, a.width_px);
  EXPECT_EQ(b.height_px, a.height_px);
  EXPECT_EQ(b.data, a.data);
  EXPECT_EQ(b.encoding, "jpeg");
  EXPECT_TRUE(b.keyframe);
  EXPECT_EQ(b.joints_deg, a.joints_deg);
  expectPose(b.odom_pose, a.odom_pose);
}

TEST_F(Exchange, VideoFrameH264NotKeyframe) {
  VideoFrame a;
  a.frame_id = 7;
  a.encoding = "h264";
  a.keyframe = false;
  a.data = {0x00, 0x00, 0x00, 0x01, 0x41, 0x9a, 0x02};
  const auto b = roundTrip(agent_, console_, a);
  EXPECT_EQ(b.encoding, "h264");
  EXPECT_FALSE(b.keyframe);
  EXPECT_EQ(b.data, a.data);
}

TEST_F(Exchange, VideoEncodingAsAnEnumNameIsRead) {
  VideoFrame a;
  a.frame_id = 8;
  a.encoding = "ENC_H264";  // how another implementation may spell an enum
  const auto b = roundTrip(agent_, console_, a);
  EXPECT_EQ(b.encoding, "h264");
}

TEST(Limits, AVideoEncodingOtherThanJpegOrH264IsNotSent) {
  Node agent(loopbackOptions(3, "webot_enc", "agent"));
  auto video = agent.createWriter<VideoFrame>();
  VideoFrame frame;
  frame.encoding = "png";
  EXPECT_FALSE(video->write(frame));
  frame.encoding = "JPEG";
  EXPECT_TRUE(video->write(frame));
}

TEST_F(Exchange, LinkReport) {
  LinkReport a;
  a.stamp_s = 12.5;
  a.seq = 3;
  a.window_s = 1.0;
  a.frames_received = 29;
  a.first_frame_id = 100;
  a.last_frame_id = 130;
  a.bytes_received = 123456;
  a.delay_p50_ms = 81.5;
  a.jitter_ms = 6.25;
  a.rtt_ms = 151.0;
  a.keyframe_request = true;
  const auto b = roundTrip(console_, agent_, a);
  EXPECT_EQ(b.seq, a.seq);
  EXPECT_DOUBLE_EQ(b.window_s, a.window_s);
  EXPECT_EQ(b.frames_received, a.frames_received);
  EXPECT_EQ(b.first_frame_id, a.first_frame_id);
  EXPECT_EQ(b.last_frame_id, a.last_frame_id);
  EXPECT_EQ(b.bytes_received, a.bytes_received);
  EXPECT_DOUBLE_EQ(b.delay_p50_ms, a.delay_p50_ms);
  EXPECT_DOUBLE_EQ(b.jitter_ms, a.jitter_ms);
  EXPECT_DOUBLE_EQ(b.rtt_ms, a.rtt_ms);
  EXPECT_TRUE(b.keyframe_request);
}

TEST(Limits, ImplausibleLinkReportsAreNotSent) {
  Node console(loopbackOptions(3, "webot_lr", "console"));
  auto w = console.createWriter<LinkReport>();
  LinkReport r;
  r.window_s = 1.0;
  r.stamp_s = 1766300000.0;  // the system clock
  EXPECT_TRUE(w->write(r));
  r.stamp_s = std::nan("");
  EXPECT_FALSE(w->write(r));
  r.stamp_s = 1766300000.0;
  r.delay_p50_ms = std::nan("");
  EXPECT_FALSE(w->write(r));
  r.delay_p50_ms = 10.0;
  r.first_frame_id = 5;
  r.last_frame_id = 4;
  EXPECT_FALSE(w->write(r));
}

TEST_F(Exchange, RobotDescription) {
  RobotDescription a;
  a.robot_id = testRobotId();
  core::RobotConfig& r = a.robot;
  r.name = "webot";
  r.footprint_m = {{0.25, 0.22}, {-0.25, 0.22}, {-0.25, -0.22}, {0.25, -0.22}};
  r.max_speed_mps = 0.4;
  r.max_turn_rate_dps = 90.0;
  r.max_accel_mps2 = 0.5;
  r.calibration_file = "/not/sent.yaml";
  r.camera.camera_name = "webot_camera";
  r.camera.width_px = 640;
  r.camera.height_px = 480;
  r.camera.fx = 525.5;
  r.camera.fy = 526.25;
  r.camera.cx = 319.5;
  r.camera.cy = 239.75;
  r.camera.distortion = {-0.4, 0.2, 0.001, -0.002, -0.05};
  core::DhRow fixed;
  fixed.d_m = 0.9;
  fixed.a_m = 0.05;
  core::DhRow pan;
  pan.joint = "pan";
  pan.d_m = 0.3;
  pan.alpha_deg = -90.0;
  core::DhRow tilt;
  tilt.joint = "tilt";
  tilt.theta_deg = -90.0;
  tilt.a_m = 0.04;
  r.chain = {fixed, pan, tilt};
  r.optical_axes = {"-z", "-x", "+y"};
  r.joints_deg = {{"pan", 0.0}, {"tilt", 20.0}};
  r.joint_limits_deg = {{"pan", {-90.0, 90.0}}, {"tilt", {-10.0, 60.0}}};
  r.max_range_m = 6.5;
  r.lidar = core::LidarConfig{0.15, 0.01, 0.25, 1.5, 5.5, 720};

  const auto b = roundTrip(agent_, console_, a);
  const core::RobotConfig& s = b.robot;
  EXPECT_EQ(b.robot_id, a.robot_id);
  EXPECT_EQ(s.name, r.name);
  ASSERT_EQ(s.footprint_m.size(), r.footprint_m.size());
  for (std::size_t i = 0; i < r.footprint_m.size(); ++i) {
    EXPECT_EQ(s.footprint_m[i], r.footprint_m[i]) << i;
  }
  EXPECT_DOUBLE_EQ(s.max_speed_mps, r.max_speed_mps);
  EXPECT_DOUBLE_EQ(s.max_turn_rate_dps, r.max_turn_rate_dps);
  EXPECT_DOUBLE_EQ(s.max_accel_mps2, r.max_accel_mps2);
  EXPECT_TRUE(s.calibration_file.empty());
  EXPECT_EQ(s.camera.camera_name, r.camera.camera_name);
  EXPECT_EQ(s.camera.width_px, r.camera.width_px);
  EXPECT_EQ(s.camera.height_px, r.camera.height_px);
  EXPECT_DOUBLE_EQ(s.camera.fx, r.camera.fx);
  EXPECT_DOUBLE_EQ(s.camera.fy, r.camera.fy);
  EXPECT_DOUBLE_EQ(s.camera.cx, r.camera.cx);
  EXPECT_DOUBLE_EQ(s.camera.cy, r.camera.cy);
  EXPECT_EQ(s.camera.distortion, r.camera.distortion);
  ASSERT_EQ(s.chain.size(), r.chain.size());
  for (std::size_t i = 0; i < r.chain.size(); ++i) {
    EXPECT_EQ(s.chain[i].joint, r.chain[i].joint) << i;
    EXPECT_DOUBLE_EQ(s.chain[i].theta_deg, r.chain[i].theta_deg) << i;
    EXPECT_DOUBLE_EQ(s.chain[i].d_m, r.chain[i].d_m) << i;
    EXPECT_DOUBLE_EQ(s.chain[i].a_m, r.chain[i].a_m) << i;
    EXPECT_DOUBLE_EQ(s.chain[i].alpha_deg, r.chain[i].alpha_deg) << i;
  }
  EXPECT_FALSE(s.chain[0].joint.has_value());
  EXPECT_EQ(s.optical_axes, r.optical_axes);
  EXPECT_EQ(s.joints_deg, r.joints_deg);
  EXPECT_EQ(s.joint_limits_deg, r.joint_limits_deg);
  EXPECT_DOUBLE_EQ(s.max_range_m, r.max_range_m);
  EXPECT_DOUBLE_EQ(s.lidar.x_m, r.lidar.x_m);
  EXPECT_DOUBLE_EQ(s.lidar.y_m, r.lidar.y_m);
  EXPECT_DOUBLE_EQ(s.lidar.z_m, r.lidar.z_m);
  EXPECT_DOUBLE_EQ(s.lidar.yaw_deg, r.lidar.yaw_deg);
  EXPECT_DOUBLE_EQ(s.lidar.range_max_m, r.lidar.range_max_m);
  EXPECT_EQ(s.lidar.beams, r.lidar.beams);
}

TEST_F(Exchange, OdometryKeepsNonFiniteValues) {
  // Validation is the receiver's job: a NaN or an infinity travels as it is.
  Odometry a{12.5,
             {3.0, -4.0, 1.25},
             std::numeric_limits<double>::quiet_NaN(),
             std::numeric_limits<double>::infinity()};
  const auto b = roundTrip(agent_, console_, a);
  EXPECT_DOUBLE_EQ(b.stamp_s, a.stamp_s);
  expectPose(b.pose, a.pose);
  EXPECT_TRUE(std::isnan(b.v_mps));
  EXPECT_TRUE(std::isinf(b.w_radps) && b.w_radps > 0);
}

TEST_F(Exchange, Scan) {
  Scan a;
  a.stamp_s = 99.75;
  for (int i = 0; i < 360; ++i) {
    a.angles_rad.push_back(static_cast<float>(i) * 0.0174533f);
    a.ranges_m.push_back(i % 7 == 0 ? std::numeric_limits<float>::quiet_NaN()
                                    : 0.5f + 0.01f * static_cast<float>(i));
  }
  a.range_max_m = 6.0;
  a.sensor_pose = {0.15, 0.0, 0.1};
  a.odom_pose = {-1.0, 2.0, -3.0};
  const auto b = roundTrip(agent_, console_, a);
  EXPECT_DOUBLE_EQ(b.stamp_s, a.stamp_s);
  EXPECT_EQ(b.angles_rad, a.angles_rad);
  ASSERT_EQ(b.ranges_m.size(), a.ranges_m.size());
  for (std::size_t i = 0; i < a.ranges_m.size(); ++i) {
    if (std::isnan(a.ranges_m[i])) {
      EXPECT_TRUE(std::isnan(b.ranges_m[i])) << i;
    } else {
      EXPECT_EQ(b.ranges_m[i], a.ranges_m[i]) << i;
    }
  }
  EXPECT_DOUBLE_EQ(b.range_max_m, a.range_max_m);
  expectPose(b.sensor_pose, a.sensor_pose);
  expectPose(b.odom_pose, a.odom_pose);
}

TEST_F(Exchange, NavStatus) {
  NavStatus a{7.5,
              42,
              core::NavState::failed,
              "blocked by an obstacle",
              "unreachable",
              {1.0, 2.0, 0.5},
              1.25,
              core::ControlMode::joystick,
              "op1@desk",
              "0123456789abcdef01234567"};
  const auto b = roundTrip(agent_, console_, a);
  EXPECT_EQ(b.controller_id, a.controller_id);
  EXPECT_EQ(b.controller_participant, a.controller_participant);
  EXPECT_DOUBLE_EQ(b.stamp_s, a.stamp_s);
  EXPECT_EQ(b.goal_id, a.goal_id);
  EXPECT_EQ(b.state, a.state);
  EXPECT_EQ(b.reason, a.reason);
  EXPECT_EQ(b.refusal, a.refusal);
  expectPose(b.goal, a.goal);
  EXPECT_DOUBLE_EQ(b.distance_left_m, a.distance_left_m);
  EXPECT_EQ(b.mode, a.mode);
}

TEST_F(Exchange, Path) {
  Path a;
  a.stamp_s = 3.5;
  a.goal_id = 9;
  for (int i = 0; i < 50; ++i) {
    a.poses.push_back({0.1 * i, -0.05 * i, 0.01 * i});
  }
  const auto b = roundTrip(agent_, console_, a);
  EXPECT_DOUBLE_EQ(b.stamp_s, a.stamp_s);
  EXPECT_EQ(b.goal_id, a.goal_id);
  ASSERT_EQ(b.poses.size(), a.poses.size());
  for (std::size_t i = 0; i < a.poses.size(); ++i) {
    expectPose(b.poses[i], a.poses[i]);
  }
}

TEST_F(Exchange, CmdVelocity) {
  CmdVelocity a{10.25, 77, 0.35, -0.5, true};
  const auto b = roundTrip(console_, agent_, a);
  EXPECT_DOUBLE_EQ(b.stamp_s, a.stamp_s);
  EXPECT_EQ(b.seq, a.seq);
  EXPECT_DOUBLE_EQ(b.v_mps, a.v_mps);
  EXPECT_DOUBLE_EQ(b.w_radps, a.w_radps);
  EXPECT_EQ(b.deadman, a.deadman);
}

TEST_F(Exchange, CmdGoal) {
  CmdGoal a{11.5, 5, 1234, 320.25, 400.75, true, -1.5};
  const auto b = roundTrip(console_, agent_, a);
  EXPECT_DOUBLE_EQ(b.stamp_s, a.stamp_s);
  EXPECT_EQ(b.goal_id, a.goal_id);
  EXPECT_EQ(b.frame_id, a.frame_id);
  EXPECT_DOUBLE_EQ(b.u_px, a.u_px);
  EXPECT_DOUBLE_EQ(b.v_px, a.v_px);
  EXPECT_EQ(b.has_heading, a.has_heading);
  EXPECT_DOUBLE_EQ(b.heading_rad, a.heading_rad);
}

TEST_F(Exchange, CmdControl) {
  CmdControl a;
  a.stamp_s = 12.0;
  a.seq = 3;
  a.command = CmdControl::Command::set_joints;
  a.mode = "joystick";
  a.joints_deg = {{"tilt", 35.0}};
  const auto b = roundTrip(console_, agent_, a);
  EXPECT_DOUBLE_EQ(b.stamp_s, a.stamp_s);
  EXPECT_EQ(b.seq, a.seq);
  EXPECT_EQ(b.command, a.command);
  EXPECT_EQ(b.mode, a.mode);
  EXPECT_EQ(b.joints_deg, a.joints_deg);
}

TEST_F(Exchange, Heartbeat) {
  Heartbeat a{"console-1", 100, 1000.5, 99, 999.25, 999.75};
  const auto b = roundTrip(console_, agent_, a);
  EXPECT_EQ(b.sender_id, a.sender_id);
  EXPECT_EQ(b.seq, a.seq);
  EXPECT_DOUBLE_EQ(b.send_stamp_s, a.send_stamp_s);
  EXPECT_EQ(b.echo_seq, a.echo_seq);
  EXPECT_DOUBLE_EQ(b.echo_send_stamp_s, a.echo_send_stamp_s);
  EXPECT_DOUBLE_EQ(b.echo_receive_stamp_s, a.echo_receive_stamp_s);
}

void largeFramesArriveWhole(bool shared_memory) {
  auto agent_options = loopbackOptions(2, shared_memory ? "shm" : "udp", "agent");
  agent_options.shared_memory = shared_memory;
  auto console_options = agent_options;
  console_options.participant_name = "console";
  Node agent(agent_options);
  Node console(console_options);
  Mailbox<VideoFrame> box;
  auto reader = console.createReader<VideoFrame>(box.callbacks());
  auto writer = agent.createWriter<VideoFrame>();
  ASSERT_TRUE(waitUntil([&] { return writer->matchedReaders() > 0; }));
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> byte(0, 255);
  VideoFrame frame;
  frame.width_px = 1280;
  frame.height_px = 720;
  frame.data.resize(300 * 1024);
  for (auto& b : frame.data) {
    b = static_cast<std::uint8_t>(byte(rng));
  }
  // Ten frames, paced like a 30 fps camera; keep-last-1 best effort may drop some, but
  // every frame that arrives must be whole and most must arrive on one host.
  for (int i = 0; i < 10; ++i) {
    frame.frame_id = static_cast<std::uint64_t>(i);
    frame.data[0] = static_cast<std::uint8_t>(i);
    EXPECT_TRUE(writer->write(frame));
    waitUntil([&] { return box.count() > static_cast<std::size_t>(i); }, 0.033);
  }
  // UDP loses whole frames when net.core.rmem_max caps the 4 MB socket buffer (212 KB by
  // default): there, one whole frame is what is asked.
  const std::size_t needed = shared_memory ? 5 : 1;
  ASSERT_TRUE(waitUntil([&] { return box.count() >= needed; }));
  for (const auto& got : box.samples()) {
    ASSERT_EQ(got.data.size(), frame.data.size());
    EXPECT_EQ(got.data[0], static_cast<std::uint8_t>(got.frame_id));
    EXPECT_TRUE(std::equal(got.data.begin() + 1, got.data.end(), frame.data.begin() + 1));
  }
}

TEST(Video, LargeFramesArriveWholeOverSharedMemory) {
  largeFramesArriveWhole(true);
}

TEST(Video, LargeFramesArriveWholeOverUdp) {
  largeFramesArriveWhole(false);
}

TEST(Limits, OversizedSamplesAreNotSent) {
  Node agent(loopbackOptions(3, "webot_1", "agent"));
  auto video = agent.createWriter<VideoFrame>();
  VideoFrame frame;
  frame.data.resize((4u << 20) + 1);
  EXPECT_FALSE(video->write(frame));
  frame.data.resize(4u << 20);
  EXPECT_TRUE(video->write(frame));
  auto scan_writer = agent.createWriter<Scan>();
  Scan scan;
  scan.ranges_m.assign(10001, 1.0f);
  EXPECT_FALSE(scan_writer->write(scan));
  scan.ranges_m.assign(10000, 1.0f);
  EXPECT_TRUE(scan_writer->write(scan));
}

}  // namespace
}  // namespace clickgo::transport
