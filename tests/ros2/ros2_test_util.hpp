#pragma once
/// @file ros2_test_util.hpp
/// @brief A raw ROS 2-style peer (plain Fast DDS with the generated ROS 2 types), private
/// domains and namespaces, and waiting with a deadline.

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <unistd.h>

#include <chrono>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "clickgo/ros2/participant.hpp"

namespace clickgo::ros2::test {

namespace dds = eprosima::fastdds::dds;

/// The robot and world the simulated ROS 2 robot of these tests serves.
inline const std::string kRobotFile =
    std::string(CLICKGO_SOURCE_DIR) + "/resources/robots/webot.yaml";
inline const std::string kWorldFile =
    std::string(CLICKGO_SOURCE_DIR) + "/resources/worlds/open_space.yaml";

/// Domains 2..19 are these tests'; each test process also has a namespace of its own, so
/// two runs on one domain never see each other's topics.
inline int privateDomain(int offset) {
  return 2 + static_cast<int>((::getpid() + offset) % 18);
}
inline std::string privateNamespace(const std::string& tag) {
  return "clickgo_test_" + tag + "_" + std::to_string(::getpid());
}
inline Ros2Options options(int offset, const std::string& tag) {
  Ros2Options o;
  o.domain_id = privateDomain(offset);
  o.namespace_ = privateNamespace(tag);
  o.loopback_only = true;
  o.lease_duration_s = 2.0;
  return o;
}

/// Polls `done` every 10 ms until it holds or `timeout_s` passes.
inline bool waitFor(const std::function<bool()>& done, double timeout_s = 15.0) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end) {
    if (done()) {
      return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return done();
}

/// Keeps every valid sample of type T.
template <class T>
class Collector : public dds::DataReaderListener {
 public:
  void on_data_available(dds::DataReader* reader) override {
    T sample;
    dds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode()) {
      if (info.valid_data) {
        std::lock_guard<std::mutex> lock(mutex_);
        samples_.push_back(sample);
      }
    }
  }
  std::vector<T> samples() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return samples_;
  }
  std::size_t count() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return samples_.size();
  }

 private:
  static eprosima::fastrtps::types::ReturnCode_t ReturnCode() {
    return eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }
  mutable std::mutex mutex_;
  std::vector<T> samples_;
};

/// A stand-in for a ROS 2 node: one participant, writers and readers of ROS 2 types.
class RawPeer {
 public:
  explicit RawPeer(int domain) {
    dds::DomainParticipantQos pq = dds::PARTICIPANT_QOS_DEFAULT;
    pq.transport().use_builtin_transports = false;
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->interfaceWhiteList = {"127.0.0.1"};
    auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
    shm->segment_size(16u << 20);
    pq.transport().user_transports = {shm, udp};
    participant_ = dds::DomainParticipantFactory::get_instance()->create_participant(
        static_cast<dds::DomainId_t>(domain), pq);
    publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  }
  ~RawPeer() {
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  RawPeer(const RawPeer&) = delete;
  RawPeer& operator=(const RawPeer&) = delete;

  template <class PubSub>
  dds::DataWriter* writer(const std::string& topic, bool reliable) {
    dds::DataWriterQos q = dds::DATAWRITER_QOS_DEFAULT;
    qos(reliable, &q);
    q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
    return publisher_->create_datawriter(topicOf<PubSub>(topic), q);
  }

  template <class PubSub, class T>
  dds::DataReader* reader(const std::string& topic, bool reliable, Collector<T>* collector) {
    dds::DataReaderQos q = dds::DATAREADER_QOS_DEFAULT;
    qos(reliable, &q);
    q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
    return subscriber_->create_datareader(topicOf<PubSub>(topic), q, collector);
  }

 private:
  template <class Q>
  static void qos(bool reliable, Q* q) {
    q->reliability().kind =
        reliable ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS;
    q->durability().kind = dds::VOLATILE_DURABILITY_QOS;
    q->history().kind = dds::KEEP_LAST_HISTORY_QOS;
    q->history().depth = reliable ? 10 : 5;
    q->data_sharing().off();
  }

  template <class PubSub>
  dds::Topic* topicOf(const std::string& name) {
    dds::TypeSupport type(new PubSub());
    if (participant_->find_type(type.get_type_name()).empty()) {
      type.register_type(participant_);
    }
    auto it = topics_.find(name);
    if (it != topics_.end()) {
      return it->second;
    }
    return topics_[name] =
               participant_->create_topic(name, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
  }

  dds::DomainParticipant* participant_ = nullptr;
  dds::Publisher* publisher_ = nullptr;
  dds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, dds::Topic*> topics_;
};

}  // namespace clickgo::ros2::test
