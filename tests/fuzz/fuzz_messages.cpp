// Fuzz target: every inbound DDS message type from raw bytes, as a subscriber receives it.
// The first byte picks the type; the rest is the serialized payload (4-byte encapsulation
// header, then CDR) handed to deserialize() of the type the transport registers (the
// generated PubSubType behind SafePubSubType) exactly as Fast DDS calls it on receipt, then the
// transport's withinLimits() and fromIdl() (shared/transport convert.cpp), then, for the console's
// commands, the agent's validation (validation.cpp). A payload may be refused at each step; nothing
// may crash or trip a sanitizer.
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "clickgo/core/robot_config.hpp"
#include "clickgo/service/validation.hpp"
#include "commandsPubSubTypes.h"
#include "convert.hpp"
#include "robotsPubSubTypes.h"
#include "safe_type.hpp"
#include "telemetryPubSubTypes.h"

namespace {

using namespace clickgo;
using eprosima::fastrtps::rtps::SerializedPayload_t;

const core::RobotConfig& robot() {
  static const core::RobotConfig r =
      core::loadRobotConfig(std::string(CLICKGO_FUZZ_RESOURCES) + "/robots/webot.yaml");
  return r;
}

/// deserialize -> withinLimits -> fromIdl; the message when every step accepted it.
template <class Message, class PubSub>
bool receive(const std::uint8_t* data, std::size_t size, Message* out) {
  PubSub type;
  SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size > 0) {
    std::memcpy(payload.data, data, size);
  }
  payload.length = static_cast<std::uint32_t>(size);
  typename transport::detail::IdlOf<Message>::Type sample;
  if (!type.deserialize(&payload, &sample)) {
    return false;
  }
  std::string why;
  if (!transport::detail::withinLimits(sample, &why)) {
    return false;
  }
  transport::detail::fromIdl(sample, out);
  return true;
}

/// The payload of a default sample of Message, prefixed with its selector byte.
template <class PubSub, class Idl>
void writeSeed(const std::string& dir, const char* name, std::uint8_t which) {
  PubSub type;
  Idl sample;
  SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  if (!type.serialize(&sample, &payload)) {
    return;
  }
  std::FILE* f = std::fopen((dir + "/" + name).c_str(), "wb");
  if (f != nullptr) {
    std::fputc(which, f);
    std::fwrite(payload.data, 1, payload.length, f);
    std::fclose(f);
  }
}

#define CLICKGO_SEED(Message, which) \
  writeSeed<::clickgo::msg::Message##PubSubType, ::clickgo::msg::Message>(dir, #Message, which)

// The type the transport registers (node.cpp): the generated one behind SafePubSubType.
#define CLICKGO_RECEIVE(Message) \
  receive<transport::Message,    \
          transport::detail::SafePubSubType<::clickgo::msg::Message##PubSubType>>(data, size, &m)

}  // namespace

/// CLICKGO_FUZZ_SEEDS=DIR: writes one default sample of each type to DIR (the seed corpus).
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* env = std::getenv("CLICKGO_FUZZ_SEEDS");
  if (env == nullptr) {
    return 0;
  }
  const std::string dir = env;
  CLICKGO_SEED(CmdGoal, 0);
  CLICKGO_SEED(CmdVelocity, 1);
  CLICKGO_SEED(CmdControl, 2);
  CLICKGO_SEED(Heartbeat, 3);
  CLICKGO_SEED(LinkReport, 4);
  CLICKGO_SEED(RobotAnnouncement, 5);
  CLICKGO_SEED(VideoFrame, 6);
  CLICKGO_SEED(RobotDescription, 7);
  CLICKGO_SEED(Odometry, 8);
  CLICKGO_SEED(Scan, 9);
  CLICKGO_SEED(NavStatus, 10);
  CLICKGO_SEED(Path, 11);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) {
    return 0;
  }
  const unsigned which = data[0] % 12;
  ++data;
  --size;
  (void)robot();
  switch (which) {
    case 0: {
      transport::CmdGoal m;
      if (CLICKGO_RECEIVE(CmdGoal))
        (void)service::validateGoal(m);
      break;
    }
    case 1: {
      transport::CmdVelocity m;
      if (CLICKGO_RECEIVE(CmdVelocity))
        (void)service::validateVelocity(m);
      break;
    }
    case 2: {
      transport::CmdControl m;
      if (CLICKGO_RECEIVE(CmdControl))
        (void)service::validateControl(m, robot());
      break;
    }
    case 3: {
      transport::Heartbeat m;
      (void)CLICKGO_RECEIVE(Heartbeat);
      break;
    }
    case 4: {
      transport::LinkReport m;
      (void)CLICKGO_RECEIVE(LinkReport);
      break;
    }
    case 5: {
      transport::RobotAnnouncement m;
      (void)CLICKGO_RECEIVE(RobotAnnouncement);
      break;
    }
    case 6: {
      transport::VideoFrame m;
      (void)CLICKGO_RECEIVE(VideoFrame);
      break;
    }
    case 7: {
      transport::RobotDescription m;
      (void)CLICKGO_RECEIVE(RobotDescription);
      break;
    }
    case 8: {
      transport::Odometry m;
      (void)CLICKGO_RECEIVE(Odometry);
      break;
    }
    case 9: {
      transport::Scan m;
      (void)CLICKGO_RECEIVE(Scan);
      break;
    }
    case 10: {
      transport::NavStatus m;
      (void)CLICKGO_RECEIVE(NavStatus);
      break;
    }
    default: {
      transport::Path m;
      (void)CLICKGO_RECEIVE(Path);
      break;
    }
  }
  return 0;
}
