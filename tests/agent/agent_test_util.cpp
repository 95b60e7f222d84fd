#include "agent_test_util.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdlib>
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
  test_support::SpawnOptions o;
  o.stdout_file = stdout_file;
  return test_support::spawn(argv, o);
}

}  // namespace clickgo::service::test
