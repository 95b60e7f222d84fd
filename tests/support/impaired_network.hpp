#pragma once
// ImpairedNetwork: an internet path between the console and the robot, built from network
// namespaces for one test, with both ends behind NAT and the WAN links impaired.
//
// clang-format off
//   console 10.71.1.2/24 eth0 -- lan0 10.71.1.1 [router_console] wan0 10.70.0.2 --+
//     (gateway 10.71.1.1)            NAT: masquerade, inbound only replies     c0 |
//                                                                                 |
//                              server 10.70.0.1/24 on br0 (the WAN 10.70.0.0/24) -+
//                                                                                 |
//   robot   10.71.2.2/24 eth0 -- lan0 10.71.2.1 [router_robot]   wan0 10.70.0.3 --+
//     (gateway 10.71.2.1)            NAT: the same                             r0
// clang-format on
//
// The server namespace is the WAN itself: a bridge with the server's address, where a
// rendezvous/relay server under test runs (both sides can reach it, it can reach neither
// private LAN, and console and robot cannot reach each other's private address).
// The impairments sit on each router's WAN link, per direction ("up": LAN to WAN, towards the
// server; "down": back): the delay in the router's forward path (clickgo-test-netdelay on
// NFQUEUE, since this kernel has no netem), the random loss there (nft numgen), the
// bandwidth cap as a tbf qdisc on the egress of the link's end (wan0 for up, the server's
// bridge port for down).
// The default profile gives the console<->robot path through the server 150 ms round trip
// (4 legs x 37.5 ms), about 2 % loss each way (1 % on each router), 2 Mbit/s each way.
//
// Only the namespaces this class creates carry traffic; the root namespace's interfaces,
// routes and firewall are never touched. The namespaces are named cgn<pid>-<n><role>; the
// destructor kills what was spawned in them and deletes them, and the constructor (and
// removeStaleNamespaces()) deletes those left by a test process that no longer exists.
// Not thread-safe, except socketIn(), which any thread may call.
//
//   std::string why;
//   if (!ImpairedNetwork::available(&why)) GTEST_SKIP() << why;
//   ImpairedNetwork net;  // the default profile; ImpairedNetworkOptions::clean(): none
//   NetProcess& relay = net.spawn(Host::server, {RELAY_BIN, "--port", "7400"});
//   NetProcess& agent = net.spawn(Host::robot, {AGENT_BIN, "--server", "10.70.0.1:7400"},
//                                 {{"CLICKGO_X", "1"}});
//   net.setOutage(true);  ...  net.setOutage(false);
//   EXPECT_EQ(agent.terminate(), 0) << agent.stderrText();

#include <sys/types.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "process_util.hpp"

namespace clickgo::test_support {
class TempDir;
}

namespace clickgo::test {

/// One direction of a router's WAN link. A zero turns that impairment off.
struct LinkImpairment {
  double delay_ms = 37.5;  ///< one-way delay added by the router
  double jitter_ms = 0.0;  ///< +- uniform on top of delay_ms; packets keep their order
  double loss_pct = 1.0;   ///< random loss, in 0.01 % steps
  int rate_kbit = 2000;    ///< bandwidth cap in kbit/s (1000 bit/s), tbf with a 400 ms queue
};

/// up: from the side's private LAN towards the server; down: from the server to the LAN.
struct SideImpairment {
  LinkImpairment up;
  LinkImpairment down;
};

struct ImpairedNetworkOptions {
  SideImpairment console;
  SideImpairment robot;
  /// Every one of the four links the same.
  static ImpairedNetworkOptions uniform(double delay_ms, double loss_pct, int rate_kbit);
  /// No delay, no loss, no cap (NAT and topology only).
  static ImpairedNetworkOptions clean() { return uniform(0.0, 0.0, 0); }
};

enum class Host { console, router_console, server, router_robot, robot };
enum class Side { console, robot, both };

/// A program started in one of the namespaces; killed by ~ImpairedNetwork if still running.
class NetProcess {
 public:
  NetProcess(test_support::Child child, std::string stdout_path, std::string stderr_path);
  pid_t pid() const { return child_.pid > 0 ? child_.pid : last_pid_; }
  bool running();
  /// Its exit status (exit code, or 128 + signal) once it ends; -1 if still running after
  /// timeout_s.
  int wait(double timeout_s);
  /// SIGTERM, then SIGKILL after timeout_s; the exit status.
  int terminate(double timeout_s = 5.0);
  int kill() { return terminate(0.0); }
  const std::string& stdoutPath() const { return stdout_path_; }
  const std::string& stderrPath() const { return stderr_path_; }
  std::string stdoutText() const;
  std::string stderrText() const;

 private:
  test_support::Child child_;
  pid_t last_pid_ = -1;
  int status_ = -1;
  std::string stdout_path_;
  std::string stderr_path_;
};

class ImpairedNetwork {
 public:
  static constexpr const char* kServerAddress = "10.70.0.1";
  static constexpr const char* kConsolePublicAddress = "10.70.0.2";  ///< router_console's wan0
  static constexpr const char* kRobotPublicAddress = "10.70.0.3";    ///< router_robot's wan0
  static constexpr const char* kConsoleAddress = "10.71.1.2";
  static constexpr const char* kRobotAddress = "10.71.2.2";
  static constexpr const char* kConsoleGateway = "10.71.1.1";
  static constexpr const char* kRobotGateway = "10.71.2.1";

  /// True when this process can build the network: root, ip/nft/iptables/tc and the delayer
  /// present, a namespace can be created and filtered. Otherwise false with the reason.
  static bool available(std::string* why);

  /// Builds the network; throws std::runtime_error (with the failed command's output) and
  /// leaves nothing behind when a step fails.
  explicit ImpairedNetwork(ImpairedNetworkOptions options = {});
  ~ImpairedNetwork();
  ImpairedNetwork(const ImpairedNetwork&) = delete;
  ImpairedNetwork& operator=(const ImpairedNetwork&) = delete;

  /// Changes the impairments. A changed delay restarts the router's delayer: the packets it
  /// holds go out at once and the next few pass undelayed. Throws like the constructor.
  void configure(const ImpairedNetworkOptions& options);
  const ImpairedNetworkOptions& options() const { return options_; }

  /// cut: the router(s) of side forward nothing, either way; false restores forwarding (the
  /// NAT mappings survive, so flows resume as they were).
  void setOutage(bool cut, Side side = Side::both);

  /// Starts argv in host's namespace (argv[0] looked up in PATH when it has no '/'), with env
  /// (and SKIP_DEFAULT_XML=1, as test_support::spawn does) added to the environment, stdout
  /// and stderr to files in logDir(). The process dies with the thread that spawned it; the
  /// reference lives as long as the network.
  NetProcess& spawn(Host host, const std::vector<std::string>& argv,
                    const std::vector<std::pair<std::string, std::string>>& env = {});
  /// Runs argv in host to its end: the exit status (-1 on timeout), its stdout and stderr in
  /// *output.
  int run(Host host, const std::vector<std::string>& argv, std::string* output = nullptr,
          double timeout_s = 20.0);
  /// socket(domain, type, protocol) in host's namespace (it stays there for good: bind,
  /// connect and send on it use that namespace's interfaces); -1 with errno on failure.
  int socketIn(Host host, int domain, int type, int protocol = 0) const;

  std::string netnsName(Host host) const;
  std::string netnsPath(Host host) const { return "/run/netns/" + netnsName(host); }
  /// Where spawn() writes the output files; removed with the network.
  const std::string& logDir() const;

  struct DelayerStats {
    double cpu_s = 0.0;         ///< user + system time of the delayers running now
    unsigned long packets = 0;  ///< packets they were given
    unsigned long dropped = 0;  ///< queue overflows and failed deliveries to them
  };
  DelayerStats delayerStats() const;

  /// The namespaces named after pid (this process by default) that exist now.
  static std::vector<std::string> namespacesOf(pid_t pid = 0);
  /// Deletes the namespaces of test processes that no longer exist (and whatever still runs in
  /// them); the number deleted.
  static int removeStaleNamespaces();

 private:
  struct Router;
  void build();
  void teardown();
  void applySide(Side side);
  void startDelayer(Router& router, const SideImpairment& impairment);
  void stopDelayer(Router& router);
  std::unique_ptr<NetProcess> start(Host host, const std::vector<std::string>& argv,
                                    const std::vector<std::pair<std::string, std::string>>& env);
  void mustRun(Host host, const std::vector<std::string>& argv);
  void mustRunIn(const std::string& netns_path, const std::vector<std::string>& argv);
  void writeSysctl(Host host, const std::string& key, const std::string& value);

  ImpairedNetworkOptions options_;
  std::string prefix_;
  std::unique_ptr<test_support::TempDir> logs_;
  std::vector<std::string> created_;  ///< namespace names, to delete
  std::unique_ptr<Router> routers_[2];
  std::vector<std::unique_ptr<NetProcess>> processes_;
  int output_seq_ = 0;
};

}  // namespace clickgo::test
