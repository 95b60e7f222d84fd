#include "clickgo/console/video_view.hpp"

#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <algorithm>
#include <cmath>
#include <utility>

#include "clickgo/console/status_text.hpp"
#include "clickgo/console/view_model.hpp"

namespace clickgo::console {

namespace {

QPointF toWidget(const FrameLayout& l, const core::Pixel& p) {
  const core::Pixel w = frameToWidget(l, p);
  return {w.u, w.v};
}

QPolygonF toPolygon(const FrameLayout& l, const std::vector<core::Pixel>& pts) {
  QPolygonF poly;
  for (const auto& p : pts) {
    poly << toWidget(l, p);
  }
  return poly;
}

const QColor kAcceptGreen(0, 220, 90);
const QColor kRefuseRed(255, 60, 60);

/// A line drawn three times: a dark halo, a white halo, then the colour. It stays readable
/// on a dark, a light or a coloured floor (a red mark under a green line, for instance).
void drawHaloLine(QPainter& p, const QPolygonF& line, const QColor& colour, double width,
                  bool closed = false) {
  p.setBrush(Qt::NoBrush);
  const std::pair<QColor, double> passes[] = {
      {QColor(0, 0, 0), width + 8.0}, {QColor(255, 255, 255), width + 4.0}, {colour, width}};
  for (const auto& [c, w] : passes) {
    p.setPen(QPen(c, w, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
    closed ? p.drawPolygon(line) : p.drawPolyline(line);
  }
}

/// A tick (accepted) or a cross (refused) of half-size r centred at `at`, with halos.
void drawSymbol(QPainter& p, const QPointF& at, double r, bool ok) {
  const QColor c = ok ? kAcceptGreen : kRefuseRed;
  if (ok) {
    const QPolygonF tick(
        {at + QPointF(-r, 0.0), at + QPointF(-0.3 * r, 0.7 * r), at + QPointF(r, -0.8 * r)});
    drawHaloLine(p, tick, c, std::max(4.0, 0.35 * r));
  } else {
    const double w = std::max(4.0, 0.3 * r);
    drawHaloLine(p, QPolygonF(QVector<QPointF>{at + QPointF(-r, -r), at + QPointF(r, r)}), c, w);
    drawHaloLine(p, QPolygonF(QVector<QPointF>{at + QPointF(-r, r), at + QPointF(r, -r)}), c, w);
  }
}

/// The footprint preview. Accepted: a light fill that only brightens the floor (a coloured
/// fill mixed with a red floor mark turned brown), a thick solid green outline with dark and
/// white halos, and a tick in the middle. Refused: hatched, a dashed red outline on a dark
/// rim, and a cross in the middle. So shape, line style and symbol tell them apart, not
/// colour alone.
void drawPreview(QPainter& p, const QPolygonF& poly, bool ok) {
  if (poly.size() < 3) {
    return;
  }
  p.setPen(Qt::NoPen);
  p.setBrush(ok ? QBrush(QColor(235, 255, 240, 70))
                : QBrush(QColor(kRefuseRed.red(), kRefuseRed.green(), kRefuseRed.blue(), 90),
                         Qt::BDiagPattern));
  p.drawPolygon(poly);
  if (ok) {
    drawHaloLine(p, poly, kAcceptGreen, 4.0, true);
  } else {
    p.setBrush(Qt::NoBrush);
    p.setPen(QPen(Qt::black, 8, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
    p.drawPolygon(poly);
    p.setPen(QPen(kRefuseRed, 4, Qt::DashLine, Qt::FlatCap, Qt::RoundJoin));
    p.drawPolygon(poly);
  }
  const QRectF box = poly.boundingRect();
  QPointF centre(0.0, 0.0);
  for (const QPointF& q : poly) {
    centre += q;
  }
  centre /= poly.size();
  const double r = std::clamp(0.22 * std::min(box.width(), box.height()), 7.0, 26.0);
  drawSymbol(p, centre, r, ok);
}

/// The keyboard floor cursor: four arrow heads around the previewed footprint (`box`), a
/// hint that Shift + arrows move it, white with a dark rim.
void drawKeyboardCursor(QPainter& p, const QRectF& box) {
  const double a = 12.0;  // arrow head half-width
  const double gap = 8.0;
  const QPointF c = box.center();
  const QPointF tips[] = {{c.x(), box.top() - gap - a},
                          {c.x(), box.bottom() + gap + a},
                          {box.left() - gap - a, c.y()},
                          {box.right() + gap + a, c.y()}};
  const QPointF dirs[] = {{0, -1}, {0, 1}, {-1, 0}, {1, 0}};
  p.setPen(QPen(Qt::black, 3, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
  p.setBrush(Qt::white);
  for (int k = 0; k < 4; ++k) {
    const QPointF d = dirs[k];
    const QPointF n(-d.y(), d.x());
    const QPointF base = tips[k] - a * d;
    p.drawPolygon(QPolygonF(QVector<QPointF>{tips[k], base + a * n, base - a * n}));
  }
}

/// Text in a dark rounded box, readable over any video.
void drawLabel(QPainter& p, const QPointF& anchor, const QString& text, const QColor& edge,
               const QRectF& bounds, const QRectF& avoid = QRectF()) {
  QFont f = p.font();
  f.setPointSizeF(15);
  f.setBold(true);
  p.setFont(f);
  const QFontMetricsF fm(f);
  const QRectF area = bounds.adjusted(4, 4, -4, -4);
  QRectF r = fm.boundingRect(QRectF(0, 0, area.width() - 20, 1000), Qt::TextWordWrap, text)
                 .adjusted(-10, -6, 10, 6);
  // Beside the footprint rather than over it: right, below, left, above.
  bool placed = false;
  if (avoid.isValid() && !avoid.isEmpty()) {
    const QRectF keep_off = avoid.adjusted(-10, -10, 10, 10);
    for (int side = 0; side < 4 && !placed; ++side) {
      QRectF c = r;
      if (side == 0 || side == 2) {
        side == 0 ? c.moveLeft(keep_off.right()) : c.moveRight(keep_off.left());
        c.moveTop(std::clamp(anchor.y() - c.height() / 2.0, area.top(),
                             std::max(area.top(), area.bottom() - c.height())));
      } else {
        side == 1 ? c.moveTop(keep_off.bottom()) : c.moveBottom(keep_off.top());
        c.moveLeft(std::clamp(anchor.x() - c.width() / 2.0, area.left(),
                              std::max(area.left(), area.right() - c.width())));
      }
      if (area.contains(c) && !c.intersects(avoid)) {
        r = c;
        placed = true;
      }
    }
  }
  if (!placed) {
    r.moveTopLeft(anchor + QPointF(18, 18));
    if (r.right() > area.right()) {
      r.moveRight(anchor.x() - 18);  // left of the pointer
    }
    if (r.left() < area.left()) {
      r.moveLeft(area.left());
    }
    if (r.bottom() > area.bottom()) {
      r.moveBottom(anchor.y() - 18);  // above the pointer
    }
  }
  p.setPen(QPen(edge, 3));
  p.setBrush(QColor(0, 0, 0, 200));
  p.drawRoundedRect(r, 6, 6);
  p.setPen(Qt::white);
  p.drawText(r, Qt::AlignCenter | Qt::TextWordWrap, text);
}

void drawBanner(QPainter& p, const QRect& area, const QString& text) {
  QFont f = p.font();
  f.setPointSizeF(18);
  f.setBold(true);
  p.setFont(f);
  const QRectF band(area.left(), area.top(), area.width(), QFontMetricsF(f).height() * 2.2);
  p.setPen(Qt::NoPen);
  p.setBrush(QColor(20, 20, 20, 220));
  p.drawRect(band);
  p.setPen(QPen(QColor(255, 200, 0), 4));
  p.drawLine(band.bottomLeft(), band.bottomRight());
  p.setPen(QColor(255, 220, 60));
  p.drawText(band.adjusted(12, 0, -12, 0), Qt::AlignCenter | Qt::TextWordWrap,
             QStringLiteral("\u26A0 ") + text);
}

}  // namespace

VideoView::VideoView(ConsoleViewModel* model, QWidget* parent) : QWidget(parent), model_(model) {
  setMouseTracking(true);
  setFocusPolicy(Qt::StrongFocus);
  setAttribute(Qt::WA_OpaquePaintEvent);
  setCursor(Qt::CrossCursor);
  setAccessibleName(tr("Robot video. Point at the floor and click to send the robot there."));
  connect(model_, &ConsoleViewModel::changed, this, qOverload<>(&QWidget::update));
}

FrameLayout VideoView::layout() const {
  if (!model_->hasFrame()) {
    return {};
  }
  const auto& img = model_->frame().image;
  return fitFrame(width(), height(), img.width(), img.height());
}

std::optional<core::Pixel> VideoView::toFrame(const QPoint& widget_pos) const {
  return widgetToFrame(layout(), widgetPixelCentre(widget_pos.x(), widget_pos.y()));
}

bool VideoView::noticeShown() const {
  return !model_->lastNotice().isEmpty() && model_->now() - model_->lastNoticeS() < 4.0;
}

QRectF VideoView::noticeRect() const {
  QFont f = font();
  f.setPointSizeF(15);
  f.setBold(true);
  const QFontMetricsF fm(f);
  const double max_w = std::max(60.0, width() - 20.0);
  const QRectF text = fm.boundingRect(QRectF(0, 0, max_w - 30.0, 10000.0), Qt::TextWordWrap,
                                      breakableText(model_->lastNotice()));
  QRectF r(0, 0, std::min(max_w, text.width() + 30.0), text.height() + 0.8 * fm.height());
  r.moveLeft(0.5 * (width() - r.width()));
  r.moveBottom(height() - 0.9 * fm.height());
  return r;
}

QString VideoView::previewLabelText() const {
  return labelFor(model_->videoOverlays());
}

QString VideoView::labelFor(const VideoOverlays& o) const {
  if (!o.hover_active) {
    return {};
  }
  QString text;
  const ControlState control = model_->controlState();
  const bool watching = control == ControlState::watching || control == ControlState::free;
  if (o.hover_ok && watching) {
    // The preview works for a watcher too, but a click would not be sent.
    text = QStringLiteral("\u2714 ") + tr("Free floor (%1 m): press Take control to drive")
                                           .arg(model_->hover().hit.point_m.norm(), 0, 'f', 1);
  } else if (o.hover_ok) {
    const double dist_m = model_->hover().hit.point_m.norm();
    text = QStringLiteral("\u2714 ") + (o.keyboard_cursor ? tr("Press Enter to drive here (%1 m)")
                                                          : tr("Click to drive here (%1 m)"))
                                           .arg(dist_m, 0, 'f', 1);
  } else {
    text = QStringLiteral("\u2716 ") + QString::fromStdString(o.hover_text);
  }
  if (o.heading_turn_deg) {
    text += QStringLiteral("\n") + tr("Final heading: %1").arg(headingWords(*o.heading_turn_deg));
  }
  return text;
}

void VideoView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), QColor(16, 16, 16));
  const FrameLayout l = layout();
  const QRectF frame_rect(l.x, l.y, l.width(), l.height());
  if (model_->hasFrame() && l.valid()) {
    p.drawImage(frame_rect, model_->frame().image);
    p.setRenderHint(QPainter::Antialiasing);
    const VideoOverlays o = model_->videoOverlays();
    p.setClipRect(frame_rect);

    // Lidar points: small orange dots with a dark rim.
    p.setPen(QPen(QColor(0, 0, 0, 160), 1));
    p.setBrush(QColor(255, 150, 0));
    for (const auto& px : o.lidar_px) {
      p.drawEllipse(toWidget(l, px), 3.0, 3.0);
    }
    // Path ribbon.
    for (const auto& piece : o.path_ribbon) {
      p.setPen(QPen(QColor(40, 120, 255), 2));
      p.setBrush(QColor(40, 120, 255, 90));
      p.drawPolygon(toPolygon(l, piece), Qt::WindingFill);
    }
    p.setPen(QPen(QColor(230, 240, 255), 2, Qt::DashLine));
    p.setBrush(Qt::NoBrush);
    for (const auto& piece : o.path_centre) {
      p.drawPolyline(toPolygon(l, piece));
    }
    // Goal and its heading: yellow, with a black outline for contrast.
    for (const auto& piece : o.goal_footprint) {
      p.setPen(QPen(Qt::black, 6));
      p.drawPolygon(toPolygon(l, piece));
      p.setPen(QPen(QColor(255, 215, 0), 3));
      p.drawPolygon(toPolygon(l, piece));
    }
    for (const auto& piece : o.goal_arrow) {
      p.setPen(QPen(Qt::black, 7, Qt::SolidLine, Qt::RoundCap));
      p.drawPolyline(toPolygon(l, piece));
      p.setPen(QPen(QColor(255, 215, 0), 4, Qt::SolidLine, Qt::RoundCap));
      p.drawPolyline(toPolygon(l, piece));
    }
    // Hover preview (see drawPreview): never colour alone.
    if (o.hover_active) {
      const QColor c = o.hover_ok ? kAcceptGreen : kRefuseRed;
      QRectF box;  // what the label must not cover
      for (const auto& piece : o.hover_footprint) {
        const QPolygonF poly = toPolygon(l, piece);
        drawPreview(p, poly, o.hover_ok);
        box = box.isNull() ? poly.boundingRect() : box.united(poly.boundingRect());
      }
      for (const auto& piece : o.drag_arrow) {
        drawHaloLine(p, toPolygon(l, piece), kAcceptGreen, 4.0);
      }
      const QPointF at = toWidget(l, o.hover_pixel);
      if (!o.hover_ok && o.hover_footprint.empty()) {
        drawSymbol(p, at, 10.0, false);  // nothing to place on the floor there: a cross
      }
      if (o.keyboard_cursor) {
        if (box.isNull()) {
          box = QRectF(at - QPointF(12, 12), at + QPointF(12, 12));
        }
        drawKeyboardCursor(p, box);
        box.adjust(-30, -30, 30, 30);  // the arrow heads
      }
      p.setClipping(false);
      QRectF label_area(rect());
      if (noticeShown()) {
        label_area.setBottom(noticeRect().top() - 6.0);  // keep the notice readable
      }
      drawLabel(p, at, labelFor(o), c, label_area, box);
    }
    p.setClipping(false);
    if (model_->frame().meta.frame_id != last_painted_frame_) {
      last_painted_frame_ = model_->frame().meta.frame_id;
      model_->framePainted(last_painted_frame_);
    }
  }
  const QString banner = model_->bannerText();
  if (!banner.isEmpty()) {
    drawBanner(p, rect(), banner);
  }
  // Recent notice (refused click, goal sent, ...) at the bottom for a few seconds.
  if (noticeShown()) {
    QFont f = p.font();
    f.setPointSizeF(15);
    f.setBold(true);
    p.setFont(f);
    const QRectF r = noticeRect();  // grows with the wrapped text: no line is cut off
    p.setPen(Qt::NoPen);
    p.setBrush(QColor(0, 0, 0, 210));
    p.drawRoundedRect(r, 8, 8);
    p.setPen(Qt::white);
    p.drawText(r, Qt::AlignCenter | Qt::TextWordWrap, breakableText(model_->lastNotice()));
  }
}

void VideoView::mouseMoveEvent(QMouseEvent* event) {
  if (!pressed_ && event->pos() == last_move_pos_) {
    return;  // a synthetic move of a pointer at rest must not take the keyboard cursor away
  }
  last_move_pos_ = event->pos();
  const auto px = toFrame(event->pos());
  if (pressed_) {
    if (px) {
      model_->dragTo(*px);
    }
    return;
  }
  if (px) {
    model_->hoverAt(*px);
  } else {
    model_->clearHover();
  }
}

void VideoView::mousePressEvent(QMouseEvent* event) {
  if (event->button() != Qt::LeftButton) {
    return;
  }
  setFocus(Qt::MouseFocusReason);
  const auto px = toFrame(event->pos());
  if (px) {
    pressed_ = true;
    model_->pressAt(*px);
  }
}

void VideoView::mouseReleaseEvent(QMouseEvent* event) {
  if (event->button() != Qt::LeftButton || !pressed_) {
    return;
  }
  pressed_ = false;
  auto px = toFrame(event->pos());
  if (!px) {
    // Released outside the picture: clamp to its border so the drag still counts.
    const FrameLayout l = layout();
    const double u =
        std::clamp((event->pos().x() + 0.5 - l.x) / l.scale - 0.5, 0.0, l.frame_width_px - 1.0);
    const double v =
        std::clamp((event->pos().y() + 0.5 - l.y) / l.scale - 0.5, 0.0, l.frame_height_px - 1.0);
    px = core::Pixel{u, v};
  }
  model_->releaseAt(*px);
}

void VideoView::leaveEvent(QEvent*) {
  last_move_pos_ = QPoint(-1, -1);
  if (!pressed_) {
    model_->clearHover();
  }
}

}  // namespace clickgo::console
