/// @file test_process.cpp
/// @brief A peer in another process: a crash (SIGKILL) and a clean stop (SIGTERM) are both
/// noticed by the readers; a clean stop leaves no /dev/shm files behind.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "process_util.hpp"
#include "transport_test_util.hpp"

extern char** environ;

namespace clickgo::transport {
namespace {

using test::loopbackOptions;
using test::Mailbox;
using test::waitUntil;

/// The peer process; killed on destruction if still running.
class Peer {
 public:
  Peer(int domain, const std::string& robot_id) {
    const std::string domain_s = std::to_string(domain);
    std::string exe = CLICKGO_TRANSPORT_PEER;
    char* argv[] = {exe.data(), const_cast<char*>(domain_s.c_str()),
                    const_cast<char*>(robot_id.c_str()), nullptr};
    if (::posix_spawn(&pid_, exe.c_str(), nullptr, nullptr, argv, environ) != 0) {
      pid_ = -1;
    }
  }
  ~Peer() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  Peer(const Peer&) = delete;
  Peer& operator=(const Peer&) = delete;
  pid_t pid() const { return pid_; }
  /// Sends sig and waits; returns the wait status.
  int stop(int sig) {
    ::kill(pid_, sig);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
    return status;
  }

 private:
  pid_t pid_ = -1;
};

struct Watch {
  Mailbox<RobotAnnouncement> robots;
  Mailbox<CmdVelocity> commands;
  std::unique_ptr<Reader<RobotAnnouncement>> robots_reader;
  std::unique_ptr<Reader<CmdVelocity>> commands_reader;
  Watch(Node& node) {
    robots_reader = node.createReader<RobotAnnouncement>(robots.callbacks());
    commands_reader = node.createReader<CmdVelocity>(commands.callbacks());
  }
  bool streaming() const { return robots.count() == 1 && commands.count() > 3; }
  bool linkLost() const {
    const auto l = commands.liveliness();
    return !l.empty() && !l.back();
  }
};

TEST(Process, AKilledPeerIsNoticed) {
  Node node(loopbackOptions(30, "peer_1", "watcher"));
  Watch watch(node);
  Peer peer(test::kDomainBase + 30, "peer_1");
  ASSERT_GT(peer.pid(), 0);
  ASSERT_TRUE(waitUntil([&] { return watch.streaming(); }, 5.0));
  const auto child_files = test_support::shmFilesOf(peer.pid());
  const auto our_files = test_support::shmFilesOf(::getpid());
  const int status = peer.stop(SIGKILL);
  EXPECT_TRUE(WIFSIGNALED(status));
  // cmd_velocity: deadline (0.2 s) then liveliness (0.5 s lease); robots: the 1 s lease.
  EXPECT_TRUE(waitUntil([&] { return watch.commands.deadlinesMissed() > 0; }, 1.0));
  EXPECT_TRUE(waitUntil([&] { return watch.linkLost(); }, 1.5));
  EXPECT_TRUE(waitUntil([&] { return !watch.robots.gone().empty(); }, 3.0));
  EXPECT_EQ(watch.robots.gone(), std::vector<std::string>{"peer_1"});
  // A SIGKILLed process cannot clean up. Remove its segments: those whose owner lock
  // ("<segment>_el", held by the creating process while it lives) nobody holds any more.
  (void)our_files;
  for (const auto& f : child_files) {
    if (f.find("/fastrtps_port") != std::string::npos || f.find("/sem.") != std::string::npos) {
      continue;  // ports are shared with the live participants of this test
    }
    const std::string lock_file = f + "_el";
    const int fd = ::open(lock_file.c_str(), O_RDWR);
    if (fd < 0) {
      continue;
    }
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {
      std::error_code ec;
      std::filesystem::remove(f, ec);
      std::filesystem::remove(lock_file, ec);
    }
    ::close(fd);
  }
}

TEST(Process, ACleanStopIsNoticedAndLeavesNoShmFiles) {
  Node node(loopbackOptions(31, "peer_2", "watcher"));
  Watch watch(node);
  Peer peer(test::kDomainBase + 31, "peer_2");
  ASSERT_GT(peer.pid(), 0);
  ASSERT_TRUE(waitUntil([&] { return watch.streaming(); }, 5.0));
  const auto child_files = test_support::shmFilesOf(peer.pid());
  const auto our_files = test_support::shmFilesOf(::getpid());
  ASSERT_FALSE(child_files.empty());
  const int status = peer.stop(SIGTERM);
  ASSERT_TRUE(WIFEXITED(status)) << "SIGTERM must be handled";
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_TRUE(waitUntil([&] { return watch.linkLost(); }, 1.5));
  EXPECT_TRUE(waitUntil([&] { return !watch.robots.gone().empty(); }, 3.0));
  for (const auto& f : child_files) {
    if (our_files.count(f) == 0) {
      EXPECT_FALSE(std::filesystem::exists(f)) << f << " left behind by the peer";
    }
  }
}

}  // namespace
}  // namespace clickgo::transport
