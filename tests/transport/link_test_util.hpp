#pragma once
/// @file link_test_util.hpp
/// @brief Helpers of the link tests: TCP nodes on 127.0.0.1, free ports, TLS certificates
/// made by openssl, a TCP relay on 127.0.0.1 that can freeze a connection.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "tcp_relay.hpp"
#include "transport_test_util.hpp"

namespace clickgo::transport::test {

/// A TCP port of 127.0.0.1 free now (the system's pick).
inline int freeTcpPort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  int port = -1;
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) == 0) {
    socklen_t len = sizeof a;
    ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
    port = ntohs(a.sin_port);
  }
  ::close(fd);
  return port;
}

/// A UDP port of 127.0.0.1 free now.
inline int freeUdpPort() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  int port = -1;
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) == 0) {
    socklen_t len = sizeof a;
    ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
    port = ntohs(a.sin_port);
  }
  ::close(fd);
  return port;
}

inline LinkEndpoint loopbackAt(int port) {
  return LinkEndpoint{"127.0.0.1", port};
}

/// A node of the link tests: TCP on 127.0.0.1, listening on listen_port (0: client only),
/// connecting to peers.
inline NodeOptions tcpOptions(int domain_offset, const std::string& robot_id,
                              const std::string& name, int listen_port,
                              std::vector<LinkEndpoint> peers = {}) {
  NodeOptions o = loopbackOptions(domain_offset, robot_id, name);
  o.link.transport = LinkTransport::tcp;
  o.link.tcp.listen_port = listen_port;
  o.link.tcp.peers = std::move(peers);
  return o;
}

/// A listening robot reached through the "internet": a TcpRelay with 25 ms each way standing
/// for the robot's port forward from the relay's port to its listen port (wan_port), so that
/// nothing reaches the robot but through the relay.
struct Wan {
  int listen_port = freeTcpPort();
  TcpRelay relay{listen_port};

  NodeOptions listener(int domain_offset, const std::string& robot_id,
                       const std::string& name) const {
    NodeOptions o = tcpOptions(domain_offset, robot_id, name, listen_port);
    o.link.tcp.wan_port = relay.port();
    return o;
  }
  NodeOptions client(int domain_offset, const std::string& robot_id,
                     const std::string& name) const {
    return tcpOptions(domain_offset, robot_id, name, 0, {loopbackAt(relay.port())});
  }
};

/// Runs a shell command; true when it exits 0.
inline bool run(const std::string& command) {
  return std::system((command + " > /dev/null 2>&1").c_str()) == 0;
}

inline bool haveOpenssl() {
  return run("command -v openssl");
}

/// A node's TLS files: the CA it trusts and its certificate and key, PEM.
struct TlsFiles {
  std::string ca_file;
  std::string cert_file;
  std::string key_file;
};

/// Makes (with openssl, EC P-256) the CA `ca` in dir (dir/ca.pem, dir/ca.key) unless it
/// exists, and a certificate for `name` (CN=name, subjectAltName IP:127.0.0.1) signed by it.
inline TlsFiles makeTlsFiles(const std::string& dir, const std::string& ca,
                             const std::string& name) {
  const std::string c = dir + "/" + ca;
  const std::string n = dir + "/" + name;
  const std::string ec = " -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes";
  const std::string script =
      "set -e; umask 077; cd '" + dir + "'; [ -f '" + c + ".pem' ] || openssl req -x509" + ec +
      " -keyout '" + c + ".key' -out '" + c + ".pem' -days 2 -subj '/CN=" + ca + "'; openssl req" +
      ec + " -keyout '" + n + ".key' -out '" + n + ".csr' -subj '/CN=" + name +
      "'; printf 'subjectAltName=IP:127.0.0.1\\n' > '" + n + ".ext'; openssl x509 -req -in '" + n +
      ".csr' -CA '" + c + ".pem' -CAkey '" + c + ".key' -CAcreateserial -days 2 -out '" + n +
      ".pem' -extfile '" + n + ".ext'";
  if (!run("sh -c \"" + script + "\"")) {
    return {};
  }
  return TlsFiles{c + ".pem", n + ".pem", n + ".key"};
}

/// The TLS options of a link with these files.
inline TlsLinkOptions tlsWith(const TlsFiles& f, bool with_certificate = true,
                              bool verify_peer = true) {
  TlsLinkOptions t;
  t.enabled = true;
  t.ca_file = verify_peer ? f.ca_file : "";
  t.cert_file = with_certificate ? f.cert_file : "";
  t.key_file = with_certificate ? f.key_file : "";
  t.verify_peer = verify_peer;
  return t;
}

/// Established TCP connections of this host with one end on 127.0.0.1:port (/proc/net/tcp).
inline int establishedOn(int port) {
  FILE* f = std::fopen("/proc/net/tcp", "r");
  if (f == nullptr) {
    return -1;
  }
  char line[512];
  int n = 0;
  std::fgets(line, sizeof line, f);  // header
  while (std::fgets(line, sizeof line, f) != nullptr) {
    unsigned local_ip = 0, local_port = 0, remote_ip = 0, remote_port = 0, state = 0;
    if (std::sscanf(line, " %*d: %8X:%4X %8X:%4X %2X", &local_ip, &local_port, &remote_ip,
                    &remote_port, &state) == 5 &&
        state == 1 &&
        (static_cast<int>(local_port) == port || static_cast<int>(remote_port) == port)) {
      ++n;
    }
  }
  std::fclose(f);
  return n;
}

}  // namespace clickgo::transport::test
