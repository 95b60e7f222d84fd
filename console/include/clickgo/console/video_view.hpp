#pragma once
/// @file video_view.hpp
/// @brief The live video, whole and aspect kept, with the overlays of the view-model, the
/// hover label, the banners; mouse input is mapped to frame pixels and given to the model.

#include <QWidget>
#include <cstdint>

#include "clickgo/console/frame_geometry.hpp"

namespace clickgo::console {

class ConsoleViewModel;
struct VideoOverlays;

class VideoView : public QWidget {
  Q_OBJECT

 public:
  explicit VideoView(ConsoleViewModel* model, QWidget* parent = nullptr);
  /// @brief Where the shown frame is drawn now.
  FrameLayout layout() const;
  QSize sizeHint() const override { return {800, 600}; }
  QSize minimumSizeHint() const override { return {320, 240}; }
  /// @brief The hover label's words as painted: "✔ Click to drive here (2.0 m)", or the
  /// refusal, plus "Final heading: turned 45° left" on a second line while a heading is set
  /// (drag or floor cursor turn keys). Empty without a preview.
  QString previewLabelText() const;

 protected:
  void paintEvent(QPaintEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void leaveEvent(QEvent* event) override;

 private:
  std::optional<core::Pixel> toFrame(const QPoint& widget_pos) const;
  QString labelFor(const VideoOverlays& o) const;
  /// @brief A notice (goal sent, refusal, ...) is shown at the bottom, and its box: as wide
  /// as the text up to the view's width, as tall as the wrapped text.
  bool noticeShown() const;
  QRectF noticeRect() const;

  ConsoleViewModel* model_;
  std::uint64_t last_painted_frame_ = 0;
  bool pressed_ = false;
  QPoint last_move_pos_{-1, -1};
};

}  // namespace clickgo::console
