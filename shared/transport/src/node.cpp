/// @file node.cpp
/// @brief Node, Writer<M>, Reader<M> over Fast DDS 2.9 (see node.hpp), and their explicit
/// instantiations for every message type.

#include "clickgo/transport/node.hpp"

#include <fastdds/rtps/common/InstanceHandle.h>
#include <fastdds/rtps/common/Token.h>

#include <atomic>
#include <cmath>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <map>
#include <mutex>
#include <shared_mutex>
#include <type_traits>
#include <utility>

#include "clickgo/fastdds/process.hpp"
#include "commandsPubSubTypes.h"
#include "convert.hpp"
#include "log.hpp"
#include "qos.hpp"
#include "robotsPubSubTypes.h"
#include "safe_type.hpp"
#include "telemetryPubSubTypes.h"

namespace clickgo::transport {

const char* topicName(TopicId id) {
  switch (id) {
    case TopicId::robots:
      return "clickgo/robots";
    case TopicId::video:
      return "clickgo/video";
    case TopicId::robot_description:
      return "clickgo/robot_description";
    case TopicId::odometry:
      return "clickgo/odometry";
    case TopicId::scan:
      return "clickgo/scan";
    case TopicId::nav_status:
      return "clickgo/nav_status";
    case TopicId::path:
      return "clickgo/path";
    case TopicId::cmd_velocity:
      return "clickgo/cmd_velocity";
    case TopicId::cmd_goal:
      return "clickgo/cmd_goal";
    case TopicId::cmd_control:
      return "clickgo/cmd_control";
    case TopicId::heartbeat:
      return "clickgo/heartbeat";
    case TopicId::link_report:
      return "clickgo/link_report";
  }
  return "clickgo/unknown";
}

namespace detail {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

/// The generated TopicDataType of each message (deserialisation errors caught: safe_type.hpp).
template <class M>
struct PubSubOf;
#define CLICKGO_PUBSUB_OF(Message)                                     \
  template <>                                                          \
  struct PubSubOf<Message> {                                           \
    using Type = SafePubSubType<::clickgo::msg::Message##PubSubType>; \
  }
CLICKGO_PUBSUB_OF(RobotAnnouncement);
CLICKGO_PUBSUB_OF(VideoFrame);
CLICKGO_PUBSUB_OF(RobotDescription);
CLICKGO_PUBSUB_OF(Odometry);
CLICKGO_PUBSUB_OF(Scan);
CLICKGO_PUBSUB_OF(NavStatus);
CLICKGO_PUBSUB_OF(Path);
CLICKGO_PUBSUB_OF(CmdVelocity);
CLICKGO_PUBSUB_OF(CmdGoal);
CLICKGO_PUBSUB_OF(CmdControl);
CLICKGO_PUBSUB_OF(Heartbeat);
CLICKGO_PUBSUB_OF(LinkReport);
#undef CLICKGO_PUBSUB_OF

constexpr int kMaxDomainId = 232;  // above, Fast DDS's port arithmetic calls exit()
constexpr std::size_t kMaxRobotIdLength = 64;

/// Calls a user callback; nothing it throws reaches Fast DDS.
template <class F, class... Args>
void invokeUser(const char* topic, const char* what, const F& f, Args&&... args) {
  if (!f) {
    return;
  }
  try {
    f(std::forward<Args>(args)...);
  } catch (const std::exception& e) {
    transportLog().error("{}: {} callback threw: {}", topic, what, e.what());
  } catch (...) {
    transportLog().error("{}: {} callback threw a non-standard exception", topic, what);
  }
}

void validate(const NodeOptions& o) {
  if (o.domain_id < 0 || o.domain_id > kMaxDomainId) {
    throw TransportError("NodeOptions.domain_id " + std::to_string(o.domain_id) +
                         " is out of range 0.." + std::to_string(kMaxDomainId));
  }
  if (o.robot_id.size() > kMaxRobotIdLength) {
    throw TransportError("NodeOptions.robot_id is longer than " +
                         std::to_string(kMaxRobotIdLength) + " characters");
  }
  for (const char c : o.robot_id) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-';
    if (!ok) {
      throw TransportError("NodeOptions.robot_id '" + o.robot_id +
                           "' has a character outside [A-Za-z0-9_-]");
    }
  }
  if (!std::isfinite(o.lease_duration_s) || o.lease_duration_s <= 0.0 ||
      o.lease_duration_s > 3600.0) {
    throw TransportError("NodeOptions.lease_duration_s must be in (0, 3600] s");
  }
}

/// 24 hex digits of a GUID prefix.
std::string prefixHex(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(2 * eprosima::fastrtps::rtps::GuidPrefix_t::size);
  for (const auto byte : prefix.value) {
    out.push_back(kHex[(byte >> 4) & 0xF]);
    out.push_back(kHex[byte & 0xF]);
  }
  return out;
}

std::string prefixHex(const dds::InstanceHandle_t& writer) {
  return prefixHex(eprosima::fastrtps::rtps::iHandle2GUID(writer).guidPrefix);
}

}  // namespace

/// The certificate subjects of the remote participants (DDS Security), by GUID prefix, from
/// the identity token each one announces (PKI-DH property "dds.cert.sn").
class SubjectBook : public dds::DomainParticipantListener {
 public:
  void on_participant_discovery(
      dds::DomainParticipant* /*participant*/,
      eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
    const std::string prefix = prefixHex(info.info.m_guid.guidPrefix);
    std::lock_guard<std::mutex> lock(mutex_);
    if (info.status == Status::REMOVED_PARTICIPANT || info.status == Status::DROPPED_PARTICIPANT) {
      subjects_.erase(prefix);
      return;
    }
#if HAVE_SECURITY
    const std::string* sn = eprosima::fastrtps::rtps::DataHolderHelper::find_property_value(
        info.info.identity_token_, "dds.cert.sn");
    if (sn != nullptr && subjects_.size() < kMaxParticipants) {
      subjects_[prefix] = sn->substr(0, kMaxSubjectBytes);
    }
#endif
  }

  std::string subjectOf(const std::string& prefix) const {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = subjects_.find(prefix);
    return it == subjects_.end() ? std::string() : it->second;
  }

 private:
  static constexpr std::size_t kMaxParticipants = 4096;
  static constexpr std::size_t kMaxSubjectBytes = 256;
  mutable std::mutex mutex_;
  std::map<std::string, std::string> subjects_;
};

/// What a Node shares with its writers and readers, so that either may be destroyed first.
struct NodeCore {
  NodeOptions options;
  /// Exclusive only while the participant is torn down; writes and entity deletions hold it
  /// shared.
  std::shared_mutex life;
  bool alive = false;   ///< guarded by life
  std::mutex entities;  ///< lazy creation below
  dds::DomainParticipant* participant = nullptr;
  dds::Publisher* publishers[2] = {nullptr, nullptr};  ///< [0] default, [1] robot partition
  dds::Subscriber* subscribers[2] = {nullptr, nullptr};
  std::map<TopicId, dds::Topic*> topics;
  SubjectBook subjects;   ///< participant listener; outlives the participant
  LinkResources link;     ///< what the link holds while the participant lives
  std::string self;       ///< this participant's GUID prefix

  Sender senderOf(const dds::InstanceHandle_t& writer) const {
    Sender s;
    s.participant = prefixHex(writer);
    if (!options.security_dir.empty()) {
      s.subject = subjects.subjectOf(s.participant);
    }
    return s;
  }

  std::string partition() const { return "robot." + options.robot_id; }

  void requireRobot(TopicId id) const {
    if (isPerRobot(id) && options.robot_id.empty()) {
      throw TransportError(std::string(topicName(id)) +
                           " is a per-robot topic: NodeOptions.robot_id must be set");
    }
  }

  /// Under `entities`.
  dds::Topic* topic(TopicId id, dds::TypeSupport type) {
    auto it = topics.find(id);
    if (it != topics.end()) {
      return it->second;
    }
    if (type.register_type(participant) != ReturnCode_t::RETCODE_OK) {
      throw TransportError(std::string("cannot register the type of ") + topicName(id));
    }
    dds::Topic* t =
        participant->create_topic(topicName(id), type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    if (t == nullptr) {
      throw TransportError(std::string("cannot create topic ") + topicName(id));
    }
    topics.emplace(id, t);
    return t;
  }

  /// Under `entities`.
  dds::Publisher* publisher(TopicId id) {
    const int k = isPerRobot(id) ? 1 : 0;
    if (publishers[k] == nullptr) {
      dds::PublisherQos q = dds::PUBLISHER_QOS_DEFAULT;
      if (k == 1) {
        q.partition().push_back(partition().c_str());
      }
      publishers[k] = participant->create_publisher(q);
      if (publishers[k] == nullptr) {
        throw TransportError("cannot create a DDS publisher");
      }
    }
    return publishers[k];
  }

  /// Under `entities`.
  dds::Subscriber* subscriber(TopicId id) {
    const int k = isPerRobot(id) ? 1 : 0;
    if (subscribers[k] == nullptr) {
      dds::SubscriberQos q = dds::SUBSCRIBER_QOS_DEFAULT;
      if (k == 1) {
        q.partition().push_back(partition().c_str());
      }
      subscribers[k] = participant->create_subscriber(q);
      if (subscribers[k] == nullptr) {
        throw TransportError("cannot create a DDS subscriber");
      }
    }
    return subscribers[k];
  }
};

/// Counts matched readers of a writer.
class WriterListener : public dds::DataWriterListener {
 public:
  void on_publication_matched(dds::DataWriter* /*writer*/,
                              const dds::PublicationMatchedStatus& status) override {
    matched_.store(status.current_count);
  }
  int matched() const { return matched_.load(); }

 private:
  std::atomic<int> matched_{0};
};

class WriterImpl {
 public:
  WriterImpl(std::shared_ptr<NodeCore> core, TopicId id) : core_(std::move(core)), id_(id) {}
  ~WriterImpl() {
    std::shared_lock<std::shared_mutex> lock(core_->life);
    if (core_->alive && writer_ != nullptr) {
      writer_->set_listener(nullptr);
      publisher_->delete_datawriter(writer_);
    }
  }
  WriterImpl(const WriterImpl&) = delete;
  WriterImpl& operator=(const WriterImpl&) = delete;

  void create(dds::TypeSupport type) {
    std::lock_guard<std::mutex> lock(core_->entities);
    dds::Topic* topic = core_->topic(id_, type);
    publisher_ = core_->publisher(id_);
    writer_ = publisher_->create_datawriter(topic, writerQos(id_), &listener_,
                                            dds::StatusMask::publication_matched());
    if (writer_ == nullptr) {
      throw TransportError(std::string("cannot create a writer on ") + topicName(id_));
    }
  }

  /// Never throws; false while the node is being destroyed or when Fast DDS refuses.
  bool write(void* sample) {
    std::shared_lock<std::shared_mutex> lock(core_->life, std::try_to_lock);
    if (!lock.owns_lock() || !core_->alive) {
      return false;
    }
    try {
      return writer_->write(sample);
    } catch (const std::exception& e) {
      transportLog().error("{}: write failed: {}", topicName(id_), e.what());
      return false;
    }
  }

  int matched() const { return listener_.matched(); }
  TopicId id() const { return id_; }

 private:
  std::shared_ptr<NodeCore> core_;
  TopicId id_;
  WriterListener listener_;
  dds::Publisher* publisher_ = nullptr;
  dds::DataWriter* writer_ = nullptr;
};

/// The type-independent part of a reader listener.
class ReaderListenerBase : public dds::DataReaderListener {
 public:
  int matched() const { return matched_.load(); }

 protected:
  std::atomic<int> matched_{0};
};

/// Takes every sample, converts, and calls the user; tracks robot instances for
/// on_instance_gone.
template <class M>
class ReaderListener : public ReaderListenerBase {
 public:
  using Idl = typename IdlOf<M>::Type;
  static constexpr bool kKeyed = std::is_same_v<M, RobotAnnouncement>;

  ReaderListener(const NodeCore* core, ReaderCallbacks<M> callbacks)
      : core_(core), callbacks_(std::move(callbacks)), topic_(topicName(TopicOf<M>::id)) {}

  void on_data_available(dds::DataReader* reader) override {
    Idl sample;
    dds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      // Nothing may escape to the Fast DDS thread (an exception there terminates the process):
      // the user callbacks are guarded by invokeUser, the conversion and bookkeeping here.
      try {
        deliver(sample, info);
      } catch (const std::exception& e) {
        transportLog().error("{}: dropped a sample: {}", topic_, e.what());
      }
    }
  }

  void on_subscription_matched(dds::DataReader* /*reader*/,
                               const dds::SubscriptionMatchedStatus& status) override {
    matched_.store(status.current_count);
    if (status.current_count_change < 0) {
      if (kKeyed) {
        goneWriter(status.last_publication_handle);
      }
      invokeUser(topic_, "on_writer_gone", callbacks_.on_writer_gone,
                 core_->senderOf(status.last_publication_handle));
    }
    invokeUser(topic_, "on_matched", callbacks_.on_matched, status.current_count);
  }

  void on_requested_deadline_missed(dds::DataReader* /*reader*/,
                                    const dds::RequestedDeadlineMissedStatus& /*s*/) override {
    invokeUser(topic_, "on_deadline_missed", callbacks_.on_deadline_missed);
  }

  void on_liveliness_changed(dds::DataReader* /*reader*/,
                             const dds::LivelinessChangedStatus& status) override {
    if (status.alive_count_change < 0) {
      if (kKeyed) {
        goneWriter(status.last_publication_handle);
      }
      invokeUser(topic_, "on_writer_gone", callbacks_.on_writer_gone,
                 core_->senderOf(status.last_publication_handle));
      invokeUser(topic_, "on_liveliness", callbacks_.on_liveliness, false);
    } else if (status.alive_count_change > 0) {
      invokeUser(topic_, "on_liveliness", callbacks_.on_liveliness, true);
    }
  }

 private:
  struct Instance {
    std::string robot_id;
    dds::InstanceHandle_t writer;
    bool alive = true;
  };

  void deliver(const Idl& sample, const dds::SampleInfo& info) {
    if (info.valid_data) {
      std::string why;
      if (!withinLimits(sample, &why)) {
        dropped(why);
        invokeUser(topic_, "on_rejected", callbacks_.on_rejected,
                   core_->senderOf(info.publication_handle), why);
        return;
      }
      M message;
      fromIdl(sample, &message);
      if constexpr (kKeyed) {
        seen(info.instance_handle, info.publication_handle, message.robot_id);
      }
      invokeUser(topic_, "on_data", callbacks_.on_data, message);
      if (callbacks_.on_sample) {
        invokeUser(topic_, "on_sample", callbacks_.on_sample, message,
                   core_->senderOf(info.publication_handle));
      }
    } else if (info.instance_state != dds::ALIVE_INSTANCE_STATE) {
      if constexpr (kKeyed) {
        goneInstance(info.instance_handle);
      }
    }
  }

  void dropped(const std::string& why) {
    const auto n = ++dropped_;
    if (n == 1 || n % 100 == 0) {
      transportLog().warn("{}: dropped a sample over the limits ({} so far): {}", topic_, n, why);
    }
  }

  void seen(const dds::InstanceHandle_t& instance, const dds::InstanceHandle_t& writer,
            const std::string& robot_id) {
    std::lock_guard<std::mutex> lock(mutex_);
    instances_[instance] = Instance{robot_id, writer, true};
  }

  void goneInstance(const dds::InstanceHandle_t& instance) {
    std::string robot_id;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      auto it = instances_.find(instance);
      if (it == instances_.end() || !it->second.alive) {
        return;
      }
      it->second.alive = false;
      robot_id = it->second.robot_id;
    }
    invokeUser(topic_, "on_instance_gone", callbacks_.on_instance_gone, robot_id);
  }

  void goneWriter(const dds::InstanceHandle_t& writer) {
    std::vector<std::string> gone;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (auto& [handle, instance] : instances_) {
        if (instance.alive && instance.writer == writer) {
          instance.alive = false;
          gone.push_back(instance.robot_id);
        }
      }
    }
    for (const auto& id : gone) {
      invokeUser(topic_, "on_instance_gone", callbacks_.on_instance_gone, id);
    }
  }

  const NodeCore* core_;  ///< outlives the listener (held by the ReaderImpl)
  ReaderCallbacks<M> callbacks_;
  const char* topic_;
  std::atomic<unsigned long> dropped_{0};
  std::mutex mutex_;
  std::map<dds::InstanceHandle_t, Instance> instances_;
};

class ReaderImpl {
 public:
  ReaderImpl(std::shared_ptr<NodeCore> core, TopicId id,
             std::unique_ptr<ReaderListenerBase> listener)
      : core_(std::move(core)), id_(id), listener_(std::move(listener)) {}
  ~ReaderImpl() {
    std::shared_lock<std::shared_mutex> lock(core_->life);
    if (core_->alive && reader_ != nullptr) {
      reader_->set_listener(nullptr);
      subscriber_->delete_datareader(reader_);
    }
  }
  ReaderImpl(const ReaderImpl&) = delete;
  ReaderImpl& operator=(const ReaderImpl&) = delete;

  void create(dds::TypeSupport type) {
    std::lock_guard<std::mutex> lock(core_->entities);
    dds::Topic* topic = core_->topic(id_, type);
    subscriber_ = core_->subscriber(id_);
    reader_ = subscriber_->create_datareader(topic, readerQos(id_), listener_.get(),
                                             dds::StatusMask::all());
    if (reader_ == nullptr) {
      throw TransportError(std::string("cannot create a reader on ") + topicName(id_));
    }
  }

  int matched() const { return listener_->matched(); }

 private:
  std::shared_ptr<NodeCore> core_;
  TopicId id_;
  std::unique_ptr<ReaderListenerBase> listener_;
  dds::Subscriber* subscriber_ = nullptr;
  dds::DataReader* reader_ = nullptr;
};

class NodeImpl {
 public:
  explicit NodeImpl(const NodeOptions& options) : core_(std::make_shared<NodeCore>()) {
    validate(options);
    fastdds::prepareProcess();
    core_->options = options;
    const dds::DomainParticipantQos qos = participantQos(options, &core_->link);  // may throw
    core_->participant = dds::DomainParticipantFactory::get_instance()->create_participant(
        static_cast<dds::DomainId_t>(options.domain_id), qos, &core_->subjects,
        dds::StatusMask::none());
    if (core_->participant == nullptr) {
      throw TransportError(
          "cannot create the DDS participant on domain " + std::to_string(options.domain_id) +
          (options.security_dir.empty()
               ? std::string()
               : " (were the security files of " + options.security_dir + " accepted?)") +
          linkHint(options));
    }
    core_->self = prefixHex(core_->participant->guid().guidPrefix);
    core_->alive = true;
  }

  ~NodeImpl() {
    std::unique_lock<std::shared_mutex> lock(core_->life);
    core_->alive = false;
    if (core_->participant != nullptr) {
      // Mandatory order: a participant left to the factory's static destructor crashes at
      // exit with security on, and leaves /dev/shm files behind.
      if (core_->participant->delete_contained_entities() != ReturnCode_t::RETCODE_OK ||
          dds::DomainParticipantFactory::get_instance()->delete_participant(core_->participant) !=
              ReturnCode_t::RETCODE_OK) {
        transportLog().error("domain {}: the DDS participant could not be deleted cleanly",
                             core_->options.domain_id);
      }
      core_->participant = nullptr;
    }
  }
  NodeImpl(const NodeImpl&) = delete;
  NodeImpl& operator=(const NodeImpl&) = delete;

  const NodeOptions& options() const { return core_->options; }
  const std::string& participantId() const { return core_->self; }

  template <class M>
  std::unique_ptr<WriterImpl> createWriter() {
    constexpr TopicId id = TopicOf<M>::id;
    core_->requireRobot(id);
    auto impl = std::make_unique<WriterImpl>(core_, id);
    impl->create(dds::TypeSupport(new typename PubSubOf<M>::Type()));
    return impl;
  }

  template <class M>
  std::unique_ptr<ReaderImpl> createReader(ReaderCallbacks<M> callbacks) {
    constexpr TopicId id = TopicOf<M>::id;
    core_->requireRobot(id);
    auto impl = std::make_unique<ReaderImpl>(
        core_, id, std::make_unique<ReaderListener<M>>(core_.get(), std::move(callbacks)));
    impl->create(dds::TypeSupport(new typename PubSubOf<M>::Type()));
    return impl;
  }

 private:
  std::shared_ptr<NodeCore> core_;
};

}  // namespace detail

// --- Writer<M>, Reader<M>, Node ---------------------------------------------------------------

template <class M>
Writer<M>::Writer(std::unique_ptr<detail::WriterImpl> impl) : impl_(std::move(impl)) {}

template <class M>
Writer<M>::~Writer() = default;

template <class M>
bool Writer<M>::write(const M& message) {
  try {
    typename detail::IdlOf<M>::Type sample;
    detail::toIdl(message, &sample);
    std::string why;
    if (!detail::withinLimits(sample, &why)) {
      detail::transportLog().warn("{}: refused to send an oversized sample: {}",
                                  topicName(TopicOf<M>::id), why);
      return false;
    }
    return impl_->write(&sample);
  } catch (const std::exception& e) {
    detail::transportLog().error("{}: write failed: {}", topicName(TopicOf<M>::id), e.what());
    return false;
  }
}

template <class M>
int Writer<M>::matchedReaders() const {
  return impl_->matched();
}

template <class M>
Reader<M>::Reader(std::unique_ptr<detail::ReaderImpl> impl) : impl_(std::move(impl)) {}

template <class M>
Reader<M>::~Reader() = default;

template <class M>
int Reader<M>::matchedWriters() const {
  return impl_->matched();
}

Node::Node(const NodeOptions& options) : impl_(std::make_unique<detail::NodeImpl>(options)) {}

Node::~Node() = default;

const NodeOptions& Node::options() const {
  return impl_->options();
}

std::string Node::participantId() const {
  return impl_->participantId();
}

template <class M>
std::unique_ptr<Writer<M>> Node::createWriter() {
  return std::make_unique<Writer<M>>(impl_->createWriter<M>());
}

template <class M>
std::unique_ptr<Reader<M>> Node::createReader(ReaderCallbacks<M> callbacks) {
  return std::make_unique<Reader<M>>(impl_->createReader<M>(std::move(callbacks)));
}

#define CLICKGO_INSTANTIATE(Message)                                       \
  template class Writer<Message>;                                          \
  template class Reader<Message>;                                          \
  template std::unique_ptr<Writer<Message>> Node::createWriter<Message>(); \
  template std::unique_ptr<Reader<Message>> Node::createReader<Message>(ReaderCallbacks<Message>)

CLICKGO_INSTANTIATE(RobotAnnouncement);
CLICKGO_INSTANTIATE(VideoFrame);
CLICKGO_INSTANTIATE(RobotDescription);
CLICKGO_INSTANTIATE(Odometry);
CLICKGO_INSTANTIATE(Scan);
CLICKGO_INSTANTIATE(NavStatus);
CLICKGO_INSTANTIATE(Path);
CLICKGO_INSTANTIATE(CmdVelocity);
CLICKGO_INSTANTIATE(CmdGoal);
CLICKGO_INSTANTIATE(CmdControl);
CLICKGO_INSTANTIATE(Heartbeat);
CLICKGO_INSTANTIATE(LinkReport);
#undef CLICKGO_INSTANTIATE

}  // namespace clickgo::transport
