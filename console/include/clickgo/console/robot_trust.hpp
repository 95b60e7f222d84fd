#pragma once
/// @file robot_trust.hpp
/// @brief Which program speaks for which robot. The console believes only the participant
/// that announces a robot on clickgo/robots: its video, telemetry and heartbeats. Another
/// program in the robot's partition (a test tool, a second agent started by mistake with the
/// same id, an intruder) is ignored. With DDS Security an announcement counts only when the
/// announcer's certificate is the robot's own (CN = robot id). Pure: no DDS, no Qt; the
/// bridge holds one and locks it.

#include <cstddef>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "clickgo/transport/messages.hpp"

namespace clickgo::console {

/// @brief The common name (CN) of a certificate subject, in either form: OpenSSL's one-line
/// form ("/O=ClickGo/CN=webot_1", what Fast DDS 2.9 puts in the identity token: measured in
/// tests/console/test_bridge_trust.cpp) or RFC 2253 ("CN=webot_1,O=ClickGo"). Keys are case-insensitive, spaces around keys and values are
/// dropped, backslash escapes (RFC 2253 "\,") are undone. nullopt when there is no CN, or
/// more than one (no guessing which one counts).
std::optional<std::string> subjectCommonName(const std::string& subject);

/// @brief The announcers of robot ids. The first participant to announce an id keeps it
/// while it lives; once DDS says it is gone (writer lost: stopped, killed, or frozen past
/// its lease) it stays the one believed until another participant announces the id (the
/// robot restarted). So a robot that was only frozen a while is believed again as soon as
/// it speaks, although its announcement (written once) does not come again.
class RobotAnnouncers {
 public:
  enum class Verdict {
    accepted,         ///< the announcer of this id (first time, again, or after the last one left)
    duplicate,        ///< another participant, alive, already announces this id: ignored
    bad_certificate,  ///< security on and the announcer's CN is not the id: ignored
  };
  /// @param require_certificate DDS Security is on: the announcer's subject must name the
  /// robot (CN = robot id).
  explicit RobotAnnouncers(bool require_certificate = false)
      : require_certificate_(require_certificate) {}

  /// @brief An announcement written by sender.
  Verdict onAnnouncement(const transport::RobotAnnouncement& a, const transport::Sender& sender);
  /// @brief A writer of clickgo/robots went away (or lost liveliness).
  /// @return the ids it announced, which are gone now.
  std::vector<std::string> onWriterGone(const transport::Sender& sender);
  /// @brief The announcement of robot_id has no live writer left.
  void onInstanceGone(const std::string& robot_id);
  /// @brief The participant (GUID prefix) believed for robot_id, if any.
  std::optional<std::string> announcer(const std::string& robot_id) const;
  /// @brief robot_id's announcer, gone, has spoken again: alive once more. @return its
  /// announcement the first time (to show the robot again), else nullopt.
  std::optional<transport::RobotAnnouncement> revive(const std::string& robot_id,
                                                     const std::string& participant);
  /// @brief True the first time this (robot, participant) pair is refused, so that a warning
  /// is given once, not for every repeated announcement.
  bool firstRefusal(const std::string& robot_id, const std::string& participant);

 private:
  struct Entry {
    std::string participant;
    bool alive = true;
    transport::RobotAnnouncement announcement;
  };
  bool require_certificate_;
  std::map<std::string, Entry> entries_;  ///< by robot id
  std::set<std::pair<std::string, std::string>> refused_;
  static constexpr std::size_t kMaxRefusedKept = 1024;
};

}  // namespace clickgo::console
