#include "clickgo/core/states.hpp"

#include <array>
#include <utility>

namespace clickgo::core {
namespace {

/// One table per enum: the value and its word, in declaration order.
template <class E, std::size_t N>
using WordTable = std::array<std::pair<E, const char*>, N>;

constexpr WordTable<NavState, 7> kNavStates{{
    {NavState::idle, "idle"},
    {NavState::navigating, "navigating"},
    {NavState::aligning, "aligning"},
    {NavState::arrived, "arrived"},
    {NavState::failed, "failed"},
    {NavState::cancelled, "cancelled"},
    {NavState::suspended, "suspended"},
}};

constexpr WordTable<ControlMode, 2> kModes{{
    {ControlMode::click, "click"},
    {ControlMode::joystick, "joystick"},
}};

constexpr WordTable<LinkState, 3> kLinkStates{{
    {LinkState::never, "never"},
    {LinkState::up, "up"},
    {LinkState::lost, "lost"},
}};

constexpr WordTable<CommandRefusal, 7> kCommandRefusals{{
    {CommandRefusal::invalid_message, "invalid_message"},
    {CommandRefusal::stale_command, "stale_command"},
    {CommandRefusal::future_stamp, "future_stamp"},
    {CommandRefusal::duplicate, "duplicate"},
    {CommandRefusal::not_in_control, "not_in_control"},
    {CommandRefusal::in_control_elsewhere, "in_control_elsewhere"},
    {CommandRefusal::rate_limited, "rate_limited"},
}};

template <class E, std::size_t N>
const char* wordOf(const WordTable<E, N>& table, E value) {
  for (const auto& [v, word] : table) {
    if (v == value) {
      return word;
    }
  }
  return table.front().second;
}

template <class E, std::size_t N>
std::optional<E> valueOf(const WordTable<E, N>& table, std::string_view word) {
  for (const auto& [v, w] : table) {
    if (word == w) {
      return v;
    }
  }
  return std::nullopt;
}

}  // namespace

const char* navStateName(NavState s) {
  return wordOf(kNavStates, s);
}
std::optional<NavState> parseNavState(std::string_view word) {
  return valueOf(kNavStates, word);
}
bool isGoalDriving(NavState s) {
  return s == NavState::navigating || s == NavState::aligning;
}
bool isGoalPending(NavState s) {
  return isGoalDriving(s) || s == NavState::suspended;
}

const char* controlModeName(ControlMode m) {
  return wordOf(kModes, m);
}
std::optional<ControlMode> parseControlMode(std::string_view word) {
  return valueOf(kModes, word);
}

const char* linkStateName(LinkState s) {
  return wordOf(kLinkStates, s);
}

const char* commandRefusalCode(CommandRefusal r) {
  return wordOf(kCommandRefusals, r);
}
std::optional<CommandRefusal> parseCommandRefusal(std::string_view code) {
  return valueOf(kCommandRefusals, code);
}

}  // namespace clickgo::core
