#pragma once
// Low-level helpers of ImpairedNetwork: programs and threads in named network namespaces
// (/run/netns/NAME, as `ip netns` makes them), and the processes found in one.

#include <sys/types.h>

#include <string>
#include <vector>

namespace clickgo::test {

/// The whole file ("" when it cannot be read).
std::string readText(const std::string& path);

/// name itself when it has a '/', else its path in PATH or the sbin/bin folders (a root
/// shell's PATH may lack sbin); "" when not found.
std::string findProgram(const std::string& name);

/// Alive: exists and is not a zombie (killed, not yet reaped).
bool pidAlive(pid_t pid);

/// The names in /run/netns, sorted.
std::vector<std::string> netnsNames();

/// The processes (other than this one) whose network namespace is the one at netns_path.
std::vector<pid_t> processesInNetns(const std::string& netns_path);

/// SIGKILLs what runs in the named namespace (only ever call it on one of the tests' own),
/// then deletes it; false when it is still there.
bool deleteNetns(const std::string& name);

/// Runs argv (argv[0] looked up with findProgram) to its end in the namespace at netns_path
/// ("" for this process's own), stdout and stderr into output_path, then into *output (the
/// file is removed). The exit status (128 + signal when killed), -1 on timeout, 127 when it
/// could not start.
int runInNetns(const std::vector<std::string>& argv, const std::string& netns_path,
               const std::string& output_path, std::string* output, double timeout_s);

/// A fresh path in TMPDIR for one command's output.
std::string scratchPath();

/// Puts the calling thread into the namespace at netns_path for its lifetime (sockets made
/// meanwhile stay in that namespace for good). ok() is false when it could not; the thread's
/// own namespace is restored at destruction, or the process aborts.
class ThreadInNetns {
 public:
  explicit ThreadInNetns(const std::string& netns_path);
  ~ThreadInNetns();
  ThreadInNetns(const ThreadInNetns&) = delete;
  ThreadInNetns& operator=(const ThreadInNetns&) = delete;
  bool ok() const { return entered_; }

 private:
  int home_ = -1;
  bool entered_ = false;
};

}  // namespace clickgo::test
