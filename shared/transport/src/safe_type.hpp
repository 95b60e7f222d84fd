#pragma once
/// @file safe_type.hpp
/// @brief Internal: the generated TopicDataType of a message, made safe to receive bytes from
/// anyone on the domain.
///
/// The code fastddsgen 2.3 generates catches only NotEnoughMemoryException around
/// deserialisation; Fast CDR's BadParamException (an unknown encapsulation kind, a bad bool
/// byte, a string over its bound) escapes into the Fast DDS thread that takes the sample and
/// std::terminate() ends the process: one malformed DATA packet from any peer would abort the
/// agent or the console (found by tests/fuzz/fuzz_messages; Fast DDS issue 3422). Here every
/// exception of deserialize() means "not a sample": the reader drops it.

#include <fastdds/rtps/common/SerializedPayload.h>

#include <exception>

namespace clickgo::transport::detail {

template <class Generated>
class SafePubSubType final : public Generated {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return Generated::deserialize(payload, data);
    } catch (const std::exception&) {  // fastcdr::exception::Exception, std::bad_alloc
      return false;
    }
  }
};

}  // namespace clickgo::transport::detail
