/// @file wan_qos.cpp
/// @brief The participant QoS of a link profile other than the LAN default (link_profile.hpp):
/// the TCP transport (with TLS) and discovery through servers.
///
/// Fast DDS 2.9.1 facts this relies on (TCPTransportInterface.cpp, RTCPMessageManager.cpp):
/// - A TCP locator has a physical port (the socket) and a logical port (the RTPS "port"
///   multiplexed on it). A listening ClickGo node answers discovery on the logical port of
///   participant 0 of its domain whatever its participant id, so its peers need no more than
///   "host:listen_port".
/// - A server tells its clients apart by the locator each announces when it connects: its
///   local address and its listening port, or the process id when it has none. Two
///   client-only participants of one process (the console has two) would announce the same
///   and the server would send the first one's traffic down the second one's connection
///   (fixed upstream in 2.13, "TCP unique client announced local port", the same way). So a
///   client-only node holds a TCP port the system picks (bound, never listening) and gives it
///   to Fast DDS as its listening port: Fast DDS fails to bind it (an error it logs, silenced
///   here), does not listen, and announces that port, unique. A node that really listened
///   would be connected back to by its peers, and Fast DDS 2.9.1 confuses two connections
///   between the same pair (measured: data one way only, heap corruption).
/// - maxMessageSize is at most 65500 on TCP: larger samples go as RTPS fragments.

#include <arpa/inet.h>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/TCPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <netdb.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <memory>
#include <string>

#include "clickgo/fastdds/process.hpp"
#include "qos.hpp"

namespace clickgo::transport::detail {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastdds::rtps;
using eprosima::fastrtps::rtps::DiscoveryProtocol_t;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;

namespace {

using Ipv4 = std::array<unsigned char, 4>;

std::string where(const LinkProfile& p, const std::string& key) {
  return "link profile" + (p.source.empty() ? std::string() : " " + p.source) + ": " + key + ": ";
}

/// The IPv4 address of host (a literal or a name, resolved now).
Ipv4 resolve(const LinkProfile& p, const std::string& key, const std::string& host) {
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  const int rc = ::getaddrinfo(host.c_str(), nullptr, &hints, &found);
  if (rc != 0 || found == nullptr) {
    throw TransportError(where(p, key) + "cannot resolve '" + host + "' to an IPv4 address (" +
                         ::gai_strerror(rc) + ")");
  }
  Ipv4 out{};
  const auto* in = reinterpret_cast<const sockaddr_in*>(found->ai_addr);
  std::memcpy(out.data(), &in->sin_addr, 4);
  ::freeaddrinfo(found);
  return out;
}

Locator_t locatorOf(int kind, const Ipv4& ip, int port) {
  Locator_t l;
  l.kind = kind;
  IPLocator::setIPv4(l, ip[0], ip[1], ip[2], ip[3]);
  IPLocator::setPhysicalPort(l, static_cast<uint16_t>(port));
  return l;
}

Locator_t tcpLocator(const Ipv4& ip, int port, uint16_t logical_port) {
  Locator_t l = locatorOf(LOCATOR_KIND_TCPv4, ip, port);
  IPLocator::setLogicalPort(l, logical_port);
  return l;
}

/// The logical port a listening node answers discovery on: participant 0's of the domain.
uint16_t discoveryLogicalPort(const dds::DomainParticipantQos& pq, int domain_id) {
  return static_cast<uint16_t>(
      pq.wire_protocol().port.getUnicastPort(static_cast<uint32_t>(domain_id), 0));
}

/// Binds a TCP socket to address:port (SO_REUSEADDR, as Fast DDS's acceptor does) and closes
/// it; returns the port bound (the system's pick when port is 0), or -1 with errno kept.
int probeTcpPort(const Ipv4& address, int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) {
    return -1;
  }
  const int one = 1;
  ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  std::memcpy(&a.sin_addr, address.data(), 4);
  int result = -1;
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) == 0) {
    socklen_t len = sizeof a;
    if (::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0) {
      result = ntohs(a.sin_port);
    }
  }
  const int saved = errno;
  ::close(fd);
  errno = saved;
  return result;
}

/// A TCP socket bound to a free port of every address, without SO_REUSEADDR, so that
/// nothing else can bind that port while it is open; -1 (errno kept) on failure.
int reservePort(int* port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    return -1;
  }
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_ANY);
  socklen_t len = sizeof a;
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0 ||
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) != 0) {
    const int saved = errno;
    ::close(fd);
    errno = saved;
    return -1;
  }
  *port = ntohs(a.sin_port);
  return fd;
}

void addTls(const TlsLinkOptions& s, rtps::TCPv4TransportDescriptor* tcp) {
  using Tls = rtps::TCPTransportDescriptor::TLSConfig;
  tcp->apply_security = true;
  Tls& c = tcp->tls_config;
  c.verify_file = s.ca_file;
  c.cert_chain_file = s.cert_file;
  c.private_key_file = s.key_file;
  c.server_name = s.server_name;
  // Fast DDS 2.9.1 applies one verify flag (the first set) to the sockets it connects.
  c.verify_mode = s.verify_peer ? Tls::VERIFY_PEER : Tls::VERIFY_NONE;
  c.handshake_role = Tls::DEFAULT;  // client when connecting, server when accepting
  for (const auto option : {Tls::DEFAULT_WORKAROUNDS, Tls::NO_COMPRESSION, Tls::NO_SSLV2,
                            Tls::NO_SSLV3, Tls::NO_TLSV1, Tls::NO_TLSV1_1, Tls::SINGLE_DH_USE}) {
    c.add_option(option);
  }
}

}  // namespace

LinkResources::~LinkResources() {
  if (fd_ >= 0) {
    ::close(fd_);
  }
  if (!expected_error_.empty()) {
    fastdds::forgetFastDdsError(expected_error_);
  }
}

void LinkResources::holdPort(int fd, int port) {
  fd_ = fd;
  // TCPTransportInterface::create_acceptor_socket's message for the port held here.
  expected_error_ = "TCPTransport Error binding at port: (" + std::to_string(port) + ")";
  fastdds::expectFastDdsError(expected_error_);
}

void addTcpTransport(const NodeOptions& options, LinkResources* resources,
                     dds::DomainParticipantQos* pq) {
  const LinkProfile& p = options.link;
  const TcpLinkOptions& t = p.tcp;
  auto tcp = std::make_shared<rtps::TCPv4TransportDescriptor>();
  tcp->sendBufferSize = TransportSizes::kTcpSocketBufferBytes;
  tcp->receiveBufferSize = TransportSizes::kTcpSocketBufferBytes;
  tcp->enable_tcp_nodelay = t.nodelay;
  const Ipv4 any{0, 0, 0, 0};
  const Ipv4 loopback{127, 0, 0, 1};
  const Ipv4& bind_address = options.loopback_only ? loopback : any;
  if (options.loopback_only) {
    tcp->interfaceWhiteList = {"127.0.0.1"};
  }
  if (!t.wan_address.empty()) {
    tcp->set_WAN_address(t.wan_address);
  }
  if (p.tls.enabled) {
    addTls(p.tls, tcp.get());
  }

  const uint16_t logical = discoveryLogicalPort(*pq, options.domain_id);
  if (t.listen_port > 0) {
    // Fast DDS logs a failed bind and goes on without listening: say it clearly instead.
    if (probeTcpPort(bind_address, t.listen_port) < 0) {
      throw TransportError(where(p, "link.tcp.listen_port") + "cannot listen on TCP port " +
                           std::to_string(t.listen_port) + ": " + std::strerror(errno));
    }
    tcp->add_listener_port(static_cast<uint16_t>(t.listen_port));
    // Peers are told the public port when a port forward maps another one to listen_port;
    // a TCP input channel is a logical port, so only the announced locators change.
    const int announced = t.wan_port > 0 ? t.wan_port : t.listen_port;
    pq->wire_protocol().builtin.metatrafficUnicastLocatorList.push_back(
        tcpLocator(bind_address, announced, logical));
    if (announced != t.listen_port) {
      // Logical port 0: Fast DDS fills in this participant's user-data port.
      pq->wire_protocol().default_unicast_locator_list.push_back(
          tcpLocator(bind_address, announced, 0));
    }
  } else {
    int port = 0;
    const int fd = reservePort(&port);  // see the file comment
    if (fd < 0) {
      throw TransportError(where(p, "link.tcp") + "no free TCP port: " + std::strerror(errno));
    }
    resources->holdPort(fd, port);
    tcp->add_listener_port(static_cast<uint16_t>(port));
  }
  for (std::size_t i = 0; i < t.peers.size(); ++i) {
    const std::string key = "link.tcp.peers[" + std::to_string(i) + "]";
    pq->wire_protocol().builtin.initialPeersList.push_back(
        tcpLocator(resolve(p, key, t.peers[i].host), t.peers[i].port, logical));
  }
  pq->transport().use_builtin_transports = false;
  pq->transport().user_transports = {tcp};
}

void addDiscovery(const NodeOptions& options, dds::DomainParticipantQos* pq) {
  const LinkProfile& p = options.link;
  const DiscoveryLinkOptions& d = p.discovery;
  if (d.mode == DiscoveryMode::simple) {
    return;
  }
  const bool tcp = p.transport == LinkTransport::tcp;
  auto& config = pq->wire_protocol().builtin.discovery_config;
  const uint16_t logical = discoveryLogicalPort(*pq, options.domain_id);
  if (d.mode == DiscoveryMode::client) {
    config.discoveryProtocol = DiscoveryProtocol_t::CLIENT;
    for (std::size_t i = 0; i < d.servers.size(); ++i) {
      const std::string key = "link.discovery.servers[" + std::to_string(i) + "]";
      rtps::RemoteServerAttributes server;
      if (!rtps::get_server_client_default_guidPrefix(d.server_id + static_cast<int>(i),
                                                      server.guidPrefix)) {
        throw TransportError(where(p, key) + "no server prefix for id " +
                             std::to_string(d.server_id + static_cast<int>(i)));
      }
      const Ipv4 ip = resolve(p, key, d.servers[i].host);
      server.metatrafficUnicastLocatorList.push_back(
          tcp ? tcpLocator(ip, d.servers[i].port, logical)
              : locatorOf(LOCATOR_KIND_UDPv4, ip, d.servers[i].port));
      config.m_DiscoveryServers.push_back(server);
    }
    return;
  }
  config.discoveryProtocol = DiscoveryProtocol_t::SERVER;
  if (!rtps::get_server_client_default_guidPrefix(d.server_id, pq->wire_protocol().prefix)) {
    throw TransportError(where(p, "link.discovery.server_id") + "no server prefix for id " +
                         std::to_string(d.server_id));
  }
  if (!tcp) {  // over tcp, addTcpTransport set the listening locator
    pq->wire_protocol().builtin.metatrafficUnicastLocatorList.push_back(locatorOf(
        LOCATOR_KIND_UDPv4, resolve(p, "link.discovery.listen", d.listen.host), d.listen.port));
  }
}

std::string linkHint(const NodeOptions& options) {
  const LinkProfile& p = options.link;
  if (p.isLanDefault()) {
    return {};
  }
  std::string hint = " (link " + std::string(linkTransportName(p.transport)) + ", discovery " +
                     discoveryModeName(p.discovery.mode);
  if (!p.source.empty()) {
    hint += ", profile " + p.source;
  }
  if (p.tls.enabled) {
    hint += "; are the TLS files valid PEM, the key that of the certificate?";
  }
  return hint + ")";
}

}  // namespace clickgo::transport::detail
