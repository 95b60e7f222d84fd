#pragma once
/// @file messages.hpp
/// @brief The messages of docs/CONTRACT.md §DDS topics and QoS as plain C++ values. The transport
/// library converts them to and from the generated DDS types; nothing outside shared/transport sees
/// those.
///
/// Stamps are seconds on the sender's clock (system clock, Unix epoch) unless noted.

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "clickgo/core/robot_config.hpp"
#include "clickgo/core/states.hpp"
#include "clickgo/core/types.hpp"

namespace clickgo::transport {

/// @brief Now on the wire clock: system clock, seconds since the Unix epoch (every stamp_s).
inline double wireNow_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

/// @brief Who wrote a sample, as DDS delivered it: never a field of the message, which any
/// peer can fill with anything.
struct Sender {
  /// GUID prefix of the writing participant: 24 lower-case hex digits. All writers of one
  /// participant share it (a console's heartbeats and commands, an agent's streams).
  std::string participant;
  /// With DDS Security: the certificate subject of that participant as its identity token
  /// names it (Fast DDS 2.9 gives OpenSSL's one-line form, "/O=ClickGo/CN=op1"); empty
  /// without security.
  std::string subject;
  bool operator==(const Sender& o) const { return participant == o.participant; }
  bool operator!=(const Sender& o) const { return !(*this == o); }
};

/// clickgo/robots (default partition): who is on the domain.
struct RobotAnnouncement {
  std::string robot_id;
  std::string name;
  std::string model;
  std::vector<std::string> capabilities;  ///< e.g. "click_goal", "joystick", "pan_tilt", "sim"
};

/// clickgo/video: one picture with what is needed to project a click on it.
struct VideoFrame {
  std::uint64_t frame_id = 0;
  std::uint64_t seq = 0;  ///< samples published, from 1: a gap is a sample lost on the way
  double stamp_s = 0.0;  ///< capture time
  int width_px = 0;
  int height_px = 0;
  /// "jpeg" (data: a JPEG file) or "h264" (data: one Annex B access unit). The receiver also
  /// takes an enum name ending in JPEG / H264 (another implementation's IDL) and lower-cases.
  std::string encoding = "jpeg";
  bool keyframe = true;  ///< h264: exactly on IDR access units (SPS and PPS in-band)
  std::vector<std::uint8_t> data;
  core::JointValues joints_deg;  ///< camera joints at capture
  core::Pose2D odom_pose;        ///< odometry pose of the base at capture
  /// Empty at full quality; else how the agent fits the video to the link and why.
  std::string video_note;
};

/// clickgo/robot_description: the robot file's content.
struct RobotDescription {
  std::string robot_id;
  core::RobotConfig robot;  ///< calibration_file is not sent
};

/// clickgo/odometry.
struct Odometry {
  double stamp_s = 0.0;
  core::Pose2D pose;  ///< odometry frame
  double v_mps = 0.0;
  double w_radps = 0.0;
};

/// clickgo/scan: one lidar revolution.
struct Scan {
  double stamp_s = 0.0;
  std::vector<float> angles_rad;  ///< in the sensor frame, CCW, 0 = sensor forward
  std::vector<float> ranges_m;    ///< NaN or 0 = no return
  double range_max_m = 6.0;
  core::Pose2D sensor_pose;  ///< sensor in the base frame
  core::Pose2D odom_pose;    ///< base in the odometry frame at the scan
};

/// clickgo/nav_status.
struct NavStatus {
  double stamp_s = 0.0;
  std::uint64_t goal_id = 0;
  core::NavState state = core::NavState::idle;  ///< its word on the wire
  std::string reason;                           ///< words for the operator; empty if none
  /// Code of the last refused goal or command ("outside_image", "not_in_control", ...) in
  /// the first status after the refusal, else empty.
  std::string refusal;
  core::Pose2D goal;  ///< odometry frame
  double distance_left_m = 0.0;
  core::ControlMode mode = core::ControlMode::click;  ///< its word on the wire
  /// Name of the console in control (the sender_id of its heartbeats; with DDS Security
  /// its certificate subject); empty when no console holds control.
  std::string controller_id;
  /// Sender::participant of the console in control (empty when none): names can repeat,
  /// this cannot; a console compares it with its own Node::participantId().
  std::string controller_participant;
  /// With refusal: Sender::participant of the console whose command was refused.
  std::string refused_participant;
};

/// clickgo/path: the planned path (odometry frame).
struct Path {
  double stamp_s = 0.0;
  std::uint64_t goal_id = 0;
  std::vector<core::Pose2D> poses;
};

/// clickgo/cmd_velocity: joystick command.
struct CmdVelocity {
  double stamp_s = 0.0;
  std::uint64_t seq = 0;
  double v_mps = 0.0;
  double w_radps = 0.0;
  bool deadman = false;  ///< true while the operator holds the control
};

/// clickgo/cmd_goal: a click on a video frame.
struct CmdGoal {
  double stamp_s = 0.0;
  std::uint64_t goal_id = 0;
  std::uint64_t frame_id = 0;
  double u_px = 0.0;
  double v_px = 0.0;
  bool has_heading = false;
  double heading_rad = 0.0;  ///< final heading in the base frame of the clicked frame
};

/// clickgo/cmd_control.
struct CmdControl {
  enum class Command : std::uint8_t {
    stop = 0,
    cancel = 1,
    resume = 2,
    set_mode = 3,
    set_joints = 4,
    take_control = 5,    ///< ask for control (granted if free or the holder's link is lost)
    release_control = 6  ///< give control up
  };
  double stamp_s = 0.0;
  std::uint64_t seq = 0;
  Command command = Command::stop;
  std::string mode;              ///< for set_mode: "click" or "joystick" (validated by the agent)
  core::JointValues joints_deg;  ///< for set_joints
};

/// clickgo/heartbeat: NTP-style stamps. The receiver of a heartbeat echoes the sender's seq
/// and send stamp with its own receive stamp; with the arrival time t4 the sender computes
/// rtt = (t4 - t1) - (t3 - t2) and offset = ((t2 - t1) + (t3 - t4)) / 2.
struct Heartbeat {
  /// Robot id, or the console's name for people ("op1@desk"). Only a name: receivers tell
  /// peers apart by the participant that wrote the sample (Sender), never by this field.
  std::string sender_id;
  std::uint64_t seq = 0;
  double send_stamp_s = 0.0;          ///< t3: sent now
  std::uint64_t echo_seq = 0;         ///< seq of the last heartbeat received from the peer
  double echo_send_stamp_s = 0.0;     ///< t1: that heartbeat's send stamp
  double echo_receive_stamp_s = 0.0;  ///< t2: when it was received here
};

/// clickgo/link_report (console -> agent, about once a second): what the console received
/// over the last window, for the agent to fit the video to the link; and a keyframe request.
struct LinkReport {
  double stamp_s = 0.0;  ///< console clock
  std::uint64_t seq = 0;
  double window_s = 0.0;              ///< the span the figures cover
  std::uint32_t frames_received = 0;  ///< video samples received in the window
  std::uint64_t first_frame_id = 0;   ///< of the window's first and last received sample
  std::uint64_t last_frame_id = 0;
  std::uint64_t bytes_received = 0;  ///< video payload bytes in the window
  double delay_p50_ms = -1.0;        ///< capture to arrival, clock offset removed; <0 unknown
  double jitter_ms = -1.0;           ///< spread of that delay (p90 - p10); <0 unknown
  double rtt_ms = -1.0;              ///< heartbeat round trip; <0 unknown
  bool keyframe_request = false;     ///< the console cannot decode until the next IDR
};

}  // namespace clickgo::transport
