#pragma once
/// @file link_profile.hpp
/// @brief The link profile: which transport and discovery a Node uses (LAN or internet).
///
/// The default LinkProfile is the LAN link of before: UDP + shared memory, multicast
/// discovery. A profile file selects a WAN link instead. Format (YAML; every key but
/// `link.transport` is optional; an unknown key or a bad value is refused with a
/// core::ConfigError naming the file and the dotted key; relative file names are relative to
/// the profile's directory):
///
///     link:
///       transport: tcp            # udp (LAN: UDP + shared memory) | tcp (TCP only)
///       tcp:                      # only with transport tcp
///         listen_port: 7700       # 1..65535: accept connections there; 0 or absent: client
///         wan_address: ""         # public IPv4 to announce (port forward); needs listen_port
///         wan_port: 0             # public port when the forward maps another one to
///                                 # listen_port (0 or absent: listen_port); needs listen_port
///         peers: ["192.0.2.10:7700"]  # "host:port" to connect to (IPv4 or a DNS name)
///         nodelay: true           # TCP_NODELAY (default true)
///       tls:                      # only with transport tcp: TLS on every connection
///         ca_file: ca.pem         # CA the peers' certificates must chain to
///         cert_file: node.pem     # this node's certificate (chain), PEM
///         key_file: node.key      # its private key, PEM, unencrypted
///         verify_peer: true       # check the certificate of the node connected to
///         server_name: ""         # SNI sent when connecting (not checked, see below)
///       discovery:
///         mode: simple            # simple | client (of discovery servers) | server
///         servers: ["192.0.2.10:11811"]  # client: the servers, "host:port"
///         server_id: 0            # server: this node's id; client: the id of servers[0]
///                                 # (servers[i] has id server_id + i), 0..255
///         listen: "0.0.0.0:11811" # server with transport udp: where it listens
///
/// What each combination does (Fast DDS 2.9.1; tests/transport/test_link*.cpp):
///
/// - **udp, simple**: the LAN default. **udp, client**: discovery goes to the servers (e.g.
///   `fast-discovery-server -i N -l IP -p PORT`: server_id N, servers ["IP:PORT"]) by UDP
///   unicast instead of multicast; data then goes directly between the participants (UDP or
///   shared memory), so they must reach each other's UDP ports (a LAN, a VPN). **udp,
///   server**: this node is the discovery server (prefix of id server_id, UDP on `listen`).
///   Fast DDS also honours ROS_DISCOVERY_SERVER for udp simple (it makes the node a client).
/// - **tcp**: TCP only (no UDP, no multicast, no shared memory; loopback_only = 127.0.0.1).
///   A node with listen_port accepts connections; a node without it (a "client", e.g. a
///   console behind NAT) only connects out, to its peers, and everything flows both ways on
///   that connection. The listening node needs no peers: it learns its clients when they
///   connect. It answers discovery on a fixed logical port (participant 0's of the domain),
///   so "host:port" is all a peer needs. Behind a port forward, set wan_address (and wan_port
///   if the public port differs): a client connects to what the listening node announces, so
///   an announced address it cannot reach is a link that never carries data. Large samples
///   go as RTPS fragments of < 64 KB (TCP's limit in Fast DDS) over 4 MB socket buffers
///   (capped by net.core.{r,w}mem_max).
///   **tcp, client**: the servers are ClickGo nodes in mode server ("host:listen_port");
///   peers are not used. A server only introduces its clients, who then connect to each
///   other directly, and Fast DDS 2.9.1 confuses two nodes that both listen and connect to
///   each other (measured: data one way only, a heap corruption at exit): the set-up that
///   works is the robot as the listening **tcp, server** of client-only consoles.
/// - **tls**: every TCP connection is TLS (OpenSSL 3). The node connecting checks the
///   certificate of the node it connects to against ca_file when verify_peer is true (chain
///   only: no host name check, server_name is only sent as SNI; a failed check makes Fast
///   DDS sleep 5 s before it tries again). The listening node does NOT check the nodes that
///   connect to it: Fast DDS 2.9.1 never asks for a client certificate, whatever verify_peer
///   says (test TlsLink.TheListenerDoesNotCheckClientCertificates). TLS gives privacy and
///   authenticates the listening node; to keep unknown clients out use DDS Security
///   (NodeOptions::security_dir, docs/SECURITY.md), which works on top of TCP and TLS.
///   A listening node needs cert_file and key_file; verify_peer true needs ca_file.
///
/// Link loss. Fast DDS 2.9.1 sends no TCP keep-alive (its timer is never started; hence no
/// keepalive_s key): a dead link is seen by the DDS leases as on the LAN: cmd_velocity
/// liveliness lost 0.48 s after the link died (relay frozen), robots 1 s, the participant
/// lease (2 s for the agent), and the agent's 0.4 s heartbeat link. A link that comes back
/// before TCP gives up carries data again at once. While it is dead nothing blocked write()
/// in 12 s at 3 MB/s of video (the peer is dropped after its lease and the 4 MB buffers take
/// the rest), but Fast DDS writes to TCP with a blocking send: a link slower than what is
/// written fills the buffers and then every write() of the node waits for the link
/// (measured: 3 MB/s of video into 1 MB/s, write() took up to 0.24 s after 5.7 s), the
/// agent's control loop included. Keep the video well within the robot's uplink.
///
/// Known Fast DDS 2.9.1 TCP defects (fixed upstream in 2.13/2.14), and what this code does:
/// - Two client-only participants of one process announce the same port (the process id) and
///   the server mixes up their connections: a client-only node here holds a port of its own
///   (bound, never listening) and gives it to Fast DDS as its announced port (wan_qos.cpp).
/// - A client's handshake races itself when the answer comes back before it has registered
///   its first logical port, and one racing the other way leaves a logical port unopened:
///   the connection then never carries data. Seen on loopback only (~15% of connections to
///   a running listener, direct); not seen with 25 ms of latency each way, nor when the
///   client starts before its listener (it then redials, race-free). A LAN or the internet
///   has more latency than loopback; if a node ever stays silent, make it again.
/// - After a connection reset (NAT rebinding, an address change) the client redials but the
///   listening side keeps sending on the dead connection: the client node stays deaf until
///   it is made again (measured: a new client node gets data 0.5-1.2 s after it is made).
///
/// Two peers both behind NAT (no port forward on either side) cannot reach each other with
/// this profile alone: a TCP connection needs one side that accepts it, and a discovery server
/// carries no data. clickgo-relay (shared/tools/relay) on a reachable host is the side both
/// dial out to: it forwards the ClickGo topics between them (docs/LINK.md).

#include <string>
#include <vector>

namespace clickgo::transport {

enum class LinkTransport { udp, tcp };
enum class DiscoveryMode { simple, client, server };

/// "host:port": an IPv4 address or a DNS name (resolved when the Node is made).
struct LinkEndpoint {
  std::string host;
  int port = 0;
  std::string text() const { return host + ":" + std::to_string(port); }
};

struct TcpLinkOptions {
  int listen_port = 0;              ///< 0: client only (connects out to its peers)
  std::string wan_address;          ///< announced public IPv4 (needs listen_port), empty = none
  int wan_port = 0;                 ///< announced public port (needs listen_port), 0 = listen_port
  std::vector<LinkEndpoint> peers;  ///< whom to connect to
  bool nodelay = true;              ///< TCP_NODELAY
};

struct TlsLinkOptions {
  bool enabled = false;
  std::string ca_file;    ///< absolute once loaded
  std::string cert_file;  ///< absolute once loaded
  std::string key_file;   ///< absolute once loaded
  bool verify_peer = true;
  std::string server_name;  ///< SNI only
};

struct DiscoveryLinkOptions {
  DiscoveryMode mode = DiscoveryMode::simple;
  std::vector<LinkEndpoint> servers;  ///< client: servers[i] has id server_id + i
  int server_id = 0;                  ///< 0..255, the fast-discovery-server -i id
  LinkEndpoint listen;                ///< server over udp
};

struct LinkProfile {
  LinkTransport transport = LinkTransport::udp;
  TcpLinkOptions tcp;
  TlsLinkOptions tls;
  DiscoveryLinkOptions discovery;
  std::string source;  ///< the file it was read from (messages); empty when made in code

  /// The LAN default (udp, simple discovery): the Node's transports of before.
  bool isLanDefault() const {
    return transport == LinkTransport::udp && discovery.mode == DiscoveryMode::simple;
  }
};

/// @brief Reads and checks a link profile file (format above). Throws core::ConfigError naming
/// the file and the key: missing or unreadable file, YAML errors, an unknown key, a bad value
/// (ports 1..65535, addresses "host:port", IPv4 wan_address, server_id 0..255), a TLS file that
/// does not exist or cannot be read, and keys that do not fit together (tcp or tls with udp,
/// tls without a certificate on a listening node, client without servers, ...).
LinkProfile loadLinkProfile(const std::string& path);

/// @brief The same checks on a profile made in code (relative files against the current
/// directory). Throws TransportError naming the key.
void checkLinkProfile(const LinkProfile& profile);

/// "udp" / "tcp", "simple" / "client" / "server".
const char* linkTransportName(LinkTransport t);
const char* discoveryModeName(DiscoveryMode m);

}  // namespace clickgo::transport
