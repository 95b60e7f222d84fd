#include "clickgo/console/video_view.hpp"

#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <algorithm>
#include <cmath>
#include <utility>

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

/// The keyboard floor cursor: a ring with a centre dot, dark and white halos.
void drawKeyboardCursor(QPainter& p, const QPointF& at) {
  p.setBrush(Qt::NoBrush);
  for (const auto& [c, w] :
       {std::pair{QColor(0, 0, 0), 8.0}, std::pair{QColor(255, 255, 255), 4.0}}) {
    p.setPen(QPen(c, w));
    p.drawEllipse(at, 14.0, 14.0);
  }
  p.setPen(QPen(Qt::black, 2));
  p.setBrush(Qt::white);
  p.drawEllipse(at, 4.0, 4.0);
}

/// Text in a dark rounded box, readable over any video.
void drawLabel(QPainter& p, const QPointF& anchor, const QString& text, const QColor& edge,
               const QRectF& bounds) {
  QFont f = p.font();
  f.setPointSizeF(15);
  f.setBold(true);
  p.setFont(f);
  const QFontMetricsF fm(f);
  const QRectF area = bounds.adjusted(4, 4, -4, -4);
  QRectF r = fm.boundingRect(QRectF(0, 0, area.width() - 20, 1000), Qt::TextWordWrap, text)
                 .adjusted(-10, -6, 10, 6);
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
      for (const auto& piece : o.hover_footprint) {
        drawPreview(p, toPolygon(l, piece), o.hover_ok);
      }
      for (const auto& piece : o.drag_arrow) {
        drawHaloLine(p, toPolygon(l, piece), kAcceptGreen, 4.0);
      }
      const QPointF at = toWidget(l, o.hover_pixel);
      if (!o.hover_ok && o.hover_footprint.empty()) {
        drawSymbol(p, at, 10.0, false);  // nothing to place on the floor there: a cross
      }
      if (o.keyboard_cursor) {
        drawKeyboardCursor(p, at);
      }
      QString text = QString::fromStdString(o.hover_text);
      if (o.hover_ok) {
        const double dist_m = model_->hover().hit.point_m.norm();
        text =
            QStringLiteral("\u2714 ") + (o.keyboard_cursor ? tr("Press Enter to drive here (%1 m)")
                                                           : tr("Click to drive here (%1 m)"))
                                            .arg(dist_m, 0, 'f', 1);
      } else {
        text = QStringLiteral("\u2716 ") + text;
      }
      p.setClipping(false);
      drawLabel(p, at, text, c, QRectF(rect()));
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
  if (!model_->lastNotice().isEmpty() && model_->now() - model_->lastNoticeS() < 4.0) {
    QFont f = p.font();
    f.setPointSizeF(15);
    f.setBold(true);
    p.setFont(f);
    const QFontMetricsF fm(f);
    QRectF r(0, 0, std::min<double>(width() - 20, fm.horizontalAdvance(model_->lastNotice()) + 30),
             fm.height() * 1.8);
    r.moveCenter(QPointF(width() / 2.0, height() - r.height()));
    p.setPen(Qt::NoPen);
    p.setBrush(QColor(0, 0, 0, 210));
    p.drawRoundedRect(r, 8, 8);
    p.setPen(Qt::white);
    p.drawText(r, Qt::AlignCenter | Qt::TextWordWrap, model_->lastNotice());
  }
}

void VideoView::mouseMoveEvent(QMouseEvent* event) {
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
  if (!pressed_) {
    model_->clearHover();
  }
}

}  // namespace clickgo::console
