/// @file link_profile.cpp
/// @brief Reads and checks link profile files (format in link_profile.hpp).

#include "clickgo/transport/link_profile.hpp"

#include <arpa/inet.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <optional>
#include <set>
#include <string>

#include "clickgo/core/robot_config.hpp"
#include "clickgo/core/yaml_file.hpp"
#include "clickgo/transport/node.hpp"

namespace clickgo::transport {

namespace {

using core::ConfigError;
namespace fs = std::filesystem;

/// A key that is wrong, and why.
struct Problem {
  std::string key;
  std::string what;
};

std::string describe(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) {
    return "nothing";
  }
  if (n.IsSequence()) {
    return "a list";
  }
  if (n.IsMap()) {
    return "a map";
  }
  return "'" + n.Scalar() + "'";
}

/// A YAML node with the file and dotted key it came from; reads refuse what does not fit.
class Field {
 public:
  Field(std::string file, std::string key, YAML::Node node)
      : file_(std::move(file)), key_(std::move(key)), node_(std::move(node)) {}

  [[noreturn]] void fail(const std::string& what) const { throw ConfigError(file_, key_, what); }
  bool present() const { return node_.IsDefined(); }
  const std::string& key() const { return key_; }

  Field child(const std::string& name) const {
    return Field(file_, key_.empty() ? name : key_ + "." + name, node_[name]);
  }
  Field at(std::size_t i) const {
    return Field(file_, key_ + "[" + std::to_string(i) + "]", node_[i]);
  }

  /// A map whose keys are all in `allowed`.
  void expectMapOf(std::initializer_list<const char*> allowed) const {
    if (!node_.IsMap()) {
      fail("must be a map, got " + describe(node_));
    }
    const std::set<std::string> names(allowed.begin(), allowed.end());
    for (const auto& kv : node_) {
      if (!kv.first.IsScalar()) {
        fail("keys must be names");
      }
      const std::string k = kv.first.Scalar();
      if (names.count(k) == 0) {
        if (k == "keepalive_s") {
          child(k).fail(
              "not supported: Fast DDS 2.9.1 sends no TCP keep-alive; a dead link is seen by the "
              "DDS leases (see link_profile.hpp)");
        }
        std::string list;
        for (const auto& n : names) {
          list += (list.empty() ? "" : ", ") + n;
        }
        child(k).fail("unknown key (known here: " + list + ")");
      }
    }
  }

  std::size_t listSize() const {
    if (!node_.IsSequence()) {
      fail("must be a list, got " + describe(node_));
    }
    return node_.size();
  }

  std::string text() const {
    if (!node_.IsDefined() || node_.IsNull()) {
      fail("missing value (write \"\" for none)");
    }
    if (!node_.IsScalar()) {
      fail("must be a text value, got " + describe(node_));
    }
    return node_.Scalar();
  }

  int integer(int min, int max) const {
    const std::string t = text();
    int v = 0;
    if (!YAML::convert<int>::decode(node_, v)) {
      fail("must be an integer, got '" + t + "'");
    }
    if (v < min || v > max) {
      fail("must be in " + std::to_string(min) + ".." + std::to_string(max) + ", got " +
           std::to_string(v));
    }
    return v;
  }

  bool boolean() const {
    const std::string t = text();
    if (t == "true") {
      return true;
    }
    if (t == "false") {
      return false;
    }
    fail("must be true or false, got '" + t + "'");
  }

 private:
  std::string file_;
  std::string key_;
  YAML::Node node_;
};

bool isIpv4(const std::string& s) {
  in_addr a{};
  return ::inet_pton(AF_INET, s.c_str(), &a) == 1;
}

/// An IPv4 address, or a DNS name (labels of letters, digits and '-').
bool isHost(const std::string& s, std::string* why) {
  if (s.empty()) {
    *why = "has no host before ':'";
    return false;
  }
  if (s.find_first_not_of("0123456789.") == std::string::npos) {
    if (!isIpv4(s)) {
      *why = "'" + s + "' is not an IPv4 address";
      return false;
    }
    return true;
  }
  if (s.size() > 253) {
    *why = "the host name is longer than 253 characters";
    return false;
  }
  std::size_t label = 0;
  for (std::size_t i = 0; i <= s.size(); ++i) {
    if (i == s.size() || s[i] == '.') {
      if (label == 0 || label > 63) {
        *why = "'" + s + "' is neither an IPv4 address nor a host name";
        return false;
      }
      label = 0;
      continue;
    }
    const char c = s[i];
    const bool ok =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-';
    if (!ok) {
      *why = "'" + s + "' is neither an IPv4 address nor a host name";
      return false;
    }
    ++label;
  }
  return true;
}

/// "host:port" with port 1..65535.
std::optional<LinkEndpoint> parseEndpoint(const std::string& text, std::string* why) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos) {
    *why = "must be \"host:port\", got '" + text + "'";
    return std::nullopt;
  }
  LinkEndpoint e;
  e.host = text.substr(0, colon);
  const std::string port = text.substr(colon + 1);
  std::string host_why;
  if (!isHost(e.host, &host_why)) {
    *why = "must be \"host:port\": " + host_why;
    return std::nullopt;
  }
  if (port.empty() || port.size() > 5 ||
      port.find_first_not_of("0123456789") != std::string::npos || std::stoi(port) < 1 ||
      std::stoi(port) > 65535) {
    *why = "must be \"host:port\" with a port in 1..65535, got '" + text + "'";
    return std::nullopt;
  }
  e.port = std::stoi(port);
  return e;
}

LinkEndpoint endpointOf(const Field& f) {
  std::string why;
  auto e = parseEndpoint(f.text(), &why);
  if (!e) {
    f.fail(why);
  }
  return *e;
}

std::vector<LinkEndpoint> endpointsOf(const Field& f) {
  std::vector<LinkEndpoint> out;
  const std::size_t n = f.listSize();
  for (std::size_t i = 0; i < n; ++i) {
    out.push_back(endpointOf(f.at(i)));
  }
  return out;
}

/// path, relative to dir when it is not absolute.
std::string resolveAgainst(const fs::path& dir, const std::string& path) {
  if (path.empty()) {
    return path;
  }
  const fs::path p(path);
  return (p.is_absolute() ? p : (dir / p)).lexically_normal().string();
}

std::optional<std::string> unreadable(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    return "file " + path + " does not exist";
  }
  if (!fs::is_regular_file(path, ec)) {
    return path + " is not a file";
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return "file " + path + " cannot be read";
  }
  return std::nullopt;
}

/// What does not fit together (or a TLS file that is not there), as key and reason.
std::optional<Problem> problemOf(const LinkProfile& p) {
  const bool tcp = p.transport == LinkTransport::tcp;
  const auto& t = p.tcp;
  const auto& d = p.discovery;
  if (t.listen_port < 0 || t.listen_port > 65535) {
    return Problem{"link.tcp.listen_port", "must be in 0..65535"};
  }
  if (t.wan_port < 0 || t.wan_port > 65535) {
    return Problem{"link.tcp.wan_port", "must be in 0..65535"};
  }
  if (!t.wan_address.empty() && !isIpv4(t.wan_address)) {
    return Problem{"link.tcp.wan_address", "must be an IPv4 address, got '" + t.wan_address + "'"};
  }
  auto endpointProblem = [](const LinkEndpoint& e) -> std::optional<std::string> {
    std::string why;
    if (!parseEndpoint(e.text(), &why)) {
      return why;
    }
    return std::nullopt;
  };
  for (std::size_t i = 0; i < t.peers.size(); ++i) {
    if (auto why = endpointProblem(t.peers[i])) {
      return Problem{"link.tcp.peers[" + std::to_string(i) + "]", *why};
    }
  }
  for (std::size_t i = 0; i < d.servers.size(); ++i) {
    if (auto why = endpointProblem(d.servers[i])) {
      return Problem{"link.discovery.servers[" + std::to_string(i) + "]", *why};
    }
  }
  if (!tcp) {
    const bool tcp_set =
        t.listen_port != 0 || t.wan_port != 0 || !t.wan_address.empty() || !t.peers.empty();
    if (tcp_set) {
      return Problem{"link.tcp", "is only for transport tcp (transport is udp)"};
    }
    if (p.tls.enabled) {
      return Problem{"link.tls", "needs transport tcp (TLS runs on the TCP connections)"};
    }
  }
  if (d.server_id < 0 || d.server_id > 255) {
    return Problem{"link.discovery.server_id", "must be in 0..255"};
  }
  switch (d.mode) {
    case DiscoveryMode::simple:
      if (!d.servers.empty()) {
        return Problem{"link.discovery.servers", "is only for mode client (mode is simple)"};
      }
      break;
    case DiscoveryMode::client:
      if (d.servers.empty()) {
        return Problem{"link.discovery.servers", "mode client needs at least one server"};
      }
      if (d.servers.size() + static_cast<std::size_t>(d.server_id) > 256) {
        return Problem{"link.discovery.servers", "server ids past 255 (server_id + index)"};
      }
      if (tcp && !t.peers.empty()) {
        return Problem{"link.tcp.peers",
                       "not used in discovery mode client (the servers are the peers)"};
      }
      break;
    case DiscoveryMode::server:
      if (!d.servers.empty()) {
        return Problem{"link.discovery.servers", "is only for mode client (mode is server)"};
      }
      if (tcp && t.listen_port == 0) {
        return Problem{"link.tcp.listen_port",
                       "a discovery server over tcp listens: set listen_port (1..65535)"};
      }
      if (tcp && !d.listen.host.empty()) {
        return Problem{"link.discovery.listen",
                       "only for transport udp (over tcp the server listens on tcp.listen_port)"};
      }
      if (!tcp && d.listen.host.empty()) {
        return Problem{"link.discovery.listen",
                       "mode server over udp needs listen: \"address:port\""};
      }
      if (!tcp) {
        if (auto why = endpointProblem(d.listen)) {
          return Problem{"link.discovery.listen", *why};
        }
        if (!isIpv4(d.listen.host)) {
          return Problem{"link.discovery.listen", "must be an IPv4 address and a port"};
        }
      }
      break;
  }
  if (d.mode != DiscoveryMode::server && !d.listen.host.empty()) {
    return Problem{"link.discovery.listen", "is only for mode server"};
  }
  if (tcp) {
    if (!t.wan_address.empty() && t.listen_port == 0) {
      return Problem{"link.tcp.wan_address",
                     "needs listen_port (the address is announced for incoming connections)"};
    }
    if (t.wan_port != 0 && t.listen_port == 0) {
      return Problem{"link.tcp.wan_port", "needs listen_port (the port forwarded to it)"};
    }
    if (t.listen_port == 0 && t.peers.empty() && d.mode == DiscoveryMode::simple) {
      return Problem{"link.tcp",
                     "neither listen_port nor peers: this node could reach nobody and nobody it"};
    }
  }
  const auto& s = p.tls;
  if (s.enabled) {
    if (s.cert_file.empty() != s.key_file.empty()) {
      return Problem{s.cert_file.empty() ? "link.tls.cert_file" : "link.tls.key_file",
                     "cert_file and key_file go together"};
    }
    if (t.listen_port > 0 && s.cert_file.empty()) {
      return Problem{"link.tls.cert_file",
                     "a listening node (tcp.listen_port) needs cert_file and key_file"};
    }
    if (s.verify_peer && s.ca_file.empty()) {
      return Problem{"link.tls.ca_file", "verify_peer needs ca_file"};
    }
    const std::pair<const char*, const std::string*> files[] = {
        {"link.tls.ca_file", &s.ca_file},
        {"link.tls.cert_file", &s.cert_file},
        {"link.tls.key_file", &s.key_file}};
    for (const auto& [key, path] : files) {
      if (!path->empty()) {
        if (auto why = unreadable(*path)) {
          return Problem{key, *why};
        }
      }
    }
  }
  return std::nullopt;
}

}  // namespace

const char* linkTransportName(LinkTransport t) {
  return t == LinkTransport::tcp ? "tcp" : "udp";
}

const char* discoveryModeName(DiscoveryMode m) {
  switch (m) {
    case DiscoveryMode::client:
      return "client";
    case DiscoveryMode::server:
      return "server";
    case DiscoveryMode::simple:
      break;
  }
  return "simple";
}

LinkProfile loadLinkProfile(const std::string& path) {
  const Field root(path, "", core::loadYamlFile(path));
  root.expectMapOf({"link"});
  const Field link = root.child("link");
  if (!link.present()) {
    link.fail("missing key");
  }
  link.expectMapOf({"transport", "tcp", "tls", "discovery"});
  const fs::path dir = fs::absolute(fs::path(path)).parent_path();

  LinkProfile p;
  p.source = path;
  const Field transport = link.child("transport");
  if (!transport.present()) {
    transport.fail("missing key (udp or tcp)");
  }
  const std::string transport_name = transport.text();
  if (transport_name == "udp") {
    p.transport = LinkTransport::udp;
  } else if (transport_name == "tcp") {
    p.transport = LinkTransport::tcp;
  } else {
    transport.fail("must be udp or tcp, got '" + transport_name + "'");
  }

  if (const Field tcp = link.child("tcp"); tcp.present()) {
    if (p.transport != LinkTransport::tcp) {
      tcp.fail("is only for transport tcp (transport is udp)");
    }
    tcp.expectMapOf({"listen_port", "wan_address", "wan_port", "peers", "nodelay"});
    if (const Field f = tcp.child("listen_port"); f.present()) {
      p.tcp.listen_port = f.integer(0, 65535);
    }
    if (const Field f = tcp.child("wan_port"); f.present()) {
      p.tcp.wan_port = f.integer(0, 65535);
    }
    if (const Field f = tcp.child("wan_address"); f.present()) {
      p.tcp.wan_address = f.text();
      if (!p.tcp.wan_address.empty() && !isIpv4(p.tcp.wan_address)) {
        f.fail("must be an IPv4 address (or \"\"), got '" + p.tcp.wan_address + "'");
      }
    }
    if (const Field f = tcp.child("peers"); f.present()) {
      p.tcp.peers = endpointsOf(f);
    }
    if (const Field f = tcp.child("nodelay"); f.present()) {
      p.tcp.nodelay = f.boolean();
    }
  }

  if (const Field tls = link.child("tls"); tls.present()) {
    if (p.transport != LinkTransport::tcp) {
      tls.fail("needs transport tcp (TLS runs on the TCP connections)");
    }
    tls.expectMapOf({"ca_file", "cert_file", "key_file", "verify_peer", "server_name"});
    p.tls.enabled = true;
    const std::pair<const char*, std::string*> files[] = {{"ca_file", &p.tls.ca_file},
                                                          {"cert_file", &p.tls.cert_file},
                                                          {"key_file", &p.tls.key_file}};
    for (const auto& [name, out] : files) {
      if (const Field f = tls.child(name); f.present()) {
        *out = resolveAgainst(dir, f.text());
        if (out->empty()) {
          f.fail("must name a file");
        }
        if (auto why = unreadable(*out)) {
          f.fail(*why);
        }
      }
    }
    if (const Field f = tls.child("verify_peer"); f.present()) {
      p.tls.verify_peer = f.boolean();
    }
    if (const Field f = tls.child("server_name"); f.present()) {
      p.tls.server_name = f.text();
      std::string why;
      if (!p.tls.server_name.empty() && !isHost(p.tls.server_name, &why)) {
        f.fail(why);
      }
    }
  }

  if (const Field disc = link.child("discovery"); disc.present()) {
    disc.expectMapOf({"mode", "servers", "server_id", "listen"});
    if (const Field f = disc.child("mode"); f.present()) {
      const std::string m = f.text();
      if (m == "simple") {
        p.discovery.mode = DiscoveryMode::simple;
      } else if (m == "client") {
        p.discovery.mode = DiscoveryMode::client;
      } else if (m == "server") {
        p.discovery.mode = DiscoveryMode::server;
      } else {
        f.fail("must be simple, client or server, got '" + m + "'");
      }
    }
    if (const Field f = disc.child("servers"); f.present()) {
      p.discovery.servers = endpointsOf(f);
    }
    if (const Field f = disc.child("server_id"); f.present()) {
      p.discovery.server_id = f.integer(0, 255);
    }
    if (const Field f = disc.child("listen"); f.present()) {
      p.discovery.listen = endpointOf(f);
    }
  }

  if (auto problem = problemOf(p)) {
    throw ConfigError(path, problem->key, problem->what);
  }
  return p;
}

void checkLinkProfile(const LinkProfile& profile) {
  if (auto problem = problemOf(profile)) {
    throw TransportError("link profile" + (profile.source.empty() ? "" : " " + profile.source) +
                         ": " + problem->key + ": " + problem->what);
  }
}

}  // namespace clickgo::transport
