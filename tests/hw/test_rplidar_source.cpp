// RplidarSource through MRPT's CRoboPeakLidar against an emulated RPLidar on a pty pair.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <thread>

#include "clickgo/hw/rplidar_source.hpp"
#include "rplidar_emulator.hpp"
#include "temp_dir.hpp"

using clickgo::hw::RplidarOptions;
using clickgo::hw::RplidarSource;
using clickgo::test_support::PtyPair;
using clickgo::test_support::RplidarEmulator;
using clickgo::test_support::TempDir;

namespace {

double systemNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}
double steadyNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// The room in the sensor frame (x forward, y left): a wall 2.0 m ahead, one 1.0 m to the
// left, one 1.5 m behind; open to the right. The device's raw angle theta (clockwise from
// its 0 mark) looks along pi - theta in that frame.
double roomRange(double raw_deg) {
  const double phi = M_PI - raw_deg * M_PI / 180.0;
  const double c = std::cos(phi), s = std::sin(phi);
  double r = 0.0;
  auto take = [&r](double d) {
    if (d > 0.0 && (r == 0.0 || d < r)) r = d;
  };
  if (c > 1e-9) take(2.0 / c);
  if (s > 1e-9) take(1.0 / s);
  if (c < -1e-9) take(-1.5 / c);
  return r <= 5.5 ? r : 0.0;
}

/// Range of the beam closest to angle a (NaN when none is within half a bin).
double rangeAt(const clickgo::agent::LidarScan& scan, double a_rad) {
  double best = 1e9;
  std::size_t bi = 0;
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const double d = std::abs(std::remainder(scan.angle_rad(i) - a_rad, 2 * M_PI));
    if (d < best) {
      best = d;
      bi = i;
    }
  }
  // Every third bin of MRPT 2.5.8 is empty: look at the neighbours too.
  for (std::size_t j : {bi, bi + 1, bi - 1, bi + 2, bi - 2}) {
    if (j < scan.ranges_m.size() && scan.isReturn(j)) return scan.ranges_m[j];
  }
  return std::nan("");
}

struct Rig {
  TempDir dir{"clickgo_hw_lidar"};
  PtyPair pty{dir.path()};
};

std::optional<clickgo::agent::LidarScan> waitScan(RplidarSource& src, double timeout_s) {
  const double deadline = steadyNow() + timeout_s;
  while (steadyNow() < deadline) {
    if (auto s = src.takeScan()) return s;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return std::nullopt;
}

void checkRoom(int baud) {
  if (!PtyPair::socatAvailable()) GTEST_SKIP() << "socat is not installed";
  Rig rig;
  ASSERT_TRUE(rig.pty.ok()) << "socat did not make the pty pair";
  RplidarEmulator emu(rig.pty.b(), roomRange, {});
  std::string err;
  ASSERT_TRUE(emu.start(&err)) << err;

  RplidarOptions opt;
  opt.port = rig.pty.a();
  opt.baud = baud;
  opt.sensor_pose = {0.10, -0.02, 0.0};
  opt.sensor_z_m = 0.31;
  opt.range_max_m = 8.0;
  const double t_before = systemNow();
  {
    RplidarSource src(opt);
    ASSERT_NO_THROW(src.start());
    // Skip the first scan (it may straddle the start of the stream).
    ASSERT_TRUE(waitScan(src, 5.0).has_value());
    auto scan = waitScan(src, 5.0);
    ASSERT_TRUE(scan.has_value());
    EXPECT_GE(scan->stamp_s, t_before - 0.01);
    EXPECT_LE(scan->stamp_s, systemNow());
    EXPECT_EQ(scan->ranges_m.size(), 360u);
    EXPECT_GT(scan->angle_increment_rad, 0.0);  // counter-clockwise
    EXPECT_DOUBLE_EQ(scan->range_max_m, 8.0);
    EXPECT_DOUBLE_EQ(scan->sensor_z_m, 0.31);
    EXPECT_DOUBLE_EQ(scan->sensor_pose.x_m, 0.10);

    EXPECT_NEAR(rangeAt(*scan, 0.0), 2.0, 0.03) << "ahead";
    EXPECT_NEAR(rangeAt(*scan, M_PI / 2), 1.0, 0.03) << "left";
    EXPECT_NEAR(rangeAt(*scan, M_PI), 1.5, 0.03) << "behind";
    EXPECT_NEAR(rangeAt(*scan, M_PI / 4), std::sqrt(2.0), 0.04) << "ahead-left corner side";
    EXPECT_NEAR(rangeAt(*scan, -M_PI / 6), 2.0 / std::cos(M_PI / 6), 0.04) << "ahead-right";
    // MRPT 2.5.8 loses the raw sector 253..360 degrees: the right-hand side.
    EXPECT_TRUE(std::isnan(rangeAt(*scan, -M_PI / 2))) << "right (lost by MRPT 2.5.8)";

    // Every return lies on a wall (in the sensor frame), so the directions are right.
    int returns = 0;
    for (std::size_t i = 0; i < scan->ranges_m.size(); ++i) {
      if (!scan->isReturn(i)) continue;
      ++returns;
      const double x = scan->ranges_m[i] * std::cos(scan->angle_rad(i));
      const double y = scan->ranges_m[i] * std::sin(scan->angle_rad(i));
      const double d = std::min({std::abs(x - 2.0), std::abs(y - 1.0), std::abs(x + 1.5)});
      EXPECT_LT(d, 0.05) << "beam " << i << " at " << scan->angle_rad(i) * 180 / M_PI
                         << " deg, " << scan->ranges_m[i] << " m";
    }
    EXPECT_GT(returns, 150);
    // In the base frame through the mounting pose.
    const auto pts = clickgo::agent::scanPointsInBase(*scan);
    ASSERT_FALSE(pts.empty());

    // The rate over the last second or so, once the start-up backlog (revolutions queued in
    // the pty while the motor "spun up") has left the window.
    std::this_thread::sleep_for(std::chrono::milliseconds(2000));
    const auto st = src.stats();
    EXPECT_GE(st.samples, 10u);
    EXPECT_GT(st.rate_hz, 6.0);
    EXPECT_LT(st.rate_hz, 14.0);
    ASSERT_TRUE(st.last_local_s.has_value());
    EXPECT_NEAR(*st.last_local_s, systemNow(), 1.0);
  }
  // Destroyed: the scan was stopped.
  const auto cmds = emu.commands();
  ASSERT_FALSE(cmds.empty());
  EXPECT_EQ(cmds.back(), 0x25) << "STOP last";
  EXPECT_FALSE(emu.scanning());
  EXPECT_NE(std::find(cmds.begin(), cmds.end(), 0x50), cmds.end());
  EXPECT_NE(std::find(cmds.begin(), cmds.end(), 0x52), cmds.end());
  EXPECT_NE(std::find(cmds.begin(), cmds.end(), 0x20), cmds.end());
}

}  // namespace

TEST(RplidarSource, EmulatedRoomAt115200) { checkRoom(115200); }
TEST(RplidarSource, EmulatedRoomAt256000) { checkRoom(256000); }

TEST(RplidarSource, MissingPortThrowsNamingIt) {
  RplidarOptions opt;
  opt.port = "/nonexistent/ttyUSB9";
  RplidarSource src(opt);
  try {
    src.start();
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/ttyUSB9"), std::string::npos) << e.what();
  }
}

TEST(RplidarSource, RegularFileIsNotASerialDevice) {
  TempDir dir("clickgo_hw_lidar");
  const std::string f = dir.write("not_a_tty", "hello");
  RplidarOptions opt;
  opt.port = f;
  RplidarSource src(opt);
  try {
    src.start();
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not a serial device"), std::string::npos) << e.what();
  }
}

TEST(RplidarSource, CharacterDeviceThatIsNoTtyThrows) {
  RplidarOptions opt;
  opt.port = "/dev/null";
  RplidarSource src(opt);
  const double t0 = steadyNow();
  EXPECT_THROW(src.start(), std::runtime_error);
  EXPECT_LT(steadyNow() - t0, 20.0);
}

TEST(RplidarSource, SilentPortThrowsNamingIt) {
  if (!PtyPair::socatAvailable()) GTEST_SKIP() << "socat is not installed";
  Rig rig;
  ASSERT_TRUE(rig.pty.ok());
  RplidarOptions opt;
  opt.port = rig.pty.a();
  RplidarSource src(opt);
  const double t0 = steadyNow();
  try {
    src.start();
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(rig.pty.a()), std::string::npos) << e.what();
  }
  EXPECT_LT(steadyNow() - t0, 20.0);
}

TEST(RplidarSource, BadHealthThrows) {
  if (!PtyPair::socatAvailable()) GTEST_SKIP() << "socat is not installed";
  Rig rig;
  ASSERT_TRUE(rig.pty.ok());
  RplidarEmulator::Options eo;
  eo.health_status = 2;
  RplidarEmulator emu(rig.pty.b(), roomRange, eo);
  ASSERT_TRUE(emu.start());
  RplidarOptions opt;
  opt.port = rig.pty.a();
  RplidarSource src(opt);
  EXPECT_THROW(src.start(), std::runtime_error);
}

TEST(RplidarSource, GarbledStreamNeitherCrashesNorHangs) {
  if (!PtyPair::socatAvailable()) GTEST_SKIP() << "socat is not installed";
  Rig rig;
  ASSERT_TRUE(rig.pty.ok());
  RplidarEmulator::Options eo;
  eo.garble = true;
  RplidarEmulator emu(rig.pty.b(), roomRange, eo);
  ASSERT_TRUE(emu.start());
  RplidarOptions opt;
  opt.port = rig.pty.a();
  const double t0 = steadyNow();
  {
    RplidarSource src(opt);
    ASSERT_NO_THROW(src.start());  // the handshake is clean; the scan data is noise
    const double until = steadyNow() + 2.0;
    while (steadyNow() < until) {
      if (auto s = src.takeScan()) {
        EXPECT_LE(s->ranges_m.size(), 360u);
        for (float r : s->ranges_m) EXPECT_TRUE(std::isnan(r) || r > 0.0f);
      }
      (void)src.stats();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  EXPECT_LT(steadyNow() - t0, 15.0);
}
