#include "process_util.hpp"

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <thread>

extern char** environ;

namespace clickgo::test_support {

double steadyNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

Child spawn(const std::vector<std::string>& argv, const SpawnOptions& options) {
  std::vector<char*> args;
  for (const auto& a : argv) {
    args.push_back(const_cast<char*>(a.c_str()));
  }
  args.push_back(nullptr);
  // The environment is built before fork(): a test process has DDS threads, and after fork()
  // the child may only call async-signal-safe functions (setenv/malloc could deadlock).
  std::vector<std::pair<std::string, std::string>> overrides = options.env;
  overrides.emplace_back("SKIP_DEFAULT_XML", "1");
  std::vector<std::string> env_text;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string entry = *e;
    const std::string name = entry.substr(0, entry.find('='));
    bool replaced = false;
    for (const auto& o : overrides) {
      replaced = replaced || o.first == name;
    }
    if (!replaced) {
      env_text.push_back(entry);
    }
  }
  for (const auto& [name, value] : overrides) {
    env_text.push_back(name + "=" + value);
  }
  std::vector<char*> envp;
  for (auto& e : env_text) {
    envp.push_back(e.data());
  }
  envp.push_back(nullptr);
  const bool redirect = !options.stdout_file.empty() || options.quiet;
  const std::string out = options.stdout_file.empty() ? "/dev/null" : options.stdout_file;
  Child c;
  int netns_fd = -1;
  if (!options.netns_path.empty()) {
    netns_fd = open(options.netns_path.c_str(), O_RDONLY | O_CLOEXEC);
    if (netns_fd < 0) {
      return c;  // pid -1: no child, rather than one in the wrong namespace
    }
  }
  const pid_t parent = getpid();
  c.pid = fork();
  if (c.pid == 0) {
    if (options.die_with_parent) {
      prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (getppid() != parent) {
        _exit(127);  // the parent died before prctl
      }
    }
    if (netns_fd >= 0 && setns(netns_fd, CLONE_NEWNET) != 0) {
      _exit(127);
    }
    if (!options.stderr_file.empty()) {
      const int fd = open(options.stderr_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) {
        dup2(fd, STDERR_FILENO);
        close(fd);
      }
    }
    if (redirect) {
      const int fd = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) {
        dup2(fd, STDOUT_FILENO);
        if (options.quiet && options.stderr_file.empty()) {
          dup2(fd, STDERR_FILENO);
        }
        close(fd);
      }
    }
    execve(args[0], args.data(), envp.data());
    _exit(127);
  }
  if (netns_fd >= 0) {
    close(netns_fd);
  }
  return c;
}

Child::~Child() {
  if (pid > 0) {
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
  }
}

int Child::waitExit(double timeout_s) {
  if (pid <= 0) {
    return -1;  // never waitpid(-1): that would reap some other child
  }
  const double start = steadyNow();
  while (steadyNow() - start < timeout_s) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) {
      pid = -1;
      return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return -1;
}

int Child::signalAndWait(int sig, double timeout_s) {
  if (pid <= 0) {
    return -1;
  }
  kill(pid, sig);
  const int code = waitExit(timeout_s);
  if (code < 0 && pid > 0) {
    kill(pid, SIGKILL);
    waitExit(5.0);
  }
  return code;
}

std::set<std::string> shmFilesOf(pid_t pid) {
  std::set<std::string> files;
  std::ifstream maps("/proc/" + std::to_string(pid) + "/maps");
  std::string line;
  while (std::getline(maps, line)) {
    const auto at = line.find("/dev/shm/");
    if (at != std::string::npos && line.find(" (deleted)") == std::string::npos) {
      files.insert(line.substr(at));
    }
  }
  return files;
}

bool fileExists(const std::string& path) {
  struct stat st {};
  return stat(path.c_str(), &st) == 0;
}

}  // namespace clickgo::test_support
