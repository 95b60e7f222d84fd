#pragma once
/// @file convert.hpp
/// @brief Internal: core <-> generated IDL conversions and the size limits of incoming data.
///
/// Values are copied as they are (a NaN stays a NaN: validating is the receiver's job); only
/// the sizes of sequences and strings are bounded, so one absurd sample cannot exhaust memory.

#include <cstddef>
#include <string>

#include "clickgo/transport/messages.hpp"
#include "commands.h"
#include "robots.h"
#include "telemetry.h"

namespace clickgo::transport::detail {

/// @brief The bounds of idl/*.idl (keep both in step): a sample over one is dropped on
/// receipt (and reported), and write() refuses to send one.
struct Limits {
  static constexpr std::size_t kMaxVideoBytes = 4194304;  ///< VideoFrame.data
  static constexpr std::size_t kMaxBeams = 10000;        ///< Scan.angles_rad, ranges_m
  static constexpr std::size_t kMaxPathPoses = 10000;    ///< Path.poses
  static constexpr std::size_t kMaxJoints = 16;          ///< VideoFrame, CmdControl joints
  static constexpr std::size_t kMaxCapabilities = 16;    ///< RobotAnnouncement.capabilities
  static constexpr std::size_t kMaxFootprintVertices = 256;  ///< RobotDescription.footprint_m
  static constexpr std::size_t kMaxDescriptionItems = 32;    ///< chain, joints, joint limits
  // Strings are fixed_string<N> in the generated code (string<N> in the IDL): Fast DDS cuts
  // a longer incoming one at N bytes, and convert.cpp cuts an outgoing one at a character
  // boundary. Two bounds are needed by name here:
  static constexpr std::size_t kWordBytes = 32;  ///< capabilities
  static constexpr std::size_t kAxisBytes = 8;   ///< RobotDescription.optical_axes items
};

/// @brief The generated type of each message.
template <class M>
struct IdlOf;

#define CLICKGO_IDL_OF(Message)           \
  template <>                             \
  struct IdlOf<Message> {                 \
    using Type = ::clickgo::msg::Message; \
  }

CLICKGO_IDL_OF(RobotAnnouncement);
CLICKGO_IDL_OF(VideoFrame);
CLICKGO_IDL_OF(RobotDescription);
CLICKGO_IDL_OF(Odometry);
CLICKGO_IDL_OF(Scan);
CLICKGO_IDL_OF(NavStatus);
CLICKGO_IDL_OF(Path);
CLICKGO_IDL_OF(CmdVelocity);
CLICKGO_IDL_OF(CmdGoal);
CLICKGO_IDL_OF(CmdControl);
CLICKGO_IDL_OF(Heartbeat);
CLICKGO_IDL_OF(LinkReport);
#undef CLICKGO_IDL_OF

#define CLICKGO_CONVERTERS(Message)                              \
  void toIdl(const Message& in, ::clickgo::msg::Message* out);   \
  void fromIdl(const ::clickgo::msg::Message& in, Message* out); \
  bool withinLimits(const ::clickgo::msg::Message& in, std::string* why)

CLICKGO_CONVERTERS(RobotAnnouncement);
CLICKGO_CONVERTERS(VideoFrame);
CLICKGO_CONVERTERS(RobotDescription);
CLICKGO_CONVERTERS(Odometry);
CLICKGO_CONVERTERS(Scan);
CLICKGO_CONVERTERS(NavStatus);
CLICKGO_CONVERTERS(Path);
CLICKGO_CONVERTERS(CmdVelocity);
CLICKGO_CONVERTERS(CmdGoal);
CLICKGO_CONVERTERS(CmdControl);
CLICKGO_CONVERTERS(Heartbeat);
CLICKGO_CONVERTERS(LinkReport);
#undef CLICKGO_CONVERTERS

}  // namespace clickgo::transport::detail
