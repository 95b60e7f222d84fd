/// @file test_drivers.cpp
/// @brief The ROS 2 drivers against raw Fast DDS peers of the ROS 2 types: names, QoS,
/// layouts and conversions.

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgcodecs.hpp>

#include "clickgo/ros2/drivers.hpp"
#include "geometry_msgsPubSubTypes.h"
#include "nav_msgsPubSubTypes.h"
#include "ros2_test_util.hpp"
#include "sensor_msgsPubSubTypes.h"
#include "std_msgsPubSubTypes.h"

using namespace clickgo;
using namespace clickgo::ros2;
using namespace clickgo::ros2::test;
namespace sm = sensor_msgs::msg::dds_;

namespace {

builtin_interfaces::msg::dds_::Time_ stamp(std::int32_t sec, std::uint32_t nanosec) {
  builtin_interfaces::msg::dds_::Time_ t;
  t.sec(sec);
  t.nanosec(nanosec);
  return t;
}

double systemNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace

TEST(Ros2TopicName, FollowsTheRtRule) {
  EXPECT_EQ(ros2TopicName("", "cmd_vel"), "rt/cmd_vel");
  EXPECT_EQ(ros2TopicName("robot1", "cmd_vel"), "rt/robot1/cmd_vel");
  EXPECT_EQ(ros2TopicName("/robot1", "cmd_vel"), "rt/robot1/cmd_vel");
  EXPECT_EQ(ros2TopicName("/robot1/", "image_raw/compressed"), "rt/robot1/image_raw/compressed");
  EXPECT_EQ(ros2TopicName("/a/b", "odom"), "rt/a/b/odom");
  EXPECT_EQ(ros2TopicName("robot1", "/odom"), "rt/odom");        // absolute
  EXPECT_EQ(ros2TopicName("robot1", "/other/odom"), "rt/other/odom");
  EXPECT_EQ(ros2TopicName("//robot1//", "position_controller//commands"),
            "rt/robot1/position_controller/commands");
  EXPECT_EQ(ros2TopicName("", "/scan"), "rt/scan");
  EXPECT_THROW(ros2TopicName("robot1", ""), Ros2Error);
  EXPECT_THROW(ros2TopicName("robot1", "//"), Ros2Error);
}

TEST(Ros2Types, RegisterTheRos2TypeNames) {
  EXPECT_EQ(geometry_msgs::msg::dds_::Twist_PubSubType().getName(),
            std::string("geometry_msgs::msg::dds_::Twist_"));
  EXPECT_EQ(nav_msgs::msg::dds_::Odometry_PubSubType().getName(),
            std::string("nav_msgs::msg::dds_::Odometry_"));
  EXPECT_EQ(sm::LaserScan_PubSubType().getName(), std::string("sensor_msgs::msg::dds_::LaserScan_"));
  EXPECT_EQ(sm::CompressedImage_PubSubType().getName(),
            std::string("sensor_msgs::msg::dds_::CompressedImage_"));
  EXPECT_EQ(sm::Image_PubSubType().getName(), std::string("sensor_msgs::msg::dds_::Image_"));
  EXPECT_EQ(sm::JointState_PubSubType().getName(), std::string("sensor_msgs::msg::dds_::JointState_"));
  EXPECT_EQ(std_msgs::msg::dds_::Float64MultiArray_PubSubType().getName(),
            std::string("std_msgs::msg::dds_::Float64MultiArray_"));
}

TEST(Ros2Types, TwistIsSixDoublesOnTheWire) {
  // encapsulation (4) + 6 float64: no field names, no padding.
  geometry_msgs::msg::dds_::Twist_PubSubType type;
  geometry_msgs::msg::dds_::Twist_ t;
  t.linear().x(1.0);
  EXPECT_EQ(type.getSerializedSizeProvider(&t)(), 4u + 48u);
  // Header: int32 sec, uint32 nanosec, string (uint32 length + "ab" + NUL).
  std_msgs::msg::dds_::Header_PubSubType header_type;
  std_msgs::msg::dds_::Header_ h;
  h.frame_id("ab");
  EXPECT_EQ(header_type.getSerializedSizeProvider(&h)(), 4u + 4u + 4u + 4u + 3u);
}

TEST(Ros2Participant, RefusesDomainsOutOfRange) {
  Ros2Options o;
  o.domain_id = 233;
  EXPECT_THROW(Ros2Participant p(o), Ros2Error);
  o.domain_id = -1;
  EXPECT_THROW(Ros2Participant p(o), Ros2Error);
  o.domain_id = privateDomain(0);
  o.loopback_only = true;
  o.lease_duration_s = 0.0;
  EXPECT_THROW(Ros2Participant p(o), Ros2Error);
}

TEST(Ros2Base, SendsTwistReliablyAndReadsOdometry) {
  const Ros2Options o = options(1, "base");
  RawPeer peer(o.domain_id);
  Collector<geometry_msgs::msg::dds_::Twist_> twists;
  // A reliable reader, like a ROS 2 base controller's: it never matches a best-effort writer.
  ASSERT_NE(peer.reader<geometry_msgs::msg::dds_::Twist_PubSubType>(
                ros2TopicName(o.namespace_, "cmd_vel"), true, &twists),
            nullptr);
  auto* odom = peer.writer<nav_msgs::msg::dds_::Odometry_PubSubType>(
      ros2TopicName(o.namespace_, "odom"), false);
  ASSERT_NE(odom, nullptr);

  Ros2Participant participant(o);
  Ros2Base base(participant);
  ASSERT_TRUE(waitFor([&] { return base.matchedCommandReaders() >= 1; }));
  ASSERT_TRUE(waitFor([&] {
    base.commandVelocity(0.3, -0.2);
    return twists.count() > 0;
  }));
  const auto t = twists.samples().front();
  EXPECT_DOUBLE_EQ(t.linear().x(), 0.3);
  EXPECT_DOUBLE_EQ(t.linear().y(), 0.0);
  EXPECT_DOUBLE_EQ(t.linear().z(), 0.0);
  EXPECT_DOUBLE_EQ(t.angular().x(), 0.0);
  EXPECT_DOUBLE_EQ(t.angular().z(), -0.2);
  const std::size_t before = twists.count();
  base.commandVelocity(std::nan(""), 1.0);  // a stop, never a NaN on the wire
  ASSERT_TRUE(waitFor([&] { return twists.count() > before; }));
  EXPECT_DOUBLE_EQ(twists.samples().back().linear().x(), 0.0);
  EXPECT_DOUBLE_EQ(twists.samples().back().angular().z(), 0.0);

  EXPECT_FALSE(base.latestOdometry().has_value());
  nav_msgs::msg::dds_::Odometry_ m;
  m.header().stamp(stamp(1700000000, 250000000));
  m.header().frame_id("odom");
  m.child_frame_id("base_link");
  m.pose().pose().position().x(1.5);
  m.pose().pose().position().y(-2.0);
  m.pose().pose().orientation().z(2.0 * std::sin(0.35));  // not normalised: still yaw 0.7
  m.pose().pose().orientation().w(2.0 * std::cos(0.35));
  m.twist().twist().linear().x(0.25);
  m.twist().twist().angular().z(-0.4);
  ASSERT_TRUE(waitFor([&] {
    odom->write(&m);
    return base.latestOdometry().has_value();
  }));
  const auto s = *base.latestOdometry();
  EXPECT_NEAR(s.stamp_s, 1700000000.25, 1e-6);
  EXPECT_DOUBLE_EQ(s.pose.x_m, 1.5);
  EXPECT_DOUBLE_EQ(s.pose.y_m, -2.0);
  EXPECT_NEAR(s.pose.yaw_rad, 0.7, 1e-12);
  EXPECT_DOUBLE_EQ(s.v_mps, 0.25);
  EXPECT_DOUBLE_EQ(s.w_radps, -0.4);
  const auto stats = base.odometryStats();
  EXPECT_GE(stats.samples, 1u);
  ASSERT_TRUE(stats.last_local_s.has_value());
  EXPECT_NEAR(*stats.last_local_s, systemNow(), 30.0);

  // A reliable odometry writer (as many bases have) is matched by the best-effort reader.
  auto* reliable_odom = peer.writer<nav_msgs::msg::dds_::Odometry_PubSubType>(
      ros2TopicName(o.namespace_, "odom"), true);
  ASSERT_NE(reliable_odom, nullptr);
  m.pose().pose().position().x(7.0);
  ASSERT_TRUE(waitFor([&] {
    reliable_odom->write(&m);
    return base.latestOdometry()->pose.x_m == 7.0;
  }));
}

TEST(Ros2Lidar, ConvertsScansAndRefusesAbsurdOnes) {
  const Ros2Options o = options(2, "lidar");
  RawPeer peer(o.domain_id);
  auto* w = peer.writer<sm::LaserScan_PubSubType>(ros2TopicName(o.namespace_, "scan"), false);
  ASSERT_NE(w, nullptr);
  Ros2Participant participant(o);
  const core::Pose2D mount{0.1, -0.05, 0.2};
  Ros2Lidar lidar(participant, mount, 0.3);

  sm::LaserScan_ bad;
  bad.header().stamp(stamp(10, 0));
  bad.angle_min(-1.0F);
  bad.angle_increment(std::nanf(""));
  bad.range_max(8.0F);
  bad.ranges(std::vector<float>(100, 1.0F));
  ASSERT_TRUE(waitFor([&] {
    w->write(&bad);
    return lidar.refused() >= 1;
  }));
  sm::LaserScan_ empty = bad;
  empty.angle_increment(0.01F);
  empty.ranges({});
  const auto refused = lidar.refused();
  ASSERT_TRUE(waitFor([&] {
    w->write(&empty);
    return lidar.refused() > refused;
  }));
  EXPECT_FALSE(lidar.takeScan().has_value());

  sm::LaserScan_ m;
  m.header().stamp(stamp(1700000001, 500000000));
  m.angle_min(static_cast<float>(-M_PI));
  m.angle_max(static_cast<float>(M_PI - 2.0 * M_PI / 360.0));
  m.angle_increment(static_cast<float>(2.0 * M_PI / 360.0));
  m.range_min(0.1F);
  m.range_max(8.0F);
  std::vector<float> ranges(360);
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    ranges[i] = 0.5F + 0.01F * static_cast<float>(i);
  }
  m.ranges(ranges);
  std::optional<agent::LidarScan> scan;
  ASSERT_TRUE(waitFor([&] {
    w->write(&m);
    scan = lidar.takeScan();
    return scan.has_value();
  }));
  EXPECT_NEAR(scan->stamp_s, 1700000001.5, 1e-6);
  EXPECT_FLOAT_EQ(static_cast<float>(scan->angle_min_rad), static_cast<float>(-M_PI));
  EXPECT_FLOAT_EQ(static_cast<float>(scan->angle_increment_rad),
                  static_cast<float>(2.0 * M_PI / 360.0));
  EXPECT_DOUBLE_EQ(scan->range_max_m, 8.0);
  EXPECT_EQ(scan->ranges_m, ranges);
  EXPECT_DOUBLE_EQ(scan->sensor_pose.x_m, 0.1);
  EXPECT_DOUBLE_EQ(scan->sensor_pose.y_m, -0.05);
  EXPECT_DOUBLE_EQ(scan->sensor_pose.yaw_rad, 0.2);
  EXPECT_DOUBLE_EQ(scan->sensor_z_m, 0.3);
  EXPECT_GE(lidar.stats().samples, 1u);
}

namespace {

/// Left half red, right half blue (BGR).
cv::Mat twoColours(int w, int h) {
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(0, 0, 255));
  img(cv::Rect(w / 2, 0, w - w / 2, h)).setTo(cv::Scalar(255, 0, 0));
  return img;
}

void expectNear(const cv::Vec3b& got, const cv::Vec3b& want, int tolerance) {
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(got[c], want[c], tolerance) << "channel " << c;
  }
}

}  // namespace

TEST(Ros2Camera, DecodesCompressedJpegAndPng) {
  const Ros2Options o = options(3, "camjpeg");
  RawPeer peer(o.domain_id);
  auto* w = peer.writer<sm::CompressedImage_PubSubType>(
      ros2TopicName(o.namespace_, "image_raw/compressed"), false);
  ASSERT_NE(w, nullptr);
  Ros2Participant participant(o);
  Ros2Camera camera(participant);  // "/compressed": CompressedImage
  EXPECT_EQ(camera.format(), CameraFormat::compressed);

  const cv::Mat img = twoColours(64, 48);
  std::vector<std::uint8_t> jpeg;
  ASSERT_TRUE(cv::imencode(".jpg", img, jpeg));
  sm::CompressedImage_ m;
  m.header().stamp(stamp(1700000002, 0));
  m.format("bgr8; jpeg compressed bgr8");
  m.data(jpeg);
  std::optional<agent::CameraFrame> f;
  ASSERT_TRUE(waitFor([&] {
    w->write(&m);
    f = camera.takeFrame();
    return f.has_value();
  }));
  // The loop writes until a frame comes out: the decoder thread may have received (and
  // numbered) a few copies before the first one was taken.
  EXPECT_GE(f->frame_id, 1u);
  EXPECT_NEAR(f->stamp_s, 1700000002.0, 1e-6);
  ASSERT_EQ(f->bgr.cols, 64);
  ASSERT_EQ(f->bgr.rows, 48);
  ASSERT_EQ(f->bgr.type(), CV_8UC3);
  expectNear(f->bgr.at<cv::Vec3b>(24, 8), {0, 0, 255}, 12);
  expectNear(f->bgr.at<cv::Vec3b>(24, 56), {255, 0, 0}, 12);
  EXPECT_TRUE(f->joints_deg.empty());

  std::vector<std::uint8_t> png;
  ASSERT_TRUE(cv::imencode(".png", img, png));
  m.format("bgr8; png compressed bgr8");
  m.data(png);
  m.header().stamp(stamp(1700000012, 0));  // a JPEG copy may still be in flight: tell them apart
  ASSERT_TRUE(waitFor([&] {
    w->write(&m);
    f = camera.takeFrame();
    return f.has_value() && f->stamp_s == 1700000012.0;
  }));
  EXPECT_GT(f->frame_id, 1u);
  EXPECT_EQ(cv::norm(f->bgr, img, cv::NORM_INF), 0.0);
  EXPECT_EQ(camera.stats().width_px, 64);
  EXPECT_EQ(camera.stats().height_px, 48);

  // Garbage is refused, not delivered.
  // (Copies of the good ones still in flight may arrive: those carry another stamp.)
  m.data(std::vector<std::uint8_t>(100, 7));
  m.header().stamp(stamp(99, 0));
  const auto refused = camera.refused();
  ASSERT_TRUE(waitFor([&] {
    w->write(&m);
    const auto late = camera.takeFrame();
    EXPECT_FALSE(late.has_value() && late->stamp_s == 99.0);
    return camera.refused() > refused;
  }));
}

namespace {

sm::Image_ rawImage(const std::string& encoding, int w, int h, int channels) {
  sm::Image_ m;
  m.header().stamp(stamp(1700000003, 0));
  m.width(static_cast<std::uint32_t>(w));
  m.height(static_cast<std::uint32_t>(h));
  m.encoding(encoding);
  const int step = w * channels + 2;  // padded rows
  m.step(static_cast<std::uint32_t>(step));
  std::vector<std::uint8_t> data(static_cast<std::size_t>(step * h), 0);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      for (int c = 0; c < channels; ++c) {
        data[static_cast<std::size_t>(y * step + x * channels + c)] =
            static_cast<std::uint8_t>(10 * x + 50 * y + c);
      }
    }
  }
  m.data(data);
  return m;
}

}  // namespace

TEST(Ros2Camera, DecodesRawRgbBgrMonoAndRefusesOtherEncodings) {
  const Ros2Options o = options(4, "camraw");
  RawPeer peer(o.domain_id);
  auto* w = peer.writer<sm::Image_PubSubType>(ros2TopicName(o.namespace_, "image_raw"), false);
  ASSERT_NE(w, nullptr);
  Ros2Participant participant(o);
  Ros2Camera camera(participant, "image_raw");
  EXPECT_EQ(camera.format(), CameraFormat::raw);

  // Each image with its own stamp; a copy of the one before may still be in flight, so the
  // frame taken is the one with that stamp.
  auto take = [&](sm::Image_ m, std::int32_t sec) {
    m.header().stamp(stamp(sec, 0));
    std::optional<agent::CameraFrame> f;
    EXPECT_TRUE(waitFor([&] {
      w->write(&m);
      f = camera.takeFrame();
      return f.has_value() && f->stamp_s == static_cast<double>(sec);
    }));
    return f;
  };
  auto rgb = take(rawImage("rgb8", 4, 3, 3), 1700000003);
  ASSERT_TRUE(rgb.has_value());
  ASSERT_EQ(rgb->bgr.cols, 4);
  ASSERT_EQ(rgb->bgr.rows, 3);
  // pixel (x=2, y=1): r = 70, g = 71, b = 72 → BGR (72, 71, 70)
  EXPECT_EQ(rgb->bgr.at<cv::Vec3b>(1, 2), cv::Vec3b(72, 71, 70));
  EXPECT_NEAR(rgb->stamp_s, 1700000003.0, 1e-6);

  auto bgr = take(rawImage("bgr8", 4, 3, 3), 1700000004);
  ASSERT_TRUE(bgr.has_value());
  EXPECT_EQ(bgr->bgr.at<cv::Vec3b>(1, 2), cv::Vec3b(70, 71, 72));
  EXPECT_GT(bgr->frame_id, rgb->frame_id);

  auto mono = take(rawImage("mono8", 4, 3, 1), 1700000005);
  ASSERT_TRUE(mono.has_value());
  ASSERT_EQ(mono->bgr.type(), CV_8UC3);
  EXPECT_EQ(mono->bgr.at<cv::Vec3b>(2, 3), cv::Vec3b(130, 130, 130));

  const auto refused = camera.refused();
  // (Copies of the good ones still in flight may arrive: those carry another stamp.)
  auto notBad = [&] {
    const auto late = camera.takeFrame();
    EXPECT_FALSE(late.has_value() && late->stamp_s == 99.0);
  };
  sm::Image_ yuv = rawImage("yuv422", 4, 3, 2);
  yuv.header().stamp(stamp(99, 0));
  ASSERT_TRUE(waitFor([&] {
    w->write(&yuv);
    notBad();
    return camera.refused() > refused;
  }));
  // Too few bytes for its size: refused as well.
  sm::Image_ short_one = rawImage("rgb8", 4, 3, 3);
  short_one.height(30);
  short_one.header().stamp(stamp(99, 0));
  const auto refused2 = camera.refused();
  ASSERT_TRUE(waitFor([&] {
    w->write(&short_one);
    notBad();
    return camera.refused() > refused2;
  }));
}

TEST(Ros2Camera, FormatWords) {
  EXPECT_EQ(parseCameraFormat("compressed"), CameraFormat::compressed);
  EXPECT_EQ(parseCameraFormat("raw"), CameraFormat::raw);
  EXPECT_EQ(parseCameraFormat("auto"), CameraFormat::automatic);
  EXPECT_THROW(parseCameraFormat("jpeg"), Ros2Error);
}

TEST(Ros2Joints, ReadsJointStatesAndSendsPositionCommands) {
  const Ros2Options o = options(5, "joints");
  RawPeer peer(o.domain_id);
  auto* states = peer.writer<sm::JointState_PubSubType>(ros2TopicName(o.namespace_, "joint_states"),
                                                        true);
  ASSERT_NE(states, nullptr);
  Collector<std_msgs::msg::dds_::Float64MultiArray_> commands;
  ASSERT_NE((peer.reader<std_msgs::msg::dds_::Float64MultiArray_PubSubType>(
                ros2TopicName(o.namespace_, "position_controller/commands"), true, &commands)),
            nullptr);
  Ros2Participant participant(o);
  Ros2Joints joints(participant, {"pan", "tilt"});

  sm::JointState_ m;
  m.header().stamp(stamp(1700000004, 0));
  m.name({"pan", "tilt"});
  m.position({0.5, -0.25});
  ASSERT_TRUE(waitFor([&] {
    states->write(&m);
    return joints.joints().size() == 2;
  }));
  EXPECT_NEAR(joints.joints().at("pan"), 0.5 * 180.0 / M_PI, 1e-9);
  EXPECT_NEAR(joints.joints().at("tilt"), -0.25 * 180.0 / M_PI, 1e-9);

  ASSERT_TRUE(waitFor([&] { return joints.matchedCommandReaders() >= 1; }));
  // Only tilt commanded: pan is sent at its measured position.
  ASSERT_TRUE(waitFor([&] {
    joints.commandJoints({{"tilt", -10.0}, {"unknown", 5.0}});
    return commands.count() > 0;
  }));
  const auto c = commands.samples().front();
  ASSERT_EQ(c.data().size(), 2u);
  EXPECT_NEAR(c.data()[0], 0.5, 1e-12);
  EXPECT_NEAR(c.data()[1], -10.0 * M_PI / 180.0, 1e-12);
  const std::size_t before = commands.count();
  joints.commandJoints({{"pan", 30.0}});
  ASSERT_TRUE(waitFor([&] { return commands.count() > before; }));
  const auto d = commands.samples().back();
  ASSERT_EQ(d.data().size(), 2u);
  EXPECT_NEAR(d.data()[0], 30.0 * M_PI / 180.0, 1e-12);
  EXPECT_NEAR(d.data()[1], -10.0 * M_PI / 180.0, 1e-12);  // the last command holds
}
