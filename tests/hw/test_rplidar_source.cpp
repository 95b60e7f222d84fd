// RplidarSource (its own RPLidar protocol on a termios port) against an emulated RPLidar on a
// pty pair: the full circle at the right angles and ranges, 115200 and 256000 baud, junk in
// the stream, a motor board, health errors, silence, an unplugged and replugged port.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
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
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}
double steadyNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The room in the sensor frame (x forward, y left): walls 2.0 m ahead, 1.0 m to the left,
// 1.5 m behind and 0.8 m to the right. The device's raw angle theta (clockwise from its 0
// mark) looks along pi - theta in that frame.
double roomRange(double raw_deg) {
  const double phi = M_PI - raw_deg * M_PI / 180.0;
  const double c = std::cos(phi), s = std::sin(phi);
  double r = 0.0;
  auto take = [&r](double d) {
    if (d > 0.0 && (r == 0.0 || d < r))
      r = d;
  };
  if (c > 1e-9)
    take(2.0 / c);
  if (s > 1e-9)
    take(1.0 / s);
  if (c < -1e-9)
    take(-1.5 / c);
  if (s < -1e-9)
    take(-0.8 / s);
  return r;
}
double wallDistance(double x, double y) {
  return std::min({std::abs(x - 2.0), std::abs(y - 1.0), std::abs(x + 1.5), std::abs(y + 0.8)});
}

// A range unique to every raw direction: 0.5 m + 1 cm per raw degree.
double rampRange(double raw_deg) {
  return 0.5 + 0.01 * raw_deg;
}

/// Range of the beam whose span holds angle a (NaN when it has no return).
double rangeAt(const clickgo::agent::LidarScan& scan, double a_rad) {
  const double u = std::remainder(a_rad - scan.angle_min_rad, 2 * M_PI);
  long j = std::lround(u / scan.angle_increment_rad);
  const long n = static_cast<long>(scan.ranges_m.size());
  j = ((j % n) + n) % n;
  return scan.isReturn(static_cast<std::size_t>(j)) ? scan.ranges_m[static_cast<std::size_t>(j)]
                                                    : std::nan("");
}

std::optional<clickgo::agent::LidarScan> waitScan(RplidarSource& src, double timeout_s) {
  const double deadline = steadyNow() + timeout_s;
  while (steadyNow() < deadline) {
    if (auto s = src.takeScan())
      return s;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return std::nullopt;
}

template <class Pred>
bool waitFor(Pred pred, double timeout_s) {
  const double deadline = steadyNow() + timeout_s;
  while (steadyNow() < deadline) {
    if (pred())
      return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return pred();
}

struct Rig {
  TempDir dir{"clickgo_hw_lidar"};
  std::unique_ptr<PtyPair> pty = std::make_unique<PtyPair>(dir.path());
  std::unique_ptr<RplidarEmulator> emu;

  /// An emulated RPLidar answering on one end of the pair (false when the pair or the
  /// emulator did not come up).
  bool emulate(RplidarEmulator::RangeAtRaw range, const RplidarEmulator::Options& options) {
    if (!pty->ok())
      return false;
    emu = std::make_unique<RplidarEmulator>(pty->b(), std::move(range), options);
    return emu->start();
  }
  /// Source options for the other end of the pair.
  RplidarOptions sourceOptions() const {
    RplidarOptions o;
    o.port = pty->a();
    return o;
  }
};

#define REQUIRE_SOCAT()           \
  if (!PtyPair::socatAvailable()) \
  GTEST_SKIP() << "socat is not installed"

void checkRoom(int baud) {
  REQUIRE_SOCAT();
  Rig rig;
  ASSERT_TRUE(rig.pty->ok()) << "socat did not make the pty pair";
  RplidarEmulator emu(rig.pty->b(), roomRange, {});
  std::string err;
  ASSERT_TRUE(emu.start(&err)) << err;

  RplidarOptions opt;
  opt.port = rig.pty->a();
  opt.baud = baud;
  opt.sensor_pose = {0.10, -0.02, 0.0};
  opt.sensor_z_m = 0.31;
  opt.range_max_m = 8.0;
  const double t_before = systemNow();
  {
    RplidarSource src(opt);
    ASSERT_NO_THROW(src.start());
    ASSERT_TRUE(src.connected());
    const auto dev = src.deviceInfo();
    ASSERT_TRUE(dev.has_value());
    EXPECT_EQ(dev->baud, baud) << "the rate the port was set to";
    EXPECT_EQ(dev->info.model, 0x18);
    EXPECT_EQ(dev->info.firmware_major, 1);
    EXPECT_EQ(dev->health.status, 0);
    EXPECT_FALSE(dev->motor_board);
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
    EXPECT_NEAR(rangeAt(*scan, M_PI - 0.01), 1.5, 0.03) << "behind";
    EXPECT_NEAR(rangeAt(*scan, -M_PI / 2), 0.8, 0.03) << "right (raw 270: lost by MRPT 2.5.8)";
    EXPECT_NEAR(rangeAt(*scan, -M_PI / 6), 0.8 / std::sin(M_PI / 6), 0.05) << "ahead-right";
    EXPECT_NEAR(rangeAt(*scan, -3 * M_PI / 4), 0.8 * std::sqrt(2.0), 0.05) << "behind-right";

    // Every beam has a return and lies on a wall (in the sensor frame): the directions are
    // right all around.
    int returns = 0;
    for (std::size_t i = 0; i < scan->ranges_m.size(); ++i) {
      if (!scan->isReturn(i))
        continue;
      ++returns;
      const double x = scan->ranges_m[i] * std::cos(scan->angle_rad(i));
      const double y = scan->ranges_m[i] * std::sin(scan->angle_rad(i));
      EXPECT_LT(wallDistance(x, y), 0.05)
          << "beam " << i << " at " << scan->angle_rad(i) * 180 / M_PI << " deg, "
          << scan->ranges_m[i] << " m";
    }
    EXPECT_EQ(returns, 360);
    EXPECT_EQ(clickgo::agent::scanPointsInBase(*scan).size(), 360u);

    // The rate over the last second or so.
    std::this_thread::sleep_for(std::chrono::milliseconds(2000));
    const auto st = src.stats();
    EXPECT_GE(st.samples, 10u);
    EXPECT_GT(st.rate_hz, 6.0);
    EXPECT_LT(st.rate_hz, 14.0);
    ASSERT_TRUE(st.last_local_s.has_value());
    EXPECT_NEAR(*st.last_local_s, systemNow(), 1.0);
    const auto c = src.counters();
    EXPECT_EQ(c.garbled_bytes, 0u);
    EXPECT_EQ(c.hardware_errors, 0u);
    EXPECT_EQ(c.incomplete, 0u);
    EXPECT_GE(c.nodes, 10u * 360u);
  }
  // Destroyed: the scan was stopped (once the bytes have crossed the pty pair).
  EXPECT_TRUE(waitFor([&] { return !emu.scanning(); }, 2.0));
  const auto cmds = emu.commands();
  ASSERT_FALSE(cmds.empty());
  EXPECT_EQ(cmds.back(), 0x25) << "STOP last";
  EXPECT_FALSE(emu.scanning());
  EXPECT_NE(std::find(cmds.begin(), cmds.end(), 0x50), cmds.end());
  EXPECT_NE(std::find(cmds.begin(), cmds.end(), 0x52), cmds.end());
  EXPECT_NE(std::find(cmds.begin(), cmds.end(), 0x20), cmds.end());
  EXPECT_EQ(emu.badChecksums(), 0u);
}

/// Every node the emulator sends (n per revolution) is in the scan: the beam holding its
/// direction pi - raw has the nearest of the ranges sent into it.
void checkEveryDirection(int nodes_per_revolution) {
  REQUIRE_SOCAT();
  Rig rig;
  RplidarEmulator::Options eo;
  eo.nodes_per_revolution = nodes_per_revolution;
  ASSERT_TRUE(rig.emulate(rampRange, eo));
  RplidarOptions opt = rig.sourceOptions();
  opt.range_max_m = 8.0;
  RplidarSource src(opt);
  ASSERT_NO_THROW(src.start());
  const auto scan = waitScan(src, 5.0);
  ASSERT_TRUE(scan.has_value());
  ASSERT_EQ(scan->ranges_m.size(), 360u);
  const int n = nodes_per_revolution;
  std::vector<double> nearest(360, 1e9);
  int right_sector = 0;
  for (int i = 0; i < n; ++i) {
    const double raw = RplidarEmulator::angleQ6(i, n) / 64.0;
    const double expected = std::lround(rampRange((i + 0.5) * 360.0 / n) * 4000.0) / 4000.0;
    const double phi = M_PI - raw * M_PI / 180.0;
    const double got = rangeAt(*scan, phi);
    EXPECT_LE(got, expected + 1e-6) << "raw " << raw << " deg: its return is missing";
    const double u = std::remainder(phi - scan->angle_min_rad, 2 * M_PI);
    const long j = ((std::lround(u / scan->angle_increment_rad) % 360) + 360) % 360;
    nearest[static_cast<std::size_t>(j)] = std::min(nearest[static_cast<std::size_t>(j)], expected);
    if (raw >= 253.0)
      ++right_sector;
  }
  EXPECT_GT(right_sector, n / 4);
  for (std::size_t j = 0; j < 360; ++j) {
    EXPECT_NEAR(scan->ranges_m[j], nearest[j], 1e-5) << "beam " << j;
  }
}

}  // namespace

TEST(RplidarSource, EmulatedRoomAt115200) {
  checkRoom(115200);
}
TEST(RplidarSource, EmulatedRoomAt256000) {
  checkRoom(256000);
}
TEST(RplidarSource, EveryDirectionAt360NodesPerRevolution) {
  checkEveryDirection(360);
}
TEST(RplidarSource, EveryDirectionAt1000NodesPerRevolution) {
  checkEveryDirection(1000);
}

TEST(RplidarSource, JunkBytesInTheStreamAreSkipped) {
  REQUIRE_SOCAT();
  Rig rig;
  RplidarEmulator::Options eo;
  eo.junk_every_nodes = 17;
  eo.junk_bytes = 3;
  ASSERT_TRUE(rig.emulate(roomRange, eo));
  RplidarEmulator& emu = *rig.emu;
  RplidarOptions opt = rig.sourceOptions();
  RplidarSource src(opt);
  ASSERT_NO_THROW(src.start());
  for (int k = 0; k < 5; ++k) {
    const auto scan = waitScan(src, 5.0);
    ASSERT_TRUE(scan.has_value());
    int returns = 0;
    for (std::size_t i = 0; i < scan->ranges_m.size(); ++i) {
      if (!scan->isReturn(i))
        continue;
      ++returns;
      const double x = scan->ranges_m[i] * std::cos(scan->angle_rad(i));
      const double y = scan->ranges_m[i] * std::sin(scan->angle_rad(i));
      EXPECT_LT(wallDistance(x, y), 0.05) << "beam " << i;
    }
    EXPECT_GE(returns, 360 - 360 / 17 - 1) << "at most the node before each junk burst lost";
  }
  const auto c = src.counters();
  EXPECT_GT(c.garbled_bytes, 0u);
  EXPECT_LE(c.garbled_bytes, 8 * emu.junkBytesSent() / 3 + 64) << "3 junk + 5 of the node";
  EXPECT_GT(c.resyncs, 0u);
}

TEST(RplidarSource, MotorBoardGetsPwmOnAndOff) {
  REQUIRE_SOCAT();
  Rig rig;
  RplidarEmulator::Options eo;
  eo.motor_board = true;
  ASSERT_TRUE(rig.emulate(roomRange, eo));
  RplidarEmulator& emu = *rig.emu;
  RplidarOptions opt = rig.sourceOptions();
  opt.baud = 256000;
  opt.motor_pwm = 700;
  {
    RplidarSource src(opt);
    ASSERT_NO_THROW(src.start());
    ASSERT_TRUE(src.deviceInfo()->motor_board);
    ASSERT_TRUE(waitScan(src, 5.0).has_value());
    EXPECT_EQ(emu.motorPwms(), std::vector<int>{700});
  }
  EXPECT_TRUE(waitFor([&] { return emu.motorPwms().size() >= 2; }, 2.0));
  EXPECT_EQ(emu.motorPwms(), (std::vector<int>{700, 0})) << "motor off at stop";
  EXPECT_EQ(emu.badChecksums(), 0u);
  EXPECT_FALSE(emu.scanning());
}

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
  try {
    src.start();
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/null"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not a serial port"), std::string::npos) << e.what();
  }
}

TEST(RplidarSource, SilentPortThrowsNamingIt) {
  REQUIRE_SOCAT();
  Rig rig;
  ASSERT_TRUE(rig.pty->ok());
  RplidarOptions opt;
  opt.port = rig.pty->a();
  RplidarSource src(opt);
  const double t0 = steadyNow();
  try {
    src.start();
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(rig.pty->a()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no RPLidar answering"), std::string::npos) << e.what();
  }
  EXPECT_LT(steadyNow() - t0, 5.0);
  EXPECT_FALSE(src.connected());
}

TEST(RplidarSource, HealthErrorIsRefused) {
  REQUIRE_SOCAT();
  Rig rig;
  RplidarEmulator::Options eo;
  eo.health_status = 2;
  ASSERT_TRUE(rig.emulate(roomRange, eo));
  RplidarEmulator& emu = *rig.emu;
  RplidarOptions opt = rig.sourceOptions();
  RplidarSource src(opt);
  try {
    src.start();
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(rig.pty->a()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("health error"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(emu.scanning()) << "no scan started";
  // RESET is the last command written; the emulator sees it once the bytes have crossed
  // the pty pair.
  const auto has_reset = [&] {
    const auto c = emu.commands();
    return std::find(c.begin(), c.end(), 0x40) != c.end();
  };
  EXPECT_TRUE(waitFor(has_reset, 2.0)) << "RESET sent";
  const auto cmds = emu.commands();
  EXPECT_EQ(std::find(cmds.begin(), cmds.end(), 0x20), cmds.end()) << "no SCAN sent";
}

TEST(RplidarSource, HealthWarningIsAccepted) {
  REQUIRE_SOCAT();
  Rig rig;
  RplidarEmulator::Options eo;
  eo.health_status = 1;
  ASSERT_TRUE(rig.emulate(roomRange, eo));
  RplidarOptions opt = rig.sourceOptions();
  RplidarSource src(opt);
  ASSERT_NO_THROW(src.start());
  EXPECT_EQ(src.deviceInfo()->health.status, 1);
  EXPECT_TRUE(waitScan(src, 5.0).has_value());
}

TEST(RplidarSource, GarbledStreamNeitherCrashesNorHangs) {
  REQUIRE_SOCAT();
  Rig rig;
  RplidarEmulator::Options eo;
  eo.garble = true;
  ASSERT_TRUE(rig.emulate(roomRange, eo));
  RplidarOptions opt = rig.sourceOptions();
  const double t0 = steadyNow();
  {
    RplidarSource src(opt);
    ASSERT_NO_THROW(src.start());  // the handshake is clean; the scan data is noise
    const double until = steadyNow() + 2.0;
    int scans = 0;
    while (steadyNow() < until) {
      if (auto s = src.takeScan()) {
        ++scans;
        EXPECT_EQ(s->ranges_m.size(), 360u);
        for (float r : s->ranges_m)
          EXPECT_TRUE(std::isnan(r) || r > 0.0f);
      }
      (void)src.stats();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    EXPECT_EQ(scans, 0) << "noise is not a scan";
    EXPECT_GT(src.counters().garbled_bytes, 5000u);
    EXPECT_TRUE(src.connected());
  }
  EXPECT_LT(steadyNow() - t0, 5.0);
}

TEST(RplidarSource, ADeviceThatFallsSilentIsRestarted) {
  REQUIRE_SOCAT();
  Rig rig;
  ASSERT_TRUE(rig.emulate(roomRange, {}));
  RplidarEmulator& emu = *rig.emu;
  RplidarOptions opt = rig.sourceOptions();
  RplidarSource src(opt);
  ASSERT_NO_THROW(src.start());
  ASSERT_TRUE(waitScan(src, 5.0).has_value());
  emu.haltScan();
  ASSERT_TRUE(waitFor([&] { return src.counters().empty_waits >= 1; }, 4.0));
  (void)src.takeScan();
  EXPECT_TRUE(waitScan(src, 4.0).has_value()) << "scanning again";
  const auto cmds = emu.commands();
  EXPECT_GE(std::count(cmds.begin(), cmds.end(), 0x20), 2) << "SCAN sent again";
}

TEST(RplidarSource, UnpluggedPortIsCountedAndReopened) {
  REQUIRE_SOCAT();
  Rig rig;
  ASSERT_TRUE(rig.pty->ok());
  auto emu = std::make_unique<RplidarEmulator>(rig.pty->b(), roomRange, RplidarEmulator::Options{});
  ASSERT_TRUE(emu->start());
  RplidarOptions opt;
  opt.port = rig.pty->a();
  RplidarSource src(opt);
  ASSERT_NO_THROW(src.start());
  ASSERT_TRUE(waitScan(src, 5.0).has_value());

  // Unplugged: the device and the link go away.
  emu.reset();
  rig.pty.reset();
  ASSERT_TRUE(waitFor([&] { return src.counters().hardware_errors >= 1; }, 4.0))
      << "errors " << src.counters().hardware_errors << ", last error " << src.lastError();
  EXPECT_FALSE(src.connected());
  EXPECT_NE(src.lastError().find(opt.port), std::string::npos) << src.lastError();
  const std::uint64_t samples = src.stats().samples;
  std::this_thread::sleep_for(std::chrono::milliseconds(700));
  EXPECT_EQ(src.stats().samples, samples) << "no scans from a missing device";
  (void)src.takeScan();

  // Plugged back in (the same path).
  rig.pty = std::make_unique<PtyPair>(rig.dir.path());
  ASSERT_TRUE(rig.pty->ok());
  emu = std::make_unique<RplidarEmulator>(rig.pty->b(), roomRange, RplidarEmulator::Options{});
  ASSERT_TRUE(emu->start());
  const auto scan = waitScan(src, 6.0);
  ASSERT_TRUE(scan.has_value()) << src.lastError();
  EXPECT_NEAR(rangeAt(*scan, -M_PI / 2), 0.8, 0.03);
  EXPECT_TRUE(src.connected());
  EXPECT_GE(src.counters().reconnects, 1u);
}

TEST(RplidarSource, StopIsPromptWhileReconnecting) {
  REQUIRE_SOCAT();
  Rig rig;
  ASSERT_TRUE(rig.pty->ok());
  auto emu = std::make_unique<RplidarEmulator>(rig.pty->b(), roomRange, RplidarEmulator::Options{});
  ASSERT_TRUE(emu->start());
  RplidarOptions opt;
  opt.port = rig.pty->a();
  RplidarSource src(opt);
  ASSERT_NO_THROW(src.start());
  ASSERT_TRUE(waitScan(src, 5.0).has_value());
  emu.reset();  // the pty stays, the device is gone: silence, then handshakes that fail
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  const double t0 = steadyNow();
  src.stop();
  EXPECT_LT(steadyNow() - t0, 1.0);
}
