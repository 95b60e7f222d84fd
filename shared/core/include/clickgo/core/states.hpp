#pragma once
/// @file states.hpp
/// @brief The link's state words as types, one definition for the agent and the console:
/// navigation state, control mode, link state and the refusal codes of commands. On the wire
/// they travel as the contract's words ("navigating", "joystick", "not_in_control"), which
/// peers built on another DDS implementation read without our headers; these functions are
/// the only place that turns a word into a value and back.

#include <optional>
#include <string_view>

namespace clickgo::core {

enum class NavState { idle, navigating, aligning, arrived, failed, cancelled, suspended };
/// @brief "idle", "navigating", "aligning", "arrived", "failed", "cancelled", "suspended".
const char* navStateName(NavState s);
std::optional<NavState> parseNavState(std::string_view word);
/// @brief The robot is driving to a goal (navigating or aligning).
bool isGoalDriving(NavState s);
/// @brief A goal exists that may still be driven to: driving, or suspended (waiting for the
/// controller's `resume`). Esc cancels such a goal; a new click replaces it.
bool isGoalPending(NavState s);

enum class ControlMode { click, joystick };
/// @brief "click" or "joystick".
const char* controlModeName(ControlMode m);
std::optional<ControlMode> parseControlMode(std::string_view word);

/// @brief The link to a console as the agent sees it: never up yet, up, lost.
enum class LinkState { never, up, lost };
/// @brief "never", "up", "lost".
const char* linkStateName(LinkState s);

/// @brief Why a command (not a click's geometry) was refused; the names are the contract's
/// codes. Goals have the geometric codes of core::Refusal besides these.
enum class CommandRefusal {
  invalid_message,       ///< malformed: non-finite value, unknown command or word, oversized
  stale_command,         ///< older than the age limit, or sent before the last reconnect
  future_stamp,          ///< stamped more than the tolerance ahead (after the clock offset)
  duplicate,             ///< a sequence number or goal id already seen from that console
  not_in_control,        ///< the console does not hold control (or has no live link)
  in_control_elsewhere,  ///< take_control while another console with a live link holds it
  rate_limited,          ///< more commands than the input queue takes
};
/// @brief "invalid_message", "stale_command", ...
const char* commandRefusalCode(CommandRefusal r);
std::optional<CommandRefusal> parseCommandRefusal(std::string_view code);

}  // namespace clickgo::core
