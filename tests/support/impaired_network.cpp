#include "impaired_network.hpp"

#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "netns_util.hpp"
#include "temp_dir.hpp"

#ifndef CLICKGO_TEST_NETDELAY_BIN
#define CLICKGO_TEST_NETDELAY_BIN "clickgo-test-netdelay"
#endif

namespace clickgo::test {

using test_support::Child;
using test_support::SpawnOptions;
using test_support::steadyNow;

namespace {

constexpr const char* kNamePrefix = "cgn";  // cgn<pid>-<n><role>
constexpr Host kHosts[] = {Host::console, Host::router_console, Host::server, Host::router_robot,
                           Host::robot};

const char* roleOf(Host host) {
  switch (host) {
    case Host::console:
      return "c";
    case Host::router_console:
      return "rc";
    case Host::server:
      return "s";
    case Host::router_robot:
      return "rr";
    case Host::robot:
      return "r";
  }
  return "?";
}

/// The pid a namespace name cgn<pid>-... belongs to, 0 if it is not one of ours.
pid_t ownerOf(const std::string& name) {
  const std::string prefix = kNamePrefix;
  if (name.compare(0, prefix.size(), prefix) != 0) {
    return 0;
  }
  size_t end = prefix.size();
  while (end < name.size() && name[end] >= '0' && name[end] <= '9') {
    ++end;
  }
  if (end == prefix.size() || end >= name.size() || name[end] != '-' || end - prefix.size() > 9) {
    return 0;
  }
  return static_cast<pid_t>(std::stol(name.substr(prefix.size(), end - prefix.size())));
}

std::string joined(const std::vector<std::string>& argv) {
  std::string text;
  for (const auto& a : argv) {
    text += (text.empty() ? "" : " ") + a;
  }
  return text;
}

std::string formatMs(double ms) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", ms);
  return text;
}

/// tbf needs a bucket of at least one full frame; a little more at high rates.
int burstBytes(int rate_kbit) {
  return std::max(4000, rate_kbit * 1000 / 8 / 500);
}

}  // namespace

ImpairedNetworkOptions ImpairedNetworkOptions::uniform(double delay_ms, double loss_pct,
                                                       int rate_kbit) {
  LinkImpairment link;
  link.delay_ms = delay_ms;
  link.loss_pct = loss_pct;
  link.rate_kbit = rate_kbit;
  ImpairedNetworkOptions options;
  options.console = {link, link};
  options.robot = {link, link};
  return options;
}

// ---------------------------------------------------------------------------- NetProcess

NetProcess::NetProcess(Child child, std::string stdout_path, std::string stderr_path)
    : child_(std::move(child)),
      last_pid_(child_.pid),
      stdout_path_(std::move(stdout_path)),
      stderr_path_(std::move(stderr_path)) {}

bool NetProcess::running() {
  return wait(0.0) < 0;
}

int NetProcess::wait(double timeout_s) {
  const double start = steadyNow();
  while (child_.pid > 0) {
    int status = 0;
    if (waitpid(child_.pid, &status, WNOHANG) == child_.pid) {
      status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      child_.pid = -1;
      break;
    }
    if (steadyNow() - start >= timeout_s) {
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return status_;
}

int NetProcess::terminate(double timeout_s) {
  if (child_.pid > 0) {
    if (timeout_s > 0.0) {
      ::kill(child_.pid, SIGTERM);
      wait(timeout_s);
    }
    if (child_.pid > 0) {
      ::kill(child_.pid, SIGKILL);
      wait(5.0);
    }
  }
  return status_;
}

std::string NetProcess::stdoutText() const {
  return readText(stdout_path_);
}
std::string NetProcess::stderrText() const {
  return readText(stderr_path_);
}

// ---------------------------------------------------------------------------- ImpairedNetwork

/// The router of one side and what is applied in it now.
struct ImpairedNetwork::Router {
  Host host;
  Host lan_host;
  std::string server_port;  ///< its link's end in the server namespace (down tbf)
  SideImpairment applied;
  bool configured = false;
  bool up_tbf = false;
  bool down_tbf = false;
  bool outage = false;
  std::unique_ptr<NetProcess> delayer;
};

bool ImpairedNetwork::available(std::string* why) {
  auto fail = [why](const std::string& reason) {
    if (why != nullptr) {
      *why = reason;
    }
    return false;
  };
  if (geteuid() != 0) {
    return fail("network namespaces need root");
  }
  for (const char* tool : {"ip", "nft", "iptables", "tc", "ping"}) {
    if (findProgram(tool).empty()) {
      return fail(std::string(tool) + " is not installed");
    }
  }
  if (access(CLICKGO_TEST_NETDELAY_BIN, X_OK) != 0) {
    return fail(std::string(CLICKGO_TEST_NETDELAY_BIN) + " is not built");
  }
  removeStaleNamespaces();
  const std::string probe = kNamePrefix + std::to_string(getpid()) + "-probe";
  std::string output;
  if (runInNetns({"ip", "netns", "add", probe}, "", scratchPath(), &output, 10.0) != 0) {
    return fail("cannot create a network namespace: " + output);
  }
  const std::string path = "/run/netns/" + probe;
  std::string reason;
  if (runInNetns({"nft", "add", "table", "inet", "probe"}, path, scratchPath(), &output, 10.0) !=
      0) {
    reason = "nft does not work in a namespace: " + output;
  } else if (runInNetns({"iptables", "-A", "FORWARD", "-j", "NFQUEUE", "--queue-num", "0",
                         "--queue-bypass"},
                        path, scratchPath(), &output, 10.0) != 0) {
    reason = "iptables NFQUEUE does not work in a namespace: " + output;
  } else if (runInNetns({"tc", "qdisc", "add", "dev", "lo", "root", "tbf", "rate", "1mbit", "burst",
                         "4000", "latency", "100ms"},
                        path, scratchPath(), &output, 10.0) != 0) {
    reason = "tc tbf does not work in a namespace: " + output;
  }
  deleteNetns(probe);
  return reason.empty() ? true : fail(reason);
}

ImpairedNetwork::ImpairedNetwork(ImpairedNetworkOptions options) : options_(options) {
  static std::atomic<int> instances{0};
  prefix_ = kNamePrefix + std::to_string(getpid()) + "-" + std::to_string(instances++);
  logs_ = std::make_unique<test_support::TempDir>("clickgo_net");
  routers_[0] = std::make_unique<Router>();
  routers_[0]->host = Host::router_console;
  routers_[0]->lan_host = Host::console;
  routers_[0]->server_port = "c0";
  routers_[1] = std::make_unique<Router>();
  routers_[1]->host = Host::router_robot;
  routers_[1]->lan_host = Host::robot;
  routers_[1]->server_port = "r0";
  try {
    build();
    applySide(Side::both);
  } catch (...) {
    teardown();
    throw;
  }
}

ImpairedNetwork::~ImpairedNetwork() {
  teardown();
}

const std::string& ImpairedNetwork::logDir() const {
  return logs_->path();
}

std::string ImpairedNetwork::netnsName(Host host) const {
  return prefix_ + roleOf(host);
}

void ImpairedNetwork::build() {
  removeStaleNamespaces();
  for (Host host : kHosts) {
    mustRunIn("", {"ip", "netns", "add", netnsName(host)});  // only adds a name
    created_.push_back(netnsName(host));
    writeSysctl(host, "net/ipv6/conf/all/disable_ipv6", "1");  // no router solicitations
    writeSysctl(host, "net/ipv6/conf/default/disable_ipv6", "1");
    mustRun(host, {"ip", "link", "set", "lo", "up"});
  }
  mustRun(Host::server, {"ip", "link", "add", "br0", "type", "bridge"});
  mustRun(Host::server, {"ip", "addr", "add", std::string(kServerAddress) + "/24", "dev", "br0"});
  mustRun(Host::server, {"ip", "link", "set", "br0", "up"});
  const char* lan_addresses[2] = {kConsoleAddress, kRobotAddress};
  const char* gateways[2] = {kConsoleGateway, kRobotGateway};
  const char* publics[2] = {kConsolePublicAddress, kRobotPublicAddress};
  for (int i = 0; i < 2; ++i) {
    Router& r = *routers_[i];
    // Each pair is made inside a namespace of ours with its peer put straight into the other.
    mustRun(r.lan_host, {"ip", "link", "add", "eth0", "type", "veth", "peer", "name", "lan0",
                         "netns", netnsName(r.host)});
    mustRun(r.host, {"ip", "link", "add", "wan0", "type", "veth", "peer", "name", r.server_port,
                     "netns", netnsName(Host::server)});
    mustRun(Host::server, {"ip", "link", "set", r.server_port, "master", "br0"});
    mustRun(Host::server, {"ip", "link", "set", r.server_port, "up"});
    mustRun(r.lan_host,
            {"ip", "addr", "add", std::string(lan_addresses[i]) + "/24", "dev", "eth0"});
    mustRun(r.lan_host, {"ip", "link", "set", "eth0", "up"});
    mustRun(r.lan_host, {"ip", "route", "add", "default", "via", gateways[i]});
    mustRun(r.host, {"ip", "addr", "add", std::string(gateways[i]) + "/24", "dev", "lan0"});
    mustRun(r.host, {"ip", "link", "set", "lan0", "up"});
    mustRun(r.host, {"ip", "addr", "add", std::string(publics[i]) + "/24", "dev", "wan0"});
    mustRun(r.host, {"ip", "link", "set", "wan0", "up"});
    mustRun(r.host, {"ip", "route", "add", "default", "via", kServerAddress});
    writeSysctl(r.host, "net/ipv4/ip_forward", "1");
    // NAT: masquerade out of wan0, and from wan0 only the replies of what went out. The
    // impairment chains are filled by applySide(); outage holds the drop of setOutage().
    const std::string rules = logs_->write(netnsName(r.host) + ".nft", R"(
table inet clickgo {
  chain outage {
  }
  chain up {
  }
  chain down {
  }
  chain forward {
    type filter hook forward priority -10; policy accept;
    jump outage
    oifname "wan0" goto up
    iifname "wan0" ct state established,related goto down
    iifname "wan0" drop
  }
}
table ip clickgo_nat {
  chain postrouting {
    type nat hook postrouting priority 100; policy accept;
    oifname "wan0" masquerade
  }
}
)");
    mustRun(r.host, {"nft", "-f", rules});
  }
}

void ImpairedNetwork::configure(const ImpairedNetworkOptions& options) {
  options_ = options;
  applySide(Side::both);
}

void ImpairedNetwork::applySide(Side side) {
  for (int i = 0; i < 2; ++i) {
    if ((side == Side::console && i != 0) || (side == Side::robot && i != 1)) {
      continue;
    }
    Router& r = *routers_[i];
    const SideImpairment& want = i == 0 ? options_.console : options_.robot;
    // Loss: numgen in the up/down chains, in 0.01 % steps.
    std::string nft = "flush chain inet clickgo up\nflush chain inet clickgo down\n";
    const std::pair<const char*, double> losses[] = {{"up", want.up.loss_pct},
                                                     {"down", want.down.loss_pct}};
    for (const auto& [chain, pct] : losses) {
      const long basis_points = std::lround(std::clamp(pct, 0.0, 100.0) * 100.0);
      if (basis_points > 0) {
        nft += std::string("add rule inet clickgo ") + chain + " numgen random mod 10000 < " +
               std::to_string(basis_points) + " counter drop\n";
      }
    }
    mustRun(r.host, {"nft", "-f", logs_->write(netnsName(r.host) + "-loss.nft", nft)});
    // Rate: tbf on the egress of each end of the WAN link.
    const struct {
      Host host;
      const char* dev;
      int rate_kbit;
      bool* present;
    } caps[] = {{r.host, "wan0", want.up.rate_kbit, &r.up_tbf},
                {Host::server, r.server_port.c_str(), want.down.rate_kbit, &r.down_tbf}};
    for (const auto& cap : caps) {
      if (cap.rate_kbit > 0) {
        mustRun(cap.host, {"tc", "qdisc", "replace", "dev", cap.dev, "root", "tbf", "rate",
                           std::to_string(cap.rate_kbit) + "kbit", "burst",
                           std::to_string(burstBytes(cap.rate_kbit)), "latency", "400ms"});
        *cap.present = true;
      } else if (*cap.present) {
        mustRun(cap.host, {"tc", "qdisc", "del", "dev", cap.dev, "root"});
        *cap.present = false;
      }
    }
    // Delay: the delayer restarts only when a delay changed.
    const bool delay_changed = !r.configured || r.applied.up.delay_ms != want.up.delay_ms ||
                               r.applied.up.jitter_ms != want.up.jitter_ms ||
                               r.applied.down.delay_ms != want.down.delay_ms ||
                               r.applied.down.jitter_ms != want.down.jitter_ms;
    if (delay_changed) {
      stopDelayer(r);
      startDelayer(r, want);
    }
    r.applied = want;
    r.configured = true;
  }
}

void ImpairedNetwork::startDelayer(Router& r, const SideImpairment& impairment) {
  // Queue 0: out of wan0 (up), queue 1: in from wan0 (down). --queue-bypass: packets pass
  // undelayed while no delayer is bound, so a dead delayer cannot stall the link.
  std::vector<std::string> argv = {CLICKGO_TEST_NETDELAY_BIN};
  const struct {
    const LinkImpairment& link;
    const char* match;
    const char* queue;
  } queues[] = {{impairment.up, "-o", "0"}, {impairment.down, "-i", "1"}};
  for (const auto& q : queues) {
    if (q.link.delay_ms <= 0.0 && q.link.jitter_ms <= 0.0) {
      continue;
    }
    mustRun(r.host, {"iptables", "-A", "FORWARD", q.match, "wan0", "-j", "NFQUEUE", "--queue-num",
                     q.queue, "--queue-bypass"});
    argv.push_back(std::string(q.queue) + ":" + formatMs(std::max(q.link.delay_ms, 0.0)) + ":" +
                   formatMs(std::max(q.link.jitter_ms, 0.0)));
  }
  if (argv.size() == 1) {
    return;  // no delay on this side
  }
  r.delayer = start(r.host, argv, {});
  // Ready once the kernel lists its queues (seen from its namespace).
  const std::string queues_file =
      "/proc/" + std::to_string(r.delayer->pid()) + "/net/netfilter/nfnetlink_queue";
  const size_t wanted = argv.size() - 1;
  const double start = steadyNow();
  while (true) {
    std::istringstream lines(readText(queues_file));
    size_t bound = 0;
    std::string line;
    while (std::getline(lines, line)) {
      bound += line.empty() ? 0 : 1;
    }
    if (bound >= wanted) {
      return;
    }
    if (!r.delayer->running() || steadyNow() - start > 10.0) {
      const std::string errors = r.delayer->stderrText();
      stopDelayer(r);
      throw std::runtime_error("clickgo-test-netdelay did not bind its queues in " +
                               netnsName(r.host) + ": " + errors);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

void ImpairedNetwork::stopDelayer(Router& r) {
  if (r.configured) {
    mustRun(r.host, {"iptables", "-F", "FORWARD"});
  }
  if (r.delayer) {
    r.delayer->terminate(2.0);
    r.delayer.reset();
  }
}

void ImpairedNetwork::setOutage(bool cut, Side side) {
  for (int i = 0; i < 2; ++i) {
    if ((side == Side::console && i != 0) || (side == Side::robot && i != 1)) {
      continue;
    }
    Router& r = *routers_[i];
    if (r.outage == cut) {
      continue;
    }
    if (cut) {
      mustRun(r.host, {"nft", "add", "rule", "inet", "clickgo", "outage", "drop"});
    } else {
      mustRun(r.host, {"nft", "flush", "chain", "inet", "clickgo", "outage"});
    }
    r.outage = cut;
  }
}

NetProcess& ImpairedNetwork::spawn(Host host, const std::vector<std::string>& argv,
                                   const std::vector<std::pair<std::string, std::string>>& env) {
  processes_.push_back(start(host, argv, env));
  return *processes_.back();
}

std::unique_ptr<NetProcess> ImpairedNetwork::start(
    Host host, const std::vector<std::string>& argv,
    const std::vector<std::pair<std::string, std::string>>& env) {
  if (argv.empty()) {
    throw std::invalid_argument("ImpairedNetwork::spawn: empty argv");
  }
  std::vector<std::string> args = argv;
  args[0] = findProgram(argv[0]);
  if (args[0].empty()) {
    throw std::runtime_error("ImpairedNetwork::spawn: " + argv[0] + " not found");
  }
  const std::string name = std::to_string(++output_seq_) + "-" + roleOf(host) + "-" +
                           args[0].substr(args[0].rfind('/') + 1);
  SpawnOptions options;
  options.stdout_file = logs_->file(name + ".out");
  options.stderr_file = logs_->file(name + ".err");
  options.env = env;
  options.netns_path = netnsPath(host);
  options.die_with_parent = true;
  Child child = test_support::spawn(args, options);
  if (child.pid <= 0) {
    throw std::runtime_error("ImpairedNetwork::spawn: cannot start " + args[0] + " in " +
                             netnsName(host));
  }
  return std::make_unique<NetProcess>(std::move(child), options.stdout_file, options.stderr_file);
}

int ImpairedNetwork::run(Host host, const std::vector<std::string>& argv, std::string* output,
                         double timeout_s) {
  if (argv.empty()) {
    throw std::invalid_argument("ImpairedNetwork::run: empty argv");
  }
  return runInNetns(argv, netnsPath(host), logs_->file("run-" + std::to_string(++output_seq_)),
                    output, timeout_s);
}

void ImpairedNetwork::mustRun(Host host, const std::vector<std::string>& argv) {
  mustRunIn(netnsPath(host), argv);
}

void ImpairedNetwork::mustRunIn(const std::string& netns_path,
                                const std::vector<std::string>& argv) {
  std::string output;
  const int status = runInNetns(argv, netns_path,
                                logs_->file("run-" + std::to_string(++output_seq_)), &output, 20.0);
  if (status != 0) {
    throw std::runtime_error(
        "ImpairedNetwork: `" + joined(argv) + "` in " +
        (netns_path.empty() ? std::string("the test's namespace") : netns_path) + " failed (" +
        std::to_string(status) + "): " + output);
  }
}

void ImpairedNetwork::writeSysctl(Host host, const std::string& key, const std::string& value) {
  bool ok = false;
  {
    ThreadInNetns inside(netnsPath(host));  // /proc/sys/net is the opener's namespace
    if (inside.ok()) {
      std::ofstream file("/proc/sys/" + key);
      file << value << "\n";
      file.close();
      ok = static_cast<bool>(file);
    }
  }
  if (!ok) {
    throw std::runtime_error("ImpairedNetwork: cannot set " + key + " in " + netnsName(host));
  }
}

int ImpairedNetwork::socketIn(Host host, int domain, int type, int protocol) const {
  ThreadInNetns inside(netnsPath(host));
  return inside.ok() ? socket(domain, type | SOCK_CLOEXEC, protocol) : -1;
}

ImpairedNetwork::DelayerStats ImpairedNetwork::delayerStats() const {
  DelayerStats stats;
  const double tick_s = 1.0 / static_cast<double>(sysconf(_SC_CLK_TCK));
  for (const auto& r : routers_) {
    if (!r || !r->delayer) {
      continue;
    }
    const std::string proc = "/proc/" + std::to_string(r->delayer->pid());
    const std::string stat = readText(proc + "/stat");
    const size_t paren = stat.rfind(')');
    if (paren != std::string::npos) {
      std::istringstream fields(stat.substr(paren + 1));
      std::string field;
      unsigned long utime = 0;
      unsigned long stime = 0;
      for (int i = 3; i <= 15 && fields >> field; ++i) {  // utime is field 14, stime 15
        if (i == 14) {
          utime = std::stoul(field);
        } else if (i == 15) {
          stime = std::stoul(field);
        }
      }
      stats.cpu_s += static_cast<double>(utime + stime) * tick_s;
    }
    // queue peer total copy_mode copy_range dropped user_dropped id_sequence 1
    std::istringstream lines(readText(proc + "/net/netfilter/nfnetlink_queue"));
    std::string line;
    while (std::getline(lines, line)) {
      unsigned long v[8] = {};
      std::istringstream in(line);
      for (auto& x : v) {
        in >> x;
      }
      stats.dropped += v[5] + v[6];
      stats.packets += v[7];
    }
  }
  return stats;
}

std::vector<std::string> ImpairedNetwork::namespacesOf(pid_t pid) {
  const pid_t owner = pid > 0 ? pid : getpid();
  std::vector<std::string> names;
  for (const auto& name : netnsNames()) {
    if (ownerOf(name) == owner) {
      names.push_back(name);
    }
  }
  return names;
}

int ImpairedNetwork::removeStaleNamespaces() {
  int removed = 0;
  for (const auto& name : netnsNames()) {
    const pid_t owner = ownerOf(name);
    if (owner > 0 && owner != getpid() && !pidAlive(owner) && deleteNetns(name)) {
      ++removed;
    }
  }
  return removed;
}

void ImpairedNetwork::teardown() {
  // SIGTERM everything first, so that the programs end in parallel, then wait for them.
  std::vector<NetProcess*> all;
  for (auto& p : processes_) {
    all.push_back(p.get());
  }
  for (auto& r : routers_) {
    if (r && r->delayer) {
      all.push_back(r->delayer.get());
    }
  }
  for (NetProcess* p : all) {
    if (p->running()) {
      kill(p->pid(), SIGTERM);
    }
  }
  const double deadline = steadyNow() + 3.0;
  for (NetProcess* p : all) {
    p->terminate(std::max(0.0, deadline - steadyNow()));
  }
  processes_.clear();
  for (auto& r : routers_) {
    if (r) {
      r->delayer.reset();
    }
  }
  for (const auto& name : created_) {
    deleteNetns(name);
  }
  created_.clear();
}

}  // namespace clickgo::test
