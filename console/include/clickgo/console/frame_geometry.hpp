#pragma once
/// @file frame_geometry.hpp
/// @brief Where a video frame is drawn in a widget (whole, aspect kept, centred) and the
/// mapping between widget points and frame pixels. Pure functions, no Qt.
///
/// Pixel convention (OpenCV's): the centre of frame pixel k has coordinate k, the pixel
/// covers [k - 0.5, k + 0.5]. A widget point is continuous: the centre of widget pixel i is
/// i + 0.5 (pass mouse positions through widgetPixelCentre()).

#include <optional>

#include "clickgo/core/types.hpp"

namespace clickgo::console {

/// @brief The rectangle the frame occupies in the widget.
struct FrameLayout {
  double x = 0.0;      ///< left edge of the drawn frame, widget units
  double y = 0.0;      ///< top edge
  double scale = 1.0;  ///< widget units per frame pixel
  int frame_width_px = 0;
  int frame_height_px = 0;
  double width() const { return frame_width_px * scale; }
  double height() const { return frame_height_px * scale; }
  bool valid() const { return frame_width_px > 0 && frame_height_px > 0 && scale > 0.0; }
};

/// @brief Fits a frame, whole and with its aspect kept, centred in a widget.
FrameLayout fitFrame(int widget_width, int widget_height, int frame_width_px, int frame_height_px);

/// @brief The continuous point at the centre of integer widget pixel (ix, iy).
core::Pixel widgetPixelCentre(int ix, int iy);

/// @brief Widget point -> frame pixel; nullopt outside the drawn frame.
std::optional<core::Pixel> widgetToFrame(const FrameLayout& layout, const core::Pixel& widget);

/// @brief Frame pixel -> widget point (the inverse of widgetToFrame).
core::Pixel frameToWidget(const FrameLayout& layout, const core::Pixel& frame);

}  // namespace clickgo::console
