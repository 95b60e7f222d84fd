#include "clickgo/console/view_model.hpp"

#include <QMetaType>
#include <algorithm>
#include <chrono>
#include <cmath>

#include "clickgo/console/status_text.hpp"

namespace clickgo::console {

void registerConsoleMetaTypes() {
  static const bool done = [] {
    qRegisterMetaType<ShownFrame>("clickgo::console::ShownFrame");
    qRegisterMetaType<transport::RobotAnnouncement>("clickgo::transport::RobotAnnouncement");
    qRegisterMetaType<transport::RobotDescription>("clickgo::transport::RobotDescription");
    qRegisterMetaType<transport::Odometry>("clickgo::transport::Odometry");
    qRegisterMetaType<transport::Scan>("clickgo::transport::Scan");
    qRegisterMetaType<transport::NavStatus>("clickgo::transport::NavStatus");
    qRegisterMetaType<transport::Path>("clickgo::transport::Path");
    qRegisterMetaType<transport::CmdGoal>("clickgo::transport::CmdGoal");
    qRegisterMetaType<transport::CmdVelocity>("clickgo::transport::CmdVelocity");
    qRegisterMetaType<transport::CmdControl>("clickgo::transport::CmdControl");
    return true;
  }();
  (void)done;
}

const char* modeName(Mode m) {
  return m == Mode::click ? "click" : "joystick";
}

ConsoleViewModel::ConsoleViewModel(ClockFn clock, ViewModelOptions options, QObject* parent)
    : QObject(parent),
      clock_(clock ? std::move(clock) : ClockFn(transport::wireNow_s)),
      options_(options) {
  registerConsoleMetaTypes();
  first_seen_s_ = clock_();
  timer_.setInterval(50);
  timer_.setTimerType(Qt::PreciseTimer);
  connect(&timer_, &QTimer::timeout, this, &ConsoleViewModel::tick);
}

void ConsoleViewModel::start() {
  timer_.start();
}

// ---------------------------------------------------------------- state

LinkState ConsoleViewModel::linkState() const {
  if (last_heartbeat_s_ < 0.0) {
    return clock_() - first_seen_s_ > 3.0 * options_.link_lost_s && !robot_id_.isEmpty()
               ? LinkState::lost
               : LinkState::waiting;
  }
  return clock_() - last_heartbeat_s_ > options_.link_lost_s ? LinkState::lost : LinkState::up;
}

bool ConsoleViewModel::videoLost() const {
  return !has_frame_ || clock_() - frame_.receive_s > options_.video_lost_s;
}

double ConsoleViewModel::videoRateHz() const {
  const double now = clock_();
  int n = 0;
  for (double t : frame_times_s_) {
    if (now - t <= 1.0) {
      ++n;
    }
  }
  return n;
}

std::optional<double> ConsoleViewModel::videoLatencyS() const {
  if (latencies_s_.empty() || !link_valid_) {
    return std::nullopt;
  }
  std::vector<double> v(latencies_s_.begin(), latencies_s_.end());
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

double ConsoleViewModel::videoKbps() const {
  const double now = clock_();
  std::size_t bytes = 0;
  for (const auto& [t, b] : frame_bytes_) {
    bytes += now - t <= 2.0 ? b : 0;
  }
  return 8.0 * static_cast<double>(bytes) / 2.0 / 1000.0;
}

QString ConsoleViewModel::videoNote() const {
  return has_frame_ ? QString::fromStdString(frame_.meta.video_note) : QString();
}

std::optional<double> ConsoleViewModel::frameAgeS() const {
  if (!has_frame_ || !link_valid_) {
    return std::nullopt;
  }
  return clock_() + link_.offset_s - frame_.meta.stamp_s;
}

bool ConsoleViewModel::goalActive() const {
  return has_nav_ && core::isGoalPending(nav_.state);
}

// ---------------------------------------------------------------- control

ControlState ConsoleViewModel::controlState() const {
  if (!has_nav_ || own_participant_.isEmpty()) {
    return ControlState::unknown;
  }
  if (nav_.controller_participant.empty()) {
    return ControlState::free;
  }
  return nav_.controller_participant == own_participant_.toStdString() ? ControlState::driving
                                                                       : ControlState::watching;
}

QString ConsoleViewModel::controlText() const {
  switch (controlState()) {
    case ControlState::driving:
      return tr("You are driving");
    case ControlState::watching:
      return tr("Watching — %1 is driving")
          .arg(nav_.controller_id.empty() ? tr("another console") : controllerName());
    case ControlState::free:
      return tr("Nobody is driving");
    case ControlState::unknown:
    default:
      return robot_id_.isEmpty() ? QString() : tr("Waiting for the robot's status…");
  }
}

QString ConsoleViewModel::notDrivingText() const {
  switch (controlState()) {
    case ControlState::watching:
      return tr("You are watching: press Take control to drive.");
    case ControlState::free:
      return tr("Nobody is driving: press Take control to drive.");
    case ControlState::driving:
      return released_ ? tr("You gave control back: nothing was sent.") : QString();
    case ControlState::unknown:
    default:
      return robot_id_.isEmpty() ? tr("No robot yet: nothing was sent.")
                                 : tr("Waiting for the robot's status: nothing was sent.");
  }
}

bool ConsoleViewModel::mayDrive() {
  if (driving() && !released_) {
    return true;
  }
  postNotice(notDrivingText());
  return false;
}

void ConsoleViewModel::takeControl() {
  if (driving() && !released_) {
    postNotice(tr("You are driving already."));
    return;
  }
  if (robot_id_.isEmpty() || own_participant_.isEmpty()) {
    postNotice(tr("No robot yet: there is nothing to take control of."));
    return;
  }
  if (linkState() != LinkState::up) {
    postNotice(tr("No connection to the robot: control cannot be taken now."));
    return;
  }
  released_ = false;
  auto_take_decided_ = true;  // the operator decides from now on
  sendControl(transport::CmdControl::Command::take_control);
  postNotice(controlState() == ControlState::watching
                 ? tr("Asking the robot for control (%1 is driving)…").arg(controllerName())
                 : tr("Asking the robot for control…"));
}

void ConsoleViewModel::releaseControl() {
  if (!driving() || released_) {
    return;
  }
  sendControl(transport::CmdControl::Command::release_control);
  released_ = true;
  drive_.releaseAll();  // nothing more goes out for this robot but Stop
}

void ConsoleViewModel::autoTakeControl() {
  if (auto_take_decided_ || robot_id_.isEmpty() || own_participant_.isEmpty() || !has_nav_ ||
      linkState() != LinkState::up) {
    return;
  }
  auto_take_decided_ = true;  // once per connection: later, the operator decides
  if (controlState() == ControlState::free) {
    sendControl(transport::CmdControl::Command::take_control);
  }
}

void ConsoleViewModel::controlChanged(ControlState before) {
  const ControlState after = controlState();
  if (after == before) {
    return;
  }
  if (after == ControlState::driving) {
    released_ = false;
    postNotice(tr("You are driving %1.").arg(robot_id_));
    // The robot keeps its own mode across a change of hands: bring it to the one shown here.
    const Mode robot_mode = nav_.mode == core::ControlMode::joystick ? Mode::joystick : Mode::click;
    if (robot_mode != mode_) {
      sendControl(transport::CmdControl::Command::set_mode, modeName(mode_));
    }
  } else if (before == ControlState::driving) {
    drive_.releaseAll();  // held keys no longer drive (and send nothing: not in control)
    if (!released_) {
      postNotice(
          after == ControlState::watching
              ? tr("%1 took control: you are watching now.")
                    .arg(nav_.controller_id.empty() ? tr("Another console") : controllerName())
              : tr("You are no longer driving: press Take control to drive."));
    }
  }
}

void ConsoleViewModel::setOwnParticipant(const QString& robot_id, const QString& participant_id) {
  if (robot_id != robot_id_) {
    return;  // from a robot left meanwhile
  }
  const ControlState before = controlState();
  own_participant_ = participant_id;
  controlChanged(before);
  autoTakeControl();
  emit changed();
}

QString ConsoleViewModel::ignoredText() const {
  const double now = clock_();
  QStringList words;
  for (const auto& [topic, when] : ignored_topics_) {
    if (now - when <= options_.ignored_shown_s) {
      words << topicWords(topic);
    }
  }
  if (words.isEmpty()) {
    return {};
  }
  QString list = words.front();
  for (int i = 1; i < words.size(); ++i) {
    list += (i + 1 == words.size() ? tr(" and ") : QStringLiteral(", ")) + words[i];
  }
  return tr("Ignoring %1 from another program in robot %2's group").arg(list, robot_id_);
}

void ConsoleViewModel::onIgnoredSamples(const QString& topic, const QString& robot_id,
                                        quint64 /*total*/) {
  if (robot_id != robot_id_) {
    return;
  }
  ignored_topics_[topic] = clock_();
  emit changed();
}

QString ConsoleViewModel::bannerText() const {
  if (robot_id_.isEmpty()) {
    return tr("Looking for robots…");
  }
  const LinkState link = linkState();
  if (link == LinkState::lost) {
    return tr("Connection to the robot lost — the robot stops by itself. Clicks are ignored.");
  }
  if (link == LinkState::waiting) {
    return tr("Connecting to %1…").arg(robot_id_);
  }
  if (!has_robot_) {
    return tr("Waiting for the robot's description…");
  }
  if (videoLost()) {
    return has_frame_ ? tr("Video lost — the picture is frozen. Clicks are ignored.")
                      : tr("Waiting for video…");
  }
  return {};
}

// ---------------------------------------------------------------- inputs from the bridge

void ConsoleViewModel::onRobotDescription(const transport::RobotDescription& d) {
  robot_ = d;
  try {
    rig_ = d.robot.rig();
    has_robot_ = true;
  } catch (const std::exception& e) {
    has_robot_ = false;
    postNotice(tr("The robot's description is unusable: %1").arg(e.what()));
  }
  joints_cmd_ = d.robot.joints_deg;
  updateDriveLimits();
  emit changed();
}

void ConsoleViewModel::updateDriveLimits() {
  DriveLimits l = drive_.limits();
  if (has_robot_) {
    l.v_mps = options_.joystick_speed_fraction * robot_.robot.max_speed_mps;
    l.w_radps = options_.joystick_speed_fraction * core::degToRad(robot_.robot.max_turn_rate_dps);
  }
  drive_.setLimits(l);
}

void ConsoleViewModel::onFrame(const ShownFrame& f) {
  if (has_frame_ && f.meta.frame_id != 0 && f.meta.frame_id < frame_.meta.frame_id &&
      f.meta.stamp_s < frame_.meta.stamp_s) {
    return;  // an older frame arriving late
  }
  frame_ = f;
  has_frame_ = true;
  const double now = clock_();
  frame_times_s_.push_back(now);
  while (!frame_times_s_.empty() && now - frame_times_s_.front() > 2.0) {
    frame_times_s_.pop_front();
  }
  frame_bytes_.emplace_back(now, f.bytes);
  while (!frame_bytes_.empty() && now - frame_bytes_.front().first > 2.0) {
    frame_bytes_.pop_front();
  }
  if (joints_cmd_.empty()) {
    joints_cmd_ = f.meta.joints_deg;
  }
  if (cursor_m_) {
    refreshCursorHover();  // the cursor stays on the floor; its pixel follows the camera
  } else if (hover_.active) {
    checkHover(hover_.pixel);  // re-check on the new frame
  }
  emit changed();
}

void ConsoleViewModel::onOdometry(const transport::Odometry& o) {
  odom_ = o;
  has_odom_ = true;
}

void ConsoleViewModel::onScan(const transport::Scan& s) {
  scan_ = s;
  has_scan_ = true;
}

void ConsoleViewModel::onNavStatus(const transport::NavStatus& s) {
  // A refusal is in the first status after it; the status goes to every console, so it is
  // shown here only when it names this console's participant (or, from an agent that does
  // not say whose command it refused, when this console has just sent something).
  const bool new_refusal =
      !s.refusal.empty() && (s.goal_id != nav_.goal_id || !has_nav_ || s.refusal != nav_.refusal);
  const ControlState before = controlState();
  nav_ = s;
  has_nav_ = true;
  const bool mine = s.refused_participant.empty()
                        ? clock_() - last_sent_s_ <= options_.refusal_own_window_s
                        : s.refused_participant == own_participant_.toStdString();
  if (new_refusal && mine) {
    if (const auto c = core::parseCommandRefusal(s.refusal)) {
      postNotice(commandRefusalWords(*c, controllerName()));
    } else {
      const auto r = core::refusalFromCode(s.refusal);
      postNotice(tr("The robot refused the goal: %1")
                     .arg(r ? QString::fromStdString(std::string(core::refusalMessage(*r)))
                            : QString::fromStdString(s.refusal)));
    }
  }
  controlChanged(before);
  autoTakeControl();
  emit changed();
}

void ConsoleViewModel::onPath(const transport::Path& p) {
  path_ = p;
  emit changed();
}

void ConsoleViewModel::onHeartbeat(bool has_sample, double rtt_s, double offset_s) {
  last_heartbeat_s_ = clock_();
  if (has_sample) {
    link_.rtt_s = rtt_s;
    link_.offset_s = offset_s;
    link_valid_ = true;
  }
}

void ConsoleViewModel::onRobotAnnounced(const transport::RobotAnnouncement& a) {
  auto it = std::find_if(robots_.begin(), robots_.end(),
                         [&](const auto& r) { return r.robot_id == a.robot_id; });
  if (it == robots_.end()) {
    robots_.push_back(a);
  } else {
    *it = a;
  }
  autoSelectRobot();
  emit changed();
}

void ConsoleViewModel::setPreferredRobot(const QString& robot_id) {
  preferred_robot_ = robot_id;
  preferred_until_s_ = robot_id.isEmpty() ? -1.0 : clock_() + options_.preferred_robot_wait_s;
  autoSelectRobot();
}

void ConsoleViewModel::autoSelectRobot() {
  if (!robot_id_.isEmpty() || robots_.empty()) {
    return;  // chosen already (--robot-id, the picker, or earlier), or nothing to choose
  }
  if (!preferred_robot_.isEmpty()) {
    const std::string preferred = preferred_robot_.toStdString();
    for (const auto& r : robots_) {
      if (r.robot_id == preferred) {
        selectRobot(preferred_robot_);  // the robot used last time
        return;
      }
    }
    if (clock_() < preferred_until_s_) {
      return;  // it may still be announced: wait a little
    }
  }
  selectRobot(QString::fromStdString(robots_.front().robot_id));  // the first discovered
}

void ConsoleViewModel::onRobotGone(const QString& robot_id) {
  robots_.erase(std::remove_if(robots_.begin(), robots_.end(),
                               [&](const auto& r) { return r.robot_id == robot_id.toStdString(); }),
                robots_.end());
  emit changed();
}

void ConsoleViewModel::onConnected(const QString& robot_id) {
  if (robot_id == robot_id_) {
    return;
  }
  robot_id_ = robot_id;
  own_participant_.clear();
  auto_take_decided_ = false;
  released_ = false;
  ignored_topics_.clear();
  drive_.releaseAll();
  has_robot_ = false;
  has_frame_ = false;
  has_nav_ = false;
  has_scan_ = false;
  has_odom_ = false;
  path_ = {};
  last_heartbeat_s_ = -1.0;
  link_valid_ = false;
  first_seen_s_ = clock_();
  latencies_s_.clear();
  frame_times_s_.clear();
  emit changed();
}

void ConsoleViewModel::selectRobot(const QString& robot_id) {
  if (robot_id.isEmpty() || robot_id == robot_id_) {
    return;
  }
  releaseControl();  // before the bridge leaves the robot (and sends its zero command)
  onConnected(robot_id);
  emit connectRobot(robot_id);
}

// ---------------------------------------------------------------- user input

void ConsoleViewModel::showNotice(const QString& text) {
  notice_ = text;
  notice_s_ = clock_();
  emit notice(text);
  emit changed();
}

bool ConsoleViewModel::clicksAllowed() {
  if (linkState() != LinkState::up) {
    postNotice(tr("No connection to the robot: the click was ignored."));
    return false;
  }
  if (videoLost() || !has_robot_) {
    postNotice(tr("The video is frozen: the click was ignored."));
    return false;
  }
  if (const auto age = frameAgeS(); age && *age > options_.max_click_age_s) {
    postNotice(tr("The picture is %1 s old (a slow link): the click was ignored. Wait for the "
                  "video to catch up.")
                   .arg(*age, 0, 'f', 1));
    return false;
  }
  return mayDrive();
}

void ConsoleViewModel::pressAt(const core::Pixel& frame_px) {
  pressing_ = true;
  press_px_ = frame_px;
  drag_heading_.reset();
  hoverAt(frame_px);
}

void ConsoleViewModel::dragTo(const core::Pixel& frame_px) {
  if (!pressing_) {
    hoverAt(frame_px);
    return;
  }
  drag_heading_.reset();
  const auto proj = shownProjector();
  if (proj) {
    const core::FloorHit a = proj->pixelToFloor(press_px_);
    core::Projector unlimited(proj->camera(), proj->baseToOptical(), 1e6);
    const core::FloorHit b = unlimited.pixelToFloor(frame_px);
    if (a.ok() && b.ok() && (b.point_m - a.point_m).norm() >= options_.drag_min_m) {
      drag_heading_ = std::atan2(b.point_m.y() - a.point_m.y(), b.point_m.x() - a.point_m.x());
    }
  }
  hoverAt(press_px_);
  emit changed();
}

bool ConsoleViewModel::releaseAt(const core::Pixel& frame_px) {
  if (!pressing_) {
    return false;
  }
  dragTo(frame_px);
  pressing_ = false;
  const auto heading = drag_heading_;
  drag_heading_.reset();
  const bool sent = clickAt(press_px_, heading);
  hoverAt(frame_px);
  return sent;
}

bool ConsoleViewModel::clickAt(const core::Pixel& frame_px, std::optional<double> heading_rad) {
  if (mode_ != Mode::click && driving()) {
    setMode(Mode::click);  // a click on the video means "go there"
  }
  if (!clicksAllowed()) {
    return false;
  }
  hover_.yaw_rad = heading_rad.value_or(defaultHeadingInShownFrame().value_or(0.0));
  const auto proj = shownProjector();
  const auto scan = scanInShownFrame();
  const core::FloorHit hit = core::checkClick(*proj, frame_px, scan ? &*scan : nullptr,
                                              robot_.robot.footprint_m, hover_.yaw_rad);
  if (!hit.ok()) {
    postNotice(tr("Not sent: %1")
                   .arg(QString::fromStdString(
                       core::refusalMessage(hit.refusal, robot_.robot.max_range_m))));
    return false;
  }
  transport::CmdGoal g;
  g.stamp_s = clock_();
  g.goal_id = (static_cast<std::uint64_t>(g.stamp_s * 1000.0) << 8) + (++goal_seq_ & 0xff);
  g.frame_id = frame_.meta.frame_id;
  g.u_px = frame_px.u;
  g.v_px = frame_px.v;
  g.has_heading = heading_rad.has_value();
  g.heading_rad = heading_rad.value_or(0.0);
  last_sent_s_ = clock_();
  emit goalCommand(g);
  postNotice(tr("Goal sent: %1 m ahead, %2 m to the %3.")
                 .arg(hit.point_m.x(), 0, 'f', 1)
                 .arg(std::abs(hit.point_m.y()), 0, 'f', 1)
                 .arg(hit.point_m.y() >= 0 ? tr("left") : tr("right")));
  return true;
}

void ConsoleViewModel::enterJoystickFromInput() {
  if (mode_ == Mode::click) {
    setMode(Mode::joystick);
  }
  if (goalActive()) {
    cancelGoal();
  }
}

void ConsoleViewModel::keyPressed(DriveKey key) {
  if (!mayDrive()) {
    return;  // watching: the key drives nothing (the operator is told why)
  }
  if (drive_.press(key)) {
    enterJoystickFromInput();
    tick();
  }
}

void ConsoleViewModel::keyReleased(DriveKey key) {
  if (drive_.release(key)) {
    tick();
  }
}

void ConsoleViewModel::releaseAllKeys() {
  drive_.releaseAll();
  tick();
}

void ConsoleViewModel::setGamepad(bool deadman, double stick_x, double stick_y) {
  if (!driving() || released_) {
    if (deadman && !gamepad_deadman_) {
      postNotice(notDrivingText());
    }
    gamepad_deadman_ = deadman;
    return;
  }
  gamepad_deadman_ = deadman;
  const bool was = drive_.active();
  drive_.setGamepad(deadman, stick_x, stick_y);
  if (!was && drive_.active()) {
    enterJoystickFromInput();
  }
  tick();
}

void ConsoleViewModel::sendDrive(const DriveCommand& c) {
  if (!driving() || released_) {
    return;  // not in control: the robot would refuse it
  }
  transport::CmdVelocity cmd;
  cmd.stamp_s = clock_();
  cmd.seq = ++vel_seq_;
  cmd.v_mps = c.v_mps;
  cmd.w_radps = c.w_radps;
  cmd.deadman = c.deadman;
  last_sent_s_ = clock_();
  emit velocityCommand(cmd);
}

bool ConsoleViewModel::sendControl(transport::CmdControl::Command command, const std::string& mode,
                                   const core::JointValues& joints) {
  using Command = transport::CmdControl::Command;
  const bool anyone = command == Command::stop || command == Command::take_control ||
                      command == Command::release_control;
  if (!anyone && !mayDrive()) {
    return false;
  }
  transport::CmdControl c;
  c.stamp_s = clock_();
  c.seq = ++ctl_seq_;
  c.command = command;
  c.mode = mode;
  c.joints_deg = joints;
  last_sent_s_ = clock_();
  emit controlCommand(c);
  return true;
}

void ConsoleViewModel::stop() {
  // Stop works for everyone, driving or watching.
  drive_.releaseAll();
  tick();
  sendDrive(DriveCommand{});  // (only while driving)
  sendControl(transport::CmdControl::Command::stop);
  postNotice(tr("Stop."));
}

void ConsoleViewModel::cancelGoal() {
  if (sendControl(transport::CmdControl::Command::cancel)) {
    postNotice(tr("Goal cancelled."));
  }
}

void ConsoleViewModel::setMode(Mode m) {
  if (m == mode_) {
    return;
  }
  mode_ = m;
  if (m == Mode::joystick && cursor_m_) {
    cursor_m_.reset();  // the floor cursor belongs to click mode
    hover_.active = false;
  }
  if (m == Mode::click && drive_.active()) {
    drive_.releaseAll();
    tick();
  }
  if (driving() && !released_) {  // else the mode is sent when control is taken
    sendControl(transport::CmdControl::Command::set_mode, modeName(m));
  }
  emit changed();
}

void ConsoleViewModel::toggleMode() {
  const ControlState c = controlState();
  if (c == ControlState::watching || c == ControlState::free) {
    postNotice(notDrivingText());  // the mode is the driver's
    return;
  }
  setMode(mode_ == Mode::click ? Mode::joystick : Mode::click);
}

void ConsoleViewModel::lookDown(int steps) {
  double sign = 1.0;
  if (has_robot_) {
    // Which way of the joint lowers the optical axis (its z in the base frame)?
    core::JointValues j = joints_cmd_.empty() ? robot_.robot.joints_deg : joints_cmd_;
    if (j.count("tilt") != 0) {
      const double z0 = rig_.baseToOptical(j).linear().col(2).z();
      j["tilt"] += 1.0;
      const double z1 = rig_.baseToOptical(j).linear().col(2).z();
      sign = z1 < z0 ? 1.0 : -1.0;
    }
  }
  tilt(sign * steps * options_.tilt_step_deg);
}

void ConsoleViewModel::tilt(double delta_deg) {
  if (!mayDrive()) {
    return;
  }
  if (joints_cmd_.empty() && has_robot_) {
    joints_cmd_ = robot_.robot.joints_deg;
  }
  auto it = joints_cmd_.find("tilt");
  if (it == joints_cmd_.end()) {
    postNotice(tr("This robot's camera cannot tilt."));
    return;
  }
  double t = it->second + delta_deg;
  if (has_robot_) {
    const auto lim = robot_.robot.joint_limits_deg.find("tilt");
    if (lim != robot_.robot.joint_limits_deg.end()) {
      t = std::clamp(t, lim->second.first, lim->second.second);
    }
  }
  it->second = t;
  sendControl(transport::CmdControl::Command::set_joints, {}, joints_cmd_);
  postNotice(tr("Camera tilt %1°.").arg(t, 0, 'f', 0));
}

void ConsoleViewModel::framePainted(std::uint64_t frame_id) {
  if (!has_frame_ || frame_.meta.frame_id != frame_id || !link_valid_) {
    return;
  }
  const double latency = clock_() + link_.offset_s - frame_.meta.stamp_s;
  latencies_s_.push_back(latency);
  while (latencies_s_.size() > 60) {
    latencies_s_.pop_front();
  }
  emit framePaintedLatency(frame_id, latency);
}

void ConsoleViewModel::tick() {
  if (auto c = drive_.update(clock_())) {
    sendDrive(*c);
  }
  autoSelectRobot();  // the wait for the last robot used may be over
  autoTakeControl();  // once the link is up
  const LinkState link = linkState();
  const bool vlost = videoLost();
  if (link != last_link_state_ || vlost != last_video_lost_) {
    last_link_state_ = link;
    last_video_lost_ = vlost;
    emit changed();
  }
}

}  // namespace clickgo::console
