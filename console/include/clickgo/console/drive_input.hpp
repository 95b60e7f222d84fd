#pragma once
/// @file drive_input.hpp
/// @brief Joystick-mode driving from held keys or a gamepad, at a steady command rate.
/// Pure logic (times passed in): the window feeds key presses/releases (auto-repeat
/// events already filtered out) and ticks it; it says which command to send and when.

#include <cstdint>
#include <optional>
#include <set>

namespace clickgo::console {

/// @brief The driving directions of the keyboard (arrows and W/A/S/D map to these).
enum class DriveKey { forward, backward, left, right };

/// @brief A velocity command to send (base frame: v forward, w CCW).
struct DriveCommand {
  double v_mps = 0.0;
  double w_radps = 0.0;
  bool deadman = false;  ///< true while the operator holds a control
};

struct DriveLimits {
  double v_mps = 0.3;      ///< speed for a held forward/backward key (full stick)
  double w_radps = 0.9;    ///< turn rate for a held left/right key (full stick)
  double period_s = 0.05;  ///< command period while held (20 Hz)
  double stick_deadzone = 0.15;
};

/// @brief Holds the input state and decides the commands.
class DriveInput {
 public:
  explicit DriveInput(DriveLimits limits = {}) : limits_(limits) {}
  void setLimits(const DriveLimits& limits) { limits_ = limits; }
  const DriveLimits& limits() const { return limits_; }

  /// @return true if the key was not already held (a real press).
  bool press(DriveKey key);
  /// @return true if the key was held.
  bool release(DriveKey key);
  /// @brief Releases every key and the gamepad (focus lost, mode change).
  void releaseAll();
  /// @brief Gamepad state: deadman button and left stick (x right, y up), each in [-1, 1].
  void setGamepad(bool deadman, double stick_x, double stick_y);

  /// @brief True while a key or the gamepad deadman is held.
  bool active() const;
  /// @brief The command for the current input (zero and no deadman when inactive).
  DriveCommand command() const;

  /// @brief Call on every input change and periodically. Returns the command to send now:
  /// at once when the input changed, every period_s while active, and exactly one zero
  /// command (deadman false) when the input becomes inactive.
  std::optional<DriveCommand> update(double now_s);

 private:
  DriveLimits limits_;
  std::set<DriveKey> keys_;
  bool pad_deadman_ = false;
  double pad_x_ = 0.0;
  double pad_y_ = 0.0;
  bool changed_ = false;
  bool was_active_ = false;
  double last_sent_s_ = -1e9;
};

}  // namespace clickgo::console
