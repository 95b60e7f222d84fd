// clickgo-test-link-console: a console stand-in for the link tests and the link bench. It
// connects with a link profile, takes control, decodes the video (JPEG or H.264, asking for a
// keyframe when it cannot decode), sends a link report a second, clicks once on the floor
// ahead and waits for the robot to arrive, then prints one JSON line of figures and keeps its
// heartbeats going until --seconds have passed (or it is killed).
//
//   clickgo-test-link-console --domain N --robot-id ID [--link FILE] [--seconds S]
//                             [--click-after S] [--no-click]
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "clickgo/service/console_client.hpp"
#include "clickgo/transport/link_meter.hpp"
#include "clickgo/transport/link_profile.hpp"
#include "clickgo/video/decoder.hpp"

namespace {

using clickgo::service::ConsoleClient;

double steadyNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) {
    return -1.0;
  }
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::lround(q * (v.size() - 1)))];
}

/// What arrived, decoded on the DDS thread in order (a test program: the console proper
/// decodes on its bridge thread).
struct Video {
  std::mutex mutex;
  clickgo::video::Decoder decoder;
  clickgo::transport::LinkMeter meter;
  std::uint64_t received = 0, decoded = 0, bytes = 0, lost = 0, last_seq = 0;
  bool want_keyframe = true;
  std::vector<double> transit_ms, glass_ms;  ///< capture -> arrival, capture -> decoded
  double first_s = -1.0, last_s = -1.0;
  double last_arrival_s = -1.0;  ///< steady clock

  void onFrame(const clickgo::transport::VideoFrame& f) {
    const double wall = ConsoleClient::wallNow();  // one clock: the same machine
    std::lock_guard<std::mutex> lock(mutex);
    last_arrival_s = steadyNow();
    ++received;
    bytes += f.data.size();
    if (last_seq != 0 && f.seq > last_seq + 1) {
      lost += f.seq - last_seq - 1;
      decoder.reset();
    }
    last_seq = f.seq;
    meter.onFrame(f.frame_id, f.data.size(), f.stamp_s, wall, 0.0);
    transit_ms.push_back(1000.0 * (wall - f.stamp_s));
    const auto enc = clickgo::video::parseEncoding(f.encoding);
    if (enc && decoder.decode(*enc, f.data)) {
      ++decoded;
      glass_ms.push_back(1000.0 * (ConsoleClient::wallNow() - f.stamp_s));
      const double now = steadyNow();
      first_s = first_s < 0.0 ? now : first_s;
      last_s = now;
    }
    want_keyframe = *enc == clickgo::video::Encoding::h264 && decoder.waitingForKeyframe();
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ClickGo link test console"};
  int domain = 0;
  std::string robot_id, link_file;
  double seconds = 20.0, click_after_s = 3.0;
  bool no_click = false;
  app.add_option("--domain", domain)->required();
  app.add_option("--robot-id", robot_id)->required();
  app.add_option("--link", link_file, "Link profile");
  app.add_option("--seconds", seconds, "Run this long");
  app.add_option("--click-after", click_after_s, "Click this long after control is granted");
  app.add_flag("--no-click", no_click);
  CLI11_PARSE(app, argc, argv);

  clickgo::service::ConsoleClientOptions o;
  o.domain_id = domain;
  o.robot_id = robot_id;
  o.client_id = "link-console";
  try {
    if (!link_file.empty()) {
      o.link = clickgo::transport::loadLinkProfile(link_file);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  Video video;
  // Like the console (DdsBridge::relinkIfDeaf): on a TCP link that only connects out, a
  // robot silent for 3 s gets a new node, at most every 5 s.
  const bool tcp_client =
      o.link.transport == clickgo::transport::LinkTransport::tcp && o.link.tcp.listen_port == 0;
  std::unique_ptr<ConsoleClient> holder;
  const auto makeClient = [&] {
    holder.reset();
    holder = std::make_unique<ConsoleClient>(o);
    holder->setFrameSink([&](const clickgo::transport::VideoFrame& f) { video.onFrame(f); });
  };
  makeClient();
  int relinks = 0;
  double last_relink_s = -1e9;
  const double t0 = steadyNow();
  nlohmann::json out;
  bool clicked = no_click, arrived = false, moving = false;
  double control_s = -1.0, click_s = -1.0, click_wall_s = -1.0, motion_wall_s = -1.0;
  double arrived_s = -1.0;
  double next_report_s = t0 + 1.0;
  while (steadyNow() - t0 < seconds) {
    const double now = steadyNow();
    double heard_s = -1.0;
    {
      std::lock_guard<std::mutex> lock(video.mutex);
      heard_s = video.last_arrival_s;
    }
    if (tcp_client && heard_s > 0.0 && now - heard_s > 3.0 && now - last_relink_s > 5.0) {
      last_relink_s = now;
      ++relinks;
      std::fprintf(stderr, "no video for %.1f s: a new node\n", now - heard_s);
      makeClient();
    }
    ConsoleClient& client = *holder;
    if (control_s < 0.0 && client.inControl()) {
      control_s = now;
      std::fprintf(stderr, "in control after %.2f s\n", now - t0);
    }
    if (!clicked && control_s >= 0.0 && now - control_s >= click_after_s) {
      clickgo::transport::VideoFrame frame;
      if (client.waitForFrame(0.5, &frame)) {
        click_wall_s = ConsoleClient::wallNow();
        client.sendGoal(77, frame.frame_id, 0.5 * frame.width_px, 0.8 * frame.height_px);
        click_s = steadyNow();
        clicked = true;
        std::fprintf(stderr, "clicked after %.2f s\n", click_s - t0);
      }
    }
    if (click_s >= 0.0 && !moving) {
      // The robot's own stamp of the first odometry that moves: when the robot moved, not
      // when the console heard of it (one clock: console and robot share the machine).
      if (const auto odo = client.latestOdometry(); odo && std::abs(odo->v_mps) > 0.002) {
        moving = true;
        motion_wall_s = odo->stamp_s;
      }
    }
    if (click_s >= 0.0 && !arrived) {
      if (const auto st = client.latestStatus();
          st && st->goal_id == 77 && st->state == clickgo::core::NavState::arrived) {
        arrived = true;
        arrived_s = steadyNow();
      }
    }
    {
      const auto rtt = client.rtt();  // before video.mutex: never hold it into the client
      std::lock_guard<std::mutex> lock(video.mutex);
      if (auto r = video.meter.report(ConsoleClient::wallNow(), rtt ? *rtt : -1.0,
                                      video.want_keyframe && now >= next_report_s - 0.5)) {
        client.sendLinkReport(*r);
        next_report_s = now + 1.0;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::fprintf(stderr, "loop done after %.2f s\n", steadyNow() - t0);
  const auto rtt = holder->rtt();
  std::lock_guard<std::mutex> lock(video.mutex);
  const double span = video.last_s - video.first_s;
  out["frames_received"] = video.received;
  out["frames_decoded"] = video.decoded;
  out["frames_lost"] = video.lost;
  out["decoded_fps"] = span > 0.0 ? (video.decoded - 1) / span : 0.0;
  out["kbps"] = span > 0.0 ? 8.0 * video.bytes / 1000.0 / (steadyNow() - t0) : 0.0;
  out["transit_p50_ms"] = percentile(video.transit_ms, 0.5);
  out["glass_p50_ms"] = percentile(video.glass_ms, 0.5);
  out["glass_p99_ms"] = percentile(video.glass_ms, 0.99);
  out["rtt_ms"] = rtt ? 1000.0 * *rtt : -1.0;
  out["in_control"] = control_s >= 0.0;
  out["clicked"] = click_s >= 0.0;
  out["click_to_motion_ms"] = motion_wall_s >= 0.0 ? 1000.0 * (motion_wall_s - click_wall_s) : -1.0;
  out["arrived"] = arrived;
  out["click_to_arrived_s"] = arrived ? arrived_s - click_s : -1.0;
  out["relinks"] = relinks;
  std::printf("%s\n", out.dump().c_str());
  std::fflush(stdout);
  return 0;
}
