#include "clickgo/console/robot_trust.hpp"

#include <algorithm>
#include <cctype>

namespace clickgo::console {

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) {
    return {};
  }
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

/// Splits at unescaped separators; undoes backslash escapes.
std::vector<std::string> splitUnescaped(const std::string& s, const std::string& separators) {
  std::vector<std::string> parts(1);
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (c == '\\' && i + 1 < s.size()) {
      parts.back() += s[++i];
    } else if (separators.find(c) != std::string::npos) {
      parts.emplace_back();
    } else {
      parts.back() += c;
    }
  }
  return parts;
}

}  // namespace

std::optional<std::string> subjectCommonName(const std::string& subject) {
  const std::string t = trim(subject);
  if (t.empty()) {
    return std::nullopt;
  }
  // "/O=x/CN=y" (OpenSSL one-line) or "CN=y,O=x" (RFC 2253; ';' and '+' also separate).
  const bool slashes = t.front() == '/';
  const auto parts = splitUnescaped(slashes ? t.substr(1) : t, slashes ? "/" : ",;+");
  std::optional<std::string> cn;
  for (const auto& part : parts) {
    const auto eq = part.find('=');
    if (eq == std::string::npos) {
      continue;
    }
    if (lower(trim(part.substr(0, eq))) == "cn") {
      if (cn) {
        return std::nullopt;  // two CNs: which one names the robot?
      }
      cn = trim(part.substr(eq + 1));
    }
  }
  return cn;
}

RobotAnnouncers::Verdict RobotAnnouncers::onAnnouncement(const transport::RobotAnnouncement& a,
                                                         const transport::Sender& sender) {
  if (require_certificate_) {
    const auto cn = subjectCommonName(sender.subject);
    if (!cn || *cn != a.robot_id) {
      return Verdict::bad_certificate;
    }
  }
  auto it = entries_.find(a.robot_id);
  if (it != entries_.end() && it->second.participant != sender.participant &&
      it->second.alive) {
    return Verdict::duplicate;
  }
  entries_[a.robot_id] = Entry{sender.participant, true, a};
  return Verdict::accepted;
}

std::vector<std::string> RobotAnnouncers::onWriterGone(const transport::Sender& sender) {
  std::vector<std::string> gone;
  for (auto& [id, e] : entries_) {
    if (e.participant == sender.participant && e.alive) {
      e.alive = false;
      gone.push_back(id);
    }
  }
  // A participant refused earlier may announce again later and be warned about again.
  for (auto it = refused_.begin(); it != refused_.end();) {
    it = it->second == sender.participant ? refused_.erase(it) : std::next(it);
  }
  return gone;
}

void RobotAnnouncers::onInstanceGone(const std::string& robot_id) {
  const auto it = entries_.find(robot_id);
  if (it != entries_.end()) {
    it->second.alive = false;
  }
}

std::optional<std::string> RobotAnnouncers::announcer(const std::string& robot_id) const {
  const auto it = entries_.find(robot_id);
  if (it == entries_.end()) {
    return std::nullopt;
  }
  return it->second.participant;
}

std::optional<transport::RobotAnnouncement> RobotAnnouncers::revive(
    const std::string& robot_id, const std::string& participant) {
  const auto it = entries_.find(robot_id);
  if (it == entries_.end() || it->second.alive || it->second.participant != participant) {
    return std::nullopt;
  }
  it->second.alive = true;
  return it->second.announcement;
}

bool RobotAnnouncers::firstRefusal(const std::string& robot_id, const std::string& participant) {
  if (refused_.size() >= kMaxRefusedKept) {
    refused_.clear();  // a flood of fake announcers: warn again rather than grow
  }
  return refused_.emplace(robot_id, participant).second;
}

}  // namespace clickgo::console
