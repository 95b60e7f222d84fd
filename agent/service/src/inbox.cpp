#include "inbox.hpp"

#include <chrono>
#include <functional>

namespace clickgo::service::detail {

bool Inbox::isStop(const Inbound& in) const {
  const auto* c = std::get_if<transport::CmdControl>(&in.message);
  return c != nullptr && c->command == transport::CmdControl::Command::stop;
}

void Inbox::setController(const std::string& participant) {
  std::lock_guard<std::mutex> lock(mutex_);
  controller_ = participant;
}

bool Inbox::countNotInControl(const Inbound& in, PerConsole& pc) const {
  if ((!controller_.empty() && in.from.participant == controller_) || pc.take_queued) {
    return false;  // in control, or asking for it just before: the arbiter decides in order
  }
  if (std::holds_alternative<transport::CmdGoal>(in.message)) {
    ++pc.goals_not_in_control;
    return true;
  }
  if (std::holds_alternative<transport::CmdVelocity>(in.message)) {
    ++pc.velocity_not_in_control;
    return true;
  }
  if (const auto* c = std::get_if<transport::CmdControl>(&in.message)) {
    using C = transport::CmdControl::Command;
    if (c->command != C::stop && c->command != C::take_control &&
        c->command != C::release_control) {
      ++pc.controls_not_in_control;
      return true;
    }
  }
  return false;
}

void Inbox::post(Inbound in) {
  // Goals and control commands (a stop above all) are answered at once; velocity and
  // heartbeats wait for the next control cycle (10 ms), so a flood of them cannot make the
  // control thread spin.
  const bool urgent = std::holds_alternative<transport::CmdGoal>(in.message) ||
                      std::holds_alternative<transport::CmdControl>(in.message) ||
                      std::holds_alternative<DeadlineMissed>(in.message);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    urgent_ = urgent_ || urgent;  // a spurious wake-up (item then dropped) is harmless
    if (std::holds_alternative<DeadlineMissed>(in.message)) {
      if (deadline_) {
        return;
      }
      deadline_ = true;
      items_.push_back(std::move(in));
    } else {
      auto it = per_console_.find(in.from.participant);
      if (it == per_console_.end()) {
        if (per_console_.size() >= kConsoles) {
          if (isStop(in)) {
            // Kept aside, once per console; when even that is full, a stop is pending
            // already and the robot stops anyway.
            bool known = false;
            for (const auto& s : stops_aside_) {
              known = known || s.from == in.from;
            }
            if (!known && stops_aside_.size() < kConsoles) {
              stops_aside_.push_back(std::move(in));
            }
            cv_.notify_all();
          } else {
            ++dropped_other_;
          }
          return;
        }
        it = per_console_.emplace(in.from.participant, PerConsole{}).first;
      }
      PerConsole& pc = it->second;
      if (countNotInControl(in, pc)) {
        return;  // counted; refused by the control thread at its next cycle
      }
      const std::size_t index = items_.size();
      auto replace = [&](std::optional<std::size_t>& slot) {
        if (slot) {
          items_[*slot] = std::move(in);  // newest wins, in the place of the older one
          return true;
        }
        slot = index;
        return false;
      };
      bool queued = true;
      std::visit(
          [&](const auto& m) {
            using T = std::decay_t<decltype(m)>;
            if constexpr (std::is_same_v<T, transport::CmdVelocity>) {
              queued = !replace(pc.velocity);
            } else if constexpr (std::is_same_v<T, transport::Heartbeat>) {
              queued = !replace(pc.heartbeat);
            } else if constexpr (std::is_same_v<T, transport::LinkReport>) {
              if (pc.link_report) {  // a keyframe asked for by the older one still counts
                const auto& older =
                    std::get<transport::LinkReport>(items_[*pc.link_report].message);
                std::get<transport::LinkReport>(in.message).keyframe_request =
                    m.keyframe_request || older.keyframe_request;
              }
              queued = !replace(pc.link_report);
            } else if constexpr (std::is_same_v<T, transport::CmdGoal>) {
              if (pc.goals >= kGoals) {
                ++pc.goals_over;
                queued = false;
              } else {
                ++pc.goals;
              }
            } else if constexpr (std::is_same_v<T, transport::CmdControl>) {
              pc.take_queued =
                  pc.take_queued || m.command == transport::CmdControl::Command::take_control;
              if (m.command == transport::CmdControl::Command::stop) {
                if (pc.stop) {
                  queued = false;  // one stop queued already: a second changes nothing
                } else {
                  pc.stop = index;
                }
              } else if (pc.controls >= kControls) {
                ++pc.controls_over;
                queued = false;
              } else {
                ++pc.controls;
              }
            } else if constexpr (std::is_same_v<T, WriterGone>) {
              queued = !pc.writer_gone;
              pc.writer_gone = true;
            } else if constexpr (std::is_same_v<T, Rejected>) {
              if (pc.rejected >= kRejected) {
                ++dropped_other_;
                queued = false;
              } else {
                ++pc.rejected;
              }
            }
          },
          in.message);
      if (queued) {
        items_.push_back(std::move(in));
      }
    }
  }
  if (urgent) {
    cv_.notify_all();
  }
}

Inbox::Batch Inbox::take() {
  Batch b;
  std::lock_guard<std::mutex> lock(mutex_);
  b.items.reserve(stops_aside_.size() + items_.size());
  for (auto& s : stops_aside_) {
    b.items.push_back(std::move(s));
  }
  for (auto& i : items_) {
    b.items.push_back(std::move(i));
  }
  for (const auto& [participant, pc] : per_console_) {
    transport::Sender from;
    from.participant = participant;
    auto add = [&](const char* topic, const char* code, std::uint64_t n) {
      if (n > 0) {
        b.overflow.push_back({from, topic, code, n});
      }
    };
    add("clickgo/cmd_goal", "rate_limited", pc.goals_over);
    add("clickgo/cmd_control", "rate_limited", pc.controls_over);
    add("clickgo/cmd_goal", "not_in_control", pc.goals_not_in_control);
    add("clickgo/cmd_velocity", "not_in_control", pc.velocity_not_in_control);
    add("clickgo/cmd_control", "not_in_control", pc.controls_not_in_control);
  }
  b.dropped_other = dropped_other_;
  stops_aside_.clear();
  items_.clear();
  per_console_.clear();
  deadline_ = false;
  urgent_ = false;
  dropped_other_ = 0;
  return b;
}

void Inbox::wait(double timeout_s, const std::function<bool()>& stop_waiting) {
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait_for(lock, std::chrono::duration<double>(timeout_s > 0.0 ? timeout_s : 0.0),
               [&] { return urgent_ || !stops_aside_.empty() || stop_waiting(); });
}

std::size_t Inbox::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return items_.size() + stops_aside_.size();
}

}  // namespace clickgo::service::detail
