/// @file test_link_profile.cpp
/// @brief Link profile files (link_profile.hpp): the examples of resources/links and a full
/// file parse; every bad key or value is refused with a core::ConfigError naming the file and
/// the key; a profile made in code is checked the same way when the Node is made.

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <string>
#include <vector>

#include "clickgo/core/robot_config.hpp"
#include "clickgo/transport/link_profile.hpp"
#include "clickgo/transport/node.hpp"
#include "temp_dir.hpp"

namespace clickgo::transport {
namespace {

using test_support::TempDir;

std::string example(const std::string& name) {
  return std::string(CLICKGO_SOURCE_DIR) + "/resources/links/" + name;
}

TEST(LinkProfile, TheDefaultIsTheLanLink) {
  const NodeOptions o;
  EXPECT_TRUE(o.link.isLanDefault());
  EXPECT_EQ(o.link.transport, LinkTransport::udp);
  EXPECT_EQ(o.link.discovery.mode, DiscoveryMode::simple);
  EXPECT_FALSE(o.link.tls.enabled);
}

TEST(LinkProfile, TheExamplesParse) {
  const LinkProfile lan = loadLinkProfile(example("lan.yaml"));
  EXPECT_TRUE(lan.isLanDefault());
  EXPECT_EQ(lan.source, example("lan.yaml"));

  const LinkProfile robot = loadLinkProfile(example("wan-robot-listens.yaml"));
  EXPECT_EQ(robot.transport, LinkTransport::tcp);
  EXPECT_EQ(robot.tcp.listen_port, 7700);
  EXPECT_EQ(robot.tcp.wan_address, "203.0.113.7");
  EXPECT_TRUE(robot.tcp.peers.empty());
  EXPECT_TRUE(robot.tcp.nodelay);
  EXPECT_FALSE(robot.tls.enabled);

  const LinkProfile console = loadLinkProfile(example("wan-console-client.yaml"));
  EXPECT_EQ(console.transport, LinkTransport::tcp);
  EXPECT_EQ(console.tcp.listen_port, 0);
  ASSERT_EQ(console.tcp.peers.size(), 1u);
  EXPECT_EQ(console.tcp.peers[0].host, "203.0.113.7");
  EXPECT_EQ(console.tcp.peers[0].port, 7700);

  for (const auto& [file, port] : {std::pair<const char*, int>{"relay-robot-client.yaml", 7700},
                                   {"relay-console-client.yaml", 7800}}) {
    const LinkProfile p = loadLinkProfile(example(file));
    EXPECT_EQ(p.transport, LinkTransport::tcp) << file;
    EXPECT_EQ(p.tcp.listen_port, 0) << file;  // both dial out to the relay
    ASSERT_EQ(p.tcp.peers.size(), 1u) << file;
    EXPECT_EQ(p.tcp.peers[0].port, port) << file;
  }

  const LinkProfile client = loadLinkProfile(example("discovery-client.yaml"));
  EXPECT_EQ(client.transport, LinkTransport::udp);
  EXPECT_EQ(client.discovery.mode, DiscoveryMode::client);
  ASSERT_EQ(client.discovery.servers.size(), 1u);
  EXPECT_EQ(client.discovery.servers[0].text(), "10.8.0.1:11811");
  EXPECT_EQ(client.discovery.server_id, 0);
}

TEST(LinkProfile, AFullFileParsesAndTlsFilesAreRelativeToIt) {
  TempDir dir("clickgo_link");
  dir.write("ca.pem", "ca");
  ::mkdir(dir.file("tls").c_str(), 0700);
  dir.write("tls/node.pem", "cert");
  dir.write("tls/node.key", "key");
  const std::string path = dir.write("link.yaml", R"(
link:
  transport: tcp
  tcp:
    listen_port: 7700
    wan_address: "192.0.2.10"
    wan_port: 443
    peers: ["192.0.2.20:7700", "robot.example.org:7701"]
    nodelay: false
  tls:
    ca_file: ca.pem
    cert_file: tls/node.pem
    key_file: tls/node.key
    verify_peer: false
    server_name: robot.example.org
  discovery:
    mode: server
    server_id: 7
)");
  const LinkProfile p = loadLinkProfile(path);
  EXPECT_EQ(p.transport, LinkTransport::tcp);
  EXPECT_EQ(p.tcp.listen_port, 7700);
  EXPECT_EQ(p.tcp.wan_address, "192.0.2.10");
  EXPECT_EQ(p.tcp.wan_port, 443);
  ASSERT_EQ(p.tcp.peers.size(), 2u);
  EXPECT_EQ(p.tcp.peers[1].host, "robot.example.org");
  EXPECT_EQ(p.tcp.peers[1].port, 7701);
  EXPECT_FALSE(p.tcp.nodelay);
  EXPECT_TRUE(p.tls.enabled);
  EXPECT_EQ(p.tls.ca_file, dir.file("ca.pem"));
  EXPECT_EQ(p.tls.cert_file, dir.file("tls/node.pem"));
  EXPECT_EQ(p.tls.key_file, dir.file("tls/node.key"));
  EXPECT_FALSE(p.tls.verify_peer);
  EXPECT_EQ(p.tls.server_name, "robot.example.org");
  EXPECT_EQ(p.discovery.mode, DiscoveryMode::server);
  EXPECT_EQ(p.discovery.server_id, 7);
}

struct Bad {
  const char* yaml;
  const char* key;       ///< expected ConfigError::key()
  const char* fragment;  ///< expected in the message
};

TEST(LinkProfile, EveryBadKeyOrValueIsRefusedNamingFileAndKey) {
  TempDir dir("clickgo_link");
  dir.write("ca.pem", "ca");
  dir.write("node.pem", "cert");
  dir.write("node.key", "key");
  const std::vector<Bad> cases = {
      {"foo: 1\n", "foo", "unknown key"},
      {"- 1\n", "", "must be a map"},
      {"link: [1, 2]\n", "link", "must be a map"},
      {"other: {}\n", "other", "unknown key"},
      {"link: {tcp: {listen_port: 1}}\n", "link.transport", "missing key"},
      {"link: {transport: quic}\n", "link.transport", "udp or tcp"},
      {"link: {transport: [tcp]}\n", "link.transport", "text value"},
      {"link: {transport: tcp, colour: red}\n", "link.colour", "unknown key"},
      {"link: {transport: tcp, tcp: {listen_port: 70000}}\n", "link.tcp.listen_port", "0..65535"},
      {"link: {transport: tcp, tcp: {listen_port: -1}}\n", "link.tcp.listen_port", "0..65535"},
      {"link: {transport: tcp, tcp: {listen_port: abc}}\n", "link.tcp.listen_port", "integer"},
      {"link: {transport: tcp, tcp: {listen_port: 7700.5}}\n", "link.tcp.listen_port", "integer"},
      {"link: {transport: tcp, tcp: {listen_port: }}\n", "link.tcp.listen_port", "missing value"},
      {"link: {transport: tcp, tcp: {listen_port: 7700, colour: red}}\n", "link.tcp.colour",
       "unknown key"},
      {"link: {transport: tcp, tcp: {listen_port: 7700, keepalive_s: 2}}\n", "link.tcp.keepalive_s",
       "no TCP keep-alive"},
      {"link: {transport: tcp, tcp: {peers: \"192.0.2.1:7700\"}}\n", "link.tcp.peers", "list"},
      {"link: {transport: tcp, tcp: {peers: [\"192.0.2.1\"]}}\n", "link.tcp.peers[0]", "host:port"},
      {"link: {transport: tcp, tcp: {peers: [\"192.0.2.1:0\"]}}\n", "link.tcp.peers[0]",
       "1..65535"},
      {"link: {transport: tcp, tcp: {peers: [\"192.0.2.1:7700\", \"192.0.2.1:99999\"]}}\n",
       "link.tcp.peers[1]", "1..65535"},
      {"link: {transport: tcp, tcp: {peers: [\"300.1.1.1:7700\"]}}\n", "link.tcp.peers[0]",
       "not an IPv4 address"},
      {"link: {transport: tcp, tcp: {peers: [\"bad_host!:7700\"]}}\n", "link.tcp.peers[0]",
       "host name"},
      {"link: {transport: tcp, tcp: {peers: [\":7700\"]}}\n", "link.tcp.peers[0]", "no host"},
      {"link: {transport: tcp, tcp: {listen_port: 7700, wan_address: example.org}}\n",
       "link.tcp.wan_address", "IPv4"},
      {"link: {transport: tcp, tcp: {peers: [\"192.0.2.1:7700\"], wan_address: 192.0.2.2}}\n",
       "link.tcp.wan_address", "needs listen_port"},
      {"link: {transport: tcp, tcp: {peers: [\"192.0.2.1:7700\"], wan_port: 443}}\n",
       "link.tcp.wan_port", "needs listen_port"},
      {"link: {transport: tcp, tcp: {listen_port: 7700, wan_port: 65536}}\n", "link.tcp.wan_port",
       "0..65535"},
      {"link: {transport: tcp, tcp: {listen_port: 7700, nodelay: maybe}}\n", "link.tcp.nodelay",
       "true or false"},
      {"link: {transport: tcp, tcp: {}}\n", "link.tcp", "neither listen_port nor peers"},
      {"link: {transport: tcp}\n", "link.tcp", "neither listen_port nor peers"},
      {"link: {transport: udp, tcp: {listen_port: 7700}}\n", "link.tcp", "only for transport tcp"},
      {"link: {transport: udp, tls: {ca_file: ca.pem}}\n", "link.tls", "needs transport tcp"},
      {"link: {transport: tcp, tcp: {listen_port: 7700}, tls: {cert_file: node.pem, "
       "ca_file: ca.pem}}\n",
       "link.tls.key_file", "go together"},
      {"link: {transport: tcp, tcp: {listen_port: 7700}, tls: {ca_file: ca.pem}}\n",
       "link.tls.cert_file", "listening node"},
      {"link: {transport: tcp, tcp: {peers: [\"192.0.2.1:7700\"]}, tls: {verify_peer: true}}\n",
       "link.tls.ca_file", "verify_peer needs ca_file"},
      {"link: {transport: tcp, tcp: {peers: [\"192.0.2.1:7700\"]}, tls: {ca_file: nope.pem}}\n",
       "link.tls.ca_file", "does not exist"},
      {"link: {transport: tcp, tcp: {peers: [\"192.0.2.1:7700\"]}, tls: {ca_file: \"\"}}\n",
       "link.tls.ca_file", "must name a file"},
      {"link: {transport: tcp, tcp: {peers: [\"192.0.2.1:7700\"]}, tls: {ca_file: ca.pem, "
       "pin: 1}}\n",
       "link.tls.pin", "unknown key"},
      {"link: {transport: tcp, tcp: {peers: [\"192.0.2.1:7700\"]}, tls: {ca_file: ca.pem, "
       "verify_peer: 1}}\n",
       "link.tls.verify_peer", "true or false"},
      {"link: {transport: tcp, tcp: {peers: [\"192.0.2.1:7700\"]}, tls: {ca_file: ca.pem, "
       "server_name: \"a b\"}}\n",
       "link.tls.server_name", "host name"},
      {"link: {transport: udp, discovery: {mode: multicast}}\n", "link.discovery.mode",
       "simple, client or server"},
      {"link: {transport: udp, discovery: {mode: client}}\n", "link.discovery.servers",
       "at least one server"},
      {"link: {transport: udp, discovery: {mode: client, servers: [\"10.0.0.1\"]}}\n",
       "link.discovery.servers[0]", "host:port"},
      {"link: {transport: udp, discovery: {mode: client, servers: [\"10.0.0.1:11811\"], "
       "server_id: 256}}\n",
       "link.discovery.server_id", "0..255"},
      {"link: {transport: udp, discovery: {mode: client, servers: [\"10.0.0.1:11811\"], "
       "server_id: 255, listen: \"0.0.0.0:11811\"}}\n",
       "link.discovery.listen", "only for mode server"},
      {"link: {transport: udp, discovery: {servers: [\"10.0.0.1:11811\"]}}\n",
       "link.discovery.servers", "only for mode client"},
      {"link: {transport: udp, discovery: {mode: server}}\n", "link.discovery.listen",
       "needs listen"},
      {"link: {transport: udp, discovery: {mode: server, listen: \"server.lan:11811\"}}\n",
       "link.discovery.listen", "IPv4"},
      {"link: {transport: udp, discovery: {mode: server, listen: \"0.0.0.0\"}}\n",
       "link.discovery.listen", "host:port"},
      {"link: {transport: udp, discovery: {mode: server, listen: \"0.0.0.0:1\", colour: red}}\n",
       "link.discovery.colour", "unknown key"},
      {"link: {transport: tcp, tcp: {peers: [\"192.0.2.1:7700\"]}, discovery: {mode: server}}\n",
       "link.tcp.listen_port", "listens"},
      {"link: {transport: tcp, tcp: {listen_port: 7700}, discovery: {mode: server, listen: "
       "\"0.0.0.0:11811\"}}\n",
       "link.discovery.listen", "only for transport udp"},
      {"link: {transport: tcp, tcp: {peers: [\"192.0.2.1:7700\"]}, discovery: {mode: client, "
       "servers: [\"192.0.2.1:7700\"]}}\n",
       "link.tcp.peers", "not used in discovery mode client"},
      {"link: {transport: tcp\n", "", "YAML syntax error"},
      {"", "", "empty"},
  };
  int i = 0;
  for (const Bad& c : cases) {
    const std::string path = dir.write("bad" + std::to_string(i++) + ".yaml", c.yaml);
    try {
      loadLinkProfile(path);
      ADD_FAILURE() << "accepted: " << c.yaml;
    } catch (const core::ConfigError& e) {
      EXPECT_EQ(e.file(), path) << c.yaml;
      EXPECT_EQ(e.key(), c.key) << c.yaml << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.fragment), std::string::npos)
          << c.yaml << " -> " << e.what();
    }
  }
}

TEST(LinkProfile, AMissingFileIsNamed) {
  TempDir dir("clickgo_link");
  try {
    loadLinkProfile(dir.file("absent.yaml"));
    ADD_FAILURE() << "a missing file was accepted";
  } catch (const core::ConfigError& e) {
    EXPECT_EQ(e.file(), dir.file("absent.yaml"));
  }
}

TEST(LinkProfile, AnUnreadableTlsFileIsNamed) {
  TempDir dir("clickgo_link");
  if (::geteuid() == 0) {
    GTEST_SKIP() << "root reads every file";
  }
  dir.write("ca.pem", "ca");
  const std::string key = dir.write("node.key", "key");
  dir.write("node.pem", "cert");
  ::chmod(key.c_str(), 0);
  const std::string path = dir.write("link.yaml", R"(
link:
  transport: tcp
  tcp: {listen_port: 7700}
  tls: {ca_file: ca.pem, cert_file: node.pem, key_file: node.key}
)");
  try {
    loadLinkProfile(path);
    ADD_FAILURE() << "an unreadable key was accepted";
  } catch (const core::ConfigError& e) {
    EXPECT_EQ(e.key(), "link.tls.key_file");
    EXPECT_NE(std::string(e.what()).find("cannot be read"), std::string::npos) << e.what();
  }
}

TEST(LinkProfile, AProfileMadeInCodeIsCheckedWhenTheNodeIsMade) {
  NodeOptions o;
  o.domain_id = 139;
  o.loopback_only = true;
  o.link.tls.enabled = true;  // on udp
  try {
    Node node(o);
    ADD_FAILURE() << "TLS over udp was accepted";
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("link.tls"), std::string::npos) << e.what();
  }
  o.link = LinkProfile{};
  o.link.transport = LinkTransport::tcp;
  o.link.tcp.peers = {LinkEndpoint{"127.0.0.1", 0}};
  try {
    Node node(o);
    ADD_FAILURE() << "port 0 was accepted";
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("link.tcp.peers[0]"), std::string::npos) << e.what();
  }
  EXPECT_THROW(checkLinkProfile([] {
                 LinkProfile p;
                 p.discovery.mode = DiscoveryMode::client;
                 return p;
               }()),
               TransportError);
}

}  // namespace
}  // namespace clickgo::transport
