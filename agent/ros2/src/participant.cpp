/// @file participant.cpp
/// @brief Ros2Participant, the ROS 2 topic name rule, QoS profiles, endpoints and stream
/// statistics over Fast DDS 2.9 (see participant.hpp and internal.hpp).

#include "clickgo/ros2/participant.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <sstream>
#include <utility>
#include <vector>

#include "clickgo/fastdds/process.hpp"
#include "internal.hpp"

namespace clickgo::ros2 {

namespace {

std::vector<std::string> segments(const std::string& path) {
  std::vector<std::string> out;
  std::string part;
  std::istringstream in(path);
  while (std::getline(in, part, '/')) {
    if (!part.empty()) {
      out.push_back(part);
    }
  }
  return out;
}

}  // namespace

std::string ros2TopicName(const std::string& ns, const std::string& name) {
  std::vector<std::string> parts;
  const bool absolute = !name.empty() && name.front() == '/';
  if (!absolute) {
    parts = segments(ns);
  }
  const std::vector<std::string> own = segments(name);
  if (own.empty()) {
    throw Ros2Error("ROS 2 topic name '" + name + "' is empty");
  }
  parts.insert(parts.end(), own.begin(), own.end());
  std::string out = "rt";
  for (const auto& p : parts) {
    out += '/';
    out += p;
  }
  return out;
}

namespace detail {

using eprosima::fastrtps::Duration_t;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

constexpr int kMaxDomainId = 232;  // above, Fast DDS's port arithmetic calls exit()
constexpr int kMaxMatchedWriters = 32;
constexpr int kReliableDepth = 10;  // ROS 2 default profile
constexpr int kSensorDepth = 5;     // ROS 2 sensor-data profile
constexpr unsigned kShmSegmentBytes = 16u << 20;
constexpr unsigned kShmMaxMessageBytes = 1u << 20;
constexpr unsigned kUdpSocketBufferBytes = 4u << 20;

void validate(const Ros2Options& o) {
  if (o.domain_id < 0 || o.domain_id > kMaxDomainId) {
    throw Ros2Error("ROS 2 domain id " + std::to_string(o.domain_id) + " is out of range 0.." +
                    std::to_string(kMaxDomainId));
  }
  if (!std::isfinite(o.lease_duration_s) || o.lease_duration_s <= 0.0 ||
      o.lease_duration_s > 3600.0) {
    throw Ros2Error("ROS 2 participant lease_duration_s must be in (0, 3600] s");
  }
  for (const char c : o.namespace_) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '/';
    if (!ok) {
      throw Ros2Error("ROS 2 namespace '" + o.namespace_ + "' has a character outside [A-Za-z0-9_/]");
    }
  }
}

dds::DomainParticipantQos participantQos(const Ros2Options& o) {
  dds::DomainParticipantQos pq = dds::PARTICIPANT_QOS_DEFAULT;
  pq.name(o.participant_name);
  auto& discovery = pq.wire_protocol().builtin.discovery_config;
  discovery.leaseDuration = Duration_t(o.lease_duration_s);
  discovery.leaseDuration_announcementperiod = Duration_t(o.lease_duration_s / 3.0);
  namespace rtps = eprosima::fastdds::rtps;
  pq.transport().use_builtin_transports = false;
  auto udp = std::make_shared<rtps::UDPv4TransportDescriptor>();
  udp->sendBufferSize = kUdpSocketBufferBytes;
  udp->receiveBufferSize = kUdpSocketBufferBytes;
  if (o.loopback_only) {
    udp->interfaceWhiteList = {"127.0.0.1"};
  }
  if (o.shared_memory) {
    auto shm = std::make_shared<rtps::SharedMemTransportDescriptor>();
    shm->segment_size(kShmSegmentBytes);
    shm->max_message_size(kShmMaxMessageBytes);
    pq.transport().user_transports = {shm, udp};  // UDP is still needed for discovery
  } else {
    pq.transport().user_transports = {udp};
  }
  return pq;
}

template <class Qos>
void applyProfile(bool reliable, bool large, Qos* q) {
  q->reliability().kind =
      reliable ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS;
  q->durability().kind = dds::VOLATILE_DURABILITY_QOS;
  q->history().kind = dds::KEEP_LAST_HISTORY_QOS;
  q->history().depth = reliable ? kReliableDepth : kSensorDepth;
  q->data_sharing().off();
  if (large) {
    q->endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  }
}

}  // namespace

spdlog::logger& ros2Log() {
  static const std::shared_ptr<spdlog::logger> logger = std::make_shared<spdlog::logger>(
      "clickgo.ros2", std::make_shared<spdlog::sinks::stderr_color_sink_mt>());
  return *logger;
}

dds::DataWriterQos writerQos(bool reliable, bool large) {
  dds::DataWriterQos q = dds::DATAWRITER_QOS_DEFAULT;
  applyProfile(reliable, large, &q);
  q.publish_mode().kind = dds::SYNCHRONOUS_PUBLISH_MODE;
  return q;
}

dds::DataReaderQos readerQos(bool reliable, bool large) {
  dds::DataReaderQos q = dds::DATAREADER_QOS_DEFAULT;
  applyProfile(reliable, large, &q);
  const int depth = q.history().depth;
  q.resource_limits().max_instances = 1;
  q.resource_limits().max_samples_per_instance = depth;
  q.resource_limits().max_samples = depth;
  q.resource_limits().allocated_samples = depth;
  q.reader_resource_limits().matched_publisher_allocation =
      eprosima::fastrtps::ResourceLimitedContainerConfig(1u, kMaxMatchedWriters, 1u);
  return q;
}

dds::Topic* ParticipantCore::topic(const std::string& name, dds::TypeSupport type) {
  const std::string type_name = type.get_type_name();
  auto it = topics.find(name);
  if (it != topics.end()) {
    if (it->second->get_type_name() != type_name) {
      throw Ros2Error("ROS 2 topic " + name + " is already used with type " +
                      it->second->get_type_name());
    }
    return it->second;
  }
  if (participant->find_type(type_name).empty() &&
      type.register_type(participant) != ReturnCode_t::RETCODE_OK) {
    throw Ros2Error("cannot register the DDS type " + type_name);
  }
  dds::Topic* t = participant->create_topic(name, type_name, dds::TOPIC_QOS_DEFAULT);
  if (t == nullptr) {
    throw Ros2Error("cannot create the DDS topic " + name);
  }
  topics[name] = t;
  return t;
}

// --- Endpoint -----------------------------------------------------------------------------

class Endpoint::Listener : public dds::DataWriterListener, public dds::DataReaderListener {
 public:
  Listener(Endpoint* owner, dds::TypeSupport type, OnData on_data)
      : owner_(owner), type_(std::move(type)), on_data_(std::move(on_data)) {}
  ~Listener() override {
    if (sample_ != nullptr) {
      type_.delete_data(sample_);
    }
  }

  void on_publication_matched(dds::DataWriter* /*w*/,
                              const dds::PublicationMatchedStatus& s) override {
    owner_->matched_ = s.current_count;
  }
  void on_subscription_matched(dds::DataReader* /*r*/,
                               const dds::SubscriptionMatchedStatus& s) override {
    owner_->matched_ = s.current_count;
  }

  void on_data_available(dds::DataReader* reader) override {
    if (sample_ == nullptr) {
      sample_ = type_.create_data();  // reused: its sequences keep their capacity
    }
    dds::SampleInfo info;
    while (reader->take_next_sample(sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || !on_data_) {
        continue;
      }
      try {
        on_data_(sample_);
      } catch (const std::exception& e) {
        ros2Log().error("{}: sample handler threw: {}", owner_->topic_, e.what());
      } catch (...) {
        ros2Log().error("{}: sample handler threw", owner_->topic_);
      }
    }
  }

 private:
  Endpoint* owner_;
  dds::TypeSupport type_;
  OnData on_data_;
  void* sample_ = nullptr;  ///< only touched by the (one) listener thread of this reader
};

Endpoint::Endpoint(std::shared_ptr<ParticipantCore> core, std::string topic)
    : core_(std::move(core)), topic_(std::move(topic)) {}

std::unique_ptr<Endpoint> Endpoint::writer(const std::shared_ptr<ParticipantCore>& core,
                                           const std::string& topic, dds::TypeSupport type,
                                           bool reliable, bool large) {
  std::unique_ptr<Endpoint> e(new Endpoint(core, topic));
  e->listener_ = std::make_unique<Listener>(e.get(), type, nullptr);
  std::shared_lock<std::shared_mutex> life(core->life);
  if (!core->alive) {
    throw Ros2Error("ROS 2 participant is gone: cannot write " + topic);
  }
  std::lock_guard<std::mutex> lock(core->entities);
  dds::Topic* t = core->topic(topic, type);
  e->writer_ = core->publisher->create_datawriter(t, writerQos(reliable, large), e->listener_.get(),
                                                  dds::StatusMask::publication_matched());
  if (e->writer_ == nullptr) {
    throw Ros2Error("cannot create a DDS writer on " + topic);
  }
  return e;
}

std::unique_ptr<Endpoint> Endpoint::reader(const std::shared_ptr<ParticipantCore>& core,
                                           const std::string& topic, dds::TypeSupport type,
                                           bool reliable, bool large, OnData on_data) {
  std::unique_ptr<Endpoint> e(new Endpoint(core, topic));
  e->listener_ = std::make_unique<Listener>(e.get(), type, std::move(on_data));
  std::shared_lock<std::shared_mutex> life(core->life);
  if (!core->alive) {
    throw Ros2Error("ROS 2 participant is gone: cannot read " + topic);
  }
  std::lock_guard<std::mutex> lock(core->entities);
  dds::Topic* t = core->topic(topic, type);
  e->reader_ = core->subscriber->create_datareader(
      t, readerQos(reliable, large), e->listener_.get(),
      dds::StatusMask::subscription_matched() << dds::StatusMask::data_available());
  if (e->reader_ == nullptr) {
    throw Ros2Error("cannot create a DDS reader on " + topic);
  }
  return e;
}

Endpoint::~Endpoint() {
  std::shared_lock<std::shared_mutex> life(core_->life);
  if (!core_->alive) {
    return;  // deleted with the participant
  }
  if (writer_ != nullptr) {
    writer_->set_listener(nullptr);
    core_->publisher->delete_datawriter(writer_);
  }
  if (reader_ != nullptr) {
    reader_->set_listener(nullptr);
    core_->subscriber->delete_datareader(reader_);
  }
}

bool Endpoint::write(void* sample) {
  std::shared_lock<std::shared_mutex> life(core_->life);
  if (!core_->alive || writer_ == nullptr) {
    return false;
  }
  try {
    return writer_->write(sample);
  } catch (const std::exception& e) {
    ros2Log().error("{}: write failed: {}", topic_, e.what());
    return false;
  }
}

// --- statistics, stamps --------------------------------------------------------------------

namespace {
double steadyNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
constexpr std::size_t kMaxRecent = 4096;
}  // namespace

void RateMeter::arrived() {
  const double now = steadyNow();
  ++samples_;
  last_local_s_ = systemNow();
  recent_.push_back(now);
  while (!recent_.empty() && (recent_.front() < now - 1.0 || recent_.size() > kMaxRecent)) {
    recent_.pop_front();
  }
}

agent::StreamStats RateMeter::stats() const {
  agent::StreamStats s;
  s.samples = samples_;
  s.last_local_s = last_local_s_;
  if (recent_.size() >= 2 && recent_.back() > recent_.front()) {
    s.rate_hz = static_cast<double>(recent_.size() - 1) / (recent_.back() - recent_.front());
  }
  return s;
}

void StreamState::refuse(const std::string& topic, const std::string& why) {
  const auto n = ++refused;
  bool first = false;
  {
    std::lock_guard<std::mutex> lock(warned_mutex_);
    bool& warned = warned_[why.substr(0, why.find(':'))];
    first = !warned;
    warned = true;
  }
  if (first) {
    ros2Log().warn("{}: refused a sample ({} refused so far; further ones of this kind are "
                   "counted silently): {}",
                   topic, n, why);
  }
}

double systemNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

double seconds(const builtin_interfaces::msg::dds_::Time_& t) {
  return static_cast<double>(t.sec()) + static_cast<double>(t.nanosec()) * 1e-9;
}

builtin_interfaces::msg::dds_::Time_ rosTime(double s) {
  builtin_interfaces::msg::dds_::Time_ t;
  if (!std::isfinite(s)) {
    return t;
  }
  double whole = std::floor(s);
  auto ns = static_cast<std::int64_t>(std::llround((s - whole) * 1e9));
  if (ns >= 1000000000) {
    whole += 1.0;
    ns -= 1000000000;
  }
  t.sec(static_cast<std::int32_t>(whole));
  t.nanosec(static_cast<std::uint32_t>(ns));
  return t;
}

}  // namespace detail

// --- Ros2Participant -------------------------------------------------------------------------

Ros2Participant::Ros2Participant(const Ros2Options& options)
    : core_(std::make_shared<detail::ParticipantCore>()) {
  namespace dds = eprosima::fastdds::dds;
  detail::validate(options);
  fastdds::prepareProcess();
  core_->options = options;
  auto* factory = dds::DomainParticipantFactory::get_instance();
  core_->participant = factory->create_participant(
      static_cast<dds::DomainId_t>(options.domain_id), detail::participantQos(options), nullptr,
      dds::StatusMask::none());
  if (core_->participant == nullptr) {
    throw Ros2Error("cannot create the DDS participant on ROS 2 domain " +
                    std::to_string(options.domain_id));
  }
  core_->publisher = core_->participant->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  core_->subscriber = core_->participant->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (core_->publisher == nullptr || core_->subscriber == nullptr) {
    core_->participant->delete_contained_entities();
    factory->delete_participant(core_->participant);
    throw Ros2Error("cannot create a DDS publisher or subscriber on ROS 2 domain " +
                    std::to_string(options.domain_id));
  }
  core_->alive = true;
}

Ros2Participant::~Ros2Participant() {
  namespace dds = eprosima::fastdds::dds;
  std::unique_lock<std::shared_mutex> lock(core_->life);
  core_->alive = false;
  if (core_->participant != nullptr) {
    // This order: a participant left to the factory's static destructor may crash at exit
    // and leaves /dev/shm files behind.
    if (core_->participant->delete_contained_entities() != detail::ReturnCode_t::RETCODE_OK ||
        dds::DomainParticipantFactory::get_instance()->delete_participant(core_->participant) !=
            detail::ReturnCode_t::RETCODE_OK) {
      detail::ros2Log().error("ROS 2 domain {}: the DDS participant could not be deleted cleanly",
                              core_->options.domain_id);
    }
    core_->participant = nullptr;
    core_->topics.clear();
  }
}

const Ros2Options& Ros2Participant::options() const {
  return core_->options;
}

std::string Ros2Participant::topicName(const std::string& name) const {
  return ros2TopicName(core_->options.namespace_, name);
}

}  // namespace clickgo::ros2
