// The real clickgo-console binary (offscreen platform): SIGTERM and SIGINT end it like a closed
// window does — exit 0, DDS torn down, none of the /dev/shm files it had mapped left behind.
// (Before it handled the signals, a session ending or a supervisor's SIGTERM left its Fast DDS
// segments and port files in /dev/shm for good.)
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <set>
#include <string>
#include <thread>
#include <vector>

namespace {

double steadyNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

std::vector<std::string> shmFilesOf(pid_t pid) {
  std::set<std::string> files;
  std::ifstream maps("/proc/" + std::to_string(pid) + "/maps");
  std::string line;
  while (std::getline(maps, line)) {
    const auto at = line.find("/dev/shm/");
    if (at != std::string::npos) {
      std::string path = line.substr(at);
      const auto deleted = path.find(" (deleted)");
      files.insert(deleted == std::string::npos ? path : path.substr(0, deleted));
    }
  }
  return {files.begin(), files.end()};
}

/// Exit code, 128 + signal when killed by one, -1 on timeout.
int waitExit(pid_t pid, double timeout_s) {
  const double start = steadyNow();
  while (steadyNow() - start < timeout_s) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) {
      return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return -1;
}

void runAndSignal(int sig) {
  // A domain of this test process only, and nobody else on it: every file it maps is its own.
  const int domain = 100 + static_cast<int>(getpid() % 60) + (sig == SIGINT ? 60 : 0);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int null_fd = open("/dev/null", O_WRONLY);
    dup2(null_fd, STDOUT_FILENO);
    dup2(null_fd, STDERR_FILENO);
    setenv("QT_QPA_PLATFORM", "offscreen", 1);
    setenv("SKIP_DEFAULT_XML", "1", 1);
    const std::string d = std::to_string(domain);
    execl(CLICKGO_CONSOLE_BIN, CLICKGO_CONSOLE_BIN, "--domain", d.c_str(), "--loopback",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  std::vector<std::string> shm;
  const double start = steadyNow();
  while (steadyNow() - start < 20.0) {  // the discovery participant's segment and ports
    shm = shmFilesOf(pid);
    if (shm.size() >= 2) {
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  shm = shmFilesOf(pid);
  ASSERT_GE(shm.size(), 2u) << "the console never opened its Fast DDS shared memory";
  kill(pid, sig);
  const int code = waitExit(pid, 10.0);
  if (code < 0) {
    kill(pid, SIGKILL);
    waitExit(pid, 5.0);
  }
  EXPECT_EQ(code, 0) << "exit status after signal " << sig;
  for (const auto& f : shm) {
    EXPECT_FALSE(std::ifstream(f).good()) << f << " left behind";
  }
}

TEST(ConsoleProcess, SigtermExitsCleanlyAndLeavesNoSharedMemory) {
  runAndSignal(SIGTERM);
}

TEST(ConsoleProcess, SigintExitsCleanlyAndLeavesNoSharedMemory) {
  runAndSignal(SIGINT);
}

}  // namespace
