#include "clickgo/console/drive_input.hpp"

#include <algorithm>
#include <cmath>

namespace clickgo::console {

bool DriveInput::press(DriveKey key) {
  const bool inserted = keys_.insert(key).second;
  changed_ = changed_ || inserted;
  return inserted;
}

bool DriveInput::release(DriveKey key) {
  const bool erased = keys_.erase(key) > 0;
  changed_ = changed_ || erased;
  return erased;
}

void DriveInput::releaseAll() {
  if (!keys_.empty() || pad_deadman_) {
    changed_ = true;
  }
  keys_.clear();
  pad_deadman_ = false;
  pad_x_ = 0.0;
  pad_y_ = 0.0;
}

void DriveInput::setGamepad(bool deadman, double stick_x, double stick_y) {
  auto dz = [this](double a) {
    a = std::clamp(a, -1.0, 1.0);
    return std::abs(a) < limits_.stick_deadzone ? 0.0 : a;
  };
  const double x = dz(stick_x);
  const double y = dz(stick_y);
  if (deadman != pad_deadman_ || x != pad_x_ || y != pad_y_) {
    changed_ = true;
  }
  pad_deadman_ = deadman;
  pad_x_ = x;
  pad_y_ = y;
}

bool DriveInput::active() const {
  return !keys_.empty() || pad_deadman_;
}

DriveCommand DriveInput::command() const {
  DriveCommand c;
  if (!active()) {
    return c;
  }
  c.deadman = true;
  if (!keys_.empty()) {
    const int fwd =
        (keys_.count(DriveKey::forward) ? 1 : 0) - (keys_.count(DriveKey::backward) ? 1 : 0);
    const int turn = (keys_.count(DriveKey::left) ? 1 : 0) - (keys_.count(DriveKey::right) ? 1 : 0);
    c.v_mps = fwd * limits_.v_mps;
    c.w_radps = turn * limits_.w_radps;
    return c;
  }
  c.v_mps = pad_y_ * limits_.v_mps;
  c.w_radps = -pad_x_ * limits_.w_radps;  // stick right = turn clockwise
  return c;
}

std::optional<DriveCommand> DriveInput::update(double now_s) {
  const bool act = active();
  std::optional<DriveCommand> out;
  if (act) {
    if (changed_ || !was_active_ || now_s - last_sent_s_ >= limits_.period_s - 1e-6) {
      out = command();
    }
  } else if (was_active_) {
    out = DriveCommand{};  // the one zero command on release
  }
  changed_ = false;
  was_active_ = act;
  if (out) {
    last_sent_s_ = now_s;
  }
  return out;
}

}  // namespace clickgo::console
