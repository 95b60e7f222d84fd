// The RPLidar protocol without I/O: requests, responses, the node stream parser (full circle,
// junk between nodes, random bytes) and the binning into beams.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>

#include "clickgo/hw/rplidar_protocol.hpp"
#include "clickgo/hw/rplidar_source.hpp"

namespace rp = clickgo::hw::rplidar;
using Bytes = std::vector<std::uint8_t>;

namespace {

// The test's own encoding of a node, from the protocol text (not rp::encodeNode).
void pushNode(Bytes& out, bool start, int quality, std::uint16_t angle_q6, std::uint16_t dist_q2) {
  out.push_back(static_cast<std::uint8_t>((quality << 2) | (start ? 0x1 : 0x2)));
  const int a = (angle_q6 << 1) | 1;
  out.push_back(static_cast<std::uint8_t>(a & 0xFF));
  out.push_back(static_cast<std::uint8_t>(a >> 8));
  out.push_back(static_cast<std::uint8_t>(dist_q2 & 0xFF));
  out.push_back(static_cast<std::uint8_t>(dist_q2 >> 8));
}

std::uint16_t angleQ6(int i, int n) {
  return static_cast<std::uint16_t>(std::lround((i + 0.5) * 360.0 / n * 64.0));
}
// A distance unique to each node: 0.5 m + 1 cm per raw degree (q2: mm * 4).
std::uint16_t distQ2(int i, int n) {
  return static_cast<std::uint16_t>(std::lround((500.0 + 10.0 * (i + 0.5) * 360.0 / n) * 4.0));
}

Bytes revolutions(int count, int n) {
  Bytes out;
  for (int r = 0; r < count; ++r) {
    for (int i = 0; i < n; ++i)
      pushNode(out, i == 0, 47, angleQ6(i, n), distQ2(i, n));
  }
  return out;
}

/// Beam index of a sensor angle for `bins` beams from -pi.
std::size_t beamOf(double phi_rad, std::size_t bins) {
  const double w = 2.0 * M_PI / static_cast<double>(bins);
  auto j = static_cast<std::size_t>(std::floor((phi_rad + M_PI) / w));
  return j % bins;
}

}  // namespace

TEST(RplidarProtocol, RequestsCarryTheirChecksum) {
  EXPECT_EQ(rp::makeRequest(rp::kCmdStop), (Bytes{0xA5, 0x25}));
  EXPECT_EQ(rp::makeRequest(rp::kCmdReset), (Bytes{0xA5, 0x40}));
  EXPECT_EQ(rp::makeRequest(rp::kCmdScan), (Bytes{0xA5, 0x20}));
  EXPECT_EQ(rp::makeRequest(rp::kCmdGetInfo), (Bytes{0xA5, 0x50}));
  EXPECT_EQ(rp::makeRequest(rp::kCmdGetHealth), (Bytes{0xA5, 0x52}));
  // 660 = 0x0294; checksum A5 ^ F0 ^ 02 ^ 94 ^ 02 = C1.
  EXPECT_EQ(rp::makeMotorPwmRequest(660), (Bytes{0xA5, 0xF0, 0x02, 0x94, 0x02, 0xC1}));
  EXPECT_EQ(rp::makeMotorPwmRequest(0), (Bytes{0xA5, 0xF0, 0x02, 0x00, 0x00, 0x57}));
  EXPECT_EQ(rp::makeAccBoardFlagRequest(), (Bytes{0xA5, 0xFF, 0x04, 0, 0, 0, 0, 0x5E}));
}

TEST(RplidarProtocol, DescriptorFields) {
  const Bytes scan{0xA5, 0x5A, 0x05, 0x00, 0x00, 0x40, 0x81};
  const auto d = rp::decodeDescriptor(scan.data());
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->length, 5u);
  EXPECT_EQ(d->mode, rp::kModeMultiple);
  EXPECT_EQ(d->type, rp::kTypeScan);
  const Bytes bad{0xA5, 0x5B, 0x05, 0x00, 0x00, 0x40, 0x81};
  EXPECT_FALSE(rp::decodeDescriptor(bad.data()).has_value());
}

TEST(RplidarProtocol, ResponseReaderSkipsWhatComesBeforeAndStopsAtTheEnd) {
  // Scan nodes still in flight, a stray A5, A5 5A of another type, then the health answer
  // (status 2, code 0x1234) and bytes after it.
  Bytes in;
  pushNode(in, false, 10, 100, 200);
  in.insert(in.end(), {0xA5, 0x00, 0xA5, 0x5A, 0x14, 0x00, 0x00, 0x00, 0x04});
  in.insert(in.end(), {0xA5, 0x5A, 0x03, 0x00, 0x00, 0x00, 0x06, 0x02, 0x34, 0x12});
  in.insert(in.end(), {0x77, 0x88});
  for (std::size_t chunk : {in.size(), std::size_t{1}, std::size_t{3}}) {
    rp::ResponseReader reader(rp::kTypeHealth, 3);
    std::size_t used = 0;
    while (used < in.size() && !reader.done()) {
      const std::size_t n = std::min(chunk, in.size() - used);
      used += reader.feed(in.data() + used, n);
    }
    ASSERT_TRUE(reader.done()) << "chunk " << chunk;
    EXPECT_EQ(used, in.size() - 2) << "the two bytes after the response are left";
    const auto h = rp::decodeHealth(reader.payload());
    ASSERT_TRUE(h.has_value());
    EXPECT_EQ(h->status, 2);
    EXPECT_EQ(h->error_code, 0x1234);
    EXPECT_GT(reader.skippedBytes(), 0u);
  }
}

TEST(RplidarProtocol, DeviceInfo) {
  Bytes p{0x18, 29, 1, 7};
  for (int i = 0; i < 16; ++i)
    p.push_back(static_cast<std::uint8_t>(0xA0 + i));
  const auto info = rp::decodeDeviceInfo(p);
  ASSERT_TRUE(info.has_value());
  EXPECT_EQ(info->model, 0x18);
  EXPECT_EQ(info->firmware_major, 1);
  EXPECT_EQ(info->firmware_minor, 29);
  EXPECT_EQ(info->hardware, 7);
  EXPECT_EQ(info->serial_hex, "A0A1A2A3A4A5A6A7A8A9AAABACADAEAF");
  EXPECT_FALSE(rp::decodeDeviceInfo(Bytes(19, 0)).has_value());
}

TEST(RplidarProtocol, NodeChecks) {
  Bytes b;
  pushNode(b, true, 63, 359 * 64 + 63, 65535);
  auto n = rp::decodeNode(b.data());
  ASSERT_TRUE(n.has_value());
  EXPECT_TRUE(n->start);
  EXPECT_EQ(n->quality, 63);
  EXPECT_EQ(n->angle_q6, 359 * 64 + 63);
  EXPECT_EQ(n->distance_q2, 65535);
  EXPECT_EQ(rp::encodeNode(*n), (std::array<std::uint8_t, 5>{b[0], b[1], b[2], b[3], b[4]}));
  Bytes s_equal = b;
  s_equal[0] = static_cast<std::uint8_t>((s_equal[0] & ~0x3) | 0x3);  // S = !S = 1
  EXPECT_FALSE(rp::decodeNode(s_equal.data()).has_value());
  s_equal[0] = static_cast<std::uint8_t>(s_equal[0] & ~0x3);  // S = !S = 0
  EXPECT_FALSE(rp::decodeNode(s_equal.data()).has_value());
  Bytes no_check = b;
  no_check[1] &= 0xFE;
  EXPECT_FALSE(rp::decodeNode(no_check.data()).has_value());
  Bytes far;
  pushNode(far, false, 1, 400 * 64, 100);  // 400 degrees
  EXPECT_FALSE(rp::decodeNode(far.data()).has_value());
}

TEST(RplidarParser, FullCircleEveryNodeAtItsAngle) {
  const int n = 360;
  const Bytes in = revolutions(3, n);
  rp::NodeParser parser;
  parser.feed(in.data(), in.size(), 100.0);
  const auto revs = parser.takeRevolutions();
  ASSERT_EQ(revs.size(), 2u) << "the third completes at the next start flag";
  EXPECT_EQ(parser.counters().garbled_bytes, 0u);
  // The last node waits for the one that confirms it.
  EXPECT_EQ(parser.counters().nodes, 3u * n - 1);
  for (const rp::Revolution& rev : revs) {
    ASSERT_EQ(rev.nodes.size(), static_cast<std::size_t>(n));
    EXPECT_DOUBLE_EQ(rev.first_stamp_s, 100.0);
    EXPECT_EQ(rev.longest_skip_bytes, 0u);
    EXPECT_DOUBLE_EQ(rp::lostSectorDeg(rev), 0.0);
    const std::vector<float> ranges = rp::binRanges(rev.nodes, 360);
    int right_sector = 0;
    for (int i = 0; i < n; ++i) {
      EXPECT_EQ(rev.nodes[i].angle_q6, angleQ6(i, n));
      const double raw = (i + 0.5) * 360.0 / n;
      const double phi = rp::sensorAngleRad(raw);
      EXPECT_NEAR(std::remainder(phi - (M_PI - raw * M_PI / 180.0), 2 * M_PI), 0.0, 1e-9);
      const std::size_t j = beamOf(phi, 360);
      EXPECT_NEAR(ranges[j], distQ2(i, n) / 4000.0, 1e-6) << "raw " << raw << " deg";
      if (raw > 253.0)
        ++right_sector;
    }
    EXPECT_EQ(right_sector, 107);
    for (float r : ranges)
      EXPECT_FALSE(std::isnan(r));
  }
}

TEST(RplidarParser, ByteByByteIsTheSame) {
  const Bytes in = revolutions(4, 400);
  rp::NodeParser whole, bytes;
  whole.feed(in.data(), in.size());
  for (std::uint8_t b : in)
    bytes.feed(&b, 1);
  const auto a = whole.takeRevolutions();
  const auto b = bytes.takeRevolutions();
  ASSERT_EQ(a.size(), 3u);
  ASSERT_EQ(b.size(), a.size());
  for (std::size_t r = 0; r < a.size(); ++r) {
    ASSERT_EQ(a[r].nodes.size(), b[r].nodes.size());
    for (std::size_t i = 0; i < a[r].nodes.size(); ++i) {
      EXPECT_EQ(a[r].nodes[i].angle_q6, b[r].nodes[i].angle_q6);
      EXPECT_EQ(a[r].nodes[i].distance_q2, b[r].nodes[i].distance_q2);
    }
  }
}

TEST(RplidarParser, JunkBetweenNodesIsSkippedAndCounted) {
  const int n = 360;
  std::mt19937 rng(7);
  Bytes in;
  std::uint64_t junk = 0;
  std::size_t bursts = 0;
  std::set<std::pair<int, int>> sent;  // (angle_q6, dist_q2)
  for (int r = 0; r < 6; ++r) {
    for (int i = 0; i < n; ++i) {
      pushNode(in, i == 0, 47, angleQ6(i, n), distQ2(i, n));
      sent.insert({angleQ6(i, n), distQ2(i, n)});
      if (rng() % 9 == 0) {
        const int k = 1 + static_cast<int>(rng() % 4);
        for (int m = 0; m < k; ++m)
          in.push_back(static_cast<std::uint8_t>(rng()));
        junk += static_cast<std::uint64_t>(k);
        ++bursts;
      }
    }
  }
  rp::NodeParser parser;
  parser.feed(in.data(), in.size());
  const auto revs = parser.takeRevolutions();
  ASSERT_GE(revs.size(), 4u);
  // Each burst costs the node before it (5 bytes, garbled too) and no more.
  EXPECT_GE(parser.counters().garbled_bytes, junk);
  EXPECT_LE(parser.counters().garbled_bytes, junk + 5 * bursts);
  EXPECT_GT(parser.counters().resyncs, 0u);
  std::size_t delivered = 0;
  for (const rp::Revolution& rev : revs) {
    for (const rp::Node& node : rev.nodes) {
      EXPECT_TRUE(sent.count({node.angle_q6, node.distance_q2}))
          << "phantom node at " << node.rawAngleDeg() << " deg";
    }
    delivered += rev.nodes.size();
    // At most 2 node slots in a row (4 junk bytes and a node), at the revolution's own node
    // spacing (lostSectorDeg's unit: 360 / its nodes, a little over 1 degree when it lost some).
    EXPECT_LE(rev.longest_skip_bytes, 10u);
    EXPECT_LE(rp::lostSectorDeg(rev), 2 * 360.0 / static_cast<double>(rev.nodes.size()))
        << "4 junk bytes and the node before: 2 nodes";
  }
  EXPECT_GE(delivered + bursts, revs.size() * n);
}

TEST(RplidarParser, RandomBytesNeverCrashAndStayBounded) {
  std::mt19937 rng(12345);
  rp::NodeParser parser;
  std::uint64_t fed = 0;
  for (int round = 0; round < 300; ++round) {
    Bytes in(rng() % 20000);
    for (auto& b : in)
      b = static_cast<std::uint8_t>(rng());
    if (round % 10 == 3) {  // now and then valid revolutions in the noise
      const Bytes good = revolutions(3, 360);
      in.insert(in.begin() + static_cast<std::ptrdiff_t>(in.size() / 2), good.begin(), good.end());
    }
    std::size_t at = 0;
    while (at < in.size()) {
      const std::size_t k = std::min<std::size_t>(1 + rng() % 700, in.size() - at);
      parser.feed(in.data() + at, k, round);
      at += k;
    }
    fed += in.size();
    const auto& c = parser.counters();
    ASSERT_EQ(c.bytes, fed);
    ASSERT_LE(c.garbled_bytes + 5 * c.nodes, fed);
    ASSERT_LE(fed - c.garbled_bytes - 5 * c.nodes, rp::NodeParser::kMaxLookaheadBytes);
    for (const rp::Revolution& rev : parser.takeRevolutions()) {
      ASSERT_LE(rev.nodes.size(), rp::NodeParser::kMaxNodesPerRevolution);
      ASSERT_FALSE(rev.nodes.empty());
      EXPECT_TRUE(rev.nodes.front().start);
      for (const rp::Node& node : rev.nodes)
        ASSERT_LT(node.angle_q6, rp::kMaxAngleQ6);
      for (std::size_t bins : {std::size_t{1}, std::size_t{360}, std::size_t{1000}}) {
        const auto ranges = rp::binRanges(rev.nodes, bins);
        ASSERT_EQ(ranges.size(), bins);
        for (float r : ranges)
          ASSERT_TRUE(std::isnan(r) || (std::isfinite(r) && r > 0.0f));
      }
      const double lost = rp::lostSectorDeg(rev);
      ASSERT_TRUE(lost >= 0.0 && lost <= 360.0);
    }
  }
  EXPECT_GT(parser.counters().garbled_bytes, fed / 2);
  // After all that noise, a clean stream comes through whole.
  const Bytes good = revolutions(3, 360);
  parser.feed(good.data(), good.size());
  const auto revs = parser.takeRevolutions();
  ASSERT_FALSE(revs.empty());
  EXPECT_EQ(revs.back().nodes.size(), 360u);

  // And the response reader on noise: never reads past its input, never loops.
  for (int round = 0; round < 200; ++round) {
    Bytes in(rng() % 5000);
    for (auto& b : in)
      b = static_cast<std::uint8_t>(rng() % 4 == 0 ? 0xA5 : rng());
    rp::ResponseReader reader(rp::kTypeInfo, 20);
    ASSERT_LE(reader.feed(in.data(), in.size()), in.size());
  }
}

TEST(RplidarParser, NoStartFlagForeverStaysBounded) {
  Bytes in;
  pushNode(in, true, 47, 0, 100);
  for (int i = 0; i < 40000; ++i)
    pushNode(in, false, 47, angleQ6(i % 360, 360), 100);
  rp::NodeParser parser;
  parser.feed(in.data(), in.size());
  EXPECT_TRUE(parser.takeRevolutions().empty());
  EXPECT_GT(parser.counters().discarded_nodes, rp::NodeParser::kMaxNodesPerRevolution);
}

TEST(RplidarBinning, SeveralNodesPerBeamKeepTheNearestAndNoneIsLost) {
  for (int n : {720, 1000, 1237}) {
    std::vector<rp::Node> nodes;
    for (int i = 0; i < n; ++i) {
      rp::Node node;
      node.angle_q6 = angleQ6(i, n);
      node.distance_q2 = static_cast<std::uint16_t>(2000 + (i * 7919) % 20000);
      if (i % 13 == 0)
        node.distance_q2 = 0;  // no return
      node.start = (i == 0);
      nodes.push_back(node);
    }
    const auto ranges = rp::binRanges(nodes, 360);
    std::map<std::size_t, float> nearest;
    for (const rp::Node& node : nodes) {
      if (node.distance_q2 == 0)
        continue;
      const std::size_t j = beamOf(rp::sensorAngleRad(node.rawAngleDeg()), 360);
      const auto r = static_cast<float>(node.distanceM());
      if (!nearest.count(j) || r < nearest[j])
        nearest[j] = r;
    }
    for (std::size_t j = 0; j < ranges.size(); ++j) {
      if (nearest.count(j)) {
        EXPECT_FLOAT_EQ(ranges[j], nearest[j]) << n << " nodes, beam " << j;
      } else {
        EXPECT_TRUE(std::isnan(ranges[j]));
      }
    }
  }
}

TEST(RplidarParser, AHoleInTheDataIsMeasured) {
  // 100 bytes of noise (0x00: never a node) in place of 20 nodes of a 360-node revolution.
  Bytes in = revolutions(1, 360);
  Bytes holed = revolutions(1, 360);
  std::fill(holed.begin() + 5 * 200, holed.begin() + 5 * 220, 0x00);
  in.insert(in.end(), holed.begin(), holed.end());
  const Bytes after = revolutions(1, 360);
  in.insert(in.end(), after.begin(), after.end());
  rp::NodeParser parser;
  parser.feed(in.data(), in.size());
  const auto revs = parser.takeRevolutions();
  ASSERT_EQ(revs.size(), 2u);
  EXPECT_DOUBLE_EQ(rp::lostSectorDeg(revs[0]), 0.0);
  EXPECT_GE(revs[1].longest_skip_bytes, 100u);
  EXPECT_LE(revs[1].nodes.size(), 340u);
  EXPECT_GE(rp::lostSectorDeg(revs[1]), 20.0);
  EXPECT_DOUBLE_EQ(rp::lostSectorDeg(rp::Revolution{}), 360.0);
}

TEST(RplidarParser, NodesWithoutAReturnMayCarryAnyAngle) {
  // Real devices: a node with distance 0 can report an angle off the sequence; a start flag
  // can come a few degrees before the 0 mark. Neither loses a node.
  std::mt19937 rng(3);
  Bytes in;
  const int n = 360;
  for (int r = 0; r < 4; ++r) {
    for (int k = 0; k < n; ++k) {
      const int i = (k + 353) % n;  // each revolution starts at raw 353.5 degrees
      const bool open = (i >= 90 && i < 140) || i % 11 == 0;  // no return there
      const auto angle = open ? static_cast<std::uint16_t>(rng() % (360 * 64)) : angleQ6(i, n);
      pushNode(in, k == 0, open ? 0 : 30, angle, open ? 0 : distQ2(i, n));
    }
  }
  rp::NodeParser parser;
  parser.feed(in.data(), in.size());
  const auto revs = parser.takeRevolutions();
  ASSERT_EQ(revs.size(), 3u);
  EXPECT_EQ(parser.counters().garbled_bytes, 0u);
  EXPECT_EQ(parser.counters().resyncs, 0u);
  for (const rp::Revolution& rev : revs) {
    EXPECT_EQ(rev.nodes.size(), static_cast<std::size_t>(n));
    EXPECT_NEAR(rev.nodes.front().rawAngleDeg(), 353.5, 1e-9);
    const auto ranges = rp::binRanges(rev.nodes, 360);
    std::size_t returns = 0;
    for (float r : ranges)
      returns += std::isnan(r) ? 0 : 1;
    EXPECT_EQ(returns, 281u) << "every node with a return (360 less 79 without)";
  }
}

TEST(RplidarBinning, LidarScanFrame) {
  rp::Revolution rev;
  rp::Node ahead;  // raw 180 deg: the sensor's forward direction (pi - pi = 0)
  ahead.angle_q6 = 180 * 64;
  ahead.distance_q2 = 4000 * 2;  // 2 m
  rp::Node left;                 // raw 90 deg: +pi/2 (left)
  left.angle_q6 = 90 * 64;
  left.distance_q2 = 4000;  // 1 m
  rev.nodes = {ahead, left};
  clickgo::hw::RplidarOptions o;
  o.range_max_m = 8.0;
  o.sensor_z_m = 0.3;
  const auto scan = clickgo::hw::makeLidarScan(rev, o, 12.5);
  ASSERT_EQ(scan.ranges_m.size(), 360u);
  EXPECT_DOUBLE_EQ(scan.stamp_s, 12.5);
  EXPECT_NEAR(scan.angle_min_rad, -M_PI + M_PI / 360.0, 1e-12);
  EXPECT_NEAR(scan.angle_increment_rad, M_PI / 180.0, 1e-12);
  std::size_t returns = 0;
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    if (!scan.isReturn(i))
      continue;
    ++returns;
    const double a = scan.angle_rad(i);
    if (scan.ranges_m[i] > 1.5) {
      EXPECT_NEAR(std::abs(a), M_PI / 360.0, 1e-9) << "ahead: the beam next to 0";
    } else {
      EXPECT_NEAR(std::abs(a - M_PI / 2), M_PI / 360.0, 1e-9) << "left";
    }
  }
  EXPECT_EQ(returns, 2u);
}
