#pragma once
/// @file qos.hpp
/// @brief Internal: the QoS of every ClickGo stream (docs/CONTRACT.md §DDS topics and QoS)
/// and of the participant.

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <string>

#include "clickgo/transport/node.hpp"

namespace clickgo::transport::detail {

/// @brief Fixed timing figures of the streams (seconds).
struct StreamTiming {
  static constexpr double kCmdVelocityDeadlineS = 0.2;
  static constexpr double kCmdVelocityLeaseS = 0.5;
  static constexpr double kCmdVelocityAnnounceS = 0.15;
  static constexpr double kRobotsLeaseS = 1.0;
  static constexpr double kRobotsAnnounceS = 0.3;
  static constexpr double kReliableHeartbeatS = 0.1;
};

/// @brief Shared-memory transport sizes: a 300 KB JPEG must travel unfragmented.
struct TransportSizes {
  static constexpr unsigned kShmSegmentBytes = 8u << 20;
  static constexpr unsigned kShmMaxMessageBytes = 1u << 20;
  static constexpr unsigned kUdpSocketBufferBytes = 4u << 20;
  /// TCP sockets (link profile tcp): a video frame is ~100 KB, the link may be slow.
  static constexpr unsigned kTcpSocketBufferBytes = 4u << 20;
};

/// @brief What a link keeps for as long as its participant lives (wan_qos.cpp): the TCP port
/// a client-only node announces, held so that no other socket takes it.
class LinkResources {
 public:
  LinkResources() = default;
  ~LinkResources();
  LinkResources(const LinkResources&) = delete;
  LinkResources& operator=(const LinkResources&) = delete;
  /// Takes fd (bound to port, never listening) and silences Fast DDS's error about it.
  void holdPort(int fd, int port);

 private:
  int fd_ = -1;
  std::string expected_error_;
};

/// @brief True for the topics that live in the per-robot partition.
bool isPerRobot(TopicId id);

/// @brief The writer QoS of a topic.
eprosima::fastdds::dds::DataWriterQos writerQos(TopicId id);
/// @brief The reader QoS of a topic (always matched by writerQos of the same topic).
eprosima::fastdds::dds::DataReaderQos readerQos(TopicId id);
/// @brief Participant QoS: name, lease, transports, security. Throws TransportError when a
/// security file is missing or the link profile does not hold. `resources` must outlive the
/// participant.
eprosima::fastdds::dds::DomainParticipantQos participantQos(const NodeOptions& options,
                                                            LinkResources* resources);

/// @brief wan_qos.cpp: replaces the transports with TCP (and TLS) as options.link says.
/// Throws TransportError naming the profile key (name not resolved, port in use).
void addTcpTransport(const NodeOptions& options, LinkResources* resources,
                     eprosima::fastdds::dds::DomainParticipantQos* pq);
/// @brief wan_qos.cpp: discovery client or server as options.link says (nothing for simple).
void addDiscovery(const NodeOptions& options, eprosima::fastdds::dds::DomainParticipantQos* pq);
/// @brief wan_qos.cpp: " (link tcp, discovery simple, profile FILE...)" for the message of a
/// participant that could not be made; empty for the LAN default.
std::string linkHint(const NodeOptions& options);

/// @brief The six file names the security directory must hold (see docs/SECURITY.md).
struct SecurityFiles {
  static constexpr const char* kIdentityCa = "identity_ca.pem";
  static constexpr const char* kCertificate = "cert.pem";
  static constexpr const char* kPrivateKey = "key.pem";
  static constexpr const char* kPermissionsCa = "permissions_ca.pem";
  static constexpr const char* kGovernance = "governance.p7s";
  static constexpr const char* kPermissions = "permissions.p7s";
};

}  // namespace clickgo::transport::detail
