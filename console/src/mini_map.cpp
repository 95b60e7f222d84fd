#include "clickgo/console/mini_map.hpp"

#include <QPainter>
#include <QPainterPath>
#include <cmath>

#include "clickgo/console/view_model.hpp"

namespace clickgo::console {

MiniMap::MiniMap(ConsoleViewModel* model, QWidget* parent) : QWidget(parent), model_(model) {
  setMinimumSize(200, 160);
  setAccessibleName(tr("Map seen from above, robot in the centre facing up, 1 metre grid"));
  connect(model_, &ConsoleViewModel::changed, this, qOverload<>(&QWidget::update));
}

void MiniMap::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  p.fillRect(rect(), QColor(245, 245, 240));
  const double side = std::min(width(), height());
  const double ppm = 0.5 * side / range_m_;
  const QPointF c(width() / 2.0, height() / 2.0);
  // Base frame (x forward, y left) -> screen, robot facing up.
  auto map = [&](const Eigen::Vector2d& m) {
    return QPointF(c.x() - m.y() * ppm, c.y() - m.x() * ppm);
  };

  // 1 m grid, aligned with the robot.
  p.setPen(QPen(QColor(200, 200, 195), 1));
  const int n = static_cast<int>(std::ceil(range_m_ * std::max(width(), height()) / side)) + 1;
  for (int i = -n; i <= n; ++i) {
    p.drawLine(map({static_cast<double>(i), -n * 1.0}), map({static_cast<double>(i), n * 1.0}));
    p.drawLine(map({-n * 1.0, static_cast<double>(i)}), map({n * 1.0, static_cast<double>(i)}));
  }
  const MapContent m = model_->mapContent();

  // Lidar points.
  p.setPen(Qt::NoPen);
  p.setBrush(QColor(200, 90, 0));
  for (const auto& pt : m.lidar_m) {
    p.drawEllipse(map(pt), 2.2, 2.2);
  }
  // Path.
  if (m.path_m.size() >= 2) {
    QPolygonF line;
    for (const auto& pt : m.path_m) {
      line << map(pt);
    }
    p.setPen(QPen(QColor(40, 120, 255), 4, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
    p.setBrush(Qt::NoBrush);
    p.drawPolyline(line);
  }
  // Goal: footprint outline and heading arrow.
  if (m.goal) {
    const core::Pose2D& g = *m.goal;
    QPolygonF fp;
    for (const auto& corner : m.footprint_m) {
      fp << map(core::transformPoint(g, corner));
    }
    p.setPen(QPen(QColor(160, 120, 0), 3));
    p.setBrush(QColor(255, 215, 0, 120));
    p.drawPolygon(fp);
    const Eigen::Vector2d at(g.x_m, g.y_m);
    const Eigen::Vector2d tip =
        at + 0.5 * Eigen::Vector2d(std::cos(g.yaw_rad), std::sin(g.yaw_rad));
    p.setPen(QPen(QColor(120, 90, 0), 3, Qt::SolidLine, Qt::RoundCap));
    p.drawLine(map(at), map(tip));
  }
  // The robot.
  QPolygonF robot;
  for (const auto& corner : m.footprint_m) {
    robot << map(corner);
  }
  p.setPen(QPen(Qt::black, 2));
  p.setBrush(QColor(60, 60, 60, 200));
  p.drawPolygon(robot);
  p.setPen(QPen(Qt::white, 3, Qt::SolidLine, Qt::RoundCap));
  p.drawLine(map({0.0, 0.0}), map({0.3, 0.0}));

  QFont f = p.font();
  f.setPointSizeF(11);
  p.setFont(f);
  p.setPen(QColor(60, 60, 60));
  p.drawText(rect().adjusted(6, 4, -6, -4), Qt::AlignBottom | Qt::AlignLeft, tr("grid: 1 m"));
  p.drawText(rect().adjusted(6, 4, -6, -4), Qt::AlignTop | Qt::AlignHCenter, tr("▲ ahead"));
  p.setPen(QPen(QColor(150, 150, 150), 1));
  p.setBrush(Qt::NoBrush);
  p.drawRect(rect().adjusted(0, 0, -1, -1));
}

}  // namespace clickgo::console
