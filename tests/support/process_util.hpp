#pragma once
// Helpers of the tests that run real programs: child processes with a deadline, and the
// /dev/shm files (Fast DDS segments, port files, semaphores) a process has mapped.

#include <sys/types.h>

#include <set>
#include <string>
#include <utility>
#include <vector>

namespace clickgo::test_support {

double steadyNow();

/// A child process; SIGKILLed and reaped on destruction if still running, so a failed test
/// never hangs on it.
struct Child {
  Child() = default;
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  Child(Child&& other) noexcept : pid(other.pid) { other.pid = -1; }
  ~Child();
  pid_t pid = -1;
  /// Sends sig and waits; returns the exit status (exit code, or 128 + signal), -1 on timeout.
  int signalAndWait(int sig, double timeout_s = 20.0);
  /// The exit status (as above) once it ends, -1 when it is still running after timeout_s.
  int waitExit(double timeout_s);
};

/// Starts argv[0] with SKIP_DEFAULT_XML=1 and env added to the environment; stdout (and
/// stderr, when quiet) go to stdout_file or /dev/null when given.
struct SpawnOptions {
  std::string stdout_file;
  bool quiet = false;  ///< stdout and stderr to /dev/null unless stdout_file is set
  std::vector<std::pair<std::string, std::string>> env;
  std::string stderr_file;  ///< when set, stderr goes there (whatever quiet says)
  /// When set (e.g. /run/netns/NAME), the child joins that network namespace before exec.
  std::string netns_path;
  /// SIGKILL the child when the thread that spawned it ends (a test killed by ctest's timeout
  /// leaves nothing behind).
  bool die_with_parent = false;
};
Child spawn(const std::vector<std::string>& argv, const SpawnOptions& options = {});

/// The /dev/shm files a process maps now (unlinked ones left out).
std::set<std::string> shmFilesOf(pid_t pid);
bool fileExists(const std::string& path);

}  // namespace clickgo::test_support
