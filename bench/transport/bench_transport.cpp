/// @file bench_transport.cpp
/// @brief Transport figures between two processes on this host (the usual agent/console
/// split): heartbeat round trip, 300 KB video one-way latency, and a 30 fps 300 KB stream.
///
/// main() forks an echo process before any DDS thread exists. The echo answers each
/// heartbeat, and for each video frame sends back how long the frame took (both processes
/// read the same system clock). Run: bench_transport [--udp] [--benchmark_filter=...];
/// --udp turns shared memory off, so the figures are those of the UDP (network) path.

#include <benchmark/benchmark.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "clickgo/transport/node.hpp"
#include "clickgo/transport/shutdown.hpp"

namespace {

using namespace clickgo::transport;

constexpr int kDomain = 150;  // outside the tests' 100..149
constexpr const char* kRobot = "bench";
bool g_udp_only = false;

double nowS() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

NodeOptions options(const char* name) {
  NodeOptions o;
  o.domain_id = kDomain;
  o.robot_id = kRobot;
  o.participant_name = name;
  o.loopback_only = true;
  o.shared_memory = !g_udp_only;
  return o;
}

/// The echo process: heartbeats come back; each video frame is answered with a heartbeat
/// whose echo_seq is the frame id and echo_receive_stamp_s its arrival time.
int runEcho() {
  installShutdownHandlers();
  Node node(options("echo"));
  auto out = node.createWriter<Heartbeat>();
  Writer<Heartbeat>* w = out.get();
  ReaderCallbacks<Heartbeat> hb;
  hb.on_data = [w](const Heartbeat& h) {
    if (h.sender_id == "bench") {
      w->write(Heartbeat{"echo", h.seq, nowS(), h.seq, h.send_stamp_s, nowS()});
    }
  };
  ReaderCallbacks<VideoFrame> video;
  video.on_data = [w](const VideoFrame& f) {
    const double t = nowS();
    w->write(Heartbeat{"video", f.frame_id, t, f.frame_id, f.stamp_s, t});
  };
  auto hb_reader = node.createReader<Heartbeat>(hb);
  auto video_reader = node.createReader<VideoFrame>(video);
  waitForShutdown(3600.0);
  return 0;
}

/// The measuring side, shared by every benchmark.
class Bench {
 public:
  Bench() : node_(options("bench")) {
    ReaderCallbacks<Heartbeat> cb;
    cb.on_data = [this](const Heartbeat& h) {
      if (h.sender_id == "bench") {
        return;
      }
      std::lock_guard<std::mutex> lock(mutex_);
      if (h.sender_id == "echo") {
        echoes_[h.echo_seq] = nowS();
      } else {
        frames_[h.echo_seq] = h.echo_receive_stamp_s - h.echo_send_stamp_s;
      }
      cv_.notify_all();
    };
    reader_ = node_.createReader<Heartbeat>(cb);
    heartbeat_ = node_.createWriter<Heartbeat>();
    video_ = node_.createWriter<VideoFrame>();
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (!ready() && std::chrono::steady_clock::now() < end) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));  // let discovery settle
  }

  /// Round trip of one heartbeat (s), or a negative value if it was lost.
  double ping(std::uint64_t seq) {
    const double t0 = nowS();
    heartbeat_->write(Heartbeat{"bench", seq, t0, 0, 0.0, 0.0});
    std::unique_lock<std::mutex> lock(mutex_);
    if (!cv_.wait_for(lock, std::chrono::milliseconds(200),
                      [&] { return echoes_.count(seq) > 0; })) {
      return -1.0;
    }
    return echoes_[seq] - t0;
  }

  /// Sends one frame; returns its one-way latency (s), negative if it did not arrive within
  /// wait_s.
  double frame(VideoFrame& f, std::uint64_t id, double wait_s) {
    f.frame_id = id;
    f.stamp_s = nowS();
    video_->write(f);
    std::unique_lock<std::mutex> lock(mutex_);
    if (!cv_.wait_for(lock, std::chrono::duration<double>(wait_s),
                      [&] { return frames_.count(id) > 0; })) {
      return -1.0;
    }
    return frames_[id];
  }

  void send(VideoFrame& f, std::uint64_t id) {
    f.frame_id = id;
    f.stamp_s = nowS();
    video_->write(f);
  }
  /// Latencies (s) of the frames with ids in [first, last).
  std::vector<double> received(std::uint64_t first, std::uint64_t last) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<double> out;
    for (auto it = frames_.lower_bound(first); it != frames_.end() && it->first < last; ++it) {
      out.push_back(it->second);
    }
    return out;
  }
  bool ready() const {
    return heartbeat_->matchedReaders() > 0 && video_->matchedReaders() > 0 &&
           reader_->matchedWriters() > 0;
  }

 private:
  Node node_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::map<std::uint64_t, double> echoes_;
  std::map<std::uint64_t, double> frames_;
  std::unique_ptr<Reader<Heartbeat>> reader_;
  std::unique_ptr<Writer<Heartbeat>> heartbeat_;
  std::unique_ptr<Writer<VideoFrame>> video_;
};

Bench* g_bench = nullptr;
std::uint64_t g_seq = 1;

double percentile(std::vector<double> v, double p) {
  if (v.empty()) {
    return -1.0;
  }
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5);
  return v[std::min(i, v.size() - 1)];
}

void reportLatency(benchmark::State& state, const std::vector<double>& lat_s, int sent) {
  state.counters["p50_us"] = percentile(lat_s, 0.5) * 1e6;
  state.counters["p99_us"] = percentile(lat_s, 0.99) * 1e6;
  state.counters["delivered_pct"] = 100.0 * static_cast<double>(lat_s.size()) / sent;
}

void BM_HeartbeatRoundTrip(benchmark::State& state) {
  std::vector<double> rtt;
  int sent = 0;
  for (auto _ : state) {
    const double r = g_bench->ping(g_seq++);
    ++sent;
    if (r >= 0.0) {
      rtt.push_back(r);
      state.SetIterationTime(r);
    } else {
      state.SetIterationTime(0.2);
    }
  }
  reportLatency(state, rtt, sent);
  state.counters["one_way_p50_us"] = percentile(rtt, 0.5) * 0.5e6;
}
BENCHMARK(BM_HeartbeatRoundTrip)->UseManualTime()->Iterations(2000)->Unit(benchmark::kMicrosecond);

void BM_VideoOneWay(benchmark::State& state) {
  VideoFrame f;
  f.width_px = 1280;
  f.height_px = 720;
  f.data.assign(static_cast<std::size_t>(state.range(0)), 0xa5);
  std::vector<double> lat;
  int sent = 0;
  for (auto _ : state) {
    const double l = g_bench->frame(f, g_seq++, 0.5);
    ++sent;
    state.SetIterationTime(l >= 0.0 ? l : 0.5);
    if (l >= 0.0) {
      lat.push_back(l);
    }
  }
  reportLatency(state, lat, sent);
  state.SetBytesProcessed(static_cast<int64_t>(lat.size()) * state.range(0));
}
BENCHMARK(BM_VideoOneWay)
    ->Arg(30 << 10)
    ->Arg(300 << 10)
    ->Arg(1 << 20)
    ->UseManualTime()
    ->Iterations(200)
    ->Unit(benchmark::kMicrosecond);

/// 300 KB frames at a fixed rate, without waiting for each: what a camera stream gets.
void BM_VideoStream(benchmark::State& state) {
  const double fps = static_cast<double>(state.range(0));
  const int frames = 150;
  VideoFrame f;
  f.data.assign(300 << 10, 0x5a);
  for (auto _ : state) {
    const std::uint64_t first = g_seq;
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < frames; ++i) {
      std::this_thread::sleep_until(start + std::chrono::duration_cast<std::chrono::nanoseconds>(
                                                std::chrono::duration<double>(i / fps)));
      g_bench->send(f, g_seq++);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    const auto lat = g_bench->received(first, g_seq);
    reportLatency(state, lat, frames);
    state.counters["fps_delivered"] = static_cast<double>(lat.size()) / (frames / fps);
  }
}
BENCHMARK(BM_VideoStream)->Arg(30)->Arg(60)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--udp") {
      g_udp_only = true;
      for (int j = i; j + 1 < argc; ++j) {
        argv[j] = argv[j + 1];
      }
      --argc;
      break;
    }
  }
  const pid_t echo = ::fork();  // before any DDS thread exists
  if (echo < 0) {
    std::perror("fork");
    return 1;
  }
  if (echo == 0) {
    ::_exit(runEcho());
  }
  int rc = 0;
  {
    Bench bench;
    g_bench = &bench;
    if (!bench.ready()) {
      std::fprintf(stderr, "bench_transport: the echo process did not match\n");
      rc = 1;
    } else {
      benchmark::Initialize(&argc, argv);
      benchmark::RunSpecifiedBenchmarks();
      benchmark::Shutdown();
    }
    g_bench = nullptr;
  }
  ::kill(echo, SIGTERM);
  ::waitpid(echo, nullptr, 0);
  return rc;
}
