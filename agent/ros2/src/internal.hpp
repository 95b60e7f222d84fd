#pragma once
/// @file internal.hpp
/// @brief Internal: the participant's shared core, endpoints (one DDS writer or reader each),
/// ROS 2 QoS profiles, stamps, stream statistics and the logger.

#include <spdlog/spdlog.h>

#include <atomic>
#include <cstdint>
#include <deque>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <shared_mutex>
#include <string>

#include "builtin_interfaces.h"
#include "clickgo/agent/streams.hpp"
#include "clickgo/ros2/participant.hpp"

namespace clickgo::ros2::detail {

namespace dds = eprosima::fastdds::dds;

/// @brief The "clickgo.ros2" logger (stderr).
spdlog::logger& ros2Log();

/// @brief What a participant shares with its endpoints, so that either may go first.
struct ParticipantCore {
  Ros2Options options;
  std::shared_mutex life;  ///< exclusive while the participant is torn down
  bool alive = false;      ///< guarded by life
  std::mutex entities;     ///< creation of publisher, subscriber, topics
  dds::DomainParticipant* participant = nullptr;
  dds::Publisher* publisher = nullptr;
  dds::Subscriber* subscriber = nullptr;
  std::map<std::string, dds::Topic*> topics;

  /// The topic of that name (created once; its type registered once). Throws Ros2Error when
  /// the name is already used with another type. Call with `entities` held.
  dds::Topic* topic(const std::string& name, dds::TypeSupport type);
};

/// @brief ROS 2 QoS profiles. reliable: ROS 2 default (reliable, volatile, keep last 10);
/// otherwise sensor data (best effort, volatile, keep last 5). large: samples allocated as
/// needed (images, scans) instead of preallocated at their bound.
dds::DataWriterQos writerQos(bool reliable, bool large);
dds::DataReaderQos readerQos(bool reliable, bool large);

/// @brief One DataWriter or DataReader on a ROS 2 topic.
class Endpoint {
 public:
  /// Reader: `on_data` is called on a Fast DDS thread for each valid sample (a T of the
  /// type's PubSubType, passed as void*; the handler may move its contents out).
  using OnData = std::function<void(void* sample)>;

  static std::unique_ptr<Endpoint> writer(const std::shared_ptr<ParticipantCore>& core,
                                          const std::string& topic, dds::TypeSupport type,
                                          bool reliable, bool large);
  static std::unique_ptr<Endpoint> reader(const std::shared_ptr<ParticipantCore>& core,
                                          const std::string& topic, dds::TypeSupport type,
                                          bool reliable, bool large, OnData on_data);
  ~Endpoint();
  Endpoint(const Endpoint&) = delete;
  Endpoint& operator=(const Endpoint&) = delete;

  /// @return false when not written (participant gone, Fast DDS refused); never throws.
  bool write(void* sample);
  int matched() const { return matched_.load(); }
  const std::string& topicName() const { return topic_; }

 private:
  class Listener;
  Endpoint(std::shared_ptr<ParticipantCore> core, std::string topic);

  std::shared_ptr<ParticipantCore> core_;
  std::string topic_;
  std::atomic<int> matched_{0};
  std::unique_ptr<Listener> listener_;
  dds::DataWriter* writer_ = nullptr;
  dds::DataReader* reader_ = nullptr;
};

/// @brief Arrival count and rate (over the last second) of one stream.
class RateMeter {
 public:
  void arrived();  ///< now, on the steady and the system clock
  agent::StreamStats stats() const;

 private:
  std::uint64_t samples_ = 0;
  std::deque<double> recent_;  ///< steady-clock arrival times within the last second
  std::optional<double> last_local_s_;
};

/// @brief What a driver shares with its DDS callbacks (derived per driver).
struct StreamState {
  virtual ~StreamState() = default;
  mutable std::mutex mutex;
  RateMeter rate;  ///< guarded by mutex
  std::atomic<std::uint64_t> refused{0};
  /// Warns the first time a refusal of this kind happens; counts every one.
  void refuse(const std::string& topic, const std::string& why);

 private:
  std::mutex warned_mutex_;
  std::map<std::string, bool> warned_;
};

/// @brief System-clock seconds since the Unix epoch.
double systemNow();
/// @brief ROS 2 Time ↔ seconds.
double seconds(const builtin_interfaces::msg::dds_::Time_& t);
builtin_interfaces::msg::dds_::Time_ rosTime(double seconds);

}  // namespace clickgo::ros2::detail
