/// @file test_link_loss.cpp
/// @brief Link loss over TCP: a writer node that goes is seen at once, a link that goes dead
/// (a relay that stops forwarding) within the liveliness lease, and a connection reset is
/// redialled. The figures are printed as "[figure] ..." lines.

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>

#include "link_test_util.hpp"
#include "tcp_relay.hpp"

namespace clickgo::transport {
namespace {

using test::freeTcpPort;
using test::loopbackAt;
using test::Mailbox;
using test::tcpOptions;
using test::waitUntil;
using test::writeUntilReceived;
using Clock = std::chrono::steady_clock;

std::string testRobotId() {
  return ::testing::UnitTest::GetInstance()->current_test_info()->name();
}

double seconds(Clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

/// When the reader's liveliness changed last, and to what.
struct LivelinessClock {
  std::mutex mutex;
  bool alive = false;
  Clock::time_point changed{};
  Clock::time_point writer_gone{};

  void attach(ReaderCallbacks<CmdVelocity>* cb) {
    cb->on_liveliness = [this](bool a) {
      std::lock_guard<std::mutex> lock(mutex);
      alive = a;
      changed = Clock::now();
    };
    cb->on_writer_gone = [this](const Sender&) {
      std::lock_guard<std::mutex> lock(mutex);
      if (writer_gone == Clock::time_point{}) {
        writer_gone = Clock::now();
      }
    };
  }
  bool isAlive() {
    std::lock_guard<std::mutex> lock(mutex);
    return alive;
  }
  Clock::time_point lastChange() {
    std::lock_guard<std::mutex> lock(mutex);
    return changed;
  }
};

TEST(TcpLinkLoss, LivelinessLostAtOnceWhenTheWriterNodeIsDestroyed) {
  const int port = freeTcpPort();
  const std::string id = testRobotId();
  auto console = std::make_unique<Node>(tcpOptions(33, id, "console", 0, {loopbackAt(port)}));
  Node agent(tcpOptions(33, id, "agent", port));
  LivelinessClock live;
  Mailbox<CmdVelocity> box;
  auto cb = box.callbacks();
  live.attach(&cb);
  auto reader = agent.createReader<CmdVelocity>(cb);
  auto writer = console->createWriter<CmdVelocity>();
  ASSERT_TRUE(writeUntilReceived(*writer, CmdVelocity{0.0, 1, 0.1, 0.0, true}, box, 10.0));
  ASSERT_TRUE(waitUntil([&] { return live.isAlive(); }));
  const auto t0 = Clock::now();
  writer.reset();
  console.reset();
  ASSERT_TRUE(waitUntil([&] { return !live.isAlive(); }, 3.0));
  EXPECT_TRUE(waitUntil([&] { return reader->matchedWriters() == 0; }));
  const double lost_s = seconds(live.lastChange() - t0);
  std::printf("[figure] tcp: writer node destroyed -> liveliness lost after %.3f s\n", lost_s);
  EXPECT_LT(lost_s, 1.0);
}

/// An agent streaming 100 KB frames at 30 fps and reading CmdVelocity; a console sending
/// CmdVelocity at 20 Hz through a relay; both writers' write() times are kept.
class RelayedLink : public ::testing::Test {
 protected:
  void SetUp() override {
    // The relay stands for a port forward from another port: the agent announces the
    // relay's port (wan_port), so nothing reaches it but through the relay.
    port_ = freeTcpPort();
    relay_ = std::make_unique<test::TcpRelay>(port_);
    auto agent_options = tcpOptions(34, testRobotId(), "agent", port_);
    agent_options.link.tcp.wan_port = relay_->port();
    agent_ = std::make_unique<Node>(agent_options);
    console_ = std::make_unique<Node>(
        tcpOptions(34, testRobotId(), "console", 0, {loopbackAt(relay_->port())}));
    ReaderCallbacks<CmdVelocity> cb;
    live_.attach(&cb);
    command_reader_ = agent_->createReader<CmdVelocity>(cb);
    ReaderCallbacks<VideoFrame> vcb;
    vcb.on_data = [this](const VideoFrame&) {
      ++frames_;
      last_frame_ns_ = Clock::now().time_since_epoch().count();
    };
    video_reader_ = console_->createReader<VideoFrame>(vcb);
    video_writer_ = agent_->createWriter<VideoFrame>();
    command_writer_ = console_->createWriter<CmdVelocity>();
    video_thread_ = std::thread([this] { loop(33, [this] { return writeFrame(); }); });
    command_thread_ = std::thread([this] { loop(50, [this] { return writeCommand(); }); });
    ASSERT_TRUE(waitUntil([&] { return live_.isAlive() && frames_ > 5; }, 15.0))
        << "the relayed link did not come up";
  }
  void TearDown() override {
    stop_ = true;
    if (video_thread_.joinable()) {
      video_thread_.join();
    }
    if (command_thread_.joinable()) {
      command_thread_.join();
    }
    relay_->freeze(false);
    command_writer_.reset();
    video_writer_.reset();
    video_reader_.reset();
    command_reader_.reset();
    console_.reset();
    agent_.reset();
    relay_.reset();
  }

  /// Calls write every period_ms and records the longest call.
  void loop(int period_ms, const std::function<double()>& write) {
    while (!stop_) {
      const double took = write();
      {
        std::lock_guard<std::mutex> lock(mutex_);
        longest_write_s_ = std::max(longest_write_s_, took);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(period_ms));
    }
  }
  double writeFrame() {
    frame_.frame_id++;
    frame_.data.resize(100 * 1024);
    const auto t = Clock::now();
    video_writer_->write(frame_);
    return seconds(Clock::now() - t);
  }
  double writeCommand() {
    const auto t = Clock::now();
    command_writer_->write(CmdVelocity{wireNow_s(), ++seq_, 0.2, 0.0, true});
    return seconds(Clock::now() - t);
  }
  double takeLongestWrite() {
    std::lock_guard<std::mutex> lock(mutex_);
    const double l = longest_write_s_;
    longest_write_s_ = 0.0;
    return l;
  }
  double sinceLastFrame() const {
    return seconds(Clock::now().time_since_epoch() - Clock::duration(last_frame_ns_.load()));
  }

  int port_ = 0;
  std::unique_ptr<Node> agent_;
  std::unique_ptr<test::TcpRelay> relay_;
  std::unique_ptr<Node> console_;
  LivelinessClock live_;
  std::unique_ptr<Reader<CmdVelocity>> command_reader_;
  std::unique_ptr<Reader<VideoFrame>> video_reader_;
  std::unique_ptr<Writer<VideoFrame>> video_writer_;
  std::unique_ptr<Writer<CmdVelocity>> command_writer_;
  std::atomic<int> frames_{0};
  std::atomic<Clock::rep> last_frame_ns_{0};
  std::atomic<bool> stop_{false};
  VideoFrame frame_;
  std::uint64_t seq_ = 0;
  std::mutex mutex_;
  double longest_write_s_ = 0.0;
  std::thread video_thread_;
  std::thread command_thread_;
};

TEST_F(RelayedLink, ADeadLinkIsSeenWithinTheLeaseAndComesBack) {
  takeLongestWrite();
  const auto t0 = Clock::now();
  relay_->freeze(true);
  ASSERT_TRUE(waitUntil([&] { return !live_.isAlive(); }, 5.0)) << "a dead link went unseen";
  const double lost_s = seconds(live_.lastChange() - t0);
  // Fast DDS 2.9.1 sends on TCP with a blocking write: once the socket buffers (4 MB here)
  // are full, write() waits for the link. How long until it does, at 3 MB/s of video?
  double blocked_after_s = -1.0;
  double longest_s = 0.0;
  while (seconds(Clock::now() - t0) < 12.0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    longest_s = std::max(longest_s, takeLongestWrite());
    if (longest_s > 0.2) {
      blocked_after_s = seconds(Clock::now() - t0);
      break;
    }
  }
  const double video_gap_s = sinceLastFrame();
  const auto t1 = Clock::now();
  relay_->freeze(false);
  const bool back = waitUntil([&] { return live_.isAlive() && sinceLastFrame() < 0.1; }, 20.0);
  const double back_s = seconds(Clock::now() - t1);
  std::printf(
      "[figure] tcp dead link: cmd_velocity liveliness lost after %.3f s; write() "
      "blocked (> 0.2 s) after %.1f s of dead link (-1: not in 12 s); video silent "
      "%.1f s; link back %.3f s after it revived\n",
      lost_s, blocked_after_s, video_gap_s, back_s);
  EXPECT_LT(lost_s, 1.0);  // the 0.5 s lease of cmd_velocity
  EXPECT_TRUE(back) << "the link did not come back";
}

TEST_F(RelayedLink, ALinkSlowerThanTheVideoMakesWriteWait) {
  // 3 MB/s of video into a 1 MB/s link: Fast DDS 2.9.1 sends on TCP with a blocking write,
  // so once the socket buffers are full every write() of the node (video, and the control
  // loop's odometry or status on the agent) waits for the link. If this test fails, TCP
  // sends no longer block: update link_profile.hpp.
  relay_->limit(1e6);
  takeLongestWrite();
  const auto t0 = Clock::now();
  double blocked_after_s = -1.0;
  double longest_s = 0.0;
  while (seconds(Clock::now() - t0) < 15.0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    longest_s = std::max(longest_s, takeLongestWrite());
    if (longest_s > 0.2 && blocked_after_s < 0.0) {
      blocked_after_s = seconds(Clock::now() - t0);
    }
    if (blocked_after_s > 0.0 && seconds(Clock::now() - t0) > blocked_after_s + 2.0) {
      break;
    }
  }
  relay_->limit(0.0);
  std::printf(
      "[figure] tcp link of 1 MB/s under 3 MB/s of video: write() blocked (> 0.2 s) "
      "after %.1f s; longest write() %.2f s\n",
      blocked_after_s, longest_s);
  EXPECT_GT(blocked_after_s, 0.0) << "write() never waited for the slow link";
}

TEST_F(RelayedLink, AfterAResetOnlyANewClientNodeGetsDataAgain) {
  // Fast DDS 2.9.1 redials a reset connection, but the listening side keeps sending to the
  // client over the connection that was reset (its sender resource is never updated, see
  // link_profile.hpp): the old client node stays deaf. A client node made again is served.
  const auto t0 = Clock::now();
  relay_->cut();
  ASSERT_TRUE(waitUntil([&] { return !live_.isAlive(); }, 5.0));
  const bool old_back = waitUntil([&] { return sinceLastFrame() < 0.1; }, 5.0);
  std::printf("[figure] tcp connection reset: the old client node %s within %.1f s\n",
              old_back ? "got data again" : "got no data", seconds(Clock::now() - t0));
  stop_ = true;
  command_thread_.join();
  video_thread_.join();
  command_writer_.reset();
  video_reader_.reset();
  const auto t1 = Clock::now();
  console_ = std::make_unique<Node>(
      tcpOptions(34, testRobotId(), "console-again", 0, {loopbackAt(relay_->port())}));
  Mailbox<Odometry> box;
  auto reader = console_->createReader<Odometry>(box.callbacks());
  auto writer = agent_->createWriter<Odometry>();
  EXPECT_TRUE(writeUntilReceived(*writer, Odometry{1.0, {}, 0, 0}, box, 15.0));
  std::printf(
      "[figure] tcp connection reset: a new client node got data %.3f s after it was "
      "made\n",
      seconds(Clock::now() - t1));
}

}  // namespace
}  // namespace clickgo::transport
