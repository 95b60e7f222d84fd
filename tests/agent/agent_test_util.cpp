#include "agent_test_util.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include "clickgo/core/projection.hpp"

namespace clickgo::service::test {
namespace {

/// Before any participant exists: no DEFAULT_FASTRTPS_PROFILES.xml from the working directory
/// (intra-process delivery is switched off by the transport itself).
const bool kSkipDefaultXml = [] {
  setenv("SKIP_DEFAULT_XML", "1", 0);
  return true;
}();

}  // namespace

int privateDomain() {
  return 160 + static_cast<int>(getpid() % 70);
}

std::string privateRobotId() {
  return "h5test" + std::to_string(getpid());
}

AgentOptions agentOptions(const std::string& world) {
  AgentOptions o;
  o.robot_file = std::string(CLICKGO_TEST_RESOURCES) + "/robots/webot.yaml";
  o.world_file = std::string(CLICKGO_TEST_RESOURCES) + "/worlds/" + world + ".yaml";
  o.robot_id = privateRobotId();
  o.domain_id = privateDomain();
  o.loopback_only = true;
  o.participant_lease_s = 1.0;
  return o;
}

std::optional<core::Pixel> pixelOf(const transport::RobotDescription& description,
                                   const transport::VideoFrame& frame,
                                   const Eigen::Vector2d& world_point_m,
                                   const core::Pose2D& world_start) {
  const core::CameraRig rig = description.robot.rig();
  const core::Projector projector(rig.camera(), rig.baseToOptical(frame.joints_deg),
                                  description.robot.max_range_m);
  const core::Pose2D base_in_world = core::compose(world_start, frame.odom_pose);
  const Eigen::Vector2d in_base = core::transformPoint(core::inverse(base_in_world), world_point_m);
  const core::PixelHit hit = projector.floorToPixel(in_base);
  if (!hit.ok()) {
    return std::nullopt;
  }
  return hit.pixel;
}

double steadyNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double waitUntil(const std::function<bool()>& pred, double timeout_s, double poll_s) {
  const double start = steadyNow();
  while (true) {
    if (pred()) {
      return steadyNow() - start;
    }
    if (steadyNow() - start > timeout_s) {
      return -1.0;
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(poll_s));
  }
}

Child spawn(const std::vector<std::string>& argv, const std::string& stdout_file) {
  Child c;
  std::vector<char*> args;
  for (const auto& a : argv) {
    args.push_back(const_cast<char*>(a.c_str()));
  }
  args.push_back(nullptr);
  c.pid = fork();
  if (c.pid == 0) {
    if (!stdout_file.empty()) {
      const int fd = open(stdout_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) {
        dup2(fd, STDOUT_FILENO);
        close(fd);
      }
    }
    setenv("SKIP_DEFAULT_XML", "1", 1);
    execv(args[0], args.data());
    _exit(127);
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
  const double start = steadyNow();
  while (steadyNow() - start < timeout_s) {
    int status = 0;
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) {
      pid = -1;
      if (WIFEXITED(status)) {
        return WEXITSTATUS(status);
      }
      return 128 + WTERMSIG(status);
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

std::vector<std::string> shmFilesOf(pid_t pid) {
  std::set<std::string> files;
  std::ifstream maps("/proc/" + std::to_string(pid) + "/maps");
  std::string line;
  while (std::getline(maps, line)) {
    const auto at = line.find("/dev/shm/");
    if (at != std::string::npos) {
      std::string path = line.substr(at);
      const auto deleted = path.find(" (deleted)");
      if (deleted != std::string::npos) {
        path = path.substr(0, deleted);
      }
      files.insert(path);
    }
  }
  return {files.begin(), files.end()};
}

bool fileExists(const std::string& path) {
  struct stat st {};
  return stat(path.c_str(), &st) == 0;
}

}  // namespace clickgo::service::test
