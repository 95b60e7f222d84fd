#pragma once
/// @file control_arbiter.hpp
/// @brief Who may command the robot: the consoles the agent hears, each known by the DDS
/// participant that writes its samples (never by a field of a message), with its own link,
/// clock estimate and replay state; and the one console in control.
///
/// Rules (docs/PROTOCOL.md, "Control"):
/// - take_control is granted when nobody holds control or the holder's link is lost;
///   otherwise in_control_elsewhere. A console without a live link is never in control.
/// - Goals, velocity, resume, set_mode, set_joints and release_control are admitted only
///   from the console in control with its link up (else not_in_control), and then only when
///   fresh (stale_command), not from the future (future_stamp) and not repeated (duplicate),
///   each checked against that console's own stamps and sequence numbers.
/// - stop is never checked here: the service applies it at once, whoever sent it.
/// - The link that keeps the robot moving is the controller's: its heartbeats, and the loss
///   of its writers. Another console's heartbeats, or a writer that joins and leaves, change
///   nothing for the controller. A controller whose link came back keeps control unless
///   another console took it meanwhile.
/// - A heartbeat echo counts for the round trip and the clock offset only when it answers a
///   heartbeat the agent sent to that console (transport::HeartbeatExchange).
/// - At most max_consoles consoles are tracked; a console not heard for forget_after_s (and
///   not in control) is forgotten.
/// Not thread-safe: the service calls it from its control thread only.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "clickgo/agent/clock.hpp"
#include "clickgo/core/states.hpp"
#include "clickgo/safety/monitors.hpp"
#include "clickgo/transport/heartbeat.hpp"
#include "clickgo/transport/messages.hpp"
#include "clickgo/transport/node.hpp"

namespace clickgo::service {

struct ArbiterConfig {
  double link_timeout_s = 0.4;     ///< heartbeat silence -> that console's link is lost
  double max_command_age_s = 0.5;  ///< older commands are stale
  double max_future_s = 0.5;       ///< commands further ahead are future_stamp
  std::size_t max_consoles = 32;
  double forget_after_s = 10.0;
};

/// @brief The streams a console commands on, each with its own replay state.
enum class CommandStream { velocity, goal, control };

/// @brief A change of the controller's link, for the log ({"event":"link",...}).
struct LinkEvent {
  core::LinkState state = core::LinkState::up;  ///< up or lost
  std::string console;                          ///< the controller's name
};

class ControlArbiter {
 public:
  /// @param steady injected clock for timeouts
  /// @param wall local wall clock (system seconds), for stamps on the wire
  /// @param robot_id sender_id of the agent's heartbeats
  ControlArbiter(const agent::Clock& steady, const agent::Clock& wall, std::string robot_id,
                 ArbiterConfig config = {});

  // ----- input from the wire -----
  /// @brief A heartbeat of the console `from`.
  void onHeartbeat(const transport::Sender& from, const transport::Heartbeat& hb);
  /// @brief A writer of `from` went away (deleted, participant gone, liveliness lost):
  /// that console's link is lost at once.
  void onWriterGone(const transport::Sender& from);

  // ----- control -----
  /// @return nullopt when granted (or already held)
  std::optional<core::CommandRefusal> takeControl(const transport::Sender& from);
  /// @return nullopt when released (or not held: nothing to do)
  std::optional<core::CommandRefusal> releaseControl(const transport::Sender& from);
  /// @brief Admission of a command of `from` on `stream` (seq 0 for goals: stamps only).
  /// @return nullopt when admitted; a refused command changes no state.
  std::optional<core::CommandRefusal> admit(const transport::Sender& from, CommandStream stream,
                                           double sender_stamp_s, std::uint64_t seq);

  // ----- periodic -----
  /// @brief Evaluates every console's link; returns the controller's link (never when
  /// nobody is in control).
  core::LinkState update();
  /// @brief The heartbeats to send now: one per console heard recently, each echoing that
  /// console's last heartbeat; one plain heartbeat when none is known.
  std::vector<transport::Heartbeat> heartbeats();
  std::vector<LinkEvent> takeEvents();

  // ----- state -----
  bool inControl(const transport::Sender& from) const;
  /// @brief The controller's name (heartbeat sender_id, or its certificate subject with DDS
  /// Security); empty when nobody is in control.
  std::string controllerName() const;
  /// @brief The controller's participant (GUID prefix); empty when none.
  std::string controllerParticipant() const;
  core::LinkState controllerLink() const;
  /// @brief Round trip of the controller's link, when measured.
  std::optional<double> controllerRtt() const;
  /// @brief Consoles tracked now.
  std::size_t consoles() const { return consoles_.size(); }
  /// @brief The name of a tracked console, or its participant id when it has none yet.
  std::string nameOf(const transport::Sender& from) const;

 private:
  struct Console {
    explicit Console(const std::string& robot_id, const ArbiterConfig& c)
        : link(c.link_timeout_s),
          exchange(robot_id),
          velocity(c.max_command_age_s, c.max_future_s),
          goal(c.max_command_age_s, c.max_future_s),
          control(c.max_command_age_s, c.max_future_s) {}
    std::string name;
    safety::LinkMonitor link;
    transport::HeartbeatExchange exchange;
    safety::ReplayGuard velocity, goal, control;
    std::optional<double> one_way_offset_s;  ///< until an echo gives a real estimate
    double last_heard_s = 0.0;               ///< steady clock
    std::uint64_t goal_seq = 0;
  };
  Console* find(const transport::Sender& from);
  const Console* find(const transport::Sender& from) const;
  /// Finds or creates; nullptr when the table is full of consoles it may not forget.
  Console* track(const transport::Sender& from);
  std::optional<double> offsetOf(const Console& c) const;
  bool linkUp(const Console& c) const;

  const agent::Clock& steady_;
  const agent::Clock& wall_;
  std::string robot_id_;
  ArbiterConfig config_;
  std::map<std::string, Console> consoles_;  ///< by participant
  std::string controller_;                   ///< participant; empty when none
  core::LinkState last_link_ = core::LinkState::never;
  std::string last_controller_;
  std::uint64_t plain_seq_ = 0;  ///< heartbeats sent while no console is known
  std::vector<LinkEvent> events_;
};

/// @brief The refusal code of a replay verdict (duplicate, stale_command, future_stamp).
core::CommandRefusal refusalOf(safety::Admission a);
/// @brief A refusal in words, for the operator and the log.
std::string refusalWords(core::CommandRefusal r);
/// @brief Listens up to wait_s for a participant other than `node` announcing robot_id on
/// clickgo/robots (transient local: an agent already running is heard at once).
std::optional<transport::Sender> findOtherAnnouncer(transport::Node& node,
                                                    const std::string& robot_id, double wait_s);

}  // namespace clickgo::service
