#pragma once
/// @file rplidar_protocol.hpp
/// @brief The RPLidar serial protocol (Slamtec's public protocol description), without I/O:
/// requests as bytes, responses and the standard-scan node stream parsed from bytes.
///
/// Requests are `A5 cmd` or, for commands with a payload, `A5 cmd size payload checksum`
/// (checksum = XOR of every byte before it). A response starts with a 7-byte descriptor
/// `A5 5A` + 4 bytes little endian (30-bit length, 2-bit send mode) + 1 byte data type.
/// After SCAN the device streams 5-byte nodes until STOP:
///
///   byte 0   quality << 2 | !S << 1 | S      (S: this node starts a new revolution)
///   byte 1-2 angle_q6 << 1 | C               (C, the check bit, is always 1)
///   byte 3-4 distance_q2                     (millimetres * 4; 0 = no return)
///
/// Angles are the device's raw angle: degrees * 64, clockwise from the device's 0 mark.
/// Everything here is pure and never throws on bad input.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace clickgo::hw::rplidar {

inline constexpr std::uint8_t kSync = 0xA5;          ///< first byte of requests and responses
inline constexpr std::uint8_t kResponseSync = 0x5A;  ///< second byte of a response
inline constexpr std::uint8_t kCmdStop = 0x25;
inline constexpr std::uint8_t kCmdReset = 0x40;
inline constexpr std::uint8_t kCmdScan = 0x20;
inline constexpr std::uint8_t kCmdGetInfo = 0x50;
inline constexpr std::uint8_t kCmdGetHealth = 0x52;
inline constexpr std::uint8_t kCmdGetAccBoardFlag = 0xFF;  ///< motor control board present?
inline constexpr std::uint8_t kCmdSetMotorPwm = 0xF0;

inline constexpr std::uint8_t kTypeInfo = 0x04;
inline constexpr std::uint8_t kTypeHealth = 0x06;
inline constexpr std::uint8_t kTypeScan = 0x81;
inline constexpr std::uint8_t kTypeAccBoardFlag = 0xFF;

inline constexpr std::uint8_t kModeSingle = 0;    ///< one payload of `length` bytes
inline constexpr std::uint8_t kModeMultiple = 1;  ///< a stream of `length`-byte records

inline constexpr std::size_t kNodeBytes = 5;
inline constexpr std::uint16_t kDefaultMotorPwm = 660;

/// @brief A request: `A5 cmd`, or `A5 cmd size payload checksum` when payload is not empty
/// (or the command is >= 0x80, which always carries a payload).
std::vector<std::uint8_t> makeRequest(std::uint8_t cmd,
                                      const std::vector<std::uint8_t>& payload = {});
/// @brief SET_MOTOR_PWM (A2/A3 motor control board): 0 stops the motor.
std::vector<std::uint8_t> makeMotorPwmRequest(std::uint16_t pwm);
/// @brief GET_ACC_BOARD_FLAG (four zero bytes of payload).
std::vector<std::uint8_t> makeAccBoardFlagRequest();

struct Descriptor {
  std::uint32_t length = 0;  ///< bytes of the payload (single) or of each record (multiple)
  std::uint8_t mode = 0;     ///< kModeSingle or kModeMultiple
  std::uint8_t type = 0;
};

/// @brief Decodes the 7 bytes of a descriptor; nullopt when they do not start with A5 5A.
std::optional<Descriptor> decodeDescriptor(const std::uint8_t* bytes7);

/// @brief Finds one response of the given type in a byte stream: skips whatever comes before
/// its descriptor (scan data still in flight, a reset banner, noise), then collects the
/// payload (single mode). A multiple-mode response (SCAN) is done after its descriptor; the
/// nodes that follow are the caller's.
class ResponseReader {
 public:
  /// `min_length`: the shortest payload/record length accepted (a longer one is read whole).
  ResponseReader(std::uint8_t type, std::uint32_t min_length);
  /// @brief Consumes bytes up to the end of the response; returns how many it took (the
  /// rest, if any, follows the response).
  std::size_t feed(const std::uint8_t* data, std::size_t n);
  bool done() const { return done_; }
  const Descriptor& descriptor() const { return descriptor_; }
  const std::vector<std::uint8_t>& payload() const { return payload_; }
  std::uint64_t skippedBytes() const { return skipped_; }

 private:
  void pushHead(std::uint8_t b);

  std::uint8_t type_;
  std::uint32_t min_length_;
  std::vector<std::uint8_t> head_;  ///< descriptor bytes so far
  Descriptor descriptor_;
  bool have_descriptor_ = false;
  bool done_ = false;
  std::vector<std::uint8_t> payload_;
  std::uint64_t skipped_ = 0;
};

struct DeviceInfo {
  int model = 0;
  int firmware_major = 0;
  int firmware_minor = 0;
  int hardware = 0;
  std::string serial_hex;  ///< 16 bytes as 32 hex digits
};
/// @brief GET_INFO's payload (20 bytes; nullopt when shorter).
std::optional<DeviceInfo> decodeDeviceInfo(const std::vector<std::uint8_t>& payload);

struct Health {
  int status = 0;  ///< 0 good, 1 warning, 2 error (the device stopped itself)
  int error_code = 0;
};
/// @brief GET_HEALTH's payload (3 bytes; nullopt when shorter).
std::optional<Health> decodeHealth(const std::vector<std::uint8_t>& payload);

/// @brief One standard-scan measurement.
struct Node {
  std::uint16_t angle_q6 = 0;     ///< raw device degrees * 64, clockwise
  std::uint16_t distance_q2 = 0;  ///< millimetres * 4; 0 = no return
  std::uint8_t quality = 0;
  bool start = false;  ///< first node of a new revolution

  double rawAngleDeg() const { return angle_q6 / 64.0; }
  double distanceM() const { return distance_q2 / 4000.0; }
};

/// Largest raw angle accepted (q6): up to 361 degrees; anything larger is garbage.
inline constexpr std::uint16_t kMaxAngleQ6 = 361 * 64;

/// @brief The 5 bytes of a node, or nullopt when a check fails (S and !S equal, check bit
/// 0, angle past kMaxAngleQ6).
std::optional<Node> decodeNode(const std::uint8_t* bytes5);
/// @brief The 5 bytes the device sends for a node (the emulator and the tests use it).
std::array<std::uint8_t, kNodeBytes> encodeNode(const Node& node);

/// @brief Nodes from start flag to start flag.
struct Revolution {
  std::vector<Node> nodes;
  double first_stamp_s = 0.0;            ///< stamp of the bytes of the first node
  double last_stamp_s = 0.0;             ///< stamp of the bytes of the last node
  std::uint64_t garbled_bytes = 0;       ///< bytes skipped while it was being read
  std::uint64_t longest_skip_bytes = 0;  ///< the longest run of them (one hole in the data)
};

/// @brief The widest sector (degrees) a revolution may have lost: its longest run of
/// skipped bytes as whole nodes, at its own node spacing (an upper bound: stray bytes count
/// as lost nodes). Not from the node angles: nodes without a return may carry any angle.
double lostSectorDeg(const Revolution& revolution);

struct ParserCounters {
  std::uint64_t bytes = 0;            ///< fed
  std::uint64_t nodes = 0;            ///< decoded (in a revolution or not)
  std::uint64_t revolutions = 0;      ///< complete revolutions handed out
  std::uint64_t garbled_bytes = 0;    ///< skipped to find the node boundaries again
  std::uint64_t resyncs = 0;          ///< times the node boundaries were lost
  std::uint64_t discarded_nodes = 0;  ///< before the first start flag, in an overlong
                                      ///< revolution, or in revolutions nobody took
};

/// @brief Bytes of the standard-scan stream in, revolutions out.
///
/// The protocol has no checksum on nodes, only the S/!S and check bits, which a window that
/// straddles two nodes passes often. So, beyond those bits, a node must fit the stream: a
/// node with a return at most kMaxBackStepDeg before, and at most kMaxStepDeg per node (lost
/// bytes count as nodes) after, the last node with a return (a node without a return,
/// distance 0, may carry any angle: real devices send such angles), and a start flag at
/// least kMinNodesPerRevolution nodes after the last one.
///
/// In step, a node is taken when it fits and the 5 bytes after it are a node that fits too
/// (so the last node fed waits for the next). Otherwise the parser resyncs:
///  - if the node itself fits, it is held and the next bytes decide. Two nodes in a row that
///    fit, starting inside the held node (1 to 4 bytes after its start), mean the held node
///    lost bytes (its distance would hold the next node's first bytes) or the first of the
///    two is the held node's tail and junk: both are dropped, the parser goes on from the
///    second. Else a node that fits after the held one, starting 0 to 4 bytes after its end
///    (junk after a whole node), takes the held node; the bytes between are dropped. Else the
///    held node is dropped too;
///  - otherwise one byte at a time is dropped until kLockNodes nodes in a row fit; the first
///    of them is dropped as well (it may be the tail of a node before a stray byte plus that
///    byte), except at the start of a session (after reset()), where the stream starts on a
///    node boundary.
/// Bytes dropped count as lost node slots for the angle check. So stray bytes after a node
/// cost no node, bytes lost or inserted inside a node two, and random bytes (no run of three
/// nodes a few degrees apart) make next to no nodes and never a start flag soon after
/// another. Every byte is either in a node taken or counted as garbled, but for at most
/// kMaxLookaheadBytes waiting for more input. A revolution is handed out when the next start
/// flag arrives. Bounded memory whatever the input.
class NodeParser {
 public:
  static constexpr std::size_t kMaxNodesPerRevolution = 16384;
  static constexpr std::size_t kMaxPendingRevolutions = 8;
  static constexpr double kMaxStepDeg = 5.0;
  static constexpr double kMaxBackStepDeg = 1.0;
  /// A start flag sooner than this many nodes after the last one is not taken (a window
  /// straddling two nodes shows one every few nodes; a real revolution has hundreds: 2000
  /// samples/s at 15 Hz is 133).
  static constexpr std::size_t kMinNodesPerRevolution = 64;
  /// Nodes in a row that must fit to be back in step.
  static constexpr std::size_t kLockNodes = 3;
  /// The most bytes that can wait for more input (a run of kLockNodes nodes, less one).
  static constexpr std::size_t kMaxLookaheadBytes = kLockNodes * kNodeBytes - 1;

  /// @brief Parses bytes read at stamp_s (any clock; only copied into the revolutions).
  void feed(const std::uint8_t* data, std::size_t n, double stamp_s = 0.0);
  /// @brief The revolutions completed since the last call, oldest first.
  std::vector<Revolution> takeRevolutions();
  /// @brief A new scan session (after SCAN): forgets partial data, keeps the counters.
  void reset();
  const ParserCounters& counters() const { return counters_; }
  /// In step with the node boundaries.
  bool locked() const { return mode_ == Mode::in_step; }

 private:
  /// What the nodes taken say about the next: the last node with a return and how long ago
  /// the last start flag was.
  struct Chain {
    std::optional<Node> anchor;
    std::size_t since_anchor = 0;                      ///< nodes (or lost node slots) after it
    std::size_t since_start = kMinNodesPerRevolution;  ///< nodes since the last start flag
    bool fits(const Node& node) const;
    void add(const Node& node);
    /// `nodes` node slots lost (skipped bytes).
    void skip(std::size_t nodes);
  };
  enum class Mode {
    fresh,    ///< session start: the stream starts on a node boundary
    in_step,  ///< on the node boundaries
    held,     ///< the node at offset_ fits; looking for the run after it
    search,   ///< dropping bytes until a run of nodes that fit
  };

  void process(double stamp_s);
  /// Whether `nodes` nodes in a row from byte `at` fit after `chain` (the bytes must be
  /// there).
  bool runFits(std::size_t at, Chain chain, std::size_t nodes) const;
  /// chain_ with the bytes dropped since the last node taken as lost node slots.
  Chain chainAfterSkip() const;
  void drop(std::size_t bytes);
  void accept(const Node& node, double stamp_s);

  std::vector<std::uint8_t> pending_;
  std::size_t offset_ = 0;  ///< first unparsed byte of pending_
  Mode mode_ = Mode::fresh;
  Chain chain_;                 ///< of the nodes taken
  std::uint64_t skip_run_ = 0;  ///< bytes dropped since the last node taken
  bool in_revolution_ = false;
  Revolution current_;
  std::uint64_t garbled_at_start_ = 0;
  std::vector<Revolution> done_;
  ParserCounters counters_;
};

/// @brief Bins a revolution by direction in the sensor frame (CCW, 0 = forward; raw angle
/// theta looks along pi - theta): beam j covers [-pi + j w, -pi + (j + 1) w), w = 2 pi / bins.
/// A beam holds the nearest return of its nodes (so no obstacle is lost when several nodes
/// fall into one beam); a beam without a return is NaN.
std::vector<float> binRanges(const std::vector<Node>& nodes, std::size_t bins);

/// @brief Direction in the sensor frame (radians, in [-pi, pi)) of a raw device angle.
double sensorAngleRad(double raw_deg);

}  // namespace clickgo::hw::rplidar
