/// @file base.cpp
/// @brief Ros2Base: cmd_vel out, odom in.

#include <cmath>
#include <utility>

#include "clickgo/ros2/drivers.hpp"
#include "convert.hpp"
#include "geometry_msgsPubSubTypes.h"
#include "internal.hpp"
#include "nav_msgsPubSubTypes.h"

namespace clickgo::ros2 {

namespace detail {
struct BaseState : StreamState {
  std::optional<agent::OdometrySample> latest;  ///< guarded by mutex
};
}  // namespace detail

Ros2Base::Ros2Base(Ros2Participant& participant, const std::string& cmd_vel_topic,
                   const std::string& odom_topic)
    : state_(std::make_shared<detail::BaseState>()) {
  namespace dds = eprosima::fastdds::dds;
  cmd_ = detail::Endpoint::writer(
      participant.core(), participant.topicName(cmd_vel_topic),
      dds::TypeSupport(new geometry_msgs::msg::dds_::Twist_PubSubType()), true, false);
  auto state = std::static_pointer_cast<detail::BaseState>(state_);
  odom_ = detail::Endpoint::reader(
      participant.core(), participant.topicName(odom_topic),
      dds::TypeSupport(new nav_msgs::msg::dds_::Odometry_PubSubType()), false, false,
      [state](void* sample) {
        const auto& m = *static_cast<nav_msgs::msg::dds_::Odometry_*>(sample);
        const agent::OdometrySample o = detail::fromRos(m);
        std::lock_guard<std::mutex> lock(state->mutex);
        state->latest = o;
        state->rate.arrived();
      });
}

Ros2Base::~Ros2Base() = default;

void Ros2Base::commandVelocity(double v_mps, double w_radps) {
  geometry_msgs::msg::dds_::Twist_ t;
  if (std::isfinite(v_mps) && std::isfinite(w_radps)) {
    t.linear().x(v_mps);
    t.angular().z(w_radps);
  }
  cmd_->write(&t);
}

std::optional<agent::OdometrySample> Ros2Base::latestOdometry() {
  std::lock_guard<std::mutex> lock(state_->mutex);
  return static_cast<detail::BaseState&>(*state_).latest;
}

agent::StreamStats Ros2Base::odometryStats() const {
  std::lock_guard<std::mutex> lock(state_->mutex);
  return state_->rate.stats();
}

int Ros2Base::matchedCommandReaders() const {
  return cmd_->matched();
}

}  // namespace clickgo::ros2
