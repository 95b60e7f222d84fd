#pragma once
/// @file qos.hpp
/// @brief Internal: the QoS of every ClickGo stream (SPEC §5) and of the participant.

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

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
};

/// @brief True for the topics that live in the per-robot partition.
bool isPerRobot(TopicId id);

/// @brief The writer QoS of a topic.
eprosima::fastdds::dds::DataWriterQos writerQos(TopicId id);
/// @brief The reader QoS of a topic (always matched by writerQos of the same topic).
eprosima::fastdds::dds::DataReaderQos readerQos(TopicId id);
/// @brief Participant QoS: name, lease, transports, security. Throws TransportError when a
/// security file is missing.
eprosima::fastdds::dds::DomainParticipantQos participantQos(const NodeOptions& options);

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
