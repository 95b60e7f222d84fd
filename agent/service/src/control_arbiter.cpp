#include "clickgo/service/control_arbiter.hpp"

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <utility>

namespace clickgo::service {

namespace {
/// Consoles heard within this long get a heartbeat echo of their own.
constexpr double kEchoWithinS = 2.0;
}  // namespace

core::CommandRefusal refusalOf(safety::Admission a) {
  switch (a) {
    case safety::Admission::duplicate:
      return core::CommandRefusal::duplicate;
    case safety::Admission::future:
      return core::CommandRefusal::future_stamp;
    case safety::Admission::accepted:  // not a refusal; callers never ask
    case safety::Admission::before_reconnect:
    case safety::Admission::stale:
      break;
  }
  return core::CommandRefusal::stale_command;
}

std::string refusalWords(core::CommandRefusal r) {
  switch (r) {
    case core::CommandRefusal::not_in_control:
      return "this console is not in control of the robot";
    case core::CommandRefusal::in_control_elsewhere:
      return "another console is in control of the robot";
    case core::CommandRefusal::future_stamp:
      return "the command is stamped in the future (clocks differ?)";
    case core::CommandRefusal::stale_command:
      return "the command is too old or from before the last reconnect";
    case core::CommandRefusal::duplicate:
      return "the command was received already";
    case core::CommandRefusal::rate_limited:
      return "more commands than the agent takes";
    case core::CommandRefusal::invalid_message:
      break;
  }
  return "the message is malformed";
}

std::optional<transport::Sender> findOtherAnnouncer(transport::Node& node,
                                                    const std::string& robot_id, double wait_s) {
  std::mutex m;
  std::condition_variable cv;
  std::optional<transport::Sender> other;
  const std::string self = node.participantId();
  transport::ReaderCallbacks<transport::RobotAnnouncement> cb;
  cb.on_sample = [&](const transport::RobotAnnouncement& a, const transport::Sender& from) {
    if (a.robot_id == robot_id && from.participant != self) {
      std::lock_guard<std::mutex> lock(m);
      other = from;
      cv.notify_all();
    }
  };
  auto reader = node.createReader<transport::RobotAnnouncement>(cb);
  {
    std::unique_lock<std::mutex> lock(m);
    cv.wait_for(lock, std::chrono::duration<double>(wait_s), [&] { return other.has_value(); });
  }
  reader.reset();  // no callback may run after this function returns
  std::lock_guard<std::mutex> lock(m);
  return other;
}

ControlArbiter::ControlArbiter(const agent::Clock& steady, const agent::Clock& wall,
                               std::string robot_id, ArbiterConfig config)
    : steady_(steady), wall_(wall), robot_id_(std::move(robot_id)), config_(config) {}

ControlArbiter::Console* ControlArbiter::find(const transport::Sender& from) {
  auto it = consoles_.find(from.participant);
  return it == consoles_.end() ? nullptr : &it->second;
}

const ControlArbiter::Console* ControlArbiter::find(const transport::Sender& from) const {
  auto it = consoles_.find(from.participant);
  return it == consoles_.end() ? nullptr : &it->second;
}

ControlArbiter::Console* ControlArbiter::track(const transport::Sender& from) {
  if (from.participant.empty()) {
    return nullptr;
  }
  if (Console* c = find(from)) {
    return c;
  }
  if (consoles_.size() >= config_.max_consoles) {
    // Make room by forgetting the console heard least recently, if it is not in control
    // and its link is not up; else the newcomer is not tracked (its commands, other than
    // stop, are refused not_in_control).
    auto oldest = consoles_.end();
    for (auto it = consoles_.begin(); it != consoles_.end(); ++it) {
      if (it->first != controller_ && it->second.link.state() != core::LinkState::up &&
          (oldest == consoles_.end() || it->second.last_heard_s < oldest->second.last_heard_s)) {
        oldest = it;
      }
    }
    if (oldest == consoles_.end()) {
      return nullptr;
    }
    consoles_.erase(oldest);
  }
  return &consoles_.emplace(from.participant, Console(robot_id_, config_)).first->second;
}

void ControlArbiter::onHeartbeat(const transport::Sender& from, const transport::Heartbeat& hb) {
  if (!std::isfinite(hb.send_stamp_s)) {
    return;
  }
  Console* c = track(from);
  if (c == nullptr) {
    return;
  }
  const double now = steady_.now_s();
  const double wall_now = wall_.now_s();
  // With DDS Security the certificate names the console; else what it calls itself.
  c->name = !from.subject.empty() ? from.subject
            : !hb.sender_id.empty() ? hb.sender_id
                                    : "console " + from.participant.substr(0, 8);
  c->last_heard_s = now;
  c->exchange.onReceive(hb, wall_now);
  c->one_way_offset_s = hb.send_stamp_s - wall_now;
  const bool was_up = c->link.update(now) == core::LinkState::up;
  c->link.onHeartbeat(now);
  if (!was_up) {
    // Commands this console sent before this heartbeat belong to its previous link.
    c->velocity.onReconnect(hb.send_stamp_s);
    c->goal.onReconnect(hb.send_stamp_s);
    c->control.onReconnect(hb.send_stamp_s);
  }
}

void ControlArbiter::onWriterGone(const transport::Sender& from) {
  if (Console* c = find(from)) {
    c->link.onMatched(0, steady_.now_s());
  }
}

bool ControlArbiter::linkUp(const Console& c) const {
  // LinkMonitor::update only moves up -> lost on a timeout: evaluate it on a copy so a
  // const query sees the timeout too.
  safety::LinkMonitor m = c.link;
  return m.update(steady_.now_s()) == core::LinkState::up;
}

std::optional<double> ControlArbiter::offsetOf(const Console& c) const {
  if (c.exchange.sync().valid()) {
    return c.exchange.sync().offsetS();
  }
  return c.one_way_offset_s;
}

std::optional<core::CommandRefusal> ControlArbiter::takeControl(const transport::Sender& from) {
  Console* c = find(from);
  if (c == nullptr || !linkUp(*c)) {
    return core::CommandRefusal::not_in_control;
  }
  if (controller_ != from.participant && !controller_.empty()) {
    const auto holder = consoles_.find(controller_);
    if (holder != consoles_.end() && linkUp(holder->second)) {
      return core::CommandRefusal::in_control_elsewhere;
    }
  }
  controller_ = from.participant;
  return std::nullopt;
}

std::optional<core::CommandRefusal> ControlArbiter::releaseControl(const transport::Sender& from) {
  if (controller_ == from.participant) {
    controller_.clear();
  }
  return std::nullopt;
}

std::optional<core::CommandRefusal> ControlArbiter::admit(const transport::Sender& from,
                                                          CommandStream stream,
                                                          double sender_stamp_s,
                                                          std::uint64_t seq) {
  Console* c = find(from);
  if (c == nullptr || controller_ != from.participant || !linkUp(*c)) {
    return core::CommandRefusal::not_in_control;
  }
  safety::ReplayGuard* guard = &c->control;
  if (stream == CommandStream::velocity) {
    guard = &c->velocity;
  } else if (stream == CommandStream::goal) {
    guard = &c->goal;
    seq = ++c->goal_seq;  // goal ids are not sequence numbers: stamps only
  }
  const safety::Admission a = guard->admit(sender_stamp_s, seq, wall_.now_s(), offsetOf(*c));
  if (a != safety::Admission::accepted) {
    return refusalOf(a);
  }
  return std::nullopt;
}

core::LinkState ControlArbiter::update() {
  const double now = steady_.now_s();
  for (auto it = consoles_.begin(); it != consoles_.end();) {
    it->second.link.update(now);
    if (it->first != controller_ && now - it->second.last_heard_s > config_.forget_after_s) {
      it = consoles_.erase(it);
    } else {
      ++it;
    }
  }
  const core::LinkState link = controllerLink();
  if ((controller_ != last_controller_ || link != last_link_) && link != core::LinkState::never) {
    events_.push_back({link, controllerName()});
  }
  last_controller_ = controller_;
  last_link_ = link;
  return link;
}

std::vector<transport::Heartbeat> ControlArbiter::heartbeats() {
  std::vector<transport::Heartbeat> out;
  const double now = steady_.now_s();
  const double wall_now = wall_.now_s();
  for (auto& [participant, c] : consoles_) {
    if (now - c.last_heard_s <= kEchoWithinS) {
      out.push_back(c.exchange.makeHeartbeat(wall_now));
    }
  }
  if (out.empty()) {
    transport::Heartbeat h;
    h.sender_id = robot_id_;
    h.seq = ++plain_seq_;
    h.send_stamp_s = wall_now;
    out.push_back(h);
  }
  return out;
}

std::vector<LinkEvent> ControlArbiter::takeEvents() {
  std::vector<LinkEvent> e;
  e.swap(events_);
  return e;
}

bool ControlArbiter::inControl(const transport::Sender& from) const {
  return !controller_.empty() && controller_ == from.participant;
}

std::string ControlArbiter::controllerName() const {
  auto it = consoles_.find(controller_);
  return it == consoles_.end() ? std::string() : it->second.name;
}

std::string ControlArbiter::controllerParticipant() const {
  return controller_;
}

core::LinkState ControlArbiter::controllerLink() const {
  if (controller_.empty()) {
    return core::LinkState::never;
  }
  auto it = consoles_.find(controller_);
  if (it == consoles_.end()) {
    return core::LinkState::lost;
  }
  return linkUp(it->second) ? core::LinkState::up : core::LinkState::lost;
}

std::optional<double> ControlArbiter::controllerRtt() const {
  auto it = consoles_.find(controller_);
  if (it == consoles_.end() || !it->second.exchange.sync().valid()) {
    return std::nullopt;
  }
  return it->second.exchange.sync().rttS();
}

std::string ControlArbiter::nameOf(const transport::Sender& from) const {
  const Console* c = find(from);
  if (c != nullptr && !c->name.empty()) {
    return c->name;
  }
  return from.subject.empty() ? from.participant : from.subject;
}

}  // namespace clickgo::service
