#include "clickgo/console/status_text.hpp"

#include <QObject>
#include <cmath>

namespace clickgo::console {

QString formatMilliseconds(double seconds) {
  if (!std::isfinite(seconds)) {
    return QStringLiteral("\u2014");
  }
  const double ms = seconds * 1000.0;
  if (ms < 0.1) {
    return QStringLiteral("< 0.1 ms");
  }
  // Round first, so 9.96 ms reads "10 ms" and not "10.0 ms".
  const double tenths = std::round(ms * 10.0) / 10.0;
  if (tenths < 10.0) {
    return QStringLiteral("%1 ms").arg(tenths, 0, 'f', 1);
  }
  return QStringLiteral("%1 ms").arg(std::round(ms), 0, 'f', 0);
}

QString headingWords(double turn_deg) {
  const long deg = std::lround(turn_deg);
  if (deg == 0) {
    return QObject::tr("facing as now");
  }
  if (deg >= 180 || deg <= -180) {
    return QObject::tr("turned around (180°)");
  }
  return deg > 0 ? QObject::tr("turned %1° left").arg(deg)
                 : QObject::tr("turned %1° right").arg(-deg);
}

QString breakableText(const QString& text) {
  constexpr int kLongWord = 20;
  constexpr int kPiece = 14;
  const QChar zwsp(0x200B);
  QString out;
  out.reserve(text.size() + text.size() / kPiece + 1);
  int start = 0;
  while (start < text.size()) {
    int end = start;
    while (end < text.size() && !text.at(end).isSpace()) {
      ++end;
    }
    const QString word = text.mid(start, end - start);
    if (word.size() <= kLongWord) {
      out += word;
    } else {
      int since_break = 0;
      for (int i = 0; i < word.size(); ++i) {
        const QChar c = word.at(i);
        out += c;
        ++since_break;
        const bool chance = c == '/' || c == '_' || c == '.' || c == ':' || c == '=';
        // Never between the two halves of a surrogate pair (an emoji, a rare CJK character).
        if (i + 1 < word.size() && !c.isHighSurrogate() && (chance || since_break >= kPiece)) {
          out += zwsp;
          since_break = 0;
        }
      }
    }
    while (end < text.size() && text.at(end).isSpace()) {
      out += text.at(end++);
    }
    start = end;
  }
  return out;
}

QString navStateWords(core::NavState state) {
  switch (state) {
    case core::NavState::idle:
      return QObject::tr("Idle");
    case core::NavState::navigating:
      return QObject::tr("Driving to the goal");
    case core::NavState::aligning:
      return QObject::tr("Turning at the goal");
    case core::NavState::arrived:
      return QObject::tr("Arrived");
    case core::NavState::failed:
      return QObject::tr("Could not get there");
    case core::NavState::cancelled:
      return QObject::tr("Goal cancelled");
    case core::NavState::suspended:
      return QObject::tr("Paused (link lost)");
  }
  return QString::fromUtf8(core::navStateName(state));
}

QString commandRefusalWords(core::CommandRefusal refusal, const QString& controller) {
  const QString who = controller.isEmpty() ? QObject::tr("Another console") : controller;
  switch (refusal) {
    case core::CommandRefusal::not_in_control:
      return controller.isEmpty()
                 ? QObject::tr("The robot did not obey: this console is not driving. Press "
                               "Take control to drive.")
                 : QObject::tr("%1 is driving: the robot did not obey this console. Press Take "
                               "control to drive.")
                       .arg(controller);
    case core::CommandRefusal::in_control_elsewhere:
      return QObject::tr("%1 is driving: you can take control when they give it back or lose "
                         "their connection to the robot.")
          .arg(who);
    case core::CommandRefusal::rate_limited:
      return QObject::tr("Too many commands at once: the robot skipped some. Slow down and try "
                         "again.");
    case core::CommandRefusal::future_stamp:
      return QObject::tr("This computer's clock is ahead of the robot's, so the robot refused "
                         "the command. Set the clocks right (NTP) and try again.");
    case core::CommandRefusal::duplicate:
      return QObject::tr("The robot had received that command already: it was done once.");
    case core::CommandRefusal::stale_command:
      return QObject::tr("The command reached the robot too late and was refused: the "
                         "connection is slow. Try again.");
    case core::CommandRefusal::invalid_message:
      return QObject::tr("The robot could not read the command and refused it (invalid "
                         "message).");
  }
  return QString::fromUtf8(core::commandRefusalCode(refusal));
}

QString topicWords(const QString& topic) {
  if (topic == QLatin1String("video"))
    return QObject::tr("video");
  if (topic == QLatin1String("robot_description"))
    return QObject::tr("robot description");
  if (topic == QLatin1String("odometry"))
    return QObject::tr("odometry");
  if (topic == QLatin1String("scan"))
    return QObject::tr("lidar scans");
  if (topic == QLatin1String("nav_status"))
    return QObject::tr("navigation status");
  if (topic == QLatin1String("path"))
    return QObject::tr("planned path");
  if (topic == QLatin1String("heartbeat"))
    return QObject::tr("heartbeats");
  return topic;
}

}  // namespace clickgo::console
