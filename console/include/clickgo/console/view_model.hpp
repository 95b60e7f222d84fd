#pragma once
/// @file view_model.hpp
/// @brief The console's state and rules, without widgets: robot, shown frame, telemetry,
/// link and video health, mode and input arbitration, hover checks, overlays. Widgets
/// draw what it computes and forward user input to it; the DDS bridge feeds it through
/// queued signals and sends what it emits. Tests drive it directly.
///
/// Control: one console drives a robot at a time, the others watch. The robot names the
/// console in control in its navigation status (controller_participant); this console is
/// driving when that is its own robot participant (setOwnParticipant). While it is not,
/// goals, drive commands, mode changes, camera tilts and cancels are not sent (the operator
/// is told how to take control); Stop always is. It takes control by itself once when it
/// connects to a robot that nobody drives, and gives it back (release_control) on quit or
/// when it switches robots.

#include <QObject>
#include <QString>
#include <QTimer>
#include <deque>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "clickgo/console/drive_input.hpp"
#include "clickgo/console/shown_frame.hpp"
#include "clickgo/core/goal_check.hpp"
#include "clickgo/core/projection.hpp"
#include "clickgo/transport/heartbeat.hpp"
#include "clickgo/transport/messages.hpp"

namespace clickgo::console {

enum class Mode { click, joystick };
enum class LinkState { waiting, up, lost };
/// @brief Who drives the connected robot, as its navigation status says.
enum class ControlState {
  unknown,   ///< no status of the robot yet (or this console's participant not known yet)
  driving,   ///< this console is in control
  watching,  ///< another console is in control
  free,      ///< nobody is in control
};

/// @brief "click" / "joystick".
const char* modeName(Mode m);

struct ViewModelOptions {
  double link_lost_s = 1.0;   ///< no heartbeat for this long -> link lost
  double video_lost_s = 1.0;  ///< no frame for this long -> video lost
  /// A click on a picture older than this (capture to now) is refused: what it shows is
  /// no longer where the robot is.
  double max_click_age_s = 1.5;
  double tilt_step_deg = 5.0;  ///< Page Up / Page Down step
  double drag_min_m = 0.15;    ///< a drag shorter than this on the floor sets no heading
  double path_half_width_m = 0.12;
  double joystick_speed_fraction = 0.6;  ///< keys drive at this fraction of the limits
  double cursor_step_m = 0.1;            ///< keyboard floor cursor step (Shift + arrows)
  double cursor_start_m = 1.5;           ///< where the floor cursor first appears (ahead)
  double cursor_turn_step_deg = 15.0;    ///< floor cursor heading step (Shift + Page Up / Down)
  double preferred_robot_wait_s = 2.0;   ///< how long to wait for the last robot used
  /// A refusal in the robot's status is shown only if this console sent a command this
  /// recently (the status goes to every console; the refusal may be another console's).
  double refusal_own_window_s = 2.0;
  double ignored_shown_s = 6.0;  ///< "Ignoring video from another program" stays this long
};

/// @brief The hover preview at one frame pixel.
struct HoverState {
  bool active = false;
  core::Pixel pixel;     ///< frame pixel
  core::FloorHit hit;    ///< refusal, or the floor point in the shown frame's base
  double yaw_rad = 0.0;  ///< heading of the previewed footprint (shown frame's base)
};

/// @brief Everything drawn over the video, in frame pixels.
struct VideoOverlays {
  core::PixelPolylines hover_footprint;
  bool hover_ok = false;
  std::string hover_text;  ///< "Click to drive here" or the refusal in words
  core::Pixel hover_pixel;
  bool hover_active = false;
  bool keyboard_cursor = false;  ///< the preview is the keyboard floor cursor's
  core::PixelPolylines goal_footprint;
  core::PixelPolylines goal_arrow;  ///< shaft and head of the final heading
  /// The final heading being set, by a drag or by the floor cursor's turn keys (one arrow
  /// for both), and that heading relative to the way the robot faces now (degrees, left > 0).
  core::PixelPolylines drag_arrow;
  std::optional<double> heading_turn_deg;
  core::PixelPolylines path_ribbon;  ///< closed outline(s) of the ribbon
  core::PixelPolylines path_centre;
  std::vector<core::Pixel> lidar_px;
};

/// @brief The mini-map content, in the robot's current base frame (metres).
struct MapContent {
  core::Polygon2D footprint_m;
  std::vector<Eigen::Vector2d> lidar_m;
  core::Polygon2D path_m;
  std::optional<core::Pose2D> goal;
};

/// @brief See file comment. All times come from the injected clock (seconds, system
/// epoch, the clock heartbeat stamps are on).
class ConsoleViewModel : public QObject {
  Q_OBJECT

 public:
  using ClockFn = std::function<double()>;
  explicit ConsoleViewModel(ClockFn clock = {}, ViewModelOptions options = {},
                            QObject* parent = nullptr);

  // ---- state ----
  double now() const { return clock_(); }
  bool hasRobot() const { return has_robot_; }
  const transport::RobotDescription& robot() const { return robot_; }
  bool hasFrame() const { return has_frame_; }
  const ShownFrame& frame() const { return frame_; }
  Mode mode() const { return mode_; }
  LinkState linkState() const;
  bool videoLost() const;
  double rttS() const { return link_.rtt_s; }
  bool clockSynced() const { return link_valid_; }
  double clockOffsetS() const { return link_.offset_s; }
  double videoRateHz() const;
  /// @brief Median glass-to-glass latency of recent painted frames (nullopt until synced).
  std::optional<double> videoLatencyS() const;
  /// @brief Video bitrate received over the last two seconds, kbit/s.
  double videoKbps() const;
  /// @brief How the robot reduced the video to fit the link (empty at full quality).
  QString videoNote() const;
  /// @brief Age of the shown picture (capture to now, clock offset removed); nullopt before
  /// the clocks are synchronised.
  std::optional<double> frameAgeS() const;
  const transport::NavStatus& navStatus() const { return nav_; }
  bool hasNavStatus() const { return has_nav_; }
  bool goalActive() const;
  const transport::Odometry& odometry() const { return odom_; }
  const HoverState& hover() const { return hover_; }
  const std::vector<transport::RobotAnnouncement>& robots() const { return robots_; }
  const QString& connectedRobotId() const { return robot_id_; }
  const DriveInput& drive() const { return drive_; }
  /// @brief The last notice shown to the operator (refused click, ...), and when.
  const QString& lastNotice() const { return notice_; }
  double lastNoticeS() const { return notice_s_; }
  /// @brief The keyboard floor cursor, in the shown frame's base (metres), if shown.
  const std::optional<Eigen::Vector2d>& floorCursor() const { return cursor_m_; }
  /// @brief Banner text over the video ("" when none).
  QString bannerText() const;

  // ---- control ----
  ControlState controlState() const;
  /// @brief True while this console is in control (controlState() == driving).
  bool driving() const { return controlState() == ControlState::driving; }
  /// @brief The name of the console in control (empty when none).
  QString controllerName() const { return QString::fromStdString(nav_.controller_id); }
  /// @brief "You are driving", "Watching — NAME is driving", "Nobody is driving", or
  /// "Waiting for the robot's status…".
  QString controlText() const;
  /// @brief The GUID prefix of this console's participant for the connected robot.
  const QString& ownParticipant() const { return own_participant_; }
  /// @brief Take control button / Ctrl+T: asks the robot for control.
  void takeControl();
  /// @brief Gives control back (release_control) if this console is in control; nothing
  /// else is sent for this robot afterwards but Stop. Called on quit and on a robot switch.
  void releaseControl();
  /// @brief What the operator is told when a command is held back because this console is
  /// not in control ("You are watching: press Take control to drive", ...).
  QString notDrivingText() const;
  /// @brief "Ignoring video from another program in robot webot_1's group" while such
  /// samples were reported recently; empty otherwise.
  QString ignoredText() const;

  // ---- geometry for the widgets ----
  /// @brief Projector of the shown frame (camera pose at its joints); nullopt without a
  /// robot description or a frame.
  std::optional<core::Projector> shownProjector() const;
  /// @brief The latest scan re-expressed in the shown frame's base (nullopt if none).
  std::optional<core::LidarView> scanInShownFrame() const;
  VideoOverlays videoOverlays() const;
  MapContent mapContent() const;

  // ---- input from the user ----
  /// @brief Hover at a frame pixel: runs core::checkClick on the shown frame.
  void hoverAt(const core::Pixel& frame_px);
  void clearHover();
  /// @brief Press on the video starts a click (or a drag that sets the heading).
  void pressAt(const core::Pixel& frame_px);
  void dragTo(const core::Pixel& frame_px);
  /// @brief Release ends the click: sends the goal if accepted. @return true if sent.
  bool releaseAt(const core::Pixel& frame_px);
  /// @brief A click without drag. @return true if a goal was sent.
  bool clickAt(const core::Pixel& frame_px, std::optional<double> heading_rad = std::nullopt);
  /// @brief Keyboard click-to-go (Shift + arrows): the first call shows the floor cursor
  /// (switching to click mode), later ones move it by cursor_step_m ahead (forward_steps)
  /// and to the left (left_steps) on the floor. It stays in the picture and within a metre
  /// beyond the click range. @return true if the cursor was shown or moved.
  bool moveFloorCursor(int forward_steps, int left_steps);
  /// @brief Enter: sends the goal at the floor cursor, with the same checks and messages as a
  /// click; without a cursor, shows it first. @return true if a goal was sent (the cursor
  /// then goes away).
  bool sendFloorCursorGoal();
  /// @brief Shift + Page Up / Page Down: turns the floor cursor's final heading by
  /// cursor_turn_step_deg to the left (left_steps > 0) or right, shown with the drag's arrow;
  /// Enter then sends the goal with that heading, as a click and drag would. Shows the cursor
  /// first if there is none. A new cursor starts with the robot's heading (no turn).
  /// @return true if the cursor was turned.
  bool turnFloorCursor(int left_steps);
  /// @brief The floor cursor's turn from the robot's current heading, degrees in (-180, 180],
  /// left > 0; 0 without a cursor.
  double floorCursorTurnDeg() const { return cursor_m_ ? cursor_turn_deg_ : 0.0; }
  /// @brief Removes the floor cursor. @return true if there was one.
  bool removeFloorCursor();
  /// @brief Esc: removes the floor cursor and cancels the goal.
  void escape();
  void keyPressed(DriveKey key);
  void keyReleased(DriveKey key);
  void releaseAllKeys();
  void setGamepad(bool deadman, double stick_x, double stick_y);
  void stop();
  void cancelGoal();
  void setMode(Mode m);
  void toggleMode();
  /// @brief Changes the "tilt" joint by delta_deg (raw joint sign), within its limits.
  void tilt(double delta_deg);
  /// @brief Tilts the camera down (steps > 0) or up (steps < 0) by tilt_step_deg each,
  /// whatever the sign convention of the robot's tilt joint.
  void lookDown(int steps);
  void selectRobot(const QString& robot_id);
  /// @brief The robot used last time (QSettings): if it is announced within
  /// preferred_robot_wait_s from now it is chosen, else the first robot discovered. Does
  /// nothing once a robot is chosen (--robot-id wins).
  void setPreferredRobot(const QString& robot_id);
  const QString& preferredRobot() const { return preferred_robot_; }
  /// @brief Called by the video widget once a frame has been painted (latency figure).
  void framePainted(std::uint64_t frame_id);
  /// @brief Steady-rate work: link/video timeouts and joystick commands (20 Hz timer).
  void tick();
  /// @brief Starts the internal 20 Hz tick timer.
  void start();

 public slots:
  void onRobotDescription(const clickgo::transport::RobotDescription& d);
  void onFrame(const clickgo::console::ShownFrame& f);
  void onOdometry(const clickgo::transport::Odometry& o);
  void onScan(const clickgo::transport::Scan& s);
  void onNavStatus(const clickgo::transport::NavStatus& s);
  void onPath(const clickgo::transport::Path& p);
  /// @brief A heartbeat from the robot arrived; sample set when it echoed ours.
  void onHeartbeat(bool has_sample, double rtt_s, double offset_s);
  void onRobotAnnounced(const clickgo::transport::RobotAnnouncement& a);
  void onRobotGone(const QString& robot_id);
  void onConnected(const QString& robot_id);
  /// @brief The bridge's robot participant for robot_id (ignored for another robot).
  void setOwnParticipant(const QString& robot_id, const QString& participant_id);
  /// @brief The bridge ignored samples of `topic` from another program in robot_id's group.
  void onIgnoredSamples(const QString& topic, const QString& robot_id, quint64 total);
  /// @brief Shows a message to the operator (refusals, errors).
  void showNotice(const QString& text);

 signals:
  void changed();
  void goalCommand(const clickgo::transport::CmdGoal& goal);
  void velocityCommand(const clickgo::transport::CmdVelocity& cmd);
  void controlCommand(const clickgo::transport::CmdControl& cmd);
  void connectRobot(const QString& robot_id);
  void notice(const QString& text);
  /// @brief Latency of a painted frame (capture -> painted, robot clock), for figures.
  void framePaintedLatency(std::uint64_t frame_id, double latency_s);

 private:
  void postNotice(const QString& text) { showNotice(text); }
  void sendDrive(const DriveCommand& c);
  /// @brief Emits the control command; anything but stop, take_control and
  /// release_control only while driving (else posts notDrivingText()). @return true if sent.
  bool sendControl(transport::CmdControl::Command command, const std::string& mode = {},
                   const core::JointValues& joints = {});
  /// @brief False (and the operator told why) when this console is not in control.
  bool mayDrive();
  /// @brief The first time the link is up with a status saying nobody drives: take_control.
  void autoTakeControl();
  /// @brief Reacts to a change of controlState() (messages, held keys dropped).
  void controlChanged(ControlState before);
  void enterJoystickFromInput();
  void updateDriveLimits();
  std::optional<double> defaultHeadingInShownFrame() const;
  /// @brief The final heading being set (shown frame's base): the drag's while the button is
  /// down, else the floor cursor's when turned; nullopt = keep the robot's heading.
  std::optional<double> previewHeading() const;
  /// @brief Refuses a click when the link or the video is lost (posts why).
  bool clicksAllowed();
  /// @brief The hover check itself (hoverAt also hands the preview back to the pointer).
  void checkHover(const core::Pixel& frame_px);
  /// @brief Where a floor point of the shown frame's base is in the picture, if it is.
  std::optional<core::Pixel> pictureOf(const Eigen::Vector2d& floor_m) const;
  /// @brief Places the hover preview on the floor cursor (hides it if out of the picture).
  void refreshCursorHover();
  /// @brief Picks a robot once none is chosen: the preferred one, or after the wait the
  /// first discovered.
  void autoSelectRobot();

  ClockFn clock_;
  ViewModelOptions options_;
  QTimer timer_;

  bool has_robot_ = false;
  transport::RobotDescription robot_;
  core::CameraRig rig_;
  bool has_frame_ = false;
  ShownFrame frame_;
  bool has_odom_ = false;
  transport::Odometry odom_;
  bool has_scan_ = false;
  transport::Scan scan_;
  bool has_nav_ = false;
  transport::NavStatus nav_;
  transport::Path path_;
  std::vector<transport::RobotAnnouncement> robots_;
  QString robot_id_;
  QString preferred_robot_;
  double preferred_until_s_ = -1.0;

  Mode mode_ = Mode::click;
  DriveInput drive_;
  std::uint64_t vel_seq_ = 0;
  std::uint64_t ctl_seq_ = 0;
  std::uint64_t goal_seq_ = 0;
  HoverState hover_;
  bool pressing_ = false;
  core::Pixel press_px_;
  std::optional<double> drag_heading_;
  std::optional<Eigen::Vector2d> cursor_m_;
  double cursor_turn_deg_ = 0.0;
  core::JointValues joints_cmd_;

  QString own_participant_;
  bool auto_take_decided_ = false;            ///< the take-control-by-itself decision was made
  bool released_ = false;                     ///< release_control sent: nothing more to send
  bool gamepad_deadman_ = false;              ///< last deadman state seen (a notice per press)
  double last_sent_s_ = -1e300;               ///< when this console last sent a command
  std::map<QString, double> ignored_topics_;  ///< topic -> when last reported

  double last_heartbeat_s_ = -1.0;
  double first_seen_s_ = 0.0;
  transport::LinkSample link_;
  bool link_valid_ = false;
  LinkState last_link_state_ = LinkState::waiting;
  bool last_video_lost_ = false;
  std::deque<double> frame_times_s_;
  std::deque<std::pair<double, std::size_t>> frame_bytes_;  ///< (arrival, bytes), 2 s
  std::deque<double> latencies_s_;
  QString notice_;
  double notice_s_ = -1.0;
};

}  // namespace clickgo::console
