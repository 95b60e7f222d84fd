#include "netns_util.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "process_util.hpp"

namespace clickgo::test {

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string findProgram(const std::string& name) {
  if (name.find('/') != std::string::npos) {
    return name;
  }
  const char* env = std::getenv("PATH");
  std::stringstream dirs(std::string(env != nullptr ? env : "") +
                         ":/usr/local/sbin:/usr/sbin:/sbin:/usr/local/bin:/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const std::string path = dir + "/" + name;
    if (!dir.empty() && access(path.c_str(), X_OK) == 0) {
      return path;
    }
  }
  return "";
}

bool pidAlive(pid_t pid) {
  if (kill(pid, 0) != 0 && errno != EPERM) {
    return false;
  }
  const std::string stat = readText("/proc/" + std::to_string(pid) + "/stat");
  const size_t paren = stat.rfind(')');
  return paren == std::string::npos || paren + 2 >= stat.size() || stat[paren + 2] != 'Z';
}

std::vector<std::string> netnsNames() {
  std::vector<std::string> names;
  DIR* dir = opendir("/run/netns");
  if (dir == nullptr) {
    return names;
  }
  while (dirent* entry = readdir(dir)) {
    const std::string name = entry->d_name;
    if (name != "." && name != "..") {
      names.push_back(name);
    }
  }
  closedir(dir);
  std::sort(names.begin(), names.end());
  return names;
}

std::vector<pid_t> processesInNetns(const std::string& netns_path) {
  std::vector<pid_t> pids;
  struct stat ns {};
  if (stat(netns_path.c_str(), &ns) != 0) {
    return pids;
  }
  DIR* proc = opendir("/proc");
  if (proc == nullptr) {
    return pids;
  }
  while (dirent* entry = readdir(proc)) {
    char* end = nullptr;
    const long pid = std::strtol(entry->d_name, &end, 10);
    if (pid <= 0 || *end != '\0' || pid == getpid()) {
      continue;
    }
    struct stat st {};
    const std::string path = std::string("/proc/") + entry->d_name + "/ns/net";
    if (stat(path.c_str(), &st) == 0 && st.st_ino == ns.st_ino && st.st_dev == ns.st_dev) {
      pids.push_back(static_cast<pid_t>(pid));
    }
  }
  closedir(proc);
  return pids;
}

bool deleteNetns(const std::string& name) {
  const std::string path = "/run/netns/" + name;
  for (pid_t pid : processesInNetns(path)) {
    kill(pid, SIGKILL);
  }
  runInNetns({"ip", "netns", "delete", name}, "", scratchPath(), nullptr, 10.0);
  return access(path.c_str(), F_OK) != 0;
}

int runInNetns(const std::vector<std::string>& argv, const std::string& netns_path,
               const std::string& output_path, std::string* output, double timeout_s) {
  std::vector<std::string> args = argv;
  args[0] = findProgram(argv[0]);
  if (args[0].empty()) {
    if (output != nullptr) {
      *output = argv[0] + ": not found";
    }
    return 127;
  }
  test_support::SpawnOptions options;
  options.stdout_file = output_path;
  options.quiet = true;  // stderr into the same file
  options.netns_path = netns_path;
  options.die_with_parent = true;
  test_support::Child child = test_support::spawn(args, options);
  if (child.pid <= 0) {
    if (output != nullptr) {
      *output = "cannot start " + args[0] + " in " + netns_path;
    }
    return 127;
  }
  const int status = child.waitExit(timeout_s);
  if (output != nullptr) {
    *output = readText(output_path);
  }
  unlink(output_path.c_str());
  return status;
}

std::string scratchPath() {
  static std::atomic<int> seq{0};
  const char* tmp = std::getenv("TMPDIR");
  return std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") + "/clickgo_net_" +
         std::to_string(getpid()) + "_" + std::to_string(seq++) + ".out";
}

ThreadInNetns::ThreadInNetns(const std::string& netns_path) {
  const int target = open(netns_path.c_str(), O_RDONLY | O_CLOEXEC);
  if (target < 0) {
    return;
  }
  home_ = open("/proc/thread-self/ns/net", O_RDONLY | O_CLOEXEC);
  entered_ = home_ >= 0 && setns(target, CLONE_NEWNET) == 0;
  const int error = errno;
  close(target);
  errno = error;
}

ThreadInNetns::~ThreadInNetns() {
  const int error = errno;
  if (entered_ && setns(home_, CLONE_NEWNET) != 0) {
    std::abort();  // never carry on with this thread in a test namespace
  }
  if (home_ >= 0) {
    close(home_);
  }
  errno = error;
}

}  // namespace clickgo::test
