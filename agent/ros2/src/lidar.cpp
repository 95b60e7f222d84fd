/// @file lidar.cpp
/// @brief Ros2Lidar: LaserScan in.

#include <utility>

#include "clickgo/ros2/drivers.hpp"
#include "convert.hpp"
#include "internal.hpp"
#include "sensor_msgsPubSubTypes.h"

namespace clickgo::ros2 {

namespace detail {
struct LidarState : StreamState {
  std::optional<agent::LidarScan> newest;  ///< guarded by mutex
};
}  // namespace detail

Ros2Lidar::Ros2Lidar(Ros2Participant& participant, const core::Pose2D& sensor_pose,
                     double sensor_z_m, const std::string& topic)
    : state_(std::make_shared<detail::LidarState>()) {
  namespace dds = eprosima::fastdds::dds;
  auto state = std::static_pointer_cast<detail::LidarState>(state_);
  const std::string name = participant.topicName(topic);
  scan_ = detail::Endpoint::reader(
      participant.core(), name, dds::TypeSupport(new sensor_msgs::msg::dds_::LaserScan_PubSubType()),
      false, true, [state, name, sensor_pose, sensor_z_m](void* sample) {
        auto& m = *static_cast<sensor_msgs::msg::dds_::LaserScan_*>(sample);
        std::string why;
        std::optional<agent::LidarScan> scan = detail::fromRos(m, &why);
        if (!scan) {
          state->refuse(name, why);
          return;
        }
        scan->sensor_pose = sensor_pose;
        scan->sensor_z_m = sensor_z_m;
        std::lock_guard<std::mutex> lock(state->mutex);
        state->newest = std::move(scan);
        state->rate.arrived();
      });
}

Ros2Lidar::~Ros2Lidar() = default;

std::optional<agent::LidarScan> Ros2Lidar::takeScan() {
  std::lock_guard<std::mutex> lock(state_->mutex);
  auto& newest = static_cast<detail::LidarState&>(*state_).newest;
  std::optional<agent::LidarScan> out = std::move(newest);
  newest.reset();
  return out;
}

agent::StreamStats Ros2Lidar::stats() const {
  std::lock_guard<std::mutex> lock(state_->mutex);
  return state_->rate.stats();
}

std::uint64_t Ros2Lidar::refused() const {
  return state_->refused.load();
}

}  // namespace clickgo::ros2
