// ConsoleViewModel: keyboard click-to-go. Shift + arrows move a cursor on the floor, Shift +
// Page Up / Page Down turn its final heading, Enter sends the goal there (the same check,
// messages and goal as a mouse click, or a click and drag when turned), Esc removes it.
#include <cmath>

#include "clickgo/console/status_text.hpp"
#include "clickgo/console/view_model.hpp"

namespace clickgo::console {

std::optional<core::Pixel> ConsoleViewModel::pictureOf(const Eigen::Vector2d& floor_m) const {
  const auto proj = shownProjector();
  if (!proj || floor_m.x() <= 0.0) {
    return std::nullopt;
  }
  // Beyond the click range too: the preview then says "Too far", as for the mouse.
  const core::Projector unlimited(proj->camera(), proj->baseToOptical(), 1e6);
  const core::PixelHit hit = unlimited.floorToPixel(floor_m);
  const double w = frame_.image.isNull() ? frame_.meta.width_px : frame_.image.width();
  const double h = frame_.image.isNull() ? frame_.meta.height_px : frame_.image.height();
  if (!hit.ok() || hit.pixel.u < 0.0 || hit.pixel.v < 0.0 || hit.pixel.u > w - 1.0 ||
      hit.pixel.v > h - 1.0) {
    return std::nullopt;
  }
  return hit.pixel;
}

void ConsoleViewModel::refreshCursorHover() {
  if (!cursor_m_) {
    return;
  }
  if (const auto px = pictureOf(*cursor_m_)) {
    checkHover(*px);
  } else if (hover_.active) {
    hover_.active = false;  // out of the picture now (the camera tilted): nothing to preview
    emit changed();
  }
}

bool ConsoleViewModel::moveFloorCursor(int forward_steps, int left_steps) {
  if (mode_ != Mode::click) {
    setMode(Mode::click);  // like a click on the video: keyboard click-to-go
  }
  if (!shownProjector()) {
    postNotice(tr("No picture yet: the floor cursor needs the video."));
    return false;
  }
  if (!cursor_m_) {
    std::optional<Eigen::Vector2d> start;
    const Eigen::Vector2d ahead(options_.cursor_start_m, 0.0);
    if (pictureOf(ahead)) {
      start = ahead;
    } else {
      // This camera does not see that point: the floor three quarters down the picture.
      const auto proj = shownProjector();
      const core::Projector unlimited(proj->camera(), proj->baseToOptical(), 1e6);
      const double w = frame_.image.isNull() ? frame_.meta.width_px : frame_.image.width();
      const double h = frame_.image.isNull() ? frame_.meta.height_px : frame_.image.height();
      const core::FloorHit hit = unlimited.pixelToFloor({0.5 * (w - 1.0), 0.75 * (h - 1.0)});
      if (hit.ok() && pictureOf(hit.point_m)) {
        start = hit.point_m;
      }
    }
    if (!start) {
      postNotice(tr("No floor in the picture: look down (Page Down) to use the floor cursor."));
      return false;
    }
    cursor_m_ = start;
    cursor_turn_deg_ = 0.0;  // a new cursor keeps the robot's heading
    refreshCursorHover();
    postNotice(tr("Floor cursor: Shift + arrows move it by %1 cm, Shift + Page Up / Page Down "
                  "turn it by %2°, Enter drives there, Esc removes it.")
                   .arg(options_.cursor_step_m * 100.0, 0, 'f', 0)
                   .arg(options_.cursor_turn_step_deg, 0, 'f', 0));
    return true;
  }
  const Eigen::Vector2d next =
      *cursor_m_ + options_.cursor_step_m * Eigen::Vector2d(forward_steps, left_steps);
  if (next.norm() > robot_.robot.max_range_m + 1.0) {
    postNotice(tr("The floor cursor cannot go farther: clicks must be within %1 m.")
                   .arg(robot_.robot.max_range_m, 0, 'f', 1));
    return false;
  }
  if (!pictureOf(next)) {
    postNotice(tr("The floor cursor is at the edge of the picture."));
    return false;
  }
  cursor_m_ = next;
  refreshCursorHover();
  return true;
}

bool ConsoleViewModel::turnFloorCursor(int left_steps) {
  const bool shown_now = !cursor_m_;
  if (shown_now && !moveFloorCursor(0, 0)) {
    return false;  // no cursor possible (moveFloorCursor said why)
  }
  double turn = std::fmod(cursor_turn_deg_ + left_steps * options_.cursor_turn_step_deg, 360.0);
  if (turn > 180.0) {
    turn -= 360.0;
  } else if (turn <= -180.0) {
    turn += 360.0;
  }
  cursor_turn_deg_ = std::abs(turn) < 1e-9 ? 0.0 : turn;
  refreshCursorHover();  // the footprint turns and is checked again
  if (!shown_now) {      // else the notice says how to use the cursor
    postNotice(cursor_turn_deg_ == 0.0
                   ? tr("Final heading: the robot keeps its heading.")
                   : tr("Final heading: %1.").arg(headingWords(cursor_turn_deg_)));
  }
  return true;
}

bool ConsoleViewModel::sendFloorCursorGoal() {
  if (!cursor_m_) {
    moveFloorCursor(0, 0);  // show it first: Enter alone never sends the robot anywhere
    return false;
  }
  const auto px = pictureOf(*cursor_m_);
  if (!px) {
    postNotice(tr("The floor cursor is out of the picture: move it with Shift + arrows."));
    return false;
  }
  // The drag's path: a turned cursor sends its heading as a click and drag would.
  if (!clickAt(*px, previewHeading())) {
    return false;  // clickAt said why; the cursor stays to be moved
  }
  cursor_m_.reset();
  cursor_turn_deg_ = 0.0;
  hover_.active = false;
  emit changed();
  return true;
}

bool ConsoleViewModel::removeFloorCursor() {
  if (!cursor_m_) {
    return false;
  }
  cursor_m_.reset();
  cursor_turn_deg_ = 0.0;
  hover_.active = false;
  emit changed();
  return true;
}

void ConsoleViewModel::escape() {
  const bool had_cursor = removeFloorCursor();
  const bool had_goal = goalActive();
  if (!driving()) {
    // Watching: the goal is the driver's; Esc only takes the floor cursor away.
    postNotice(had_cursor ? tr("Floor cursor removed.") : notDrivingText());
    return;
  }
  if (!sendControl(transport::CmdControl::Command::cancel)) {  // Esc cancels the goal
    return;
  }
  if (had_cursor) {
    postNotice(had_goal ? tr("Floor cursor removed, goal cancelled.")
                        : tr("Floor cursor removed."));
  } else {
    postNotice(tr("Goal cancelled."));
  }
}

}  // namespace clickgo::console
