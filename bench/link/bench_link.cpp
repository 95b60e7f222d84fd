// clickgo-link-bench: the link figures of the product, measured through the test network of
// tests/support (network namespaces; root only, nothing leaves them). One run per profile:
//
//   lan    agent and console in one network, the LAN default (UDP, multicast discovery);
//   wan    the agent on a reachable address listening on TCP, the console behind NAT on a
//          client profile: 75 ms and 1 % loss each way on the console's link, 2 Mbit/s;
//   relay  robot and console each behind NAT, both dialling clickgo-relay on the server:
//          4 legs of 37.5 ms, 1 % loss on each router, 2 Mbit/s on every link.
//
// Each run: the agent on the simulator with H.264 video, the link console stand-in takes
// control, decodes, reports its link, clicks on the floor ahead, waits for the arrival.
// Prints one markdown table (a column per profile) and one JSON line per run.
//
//   clickgo-link-bench [--profiles lan,wan,relay] [--seconds 40] [--video-kbps 800]
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "impaired_network.hpp"
#include "temp_dir.hpp"

namespace {

using clickgo::test::Host;
using clickgo::test::ImpairedNetwork;
using clickgo::test::ImpairedNetworkOptions;
using clickgo::test::NetProcess;

/// utime + stime of pid in seconds; -1 when it cannot be read.
double cpuSeconds(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto close = text.rfind(')');
  if (close == std::string::npos) {
    return -1.0;
  }
  std::istringstream fields(text.substr(close + 2));
  std::string f;
  double ticks = 0.0;
  for (int i = 3; i <= 15 && fields >> f; ++i) {
    if (i == 14 || i == 15) {
      ticks += std::stod(f);
    }
  }
  return ticks / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

double steadyNow_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string writeFile(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

nlohmann::json lastJsonLine(const std::string& text) {
  const auto end = text.find_last_not_of('\n');
  if (end == std::string::npos) {
    return nlohmann::json::value_t::discarded;
  }
  const auto start = text.rfind('\n', end);
  const std::size_t from = start == std::string::npos ? 0 : start + 1;
  return nlohmann::json::parse(text.substr(from, end + 1 - from), nullptr, false);
}

struct Run {
  std::string profile;
  nlohmann::json figures;  ///< the console's line, plus agent_cpu_pct
  std::string error;
};

Run runProfile(const std::string& profile, double seconds, int kbps) {
  Run run{profile, {}, {}};
  clickgo::test_support::TempDir dir;
  ImpairedNetworkOptions options = ImpairedNetworkOptions::clean();
  Host agent_host = Host::server, console_host = Host::server;
  std::vector<std::string> agent_link, console_link;
  bool relay = false;
  if (profile == "wan") {
    options.console.up = {75.0, 0.0, 1.0, 2000};
    options.console.down = {75.0, 0.0, 1.0, 2000};
    console_host = Host::console;
    agent_link = {"--link", writeFile(dir.path() + "/robot.yaml",
                                      "link:\n  transport: tcp\n  tcp:\n    listen_port: 7700\n")};
    console_link = {
        "--link", writeFile(dir.path() + "/console.yaml",
                            "link:\n  transport: tcp\n  tcp:\n    peers: [\"10.70.0.1:7700\"]\n")};
  } else if (profile == "relay") {
    options = ImpairedNetworkOptions{};  // the default: 4 legs of 37.5 ms, 1 %, 2 Mbit/s
    agent_host = Host::robot;
    console_host = Host::console;
    relay = true;
    agent_link = {"--link",
                  writeFile(dir.path() + "/robot.yaml",
                            "link:\n  transport: tcp\n  tcp:\n    peers: [\"10.70.0.1:7700\"]\n")};
    console_link = {
        "--link", writeFile(dir.path() + "/console.yaml",
                            "link:\n  transport: tcp\n  tcp:\n    peers: [\"10.70.0.1:7800\"]\n")};
  } else if (profile != "lan") {
    run.error = "unknown profile '" + profile + "' (lan, wan, relay)";
    return run;
  }
  ImpairedNetwork net(options);
  if (relay) {
    net.spawn(Host::server, {CLICKGO_RELAY_BIN, "--robot-id", "benchbot", "--domain", "9",
                             "--robot-port", "7700", "--console-port", "7800"});
  }
  std::vector<std::string> agent_args = {
      CLICKGO_AGENT_BIN,   "--robot",  "webot", "--world", "open_space", "--robot-id",
      "benchbot",          "--domain", "9",     "--video", "h264",       "--video-kbps",
      std::to_string(kbps)};
  agent_args.insert(agent_args.end(), agent_link.begin(), agent_link.end());
  NetProcess& agent = net.spawn(agent_host, agent_args);
  std::vector<std::string> console_args = {
      CLICKGO_LINK_CONSOLE_BIN, "--domain", "9", "--robot-id", "benchbot", "--seconds",
      std::to_string(seconds)};
  console_args.insert(console_args.end(), console_link.begin(), console_link.end());
  const double cpu0 = cpuSeconds(agent.pid());
  const double t0 = steadyNow_s();
  NetProcess& console = net.spawn(console_host, console_args);
  const int rc = console.wait(seconds + 60.0);
  const double cpu1 = cpuSeconds(agent.pid());
  const double wall = steadyNow_s() - t0;
  if (rc != 0) {
    console.kill();
    run.error =
        "the console stand-in ended with " + std::to_string(rc) + ": " + console.stderrText();
    return run;
  }
  run.figures = lastJsonLine(console.stdoutText());
  if (!run.figures.is_object()) {
    run.error = "no figures from the console: " + console.stdoutText();
    return run;
  }
  run.figures["agent_cpu_pct"] = cpu0 >= 0.0 && cpu1 >= 0.0 ? 100.0 * (cpu1 - cpu0) / wall : -1.0;
  agent.terminate();
  return run;
}

std::string cell(const nlohmann::json& j, const char* key, int decimals) {
  if (!j.is_object() || !j.contains(key)) {
    return "—";
  }
  const auto& v = j[key];
  if (v.is_boolean()) {
    return v.get<bool>() ? "yes" : "no";
  }
  const double d = v.get<double>();
  if (d < 0.0) {
    return "—";
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, d);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ClickGo link bench: the product through the test network (root only)"};
  std::string profiles = "lan,wan,relay";
  double seconds = 40.0;
  int kbps = 800;
  app.add_option("--profiles", profiles, "Comma-separated: lan, wan, relay");
  app.add_option("--seconds", seconds, "Length of each run (the click comes after 3 s)")
      ->check(CLI::Range(15.0, 600.0));
  app.add_option("--video-kbps", kbps, "H.264 target bitrate")->check(CLI::Range(100, 20000));
  CLI11_PARSE(app, argc, argv);
  std::string why;
  if (!ImpairedNetwork::available(&why)) {
    std::fprintf(stderr, "clickgo-link-bench: no test network here: %s\n", why.c_str());
    return 2;
  }
  std::vector<Run> runs;
  std::stringstream list(profiles);
  for (std::string p; std::getline(list, p, ',');) {
    std::fprintf(stderr, "running %s (%.0f s)...\n", p.c_str(), seconds);
    try {
      runs.push_back(runProfile(p, seconds, kbps));
    } catch (const std::exception& e) {
      runs.push_back({p, {}, e.what()});
    }
    if (!runs.back().error.empty()) {
      std::fprintf(stderr, "%s: %s\n", p.c_str(), runs.back().error.c_str());
    } else {
      std::printf("%s\n",
                  nlohmann::json{{"profile", p}, {"figures", runs.back().figures}}.dump().c_str());
    }
  }
  const std::vector<std::tuple<const char*, const char*, int>> rows = {
      {"video decoded (fps)", "decoded_fps", 1},
      {"samples lost", "frames_lost", 0},
      {"video payload (kbit/s)", "kbps", 0},
      {"glass-to-glass p50 (ms)", "glass_p50_ms", 0},
      {"glass-to-glass p99 (ms)", "glass_p99_ms", 0},
      {"heartbeat round trip (ms)", "rtt_ms", 0},
      {"click → first motion (ms)", "click_to_motion_ms", 0},
      {"arrived", "arrived", 0},
      {"click → arrived (s)", "click_to_arrived_s", 1},
      {"agent CPU (% of a core)", "agent_cpu_pct", 0},
  };
  std::printf("\n| figure |");
  for (const auto& r : runs) {
    std::printf(" %s |", r.profile.c_str());
  }
  std::printf("\n|---|");
  for (std::size_t i = 0; i < runs.size(); ++i) {
    std::printf("---|");
  }
  std::printf("\n");
  for (const auto& [label, key, decimals] : rows) {
    std::printf("| %s |", label);
    for (const auto& r : runs) {
      std::printf(" %s |", r.error.empty() ? cell(r.figures, key, decimals).c_str() : "failed");
    }
    std::printf("\n");
  }
  for (const auto& r : runs) {
    if (!r.error.empty()) {
      return 1;
    }
  }
  return 0;
}
