/// @file qos.cpp
/// @brief The QoS of every ClickGo stream, in one place (docs/CONTRACT.md
/// §DDS topics and QoS, resources/qos/README.md, notes/fastdds.md §2).
///
/// Matching rules to keep in mind: the writer's durability must be >= the reader's, its
/// deadline period <= the reader's and its liveliness lease <= the reader's. Every pair below
/// uses the same figures on both sides.

#include "qos.hpp"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>

#include <filesystem>
#include <memory>
#include <string>

namespace clickgo::transport::detail {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::Duration_t;

namespace {

/// Everything a stream's writer and reader have in common.
struct StreamQos {
  bool reliable = false;
  bool transient_local = false;
  int depth_writer = 1;
  int depth_reader = 1;
  double deadline_s = 0.0;      ///< 0 = none
  double lease_s = 0.0;         ///< automatic liveliness lease, 0 = infinite
  double announcement_s = 0.0;  ///< writer liveliness assertion period
  double heartbeat_s = 0.0;     ///< reliable writer heartbeat period, 0 = Fast DDS default
  /// Samples bounded large (video 4 MB, scan, path): allocate as needed and reuse, instead of
  /// preallocating the bound for every history slot.
  bool large = false;
};

/// Writers a reader matches at most: each console or agent has one per topic, so this is
/// far above any real setup and stops a peer that creates writers by the thousand.
constexpr int kMaxMatchedWriters = 32;
constexpr int kMaxRobotInstances = 256;  ///< robots announced on one domain

StreamQos streamQos(TopicId id) {
  StreamQos q;
  switch (id) {
    case TopicId::robots:
      q.reliable = true;
      q.transient_local = true;
      q.lease_s = StreamTiming::kRobotsLeaseS;
      q.announcement_s = StreamTiming::kRobotsAnnounceS;
      break;
    case TopicId::video:
      q.large = true;  // best effort, keep last 1: a late frame is worthless
      break;
    case TopicId::robot_description:
      q.reliable = true;
      q.transient_local = true;
      break;
    case TopicId::odometry:
      q.depth_reader = 5;
      break;
    case TopicId::scan:
      q.depth_reader = 2;
      q.large = true;
      break;
    case TopicId::nav_status:
      // A late joiner gets the current state only; a live reader keeps a short queue so
      // fast transitions (aligning -> arrived) are not coalesced on its side.
      q.reliable = true;
      q.transient_local = true;
      q.depth_reader = 10;
      break;
    case TopicId::path:
      q.reliable = true;
      q.transient_local = true;
      q.large = true;
      break;
    case TopicId::cmd_velocity:
      q.reliable = true;
      q.deadline_s = StreamTiming::kCmdVelocityDeadlineS;
      q.lease_s = StreamTiming::kCmdVelocityLeaseS;
      q.announcement_s = StreamTiming::kCmdVelocityAnnounceS;
      q.heartbeat_s = StreamTiming::kReliableHeartbeatS;
      break;
    case TopicId::cmd_goal:
      // Volatile: a command is never replayed to an agent that joins late.
      q.reliable = true;
      q.depth_writer = 16;
      q.depth_reader = 16;
      q.heartbeat_s = StreamTiming::kReliableHeartbeatS;
      break;
    case TopicId::cmd_control:
      q.reliable = true;
      q.depth_writer = 32;
      q.depth_reader = 32;
      q.heartbeat_s = StreamTiming::kReliableHeartbeatS;
      break;
    case TopicId::heartbeat:
      q.depth_reader = 4;
      break;
    case TopicId::link_report:
      q.depth_reader = 4;  // best effort: a lost report is replaced by the next one
      break;
  }
  return q;
}

template <class Qos>
void applyCommon(const StreamQos& s, int depth, Qos* q) {
  q->reliability().kind =
      s.reliable ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS;
  q->durability().kind =
      s.transient_local ? dds::TRANSIENT_LOCAL_DURABILITY_QOS : dds::VOLATILE_DURABILITY_QOS;
  q->history().kind = dds::KEEP_LAST_HISTORY_QOS;
  q->history().depth = depth;
  if (s.deadline_s > 0.0) {
    q->deadline().period = Duration_t(s.deadline_s);
  }
  if (s.lease_s > 0.0) {
    q->liveliness().kind = dds::AUTOMATIC_LIVELINESS_QOS;
    q->liveliness().lease_duration = Duration_t(s.lease_s);
    q->liveliness().announcement_period = Duration_t(s.announcement_s);
  }
  // Data-sharing needs bounded, unkeyed types; turn it off so every stream takes the same,
  // configured path (SHM or UDP) and leaves no fast_datasharing_* files behind.
  q->data_sharing().off();
  if (s.large) {
    q->endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  }
}

std::string requireFile(const std::filesystem::path& dir, const char* name) {
  const std::filesystem::path path = dir / name;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw TransportError("DDS security: missing file " + path.string() + " (security_dir needs " +
                         name + ", see docs/SECURITY.md)");
  }
  return "file://" + std::filesystem::absolute(path).string();
}

void addSecurity(const std::string& security_dir, dds::DomainParticipantQos* pq) {
  const std::filesystem::path dir(security_dir);
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    throw TransportError("DDS security: security_dir " + security_dir + " is not a directory");
  }
  auto& props = pq->properties().properties();
  auto add = [&props](const std::string& name, const std::string& value) {
    props.emplace_back(name, value);
  };
  const std::string pki = "dds.sec.auth.builtin.PKI-DH.";
  const std::string acc = "dds.sec.access.builtin.Access-Permissions.";
  add("dds.sec.auth.plugin", "builtin.PKI-DH");
  add(pki + "identity_ca", requireFile(dir, SecurityFiles::kIdentityCa));
  add(pki + "identity_certificate", requireFile(dir, SecurityFiles::kCertificate));
  add(pki + "private_key", requireFile(dir, SecurityFiles::kPrivateKey));
  add("dds.sec.access.plugin", "builtin.Access-Permissions");
  add(acc + "permissions_ca", requireFile(dir, SecurityFiles::kPermissionsCa));
  add(acc + "governance", requireFile(dir, SecurityFiles::kGovernance));
  add(acc + "permissions", requireFile(dir, SecurityFiles::kPermissions));
  add("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

/// UDP + shared memory, multicast discovery: the LAN link of before (link udp).
void addLanTransports(const NodeOptions& options, dds::DomainParticipantQos* pq) {
  namespace rtps = eprosima::fastdds::rtps;
  pq->transport().use_builtin_transports = false;
  auto shm = std::make_shared<rtps::SharedMemTransportDescriptor>();
  shm->segment_size(TransportSizes::kShmSegmentBytes);
  shm->max_message_size(TransportSizes::kShmMaxMessageBytes);
  auto udp = std::make_shared<rtps::UDPv4TransportDescriptor>();
  // Capped by net.core.{r,w}mem_max; large video frames need more than the 212 KB default.
  udp->sendBufferSize = TransportSizes::kUdpSocketBufferBytes;
  udp->receiveBufferSize = TransportSizes::kUdpSocketBufferBytes;
  if (options.loopback_only) {
    udp->interfaceWhiteList = {"127.0.0.1"};
  }
  if (options.shared_memory) {
    pq->transport().user_transports = {shm, udp};  // UDP is still needed for discovery
  } else {
    pq->transport().user_transports = {udp};
  }
}

}  // namespace

bool isPerRobot(TopicId id) {
  return id != TopicId::robots;
}

dds::DataWriterQos writerQos(TopicId id) {
  const StreamQos s = streamQos(id);
  dds::DataWriterQos q = dds::DATAWRITER_QOS_DEFAULT;
  applyCommon(s, s.depth_writer, &q);
  q.publish_mode().kind = dds::SYNCHRONOUS_PUBLISH_MODE;
  if (s.reliable && s.heartbeat_s > 0.0) {
    q.reliable_writer_qos().times.heartbeatPeriod = Duration_t(s.heartbeat_s);
  }
  return q;
}

dds::DataReaderQos readerQos(TopicId id) {
  const StreamQos s = streamQos(id);
  dds::DataReaderQos q = dds::DATAREADER_QOS_DEFAULT;
  applyCommon(s, s.depth_reader, &q);
  // Resource limits: a bounded history whatever the peers send, and a bounded number of
  // matched writers (a flood of writers cannot grow the reader without limit).
  // A reliable reader also holds a sample that arrived after a missing one until the writer
  // fills or gives up the gap: with room for only `depth` samples, a keep-last-1 reader whose
  // writer writes faster than the round trip never got past a lost first sample (measured
  // over TCP with 50 ms of round trip: cmd_velocity at 20 Hz never arrived). Twice the depth.
  const bool keyed = id == TopicId::robots;
  const int per_instance = s.reliable ? 2 * s.depth_reader : s.depth_reader;
  q.resource_limits().max_instances = keyed ? kMaxRobotInstances : 1;
  q.resource_limits().max_samples_per_instance = per_instance;
  q.resource_limits().max_samples = (keyed ? kMaxRobotInstances : 1) * per_instance;
  q.resource_limits().allocated_samples = s.depth_reader;
  q.reader_resource_limits().matched_publisher_allocation =
      eprosima::fastrtps::ResourceLimitedContainerConfig(1u, kMaxMatchedWriters, 1u);
  return q;
}

dds::DomainParticipantQos participantQos(const NodeOptions& options, LinkResources* resources) {
  dds::DomainParticipantQos pq = dds::PARTICIPANT_QOS_DEFAULT;
  pq.name(options.participant_name);
  auto& discovery = pq.wire_protocol().builtin.discovery_config;
  discovery.leaseDuration = Duration_t(options.lease_duration_s);
  discovery.leaseDuration_announcementperiod = Duration_t(options.lease_duration_s / 3.0);

  checkLinkProfile(options.link);  // a profile made in code is checked like a file
  if (options.link.transport == LinkTransport::tcp) {
    addTcpTransport(options, resources, &pq);  // wan_qos.cpp
  } else {
    addLanTransports(options, &pq);
  }
  addDiscovery(options, &pq);

  if (!options.security_dir.empty()) {
    addSecurity(options.security_dir, &pq);
  }
  return pq;
}

}  // namespace clickgo::transport::detail
