// clickgo-relay: forwards one robot's ClickGo topics between a robot and its consoles that
// are both behind NAT (relay.hpp, docs/LINK.md). One JSON line per event on stdout.
//
//   clickgo-relay --robot-id ID [--domain N] [--robot-port 7700] [--console-port 7800]
//                 [--wan-address IP] [--tls-cert F --tls-key F]
//                 [--security DIR] [--hold S]
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "clickgo/core/version.hpp"
#include "clickgo/transport/node.hpp"
#include "clickgo/transport/shutdown.hpp"
#include "relay.hpp"

namespace {

double steadyNow_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void printJson(const nlohmann::json& j) {
  std::printf("%s\n", j.dump().c_str());
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ClickGo relay: a robot and its consoles both behind NAT dial out to it"};
  app.set_version_flag("--version", clickgo::core::versionLine("clickgo-relay"));
  clickgo::relay::RelayOptions o;
  std::string tls_cert, tls_key;
  app.add_option("--robot-id", o.robot_id, "The robot whose topics are forwarded")->required();
  app.add_option("--domain", o.domain_id, "DDS domain id (0..232)");
  app.add_option("--robot-port", o.robot_port, "TCP port the robot dials");
  app.add_option("--console-port", o.console_port, "TCP port the consoles dial");
  app.add_option("--wan-address", o.wan_address, "Public IPv4 to announce (port forward)");
  app.add_option("--tls-cert", tls_cert, "TLS certificate (PEM) on every connection")
      ->check(CLI::ExistingFile);
  app.add_option("--tls-key", tls_key, "TLS private key (PEM)")->check(CLI::ExistingFile);
  app.add_option("--security", o.security_dir, "DDS Security directory of the relay");
  app.add_option("--hold", o.hold_s, "Seconds the active console keeps its place when gone");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);  // prints the help, the version or the error
    return rc == 0 ? 0 : 2;
  }
  if (tls_cert.empty() != tls_key.empty()) {
    std::fprintf(stderr, "clickgo-relay: --tls-cert and --tls-key go together\n");
    return 2;
  }
  if (!tls_cert.empty()) {
    o.tls.enabled = true;
    o.tls.cert_file = tls_cert;
    o.tls.key_file = tls_key;
    o.tls.verify_peer = false;  // the listening side; clients check the relay
  }
  try {
    clickgo::relay::checkRelayOptions(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "clickgo-relay: %s\n", e.what());
    return 2;
  }
  clickgo::transport::installShutdownHandlers();
  try {
    clickgo::relay::Relay relay(o, [](const clickgo::relay::RelayEvent& e) {
      nlohmann::json j{{"event", e.event}, {"state", e.state}};
      if (!e.participant.empty()) {
        j["participant"] = e.participant;
      }
      printJson(j);
    });
    double next_stats_s = steadyNow_s() + 10.0;
    while (!clickgo::transport::waitForShutdown(0.1)) {
      const double now = steadyNow_s();
      relay.poll(now);
      if (now >= next_stats_s) {
        const auto s = relay.stats();
        printJson({{"event", "stats"},
                   {"to_consoles", s.to_consoles},
                   {"to_robot", s.to_robot},
                   {"dropped", s.dropped},
                   {"active", s.active}});
        next_stats_s = now + 10.0;
      }
    }
    relay.poll(steadyNow_s());
  } catch (const clickgo::transport::TransportError& e) {
    std::fprintf(stderr, "clickgo-relay: %s\n", e.what());
    return 2;  // cannot start: a port in use, a bad security directory, ...
  }
  return 0;
}
