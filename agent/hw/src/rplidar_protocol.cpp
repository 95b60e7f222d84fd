#include "clickgo/hw/rplidar_protocol.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace clickgo::hw::rplidar {

namespace {
/// Longest single response accepted (GET_INFO is 20 bytes): a larger length is noise.
constexpr std::uint32_t kMaxResponseLength = 1024;
/// Bytes parsed per step, so one huge feed() does not make the pending buffer huge.
constexpr std::size_t kFeedChunk = 64 * 1024;
}  // namespace

std::vector<std::uint8_t> makeRequest(std::uint8_t cmd, const std::vector<std::uint8_t>& payload) {
  std::vector<std::uint8_t> out{kSync, cmd};
  if (payload.empty() && cmd < 0x80)
    return out;
  const auto size = static_cast<std::uint8_t>(std::min<std::size_t>(payload.size(), 255));
  out.push_back(size);
  out.insert(out.end(), payload.begin(), payload.begin() + size);
  std::uint8_t checksum = 0;
  for (std::uint8_t b : out)
    checksum ^= b;
  out.push_back(checksum);
  return out;
}

std::vector<std::uint8_t> makeMotorPwmRequest(std::uint16_t pwm) {
  return makeRequest(kCmdSetMotorPwm,
                     {static_cast<std::uint8_t>(pwm & 0xFF), static_cast<std::uint8_t>(pwm >> 8)});
}

std::vector<std::uint8_t> makeAccBoardFlagRequest() {
  return makeRequest(kCmdGetAccBoardFlag, {0, 0, 0, 0});
}

std::optional<Descriptor> decodeDescriptor(const std::uint8_t* b) {
  if (b[0] != kSync || b[1] != kResponseSync)
    return std::nullopt;
  const std::uint32_t word =
      static_cast<std::uint32_t>(b[2]) | (static_cast<std::uint32_t>(b[3]) << 8) |
      (static_cast<std::uint32_t>(b[4]) << 16) | (static_cast<std::uint32_t>(b[5]) << 24);
  Descriptor d;
  d.length = word & 0x3FFFFFFFu;
  d.mode = static_cast<std::uint8_t>(word >> 30);
  d.type = b[6];
  return d;
}

ResponseReader::ResponseReader(std::uint8_t type, std::uint32_t min_length)
    : type_(type), min_length_(min_length) {
  head_.reserve(7);
}

void ResponseReader::pushHead(std::uint8_t b) {
  head_.push_back(b);
  if (head_.size() == 1 && head_[0] != kSync) {
    head_.clear();
    ++skipped_;
    return;
  }
  if (head_.size() == 2 && head_[1] != kResponseSync) {
    ++skipped_;  // the first A5 was not a response's
    head_.erase(head_.begin());
    if (head_[0] != kSync) {
      head_.clear();
      ++skipped_;
    }
    return;
  }
  if (head_.size() < 7)
    return;
  const auto d = decodeDescriptor(head_.data());
  if (d && d->type == type_ && d->length >= min_length_ && d->length <= kMaxResponseLength) {
    descriptor_ = *d;
    have_descriptor_ = true;
    if (d->mode != kModeSingle || d->length == 0)
      done_ = true;
    return;
  }
  // Not the response looked for: drop its first byte and look again in the other six.
  ++skipped_;
  const std::vector<std::uint8_t> rest(head_.begin() + 1, head_.end());
  head_.clear();
  for (std::uint8_t r : rest)
    pushHead(r);  // six bytes: cannot reach 7 again
}

std::size_t ResponseReader::feed(const std::uint8_t* data, std::size_t n) {
  std::size_t i = 0;
  while (i < n && !done_) {
    if (!have_descriptor_) {
      pushHead(data[i++]);
      continue;
    }
    const std::size_t want = descriptor_.length - payload_.size();
    const std::size_t take = std::min(want, n - i);
    payload_.insert(payload_.end(), data + i, data + i + take);
    i += take;
    if (payload_.size() == descriptor_.length)
      done_ = true;
  }
  return i;
}

std::optional<DeviceInfo> decodeDeviceInfo(const std::vector<std::uint8_t>& p) {
  if (p.size() < 20)
    return std::nullopt;
  DeviceInfo info;
  info.model = p[0];
  info.firmware_minor = p[1];
  info.firmware_major = p[2];
  info.hardware = p[3];
  static constexpr char kHex[] = "0123456789ABCDEF";
  for (std::size_t i = 4; i < 20; ++i) {
    info.serial_hex.push_back(kHex[p[i] >> 4]);
    info.serial_hex.push_back(kHex[p[i] & 0xF]);
  }
  return info;
}

std::optional<Health> decodeHealth(const std::vector<std::uint8_t>& p) {
  if (p.size() < 3)
    return std::nullopt;
  Health h;
  h.status = p[0];
  h.error_code = p[1] | (p[2] << 8);
  return h;
}

std::optional<Node> decodeNode(const std::uint8_t* b) {
  const bool s = (b[0] & 0x1) != 0;
  const bool not_s = (b[0] & 0x2) != 0;
  if (s == not_s)
    return std::nullopt;
  if ((b[1] & 0x1) == 0)
    return std::nullopt;
  Node node;
  node.start = s;
  node.quality = static_cast<std::uint8_t>(b[0] >> 2);
  node.angle_q6 = static_cast<std::uint16_t>((b[1] | (b[2] << 8)) >> 1);
  if (node.angle_q6 >= kMaxAngleQ6)
    return std::nullopt;
  node.distance_q2 = static_cast<std::uint16_t>(b[3] | (b[4] << 8));
  return node;
}

std::array<std::uint8_t, kNodeBytes> encodeNode(const Node& node) {
  const auto angle_field = static_cast<std::uint16_t>((node.angle_q6 << 1) | 1);
  return {static_cast<std::uint8_t>((node.quality << 2) | (node.start ? 0x1 : 0x2)),
          static_cast<std::uint8_t>(angle_field & 0xFF),
          static_cast<std::uint8_t>(angle_field >> 8),
          static_cast<std::uint8_t>(node.distance_q2 & 0xFF),
          static_cast<std::uint8_t>(node.distance_q2 >> 8)};
}

void NodeParser::feed(const std::uint8_t* data, std::size_t n, double stamp_s) {
  std::size_t done = 0;
  while (done < n) {
    const std::size_t take = std::min(kFeedChunk, n - done);
    pending_.insert(pending_.end(), data + done, data + done + take);
    counters_.bytes += take;
    done += take;
    process(stamp_s);
    pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(offset_));
    offset_ = 0;
  }
}

bool NodeParser::Chain::fits(const Node& node) const {
  if (node.start && since_start < kMinNodesPerRevolution)
    return false;
  if (node.distance_q2 == 0 || !anchor)
    return true;
  // The step forward (clockwise) from the anchor, in [-kMaxBackStepDeg, 360 - kMaxBackStepDeg).
  double step = std::fmod(node.rawAngleDeg() - anchor->rawAngleDeg() + kMaxBackStepDeg, 360.0);
  if (step < 0.0)
    step += 360.0;
  step -= kMaxBackStepDeg;
  return step <= kMaxStepDeg * static_cast<double>(since_anchor + 1);
}

void NodeParser::Chain::add(const Node& node) {
  if (node.distance_q2 != 0) {
    anchor = node;
    since_anchor = 0;
  } else {
    since_anchor = std::min(since_anchor + 1, kMaxNodesPerRevolution);
  }
  since_start = node.start ? 0 : std::min(since_start + 1, kMaxNodesPerRevolution);
}

void NodeParser::Chain::skip(std::size_t nodes) {
  since_anchor = std::min(since_anchor + nodes, kMaxNodesPerRevolution);
  since_start = std::min(since_start + nodes, kMaxNodesPerRevolution);
}

bool NodeParser::runFits(std::size_t at, Chain chain, std::size_t nodes) const {
  for (std::size_t k = 0; k < nodes; ++k) {
    const auto node = decodeNode(pending_.data() + at + k * kNodeBytes);
    if (!node || !chain.fits(*node))
      return false;
    chain.add(*node);
  }
  return true;
}

NodeParser::Chain NodeParser::chainAfterSkip() const {
  Chain c = chain_;
  c.skip(static_cast<std::size_t>((skip_run_ + kNodeBytes - 1) / kNodeBytes));
  return c;
}

void NodeParser::drop(std::size_t bytes) {
  offset_ += bytes;
  counters_.garbled_bytes += bytes;
  skip_run_ += bytes;
}

void NodeParser::process(double stamp_s) {
  constexpr std::size_t kRunBytes = kLockNodes * kNodeBytes;
  while (true) {
    const std::size_t avail = pending_.size() - offset_;
    const std::uint8_t* at = pending_.data() + offset_;
    switch (mode_) {
      case Mode::in_step: {
        if (avail < 2 * kNodeBytes)
          return;  // wait for the bytes that decide
        const Chain chain = chainAfterSkip();
        const auto node = decodeNode(at);
        if (node && chain.fits(*node)) {
          Chain next = chain;
          next.add(*node);
          const auto after = decodeNode(at + kNodeBytes);
          if (after && next.fits(*after)) {
            chain_ = next;
            offset_ += kNodeBytes;
            accept(*node, stamp_s);
            continue;
          }
          mode_ = Mode::held;
        } else {
          mode_ = Mode::search;
        }
        ++counters_.resyncs;
        continue;
      }
      case Mode::held: {
        // The node at offset_ fits but the bytes after it are no node that fits.
        const Chain before = chainAfterSkip();
        const Node held = *decodeNode(at);
        bool found = false;
        for (std::size_t s = 1; s < 2 * kNodeBytes && !found; ++s) {
          if (s < kNodeBytes) {
            // Two nodes that fit from inside the held node: it lost bytes (its distance
            // holds the next node's first bytes), or the first of them is its tail and junk.
            // Drop both; go on from the second.
            if (avail < s + 2 * kNodeBytes)
              return;  // wait: they could still be here
            Chain c = before;
            c.skip(1);
            if (runFits(offset_ + s, c, 2)) {
              drop(s + kNodeBytes);
              found = true;
            }
          } else {
            // A node that fits after the held node's end (junk after it): the held node is
            // whole.
            if (avail < s + kNodeBytes)
              return;
            Chain c = before;
            c.add(held);
            if (s > kNodeBytes)
              c.skip(1);
            if (runFits(offset_ + s, c, 1)) {
              chain_ = before;
              chain_.add(held);
              offset_ += kNodeBytes;
              accept(held, stamp_s);
              drop(s - kNodeBytes);
              found = true;
            }
          }
        }
        if (found) {
          mode_ = Mode::in_step;
        } else {
          drop(1);  // no node near it: the held node goes too
          mode_ = Mode::search;
        }
        continue;
      }
      case Mode::fresh:
      case Mode::search: {
        if (avail < kRunBytes)
          return;
        if (!runFits(offset_, chainAfterSkip(), kLockNodes)) {
          drop(1);
          mode_ = Mode::search;
          continue;
        }
        // Back in step. Out of a search, without the run's first node: two real nodes vouch
        // for any window that passes its checks right before them, such as one made of the
        // tail of the node before a stray byte and the stray byte itself.
        if (mode_ == Mode::search)
          drop(kNodeBytes);
        mode_ = Mode::in_step;
        continue;
      }
    }
  }
}

void NodeParser::accept(const Node& node, double stamp_s) {
  ++counters_.nodes;
  // A hole just before a start flag is the end of the revolution it closes.
  if (in_revolution_) {
    current_.longest_skip_bytes = std::max(current_.longest_skip_bytes, skip_run_);
  }
  skip_run_ = 0;
  if (node.start) {
    if (in_revolution_ && !current_.nodes.empty()) {
      current_.garbled_bytes = counters_.garbled_bytes - garbled_at_start_;
      if (done_.size() >= kMaxPendingRevolutions) {
        counters_.discarded_nodes += done_.front().nodes.size();
        done_.erase(done_.begin());
      }
      done_.push_back(std::move(current_));
      ++counters_.revolutions;
    }
    current_ = Revolution{};
    current_.first_stamp_s = stamp_s;
    in_revolution_ = true;
    garbled_at_start_ = counters_.garbled_bytes;
  }
  if (!in_revolution_) {
    ++counters_.discarded_nodes;
    return;
  }
  if (current_.nodes.size() >= kMaxNodesPerRevolution) {
    // No start flag for far too long: drop it and wait for the next one.
    counters_.discarded_nodes += current_.nodes.size() + 1;
    current_ = Revolution{};
    in_revolution_ = false;
    return;
  }
  current_.nodes.push_back(node);
  current_.last_stamp_s = stamp_s;
}

std::vector<Revolution> NodeParser::takeRevolutions() {
  std::vector<Revolution> out;
  out.swap(done_);
  return out;
}

void NodeParser::reset() {
  pending_.clear();
  offset_ = 0;
  mode_ = Mode::fresh;
  chain_ = Chain{};
  skip_run_ = 0;
  if (in_revolution_)
    counters_.discarded_nodes += current_.nodes.size();
  in_revolution_ = false;
  current_ = Revolution{};
}

std::vector<float> binRanges(const std::vector<Node>& nodes, std::size_t bins) {
  std::vector<float> ranges(bins, std::numeric_limits<float>::quiet_NaN());
  if (bins == 0)
    return ranges;
  for (const Node& node : nodes) {
    if (node.distance_q2 == 0)
      continue;
    // Sensor direction phi = 180 - raw (degrees); u = phi + 180 in (0, 360].
    const double u = 360.0 - std::fmod(node.rawAngleDeg(), 360.0);
    auto j = static_cast<std::size_t>(std::floor(u * static_cast<double>(bins) / 360.0));
    if (j >= bins)
      j -= bins;
    const auto r = static_cast<float>(node.distanceM());
    if (std::isnan(ranges[j]) || r < ranges[j])
      ranges[j] = r;
  }
  return ranges;
}

double lostSectorDeg(const Revolution& revolution) {
  if (revolution.nodes.empty())
    return 360.0;
  const auto lost_nodes = (revolution.longest_skip_bytes + kNodeBytes - 1) / kNodeBytes;
  return std::min(360.0, static_cast<double>(lost_nodes) * 360.0 /
                             static_cast<double>(revolution.nodes.size()));
}

double sensorAngleRad(double raw_deg) {
  double phi = M_PI - raw_deg * M_PI / 180.0;
  phi = std::fmod(phi + M_PI, 2.0 * M_PI);
  if (phi < 0.0)
    phi += 2.0 * M_PI;
  return phi - M_PI;
}

}  // namespace clickgo::hw::rplidar
