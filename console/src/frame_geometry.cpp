#include "clickgo/console/frame_geometry.hpp"

#include <algorithm>

namespace clickgo::console {

FrameLayout fitFrame(int widget_width, int widget_height, int frame_width_px, int frame_height_px) {
  FrameLayout l;
  l.frame_width_px = frame_width_px;
  l.frame_height_px = frame_height_px;
  if (frame_width_px <= 0 || frame_height_px <= 0 || widget_width <= 0 || widget_height <= 0) {
    l.scale = 0.0;
    return l;
  }
  l.scale = std::min(static_cast<double>(widget_width) / frame_width_px,
                     static_cast<double>(widget_height) / frame_height_px);
  l.x = 0.5 * (widget_width - l.width());
  l.y = 0.5 * (widget_height - l.height());
  return l;
}

core::Pixel widgetPixelCentre(int ix, int iy) {
  return {ix + 0.5, iy + 0.5};
}

std::optional<core::Pixel> widgetToFrame(const FrameLayout& layout, const core::Pixel& widget) {
  if (!layout.valid()) {
    return std::nullopt;
  }
  const double cu = (widget.u - layout.x) / layout.scale;  // continuous, 0 = left edge
  const double cv = (widget.v - layout.y) / layout.scale;
  if (cu < 0.0 || cv < 0.0 || cu > layout.frame_width_px || cv > layout.frame_height_px) {
    return std::nullopt;
  }
  return core::Pixel{cu - 0.5, cv - 0.5};
}

core::Pixel frameToWidget(const FrameLayout& layout, const core::Pixel& frame) {
  return {layout.x + (frame.u + 0.5) * layout.scale, layout.y + (frame.v + 0.5) * layout.scale};
}

}  // namespace clickgo::console
