// clickgo-agent-probe: measures the agent's figures (issue 4) and prints them.
//
//   clickgo-agent-probe [--robot FILE] [--world FILE] [--seconds S] [--trials N] [--json OUT]
//
// Phase 1 runs the real clickgo-agent binary (beside this program) as a child process with a
// console client attached: agent CPU (from /proc/<pid>/stat) and memory (VmRSS) over S
// seconds with the simulator at 30 fps, and the video delivered (frames/s, size, latency).
// Phase 2 runs the agent service in-process: click received -> first motion command, and
// joystick stream stopped -> command zero / base stopped, over N trials each.
//
//   clickgo-agent-probe --accuracy N [--world FILE] [--noise ideal|realistic]
//                       [--realtime-factor F]
//
// runs only the accuracy phase: N times, a fresh in-process agent on the world, a click (a
// whole pixel, as a mouse gives) on the world's goal in the first frame, over DDS, and the
// simulator's ground truth at "arrived": the whole chain of the product (video, click on a
// frame, pose history, far-goal refinement from later frames, navigation) as the console uses
// it, which clickgo-bench (no DDS, no JPEG) does not cover.
//
//   clickgo-agent-probe --flood [--flood-rate N] [--flood-seconds S]
//
// runs only the flood phase: an in-process agent with console A in control, and a second
// process (this program with --flood-worker) in the robot's partition that writes N samples
// a second for S seconds (goals, velocity, control commands and heartbeats in turn, as a
// console not in control). Before and during the flood: the agent's control period (p50,
// p99, max), the latency of A's stop (sent -> applied by the agent) and this process's RSS.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <thread>

#include "clickgo/core/hardware_config.hpp"
#include "clickgo/core/projection.hpp"
#include "clickgo/core/robot_config.hpp"
#include "clickgo/core/version.hpp"
#include "clickgo/ros2/sim_robot.hpp"
#include "clickgo/service/agent_service.hpp"
#include "clickgo/service/console_client.hpp"
#include "clickgo/sim/world.hpp"
#include "hardware_parts.hpp"

namespace {

using clickgo::service::ConsoleClient;

double steadyNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void sleepFor(double s) {
  std::this_thread::sleep_for(std::chrono::duration<double>(s));
}

bool waitUntil(const std::function<bool()>& pred, double timeout_s) {
  const double end = steadyNow() + timeout_s;
  while (steadyNow() < end) {
    if (pred()) {
      return true;
    }
    sleepFor(0.001);
  }
  return pred();
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) {
    return std::nan("");
  }
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::clamp(p, 0.0, 1.0) * (v.size() - 1) + 0.5);
  return v[i];
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) {
    s += x;
  }
  return v.empty() ? std::nan("") : s / v.size();
}

/// utime + stime of a process, seconds.
double cpuSeconds(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto close = text.rfind(')');
  if (close == std::string::npos) {
    return std::nan("");
  }
  std::istringstream rest(text.substr(close + 2));
  std::string field;
  double utime = 0, stime = 0;
  for (int i = 3; i <= 15 && rest >> field; ++i) {
    if (i == 14) {
      utime = std::stod(field);
    } else if (i == 15) {
      stime = std::stod(field);
    }
  }
  return (utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

double rssMb(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) {
      return std::stod(line.substr(6)) / 1024.0;
    }
  }
  return std::nan("");
}

std::string selfDir() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n <= 0) {
    return ".";
  }
  std::string p(buf, static_cast<std::size_t>(n));
  return p.substr(0, p.rfind('/'));
}

std::optional<clickgo::core::Pixel> pixelOf(const clickgo::transport::RobotDescription& d,
                                            const clickgo::transport::VideoFrame& f,
                                            const Eigen::Vector2d& world_point) {
  const auto rig = d.robot.rig();
  const clickgo::core::Projector proj(rig.camera(), rig.baseToOptical(f.joints_deg),
                                      d.robot.max_range_m);
  const auto hit = proj.floorToPixel(
      clickgo::core::transformPoint(clickgo::core::inverse(f.odom_pose), world_point));
  if (!hit.ok()) {
    return std::nullopt;
  }
  return hit.pixel;
}

struct Figures {
  nlohmann::ordered_json j;
};

void phaseProcess(const std::string& robot, const std::string& world, double seconds, int domain,
                  Figures& fig) {
  const std::string id = "probe" + std::to_string(getpid());
  const std::string bin = selfDir() + "/clickgo-agent";
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = ::open("/dev/null", O_WRONLY);
    dup2(fd, STDOUT_FILENO);
    execl(bin.c_str(), bin.c_str(), "--robot", robot.c_str(), "--world", world.c_str(),
          "--robot-id", id.c_str(), "--domain", std::to_string(domain).c_str(), "--log-json",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  clickgo::service::ConsoleClientOptions o;
  o.domain_id = domain;
  o.robot_id = id;
  ConsoleClient client(o);
  clickgo::transport::VideoFrame frame;
  if (!client.waitForFrame(60.0, &frame)) {
    std::cerr << "probe: no video from the agent\n";
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
    return;
  }
  sleepFor(2.0);  // settle
  client.resetVideoStats();
  const double cpu0 = cpuSeconds(pid);
  const double t0 = steadyNow();
  double rss_max = 0;
  std::fprintf(stderr, "probe: measuring the agent process for %.0f s ...\n", seconds);
  while (steadyNow() - t0 < seconds) {
    sleepFor(0.5);
    rss_max = std::max(rss_max, rssMb(pid));
  }
  const double cpu1 = cpuSeconds(pid);
  const double elapsed = steadyNow() - t0;
  const auto video = client.videoStats();
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  const double span = video.last_s - video.first_s;
  auto& j = fig.j["process"];
  j["seconds"] = elapsed;
  j["cpu_percent_of_one_core"] = 100.0 * (cpu1 - cpu0) / elapsed;
  j["rss_mb_max"] = rss_max;
  j["video_fps"] = video.frames > 1 ? (video.frames - 1) / span : 0.0;
  j["video_frame_kb_mean"] = video.frames ? video.bytes / 1024.0 / video.frames : 0.0;
  j["video_mbit_per_s"] = span > 0 ? video.bytes * 8.0 / 1e6 / span : 0.0;
  j["video_latency_ms_p50"] = 1000.0 * percentile(video.latencies_s, 0.5);
  j["video_latency_ms_p99"] = 1000.0 * percentile(video.latencies_s, 0.99);
  j["exit_code_on_sigterm"] = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/// An agent service in this process and a console client beside it, connected.
struct InProcess {
  explicit InProcess(const clickgo::service::AgentOptions& o)
      : agent(o, log), client(clientOptions(o)) {
    agent.start();
  }
  static clickgo::service::ConsoleClientOptions clientOptions(
      const clickgo::service::AgentOptions& o) {
    clickgo::service::ConsoleClientOptions c;
    c.domain_id = o.domain_id;
    c.robot_id = o.robot_id;
    c.loopback_only = true;
    return c;
  }
  /// The description received and the link up (the client's heartbeats arrived).
  bool connect(clickgo::transport::RobotDescription* desc) {
    return client.waitForDescription(60.0, desc) &&
           waitUntil([&] { return agent.snapshot().link == "up"; }, 10.0);
  }
  std::ostringstream log;  ///< JSON lines (log_json) land here, not on the terminal
  clickgo::service::AgentService agent;
  ConsoleClient client;
};

clickgo::service::AgentOptions inProcessOptions(const std::string& robot, const std::string& world,
                                                const std::string& robot_id, int domain) {
  clickgo::service::AgentOptions o;
  o.robot_file = robot;
  o.world_file = world;
  o.robot_id = robot_id;
  o.domain_id = domain;
  o.loopback_only = true;
  o.log_json = true;
  return o;
}

void phaseInProcess(const std::string& robot, const std::string& world, int trials, int domain,
                    Figures& fig) {
  InProcess run(inProcessOptions(robot, world, "probein" + std::to_string(getpid()), domain));
  auto& agent = run.agent;
  auto& client = run.client;
  clickgo::transport::RobotDescription desc;
  if (!run.connect(&desc)) {
    std::cerr << "probe: in-process agent not reachable\n";
    return;
  }
  std::vector<double> click_to_motion, click_to_status;
  for (int i = 0; i < trials; ++i) {
    clickgo::transport::VideoFrame frame;
    client.waitForFrame(5.0, &frame);
    sleepFor(0.1);
    client.waitForFrame(5.0, &frame, frame.frame_id);
    const auto px = pixelOf(desc, frame, {2.0, 0.0});
    if (!px) {
      break;
    }
    const std::uint64_t goal = 1000 + static_cast<std::uint64_t>(i);
    const double sent = steadyNow();
    client.sendGoal(goal, frame.frame_id, px->u, px->v);
    if (client.waitForStatus(
            [&](const clickgo::transport::NavStatus& s) {
              return s.goal_id == goal && s.state == clickgo::core::NavState::navigating;
            },
            5.0)) {
      click_to_status.push_back(steadyNow() - sent);
    }
    waitUntil([&] { return agent.snapshot().first_motion_after_goal_s > 0.0; }, 5.0);
    const auto s = agent.snapshot();
    if (s.first_motion_after_goal_s > 0.0) {
      click_to_motion.push_back(s.first_motion_after_goal_s - s.last_goal_received_s);
    }
    sleepFor(0.5);
    client.sendControl(clickgo::transport::CmdControl::Command::cancel);
    waitUntil([&] { return agent.snapshot().true_v_mps == 0.0; }, 5.0);
  }
  std::vector<double> to_command_zero, to_base_stopped;
  for (int i = 0; i < trials; ++i) {
    const double v = (i % 2 == 0) ? -0.3 : 0.3;
    client.startJoystick(v, 0.0, 20.0);
    waitUntil([&] { return std::abs(agent.snapshot().true_v_mps) > 0.25; }, 5.0);
    client.stopJoystick();
    const double t0 = steadyNow();
    waitUntil([&] { return agent.snapshot().commanded_v_mps == 0.0; }, 3.0);
    to_command_zero.push_back(steadyNow() - t0);
    waitUntil([&] { return std::abs(agent.snapshot().true_v_mps) < 1e-3; }, 5.0);
    to_base_stopped.push_back(steadyNow() - t0);
    sleepFor(0.3);
  }
  agent.stop();
  auto& j = fig.j["in_process"];
  j["trials"] = trials;
  j["click_received_to_first_motion_command_ms_mean"] = 1000.0 * mean(click_to_motion);
  j["click_received_to_first_motion_command_ms_max"] = 1000.0 * percentile(click_to_motion, 1.0);
  j["click_sent_to_navigating_status_ms_mean"] = 1000.0 * mean(click_to_status);
  j["stream_stopped_to_command_zero_ms_mean"] = 1000.0 * mean(to_command_zero);
  j["stream_stopped_to_command_zero_ms_max"] = 1000.0 * percentile(to_command_zero, 1.0);
  j["stream_stopped_to_base_stopped_ms_mean"] = 1000.0 * mean(to_base_stopped);
  j["stream_stopped_to_base_stopped_ms_max"] = 1000.0 * percentile(to_base_stopped, 1.0);
}

void phaseAccuracy(const std::string& robot, const std::string& world_file, int trials, int domain,
                   double realtime_factor, const std::string& noise, Figures& fig) {
  namespace cc = clickgo::core;
  const clickgo::sim::World world = clickgo::sim::loadWorld(world_file);
  if (!world.has_goal) {
    throw std::runtime_error(world_file + ": the world has no goal to click on");
  }
  std::vector<double> err_m, dyaw_rad, time_s;
  int arrived = 0, failed = 0, collided = 0;
  for (int i = 0; i < trials; ++i) {
    auto o = inProcessOptions(
        robot, world_file, "probeacc" + std::to_string(getpid()) + "_" + std::to_string(i), domain);
    o.realtime_factor = realtime_factor;
    o.sim_noise = noise;  // realistic: a new draw of calibration/odometry/lidar errors per trial
    o.sim_seed = static_cast<std::uint64_t>(i + 1);
    InProcess run(o);
    auto& agent = run.agent;
    auto& client = run.client;
    clickgo::transport::RobotDescription desc;
    clickgo::transport::VideoFrame frame;
    if (!run.connect(&desc) || !client.waitForFrame(10.0, &frame)) {
      throw std::runtime_error("the in-process agent is not reachable");
    }
    // Where the goal really appears (the true camera, which differs from the robot file's
    // calibration under realistic noise): where an operator sees it and clicks. The robot is
    // at rest, so the frame shown is the picture of now.
    clickgo::core::Pixel true_px;
    if (!agent.truePixelOf({world.goal.x_m, world.goal.y_m}, &true_px)) {
      throw std::runtime_error(world_file + ": the goal is not in the first frame");
    }
    const std::optional<clickgo::core::Pixel> px = true_px;
    // The operator's hand: the realistic profile's click noise (sigma 1.5 px, docs/CONTRACT.md
    // §Simulator and noise profiles) when realistic, from its own
    // stream (the simulator draws its calibration errors from the seed itself); a whole pixel.
    double du_px = 0.0, dv_px = 0.0;
    if (noise == "realistic") {
      std::mt19937_64 rng(o.sim_seed ^ 0xc2b2ae3d27d4eb4full);
      std::normal_distribution<double> hand(0.0, 1.5);
      du_px = hand(rng);
      dv_px = hand(rng);
    }
    const double u_px = std::round(px->u + du_px);
    const double v_px = std::round(px->v + dv_px);
    const std::uint64_t goal = 5000 + static_cast<std::uint64_t>(i);
    const double sim0 = agent.snapshot().sim_time_s;
    const double dyaw_goal = cc::wrapAngle(world.goal.yaw_rad - world.start.yaw_rad);
    client.sendGoal(goal, frame.frame_id, u_px, v_px,
                    std::abs(dyaw_goal) > 1e-6 ? std::optional<double>(dyaw_goal) : std::nullopt);
    clickgo::transport::NavStatus end;
    const bool ended = client.waitForStatus(
        [&](const clickgo::transport::NavStatus& s) {
          return s.goal_id == goal && (s.state == clickgo::core::NavState::arrived ||
                                       s.state == clickgo::core::NavState::failed);
        },
        1.5 * world.timeout_s / realtime_factor + 10.0, &end);
    const auto snap = agent.snapshot();
    agent.stop();
    if (snap.collided) {
      ++collided;
    }
    if (!ended || end.state != clickgo::core::NavState::arrived) {
      ++failed;
      std::fprintf(stderr, "probe: trial %d: %s %s\n", i + 1,
                   ended ? clickgo::core::navStateName(end.state) : "timeout", end.reason.c_str());
      continue;
    }
    ++arrived;
    err_m.push_back(
        std::hypot(snap.true_pose.x_m - world.goal.x_m, snap.true_pose.y_m - world.goal.y_m));
    dyaw_rad.push_back(std::abs(cc::wrapAngle(snap.true_pose.yaw_rad - world.goal.yaw_rad)));
    time_s.push_back(snap.sim_time_s - sim0);
    std::fprintf(stderr, "probe: trial %d: arrived, error %.1f cm, |dyaw| %.3f rad, %.1f s\n",
                 i + 1, 100.0 * err_m.back(), dyaw_rad.back(), time_s.back());
  }
  auto& j = fig.j["accuracy"];
  j["world"] = world.name;
  j["noise"] = noise;
  j["trials"] = trials;
  j["arrived"] = arrived;
  j["failed"] = failed;
  j["collisions"] = collided;
  j["error_cm_mean"] = 100.0 * mean(err_m);
  j["error_cm_max"] = 100.0 * percentile(err_m, 1.0);
  j["dyaw_rad_mean"] = mean(dyaw_rad);
  j["time_s_mean"] = mean(time_s);
}

/// The flooder: a participant that never asked for control writes `rate` samples a second.
int floodWorker(int domain, const std::string& robot_id, double rate, double seconds) {
  clickgo::service::ConsoleClientOptions o;
  o.domain_id = domain;
  o.robot_id = robot_id;
  o.client_id = "flood";
  o.loopback_only = true;
  o.take_control = false;
  ConsoleClient client(o);
  sleepFor(2.0);  // discovery
  std::printf("flooding\n");
  std::fflush(stdout);
  namespace t = clickgo::transport;
  const double t0 = steadyNow();
  std::uint64_t n = 0;
  while (steadyNow() - t0 < seconds) {
    const auto due = static_cast<std::uint64_t>((steadyNow() - t0) * rate);
    for (; n < due; ++n) {
      const double now = ConsoleClient::wallNow();
      switch (n % 4) {
        case 0:
          client.sendGoalRaw(t::CmdGoal{now, 1000000 + n, 1, 320.0, 400.0, false, 0.0});
          break;
        case 1:
          client.sendVelocityRaw(t::CmdVelocity{now, n, 0.3, 0.2, true});
          break;
        case 2: {
          t::CmdControl c;
          c.stamp_s = now + 1e6;  // far in the future, the largest sequence number
          c.seq = ~0ull;
          c.command = t::CmdControl::Command::resume;
          client.sendControlRaw(c);
          break;
        }
        default: {
          t::CmdControl c;
          c.stamp_s = now;
          c.seq = n;
          c.command = t::CmdControl::Command::take_control;
          client.sendControlRaw(c);
          break;
        }
      }
    }
    sleepFor(0.001);
  }
  std::printf("sent %llu\n", static_cast<unsigned long long>(n));
  return 0;
}

struct Window {
  std::vector<double> periods_s, stop_latencies_s;
  double rss_max_mb = 0.0;
};

/// Stops of console A measured over `seconds`: A drives by joystick, stops, and so on.
void measureWindow(clickgo::service::AgentService& agent, ConsoleClient& client, double seconds,
                   Window& w) {
  struct {
    clickgo::service::AgentService& agent;
    ConsoleClient& client;
  } run{agent, client};
  run.agent.takeControlPeriods();
  const double t0 = steadyNow();
  while (steadyNow() - t0 < seconds) {
    run.client.startJoystick(0.2, 0.0);
    waitUntil([&] { return run.agent.snapshot().commanded_v_mps > 0.05; }, 1.0);
    run.client.stopJoystick();
    const double before = run.agent.snapshot().last_stop_applied_s;
    const double sent = steadyNow();
    run.client.sendControl(clickgo::transport::CmdControl::Command::stop);
    if (waitUntil([&] { return run.agent.snapshot().last_stop_applied_s > before; }, 2.0)) {
      w.stop_latencies_s.push_back(run.agent.snapshot().last_stop_applied_s - sent);
    } else {
      w.stop_latencies_s.push_back(std::nan(""));
    }
    w.rss_max_mb = std::max(w.rss_max_mb, rssMb(getpid()));
    sleepFor(0.1);
  }
  const auto p = run.agent.takeControlPeriods();
  w.periods_s.insert(w.periods_s.end(), p.begin(), p.end());
}

nlohmann::ordered_json windowJson(const Window& w) {
  nlohmann::ordered_json j;
  j["control_period_ms_p50"] = 1000.0 * percentile(w.periods_s, 0.5);
  j["control_period_ms_p99"] = 1000.0 * percentile(w.periods_s, 0.99);
  j["control_period_ms_max"] = 1000.0 * percentile(w.periods_s, 1.0);
  j["stops"] = w.stop_latencies_s.size();
  j["stop_latency_ms_p50"] = 1000.0 * percentile(w.stop_latencies_s, 0.5);
  j["stop_latency_ms_max"] = 1000.0 * percentile(w.stop_latencies_s, 1.0);
  j["rss_mb_max"] = w.rss_max_mb;
  return j;
}

void phaseFlood(const std::string& robot, const std::string& world, int domain, double rate,
                double seconds, Figures& fig) {
  const std::string id = "probeflood" + std::to_string(getpid());
  InProcess run(inProcessOptions(robot, world, id, domain));
  clickgo::transport::RobotDescription desc;
  if (!run.connect(&desc)) {
    std::cerr << "probe: in-process agent not reachable\n";
    return;
  }
  sleepFor(2.0);  // settle
  const double rss_before = rssMb(getpid());
  Window before, during;
  std::fprintf(stderr, "probe: control period and stop latency without a flood ...\n");
  measureWindow(run.agent, run.client, seconds, before);
  const std::string bin = selfDir() + "/clickgo-agent-probe";
  int out[2];
  if (pipe(out) != 0) {
    throw std::runtime_error("pipe failed");
  }
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(out[1], STDOUT_FILENO);
    execl(bin.c_str(), bin.c_str(), "--flood-worker", "--domain", std::to_string(domain).c_str(),
          "--robot-id", id.c_str(), "--flood-rate", std::to_string(rate).c_str(), "--flood-seconds",
          std::to_string(seconds + 1.0).c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  close(out[1]);
  FILE* worker = fdopen(out[0], "r");
  char line[256] = {0};
  if (worker == nullptr || std::fgets(line, sizeof(line), worker) == nullptr) {
    throw std::runtime_error("the flood worker did not start");
  }
  const auto refused0 = run.agent.snapshot().commands_refused;
  std::fprintf(stderr, "probe: the same with %.0f samples/s from another participant ...\n", rate);
  sleepFor(0.5);
  measureWindow(run.agent, run.client, seconds - 0.5, during);
  std::uint64_t sent = 0;
  if (std::fgets(line, sizeof(line), worker) != nullptr) {
    sent = std::strtoull(line + 5, nullptr, 10);
  }
  fclose(worker);
  int status = 0;
  waitpid(pid, &status, 0);
  sleepFor(1.0);
  const auto snap = run.agent.snapshot();
  auto& j = fig.j["flood"];
  j["rate_samples_per_s"] = rate;
  j["seconds"] = seconds;
  j["samples_sent"] = sent;
  j["commands_refused"] = snap.commands_refused - refused0;
  j["controller_after"] = snap.controller_id;
  j["rss_mb_before"] = rss_before;
  j["rss_mb_growth_max"] = std::max(before.rss_max_mb, during.rss_max_mb) - rss_before;
  j["without_flood"] = windowJson(before);
  j["with_flood"] = windowJson(during);
}

/// Latencies of a stream sent in order and received in order and complete (reliable): the
/// i-th receipt is the (i + k)-th send for one offset k, the one that leaves no receipt
/// before its send and the smallest latencies (the next offset adds a whole send period).
std::vector<double> matchedLatencies(const std::vector<double>& sent_s,
                                     const std::vector<double>& received_s) {
  std::vector<double> best;
  double best_median = std::numeric_limits<double>::infinity();
  const long n = static_cast<long>(sent_s.size()), m = static_cast<long>(received_s.size());
  for (long k = -std::min(m, 400L); k <= std::min(n, 400L); ++k) {
    std::vector<double> lat;
    bool causal = true;
    for (long i = 0; i < m && causal; ++i) {
      const long s = i + k;
      if (s < 0 || s >= n) {
        continue;
      }
      const double d =
          received_s[static_cast<std::size_t>(i)] - sent_s[static_cast<std::size_t>(s)];
      causal = d >= 0.0;
      lat.push_back(d);
    }
    if (!causal || lat.size() < static_cast<std::size_t>(std::min(n, m) / 2 + 1)) {
      continue;
    }
    const double med = percentile(lat, 0.5);
    if (med < best_median) {
      best_median = med;
      best = std::move(lat);
    }
  }
  return best;
}

/// The ROS 2 path: the simulator served as a ROS 2 robot in this process, the agent on the
/// hardware file sim_ros2 (every stream over the ROS 2 wire), a console client.
void phaseRos2(const std::string& robot_file, const std::string& world_file, int domain,
               double seconds, Figures& fig) {
  clickgo::ros2::Ros2SimRobotOptions r;
  r.robot_file = robot_file;
  r.world_file = world_file;
  r.ros2.domain_id = domain + 1;
  r.ros2.namespace_ = "probe" + std::to_string(getpid());
  r.ros2.loopback_only = true;
  clickgo::ros2::Ros2SimRobot sim_robot(r);
  auto o = inProcessOptions(robot_file, world_file, "probero" + std::to_string(getpid()), domain);
  o.hardware_file = clickgo::service::resolveResource("sim_ros2", "hardware");
  clickgo::core::HardwareConfig hw = clickgo::core::loadHardwareConfig(o.hardware_file);
  hw.ros2.domain = r.ros2.domain_id;
  hw.ros2.namespace_ = r.ros2.namespace_;
  std::ostringstream log;
  clickgo::service::AgentService agent(o, log,
                                       clickgo::service::detail::makeHardwareParts(
                                           hw, clickgo::core::loadRobotConfig(robot_file), o));
  agent.start();
  const auto report = agent.waitForHardware(10.0);
  if (!report.ok) {
    std::cerr << "probe: no " << report.missing << " over ROS 2 (" << report.line << ")\n";
    return;
  }
  ConsoleClient client(InProcess::clientOptions(o));
  if (!waitUntil([&] { return agent.snapshot().link == "up"; }, 10.0)) {
    std::cerr << "probe: the console never got control\n";
    return;
  }
  sleepFor(2.0);
  Window w;
  std::fprintf(stderr, "probe: control period and stop latency on the ROS 2 path ...\n");
  const std::uint64_t received_before = sim_robot.counts().velocity_commands;
  (void)agent.takeCycleTimings();
  measureWindow(agent, client, seconds, w);
  const clickgo::cycle::CycleTimings timings = agent.takeCycleTimings();
  sleepFor(0.2);  // the last commands reach the robot
  const auto receipts = sim_robot.velocityCommandsSince(received_before);
  std::vector<double> received;
  for (const auto& receipt : receipts) {
    received.push_back(receipt.received_steady_s);
  }
  auto& j = fig.j["ros2"];
  j["startup"] = report.line;
  j["window"] = windowJson(w);
  j["cycle_compute_ms_p50"] = 1000.0 * percentile(timings.compute_s, 0.5);
  j["cycle_compute_ms_p99"] = 1000.0 * percentile(timings.compute_s, 0.99);
  j["cycle_compute_ms_max"] = 1000.0 * percentile(timings.compute_s, 1.0);
  j["odometry_to_cycle_ms_p50"] = 1000.0 * percentile(timings.odometry_age_s, 0.5);
  j["odometry_to_cycle_ms_p99"] = 1000.0 * percentile(timings.odometry_age_s, 0.99);
  const std::vector<double> wire = matchedLatencies(timings.command_steady_s, received);
  j["cycle_to_cmd_vel_received_ms_p50"] = 1000.0 * percentile(wire, 0.5);
  j["cycle_to_cmd_vel_received_ms_p99"] = 1000.0 * percentile(wire, 0.99);
  j["cmd_vel_matched"] = wire.size();
  j["velocity_commands_received_by_robot"] = sim_robot.counts().velocity_commands;
  agent.stop();
}

}  // namespace

int main(int argc, char** argv) {
  std::string robot = "webot", world = "open_space", json_out;
  double seconds = 20.0;
  int trials = 5;
  int domain = 200 + static_cast<int>(getpid() % 30);
  int accuracy_trials = 0;
  double realtime_factor = 1.0;
  std::string noise = "realistic";
  bool flood = false, flood_worker = false, ros2_path = false;
  double flood_rate = 20000.0, flood_seconds = 3.0;
  std::string worker_robot_id;
  CLI::App app{"clickgo-agent-probe: the agent's latency, CPU, memory and video figures"};
  app.set_version_flag("--version", clickgo::core::versionLine("clickgo-agent-probe"));
  app.add_option("--robot", robot, "Robot file or preset name");
  app.add_option("--world", world, "World file or name");
  app.add_option("--seconds", seconds, "Measurement window of the process phase")
      ->check(CLI::PositiveNumber);
  app.add_option("--trials", trials, "Trials of the latency phase")->check(CLI::Range(1, 100));
  app.add_option("--domain", domain, "DDS domain")->check(CLI::Range(0, 232));
  app.add_option("--json", json_out, "Write the figures as JSON");
  app.add_option("--accuracy", accuracy_trials,
                 "Only the accuracy phase: N clicks on the world's goal over DDS, ground truth")
      ->check(CLI::Range(1, 100));
  app.add_option("--realtime-factor", realtime_factor, "Simulator speed of the accuracy phase")
      ->check(CLI::Range(0.1, 20.0));
  app.add_option("--noise", noise, "Accuracy phase: simulator and click noise (default realistic)")
      ->check(CLI::IsMember({"ideal", "realistic"}));
  app.add_flag("--flood", flood,
               "Only the flood phase: control period, stop latency and RSS under a flood");
  app.add_option("--flood-rate", flood_rate, "Samples a second of the flood")
      ->check(CLI::Range(1.0, 200000.0));
  app.add_option("--flood-seconds", flood_seconds, "Length of the flood")
      ->check(CLI::Range(1.0, 600.0));
  app.add_flag("--flood-worker", flood_worker)->group("");  // internal: the flooding process
  app.add_flag("--ros2", ros2_path,
               "Only the ROS 2 path: the agent on the simulator served as a ROS 2 robot");
  app.add_option("--robot-id", worker_robot_id)->group("");
  CLI11_PARSE(app, argc, argv);
  if (flood_worker) {
    return floodWorker(domain, worker_robot_id, flood_rate, flood_seconds);
  }
  robot = clickgo::service::resolveResource(robot, "robots");
  world = clickgo::service::resolveResource(world, "worlds");
  Figures fig;
  try {
    if (ros2_path) {
      phaseRos2(robot, world, domain + 4, seconds > 10.0 ? 10.0 : seconds, fig);
    } else if (flood) {
      phaseFlood(robot, world, domain + 3, flood_rate, flood_seconds, fig);
    } else if (accuracy_trials > 0) {
      phaseAccuracy(robot, world, accuracy_trials, domain + 2, realtime_factor, noise, fig);
    } else {
      phaseProcess(robot, world, seconds, domain, fig);
      phaseInProcess(robot, world, trials, domain + 1, fig);
    }
  } catch (const std::exception& e) {
    std::cerr << "probe: " << e.what() << '\n';
    return 1;
  }
  std::cout << fig.j.dump(2) << '\n';
  if (!json_out.empty()) {
    std::ofstream(json_out) << fig.j.dump(2) << '\n';
  }
  return 0;
}
