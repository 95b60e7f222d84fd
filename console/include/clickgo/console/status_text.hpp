#pragma once
/// @file status_text.hpp
/// @brief Pure formatting of the console's figures and words (no widgets, tested alone).

#include <QString>

#include "clickgo/core/states.hpp"

namespace clickgo::console {

/// @brief A short duration for the status panel, given in seconds.
///
/// Sub-millisecond values do not read "0 ms", which looks broken on a fast link:
/// - below 0.1 ms (and negative values, which come from clock-offset noise): "< 0.1 ms";
/// - below 10 ms: one decimal, "0.4 ms", "9.5 ms";
/// - from 10 ms: whole milliseconds, "18 ms", "1250 ms";
/// - not a number or infinite: "—".
QString formatMilliseconds(double seconds);

/// @brief A final heading in words, from its turn relative to the way the robot faces now
/// (degrees, left > 0), rounded to whole degrees: "turned 45° left", "turned 90° right",
/// "turned around (180°)", "facing as now" (0°).
QString headingWords(double turn_deg);

/// @brief Text with break chances (zero-width spaces, U+200B) inside words longer than 20
/// characters: after '/', '_', '.', ':', '=', and every 14 characters where there is none.
/// So a word-wrapped label never runs a long token (a path, a code) off its edge, while
/// ordinary words are left alone. Apply it before toHtmlEscaped() for rich text.
QString breakableText(const QString& text);

/// @brief A navigation state in words: "Idle", "Driving to the goal", "Turning at the goal",
/// "Arrived", "Could not get there", "Goal cancelled", "Paused (link lost)".
QString navStateWords(core::NavState state);

/// @brief A refused command in plain words. `controller` is the name of the console in
/// control (may be empty), for "op1 is driving: …".
QString commandRefusalWords(core::CommandRefusal refusal, const QString& controller);

/// @brief A telemetry topic ("video", "nav_status", … as the bridge names it) in words:
/// "video", "navigation status", "lidar scans", …; unknown names as they are.
QString topicWords(const QString& topic);

}  // namespace clickgo::console
