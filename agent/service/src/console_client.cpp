#include "clickgo/service/console_client.hpp"

#include <chrono>

namespace clickgo::service {
namespace {

double steadyNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::chrono::duration<double> seconds(double s) {
  return std::chrono::duration<double>(s);
}

}  // namespace

double ConsoleClient::wallNow() {
  return transport::wireNow_s();
}

ConsoleClient::ConsoleClient(const ConsoleClientOptions& options)
    : options_(options), exchange_(options.client_id) {
  transport::NodeOptions n;
  n.domain_id = options.domain_id;
  n.robot_id = options.robot_id;
  n.participant_name = options.client_id;
  n.loopback_only = options.loopback_only;
  n.security_dir = options.security_dir;
  n.lease_duration_s = options.lease_duration_s;
  n.link = options.link;
  node_ = std::make_unique<transport::Node>(n);
  goal_w_ = node_->createWriter<transport::CmdGoal>();
  velocity_w_ = node_->createWriter<transport::CmdVelocity>();
  control_w_ = node_->createWriter<transport::CmdControl>();
  heartbeat_w_ = node_->createWriter<transport::Heartbeat>();
  link_report_w_ = node_->createWriter<transport::LinkReport>();

  transport::ReaderCallbacks<transport::VideoFrame> video_cb;
  video_cb.on_data = [this](const transport::VideoFrame& f) {
    const double now_wall = wallNow();
    const double now = steadyNow();
    std::function<void(const transport::VideoFrame&)> sink;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      sink = frame_sink_;
      if (video_.frames == 0) {
        video_.first_s = now;
      }
      ++video_.frames;
      video_.bytes += f.data.size();
      video_.last_s = now;
      video_.latencies_s.push_back(now_wall - f.stamp_s);
      frame_ = f;
      cv_.notify_all();
    }
    if (sink) {
      sink(f);  // outside the lock: the sink may call back into this client
    }
  };
  video_r_ = node_->createReader<transport::VideoFrame>(video_cb);

  transport::ReaderCallbacks<transport::RobotDescription> description_cb;
  description_cb.on_data = [this](const transport::RobotDescription& d) {
    std::lock_guard<std::mutex> lock(mutex_);
    description_ = d;
    cv_.notify_all();
  };
  description_r_ = node_->createReader<transport::RobotDescription>(description_cb);

  transport::ReaderCallbacks<transport::Odometry> odometry_cb;
  odometry_cb.on_data = [this](const transport::Odometry& o) {
    std::lock_guard<std::mutex> lock(mutex_);
    odometry_ = o;
  };
  odometry_r_ = node_->createReader<transport::Odometry>(odometry_cb);

  transport::ReaderCallbacks<transport::NavStatus> status_cb;
  status_cb.on_data = [this](const transport::NavStatus& s) {
    std::lock_guard<std::mutex> lock(mutex_);
    statuses_.push_back(s);
    cv_.notify_all();
  };
  status_r_ = node_->createReader<transport::NavStatus>(status_cb);

  transport::ReaderCallbacks<transport::Heartbeat> hb_cb;
  hb_cb.on_sample = [this](const transport::Heartbeat& h, const transport::Sender& from) {
    const double t4 = wallNow();
    std::lock_guard<std::mutex> lock(mutex_);
    if (robot_participant_.empty() || from.participant != robot_participant_) {
      return;  // only the participant that announces the robot is the robot
    }
    exchange_.onReceive(h, t4);
    robot_heard_ = true;
  };
  heartbeat_r_ = node_->createReader<transport::Heartbeat>(hb_cb);

  // The robots topic lives in the default partition (the node handles that).
  transport::ReaderCallbacks<transport::RobotAnnouncement> robots_cb;
  robots_cb.on_sample = [this](const transport::RobotAnnouncement& a,
                               const transport::Sender& from) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (a.robot_id == options_.robot_id && robot_participant_.empty()) {
      robot_participant_ = from.participant;
    }
    announced_.insert(a.robot_id);
    gone_.erase(a.robot_id);
    cv_.notify_all();
  };
  robots_cb.on_instance_gone = [this](const std::string& id) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (announced_.erase(id) != 0) {
      gone_.insert(id);
    }
    cv_.notify_all();
  };
  robots_r_ = node_->createReader<transport::RobotAnnouncement>(robots_cb);

  heartbeat_thread_ = std::thread([this] { heartbeatLoop(); });
}

ConsoleClient::~ConsoleClient() {
  stopJoystick();
  running_.store(false);
  if (heartbeat_thread_.joinable()) {
    heartbeat_thread_.join();
  }
  // Readers first (their callbacks use this object), then writers, then the participant.
  robots_r_.reset();
  heartbeat_r_.reset();
  status_r_.reset();
  odometry_r_.reset();
  description_r_.reset();
  video_r_.reset();
  node_.reset();
}

void ConsoleClient::heartbeatLoop() {
  auto next = std::chrono::steady_clock::now();
  while (running_.load()) {
    if (heartbeat_on_.load()) {
      transport::Heartbeat h;
      bool take = false;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        h = exchange_.makeHeartbeat(wallNow());
        // Like a console: take control once, when the robot is first heard.
        take = options_.take_control && robot_heard_ && !took_control_;
        took_control_ = took_control_ || take;
      }
      heartbeat_w_->write(h);
      if (take) {
        sendControl(transport::CmdControl::Command::take_control);
      }
    }
    next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        seconds(options_.heartbeat_period_s));
    std::this_thread::sleep_until(next);
  }
}

bool ConsoleClient::waitForFrame(double timeout_s, transport::VideoFrame* frame,
                                 std::uint64_t after_id) {
  std::unique_lock<std::mutex> lock(mutex_);
  const bool ok =
      cv_.wait_for(lock, seconds(timeout_s), [&] { return frame_ && frame_->frame_id > after_id; });
  if (ok && frame != nullptr) {
    *frame = *frame_;
  }
  return ok;
}

bool ConsoleClient::waitForDescription(double timeout_s, transport::RobotDescription* d) {
  std::unique_lock<std::mutex> lock(mutex_);
  const bool ok = cv_.wait_for(lock, seconds(timeout_s), [&] { return description_.has_value(); });
  if (ok && d != nullptr) {
    *d = *description_;
  }
  return ok;
}

bool ConsoleClient::waitForStatus(const std::function<bool(const transport::NavStatus&)>& pred,
                                  double timeout_s, transport::NavStatus* status) {
  std::unique_lock<std::mutex> lock(mutex_);
  std::size_t seen = 0;  // every status received so far counts (it may be the answer)
  const bool ok = cv_.wait_for(lock, seconds(timeout_s), [&] {
    for (; seen < statuses_.size(); ++seen) {
      if (pred(statuses_[seen])) {
        if (status != nullptr) {
          *status = statuses_[seen];
        }
        return true;
      }
    }
    return false;
  });
  return ok;
}

std::optional<transport::NavStatus> ConsoleClient::latestStatus() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (statuses_.empty()) {
    return std::nullopt;
  }
  return statuses_.back();
}

std::optional<transport::Odometry> ConsoleClient::latestOdometry() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return odometry_;
}

bool ConsoleClient::robotAnnounced(const std::string& robot_id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return announced_.count(robot_id) != 0;
}

bool ConsoleClient::robotGone(const std::string& robot_id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return gone_.count(robot_id) != 0;
}

std::optional<double> ConsoleClient::rtt() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!exchange_.sync().valid()) {
    return std::nullopt;
  }
  return exchange_.sync().rttS();
}

std::string ConsoleClient::participantId() const {
  return node_->participantId();
}

bool ConsoleClient::inControl() const {
  const auto s = latestStatus();
  return s && s->controller_participant == node_->participantId();
}

VideoStats ConsoleClient::videoStats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return video_;
}

void ConsoleClient::resetVideoStats() {
  std::lock_guard<std::mutex> lock(mutex_);
  video_ = {};
}

void ConsoleClient::sendGoal(std::uint64_t goal_id, std::uint64_t frame_id, double u_px,
                             double v_px, std::optional<double> heading_rad) {
  transport::CmdGoal g;
  g.stamp_s = wallNow();
  g.goal_id = goal_id;
  g.frame_id = frame_id;
  g.u_px = u_px;
  g.v_px = v_px;
  g.has_heading = heading_rad.has_value();
  g.heading_rad = heading_rad.value_or(0.0);
  goal_w_->write(g);
}

void ConsoleClient::sendGoalRaw(const transport::CmdGoal& goal) {
  goal_w_->write(goal);
}

void ConsoleClient::sendVelocity(double v_mps, double w_radps, bool deadman) {
  transport::CmdVelocity c;
  c.stamp_s = wallNow();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    c.seq = ++velocity_seq_;
  }
  c.v_mps = v_mps;
  c.w_radps = w_radps;
  c.deadman = deadman;
  velocity_w_->write(c);
}

void ConsoleClient::sendVelocityRaw(const transport::CmdVelocity& cmd) {
  velocity_w_->write(cmd);
}

void ConsoleClient::sendControl(transport::CmdControl::Command command, const std::string& mode,
                                const core::JointValues& joints) {
  transport::CmdControl c;
  c.stamp_s = wallNow();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    c.seq = ++control_seq_;
  }
  c.command = command;
  c.mode = mode;
  c.joints_deg = joints;
  control_w_->write(c);
}

void ConsoleClient::sendControlRaw(const transport::CmdControl& cmd) {
  control_w_->write(cmd);
}

void ConsoleClient::sendLinkReport(const transport::LinkReport& report) {
  link_report_w_->write(report);
}

void ConsoleClient::setFrameSink(std::function<void(const transport::VideoFrame&)> sink) {
  std::lock_guard<std::mutex> lock(mutex_);
  frame_sink_ = std::move(sink);
}

void ConsoleClient::startJoystick(double v_mps, double w_radps, double rate_hz) {
  stopJoystick();
  joystick_on_.store(true);
  joystick_thread_ = std::thread([this, v_mps, w_radps, rate_hz] {
    auto next = std::chrono::steady_clock::now();
    while (joystick_on_.load()) {
      sendVelocity(v_mps, w_radps, true);
      next +=
          std::chrono::duration_cast<std::chrono::steady_clock::duration>(seconds(1.0 / rate_hz));
      std::this_thread::sleep_until(next);
    }
  });
}

void ConsoleClient::stopJoystick() {
  joystick_on_.store(false);
  if (joystick_thread_.joinable()) {
    joystick_thread_.join();
  }
}

}  // namespace clickgo::service
