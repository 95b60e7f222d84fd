#pragma once
/// @file relay.hpp
/// @brief clickgo-relay: the reachable host that a robot and its consoles, both behind NAT,
/// dial out to. It forwards the ClickGo topics of one robot between the two sides.
///
/// Over TCP one side of a connection must accept it, and a discovery server carries no
/// data: a robot and a console that are both behind NAT cannot reach each other. The relay
/// listens on a public address for both (docs/LINK.md, "Both behind NAT"):
///
///     robot   --dials-->  robot_port    (one participant of the relay: the robot's side)
///     console --dials-->  console_port  (every console)
///
/// The robot's streams go to every console. Commands go the other way from one console at a
/// time, the **active** one: the first that writes. The agent sees the relay's robot-side
/// participant as that console, so control, replay checks and the link per console work as
/// on a LAN; nav_status's controller_participant and refused_participant are translated
/// back to the active console's own participant, so that it recognises itself. Any other
/// console watches: its `stop` is forwarded at once (stop always wins), its other commands
/// are dropped and counted, and it sees "someone else is driving" as it would on a LAN.
///
/// When the active console goes away (its writers unmatched or its liveliness lost) the
/// relay keeps its place for hold_s: an outage that ends sooner changes nothing. After that,
/// or as soon as another console writes once it is gone, the relay makes its robot-side
/// participant again (the agent sees the old console leave: link lost, robot stopped) and
/// the next console becomes the active one, on a fresh participant.
///
/// Why one robot-side participant: Fast DDS 2.9.1's TCP client sends to the wrong
/// connection when several listening participants share one address (measured: samples for
/// one port's reader arrive on another's), so one participant per console is not possible.
///
/// With security_dir, every participant of the relay uses that DDS Security identity: the
/// relay then sees the traffic in clear (DDS Security is hop by hop across it) and the agent
/// names the active console after the relay's certificate. The relay is part of the trusted
/// system, as a VPN hub would be.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "clickgo/transport/link_profile.hpp"

namespace clickgo::relay {

struct RelayOptions {
  int domain_id = 0;
  std::string robot_id;           ///< the robot whose topics are forwarded
  int robot_port = 7700;          ///< the robot dials this port
  int console_port = 7800;        ///< consoles dial this one
  std::string wan_address;        ///< public IPv4 to announce (behind a port forward); empty: none
  transport::TlsLinkOptions tls;  ///< TLS on every connection (cert and key required)
  std::string security_dir;       ///< DDS Security identity of the relay; empty: off
  double hold_s = 30.0;           ///< the active console keeps its place this long when gone
};

/// What the relay did since it started (a snapshot).
struct RelayStats {
  std::uint64_t to_consoles = 0;  ///< samples forwarded robot -> consoles
  std::uint64_t to_robot = 0;     ///< samples forwarded consoles -> robot
  std::uint64_t dropped = 0;      ///< commands of watching consoles, not forwarded
  bool active = false;            ///< a console is the active one
};

/// One line for the operator of the relay: what happened.
struct RelayEvent {
  std::string event;  ///< "console", "robot", "relay"
  /// console: active (its commands go to the robot) | watching (a console that is not) |
  /// left (the active one went away) | released (its place given up); robot: up | lost
  std::string state;
  std::string participant;  ///< the console's participant (console events)
};

class Relay {
 public:
  /// Checks the options (throws std::invalid_argument naming the option) and makes every
  /// participant (throws transport::TransportError, e.g. a port already in use).
  explicit Relay(const RelayOptions& options, std::function<void(const RelayEvent&)> on_event = {});
  ~Relay();
  Relay(const Relay&) = delete;
  Relay& operator=(const Relay&) = delete;

  /// Gives up the place of an active console gone too long and makes the robot side again;
  /// delivers the events. Call it about every 0.1 s
  /// (clickgo-relay's main loop). now_s: a steady clock.
  void poll(double now_s);
  RelayStats stats() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

/// Throws std::invalid_argument naming the option when the options cannot work.
void checkRelayOptions(const RelayOptions& options);

}  // namespace clickgo::relay
