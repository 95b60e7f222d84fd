// The real clickgo-console binary (offscreen platform): SIGTERM and SIGINT end it like a closed
// window does — exit 0, DDS torn down, none of the /dev/shm files it had mapped left behind.
// (Before it handled the signals, a session ending or a supervisor's SIGTERM left its Fast DDS
// segments and port files in /dev/shm for good.)
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>

#include "process_util.hpp"

namespace {

using clickgo::test_support::fileExists;
using clickgo::test_support::shmFilesOf;
using clickgo::test_support::steadyNow;

void runAndSignal(int sig) {
  // A domain of this test only (the other tests use 100..232), so every file it maps is its own.
  const int domain = 50 + static_cast<int>(getpid() % 25) + (sig == SIGINT ? 25 : 0);
  clickgo::test_support::SpawnOptions o;
  o.quiet = true;
  o.env = {{"QT_QPA_PLATFORM", "offscreen"}};
  auto console = clickgo::test_support::spawn(
      {CLICKGO_CONSOLE_BIN, "--domain", std::to_string(domain), "--loopback"}, o);
  ASSERT_GT(console.pid, 0);
  const double start = steadyNow();
  while (steadyNow() - start < 20.0 && shmFilesOf(console.pid).size() < 2) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));  // its segment and ports
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const auto shm = shmFilesOf(console.pid);
  ASSERT_GE(shm.size(), 2u) << "the console never opened its Fast DDS shared memory";
  EXPECT_EQ(console.signalAndWait(sig, 10.0), 0) << "exit status after signal " << sig;
  for (const auto& f : shm) {
    EXPECT_FALSE(fileExists(f)) << f << " left behind";
  }
}

TEST(ConsoleProcess, SigtermExitsCleanlyAndLeavesNoSharedMemory) {
  runAndSignal(SIGTERM);
}

TEST(ConsoleProcess, SigintExitsCleanlyAndLeavesNoSharedMemory) {
  runAndSignal(SIGINT);
}

}  // namespace
