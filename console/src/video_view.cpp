#include "clickgo/console/video_view.hpp"

#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <cmath>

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
    // Hover footprint: green solid + tick when accepted; red dashed, hatched + cross and the
    // reason when refused (never colour alone).
    if (o.hover_active) {
      const QColor c = o.hover_ok ? QColor(0, 220, 90) : QColor(255, 60, 60);
      for (const auto& piece : o.hover_footprint) {
        const QPolygonF poly = toPolygon(l, piece);
        p.setPen(Qt::NoPen);
        p.setBrush(QBrush(QColor(c.red(), c.green(), c.blue(), 80),
                          o.hover_ok ? Qt::SolidPattern : Qt::BDiagPattern));
        p.drawPolygon(poly);
        p.setBrush(Qt::NoBrush);
        p.setPen(QPen(Qt::black, 6));
        p.drawPolygon(poly);
        p.setPen(QPen(c, 3, o.hover_ok ? Qt::SolidLine : Qt::DashLine));
        p.drawPolygon(poly);
      }
      for (const auto& piece : o.drag_arrow) {
        p.setPen(QPen(QColor(0, 220, 90), 4, Qt::SolidLine, Qt::RoundCap));
        p.drawPolyline(toPolygon(l, piece));
      }
      const QPointF at = toWidget(l, o.hover_pixel);
      if (!o.hover_ok && o.hover_footprint.empty()) {
        // Nothing to place on the floor there: a cross where the pointer is.
        for (const int width : {7, 4}) {
          p.setPen(QPen(width == 7 ? QColor(Qt::black) : c, width, Qt::SolidLine, Qt::RoundCap));
          p.drawLine(at + QPointF(-10, -10), at + QPointF(10, 10));
          p.drawLine(at + QPointF(-10, 10), at + QPointF(10, -10));
        }
      }
      QString text = QString::fromStdString(o.hover_text);
      if (o.hover_ok) {
        const auto& hit = model_->hover().hit;
        text = QStringLiteral("\u2714 ") +
               tr("Click to drive here (%1 m)").arg(hit.point_m.norm(), 0, 'f', 1);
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
