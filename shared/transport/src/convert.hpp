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

/// @brief Sane upper bounds of incoming and outgoing samples.
struct Limits {
  static constexpr std::size_t kMaxJpegBytes = 4u << 20;
  static constexpr std::size_t kMaxBeams = 10000;
  static constexpr std::size_t kMaxPathPoses = 100000;
  static constexpr std::size_t kMaxListItems = 256;          ///< joints, capabilities, chain rows
  static constexpr std::size_t kMaxFootprintVertices = 256;  ///< bound in telemetry.idl
  static constexpr std::size_t kMaxDescriptionItems = 32;    ///< chain, joints: telemetry.idl
  static constexpr std::size_t kMaxStringBytes = 4096;
  static constexpr std::size_t kMaxRobotIdBytes = 200;  ///< key of clickgo/robots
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
#undef CLICKGO_CONVERTERS

}  // namespace clickgo::transport::detail
