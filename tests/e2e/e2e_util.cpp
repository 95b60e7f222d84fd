#include "e2e_util.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>

namespace clickgo::e2e {

double nowS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string run(const std::string& command, int* rc) {
  std::string out;
  FILE* p = ::popen(command.c_str(), "r");
  if (p == nullptr) {
    if (rc != nullptr) {
      *rc = -1;
    }
    return out;
  }
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) {
    out.append(buf.data(), n);
  }
  const int status = ::pclose(p);
  if (rc != nullptr) {
    *rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) {
    out.pop_back();
  }
  return out;
}

bool fileExecutable(const std::string& path) {
  return ::access(path.c_str(), X_OK) == 0;
}

Child::Child(const std::vector<std::string>& argv, const std::string& stdout_path,
             const std::string& stderr_path, const std::map<std::string, std::string>& env) {
  pid_ = ::fork();
  if (pid_ == 0) {
    ::setpgid(0, 0);
    const int out = ::open(stdout_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = ::open(stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (out >= 0) {
      ::dup2(out, 1);
    }
    if (err >= 0) {
      ::dup2(err, 2);
    }
    for (const auto& [k, v] : env) {
      ::setenv(k.c_str(), v.c_str(), 1);
    }
    std::vector<char*> args;
    for (const auto& a : argv) {
      args.push_back(const_cast<char*>(a.c_str()));
    }
    args.push_back(nullptr);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
}

Child::~Child() {
  if (pid_ > 0 && !reaped_) {
    stop(SIGKILL, 2.0);
  }
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::optional<std::size_t> waitForText(const std::string& path, const std::string& text,
                                       double timeout_s, std::size_t from) {
  const double end = nowS() + timeout_s;
  do {
    const std::string content = readFile(path);
    if (content.size() > from) {
      const auto pos = content.find(text, from);
      if (pos != std::string::npos) {
        return pos + text.size();
      }
    }
    ::usleep(50000);
  } while (nowS() < end);
  return std::nullopt;
}

bool Child::running() {
  if (pid_ <= 0 || reaped_) {
    return false;
  }
  const pid_t r = ::waitpid(pid_, &status_, WNOHANG);
  if (r == pid_) {
    reaped_ = true;
    return false;
  }
  return true;
}

void Child::signal(int sig) {
  if (running()) {
    ::kill(pid_, sig);
  }
}

int Child::stop(int sig, double timeout_s) {
  if (running()) {
    ::kill(pid_, sig);
    const double end = nowS() + timeout_s;
    while (running() && nowS() < end) {
      ::usleep(20000);
    }
    if (running()) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, &status_, 0);
      reaped_ = true;
    }
  }
  return status_;
}

JsonLogFollower::JsonLogFollower(std::string path)
    : path_(std::move(path)), thread_([this] { loop(); }) {}

JsonLogFollower::~JsonLogFollower() {
  stop_ = true;
  thread_.join();
}

void JsonLogFollower::loop() {
  std::string partial;
  std::streamoff offset = 0;
  while (!stop_) {
    std::ifstream in(path_, std::ios::binary | std::ios::ate);
    if (in) {
      if (in.tellg() < offset) {
        offset = 0;  // truncated: a new writer started over
        partial.clear();
      }
      in.seekg(offset);
      std::string chunk((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      offset += static_cast<std::streamoff>(chunk.size());
      partial += chunk;
      const double t = nowS();
      std::size_t pos = 0;
      while ((pos = partial.find('\n')) != std::string::npos) {
        const std::string line = partial.substr(0, pos);
        partial.erase(0, pos + 1);
        auto j = nlohmann::json::parse(line, nullptr, false);
        if (!j.is_discarded() && j.is_object()) {
          std::lock_guard<std::mutex> lock(mutex_);
          events_.push_back({t, std::move(j)});
        }
      }
    }
    ::usleep(10000);
  }
}

std::vector<LogEvent> JsonLogFollower::events() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return events_;
}

std::optional<LogEvent> JsonLogFollower::waitFor(const std::string& event, const std::string& state,
                                                 double after_s, double timeout_s) const {
  const double end = nowS() + timeout_s;
  do {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (const auto& e : events_) {
        if (e.arrival_s >= after_s && e.j.value("event", "") == event &&
            (state.empty() || e.j.value("state", "") == state)) {
          return e;
        }
      }
    }
    ::usleep(20000);
  } while (nowS() < end);
  return std::nullopt;
}

std::optional<LogEvent> JsonLogFollower::lastTruth(double before_s) const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::optional<LogEvent> best;
  for (const auto& e : events_) {
    if (e.j.value("event", "") == "sim_truth" && (before_s < 0.0 || e.arrival_s <= before_s)) {
      best = e;
    }
  }
  return best;
}

std::optional<std::string> whyNotRunnable(const std::string& agent_path) {
  if (!fileExecutable(agent_path)) {
    return agent_path + " is not built (the console end-to-end test needs the agent)";
  }
  for (const char* tool : {"xdotool", "import"}) {
    int rc = 0;
    run(std::string("command -v ") + tool + " >/dev/null", &rc);
    if (rc != 0) {
      return std::string(tool) + " is not installed (scripts/deps.txt)";
    }
  }
  if (std::getenv("DISPLAY") == nullptr) {
    return std::string("no X display (run under xvfb-run, as ctest does)");
  }
  return std::nullopt;
}

}  // namespace clickgo::e2e
