/// @file joints.cpp
/// @brief Ros2Joints: JointState in, Float64MultiArray (position commands) out.

#include <cmath>
#include <utility>

#include "clickgo/ros2/drivers.hpp"
#include "internal.hpp"
#include "sensor_msgsPubSubTypes.h"
#include "std_msgsPubSubTypes.h"

namespace clickgo::ros2 {

namespace {
constexpr double kDegPerRad = 180.0 / M_PI;
constexpr std::size_t kMaxJoints = 64;
}  // namespace

namespace detail {
struct JointsState : StreamState {
  core::JointValues measured_deg;   ///< guarded by mutex
  core::JointValues commanded_deg;  ///< guarded by mutex
};
}  // namespace detail

Ros2Joints::Ros2Joints(Ros2Participant& participant, std::vector<std::string> joint_order,
                       const std::string& states_topic, const std::string& commands_topic)
    : order_(std::move(joint_order)), state_(std::make_shared<detail::JointsState>()) {
  namespace dds = eprosima::fastdds::dds;
  if (order_.empty() || order_.size() > kMaxJoints) {
    throw Ros2Error("Ros2Joints needs 1.." + std::to_string(kMaxJoints) + " joint names");
  }
  auto state = std::static_pointer_cast<detail::JointsState>(state_);
  const std::string name = participant.topicName(states_topic);
  states_ = detail::Endpoint::reader(
      participant.core(), name, dds::TypeSupport(new sensor_msgs::msg::dds_::JointState_PubSubType()),
      false, false, [state, name](void* sample) {
        const auto& m = *static_cast<sensor_msgs::msg::dds_::JointState_*>(sample);
        if (m.name().size() > kMaxJoints || m.position().size() != m.name().size()) {
          state->refuse(name, "size: " + std::to_string(m.name().size()) + " names and " +
                                  std::to_string(m.position().size()) + " positions");
          return;
        }
        core::JointValues deg;
        for (std::size_t i = 0; i < m.name().size(); ++i) {
          const std::string joint = m.name()[i].to_string();
          if (std::isfinite(m.position()[i]) && !joint.empty()) {
            deg[joint] = m.position()[i] * kDegPerRad;
          }
        }
        std::lock_guard<std::mutex> lock(state->mutex);
        // A robot may publish its joints in several messages (one per controller).
        for (auto& [joint, value] : deg) {
          state->measured_deg[joint] = value;
        }
        state->rate.arrived();
      });
  commands_ = detail::Endpoint::writer(
      participant.core(), participant.topicName(commands_topic),
      dds::TypeSupport(new std_msgs::msg::dds_::Float64MultiArray_PubSubType()), true, false);
}

Ros2Joints::~Ros2Joints() = default;

void Ros2Joints::commandJoints(const core::JointValues& joints_deg) {
  auto& st = static_cast<detail::JointsState&>(*state_);
  std_msgs::msg::dds_::Float64MultiArray_ m;
  {
    std::lock_guard<std::mutex> lock(st.mutex);
    for (const auto& joint : order_) {
      auto it = joints_deg.find(joint);
      if (it != joints_deg.end() && std::isfinite(it->second)) {
        st.commanded_deg[joint] = it->second;
      }
    }
    for (const auto& joint : order_) {
      double deg = 0.0;
      if (auto c = st.commanded_deg.find(joint); c != st.commanded_deg.end()) {
        deg = c->second;
      } else if (auto s = st.measured_deg.find(joint); s != st.measured_deg.end()) {
        deg = s->second;
      } else {
        detail::ros2Log().warn("{}: no command sent: joint '{}' has neither a command nor a "
                               "measured position yet",
                               commands_->topicName(), joint);
        return;
      }
      m.data().push_back(deg / kDegPerRad);
    }
  }
  commands_->write(&m);
}

core::JointValues Ros2Joints::joints() const {
  std::lock_guard<std::mutex> lock(state_->mutex);
  return static_cast<const detail::JointsState&>(*state_).measured_deg;
}

agent::StreamStats Ros2Joints::stats() const {
  std::lock_guard<std::mutex> lock(state_->mutex);
  return state_->rate.stats();
}

int Ros2Joints::matchedCommandReaders() const {
  return commands_->matched();
}

}  // namespace clickgo::ros2
