#pragma once
/// @file mini_map.hpp
/// @brief Top-down, robot-centred map (robot facing up): 1 m grid, footprint, lidar
/// points, planned path and goal.

#include <QWidget>

namespace clickgo::console {

class ConsoleViewModel;

class MiniMap : public QWidget {
  Q_OBJECT

 public:
  explicit MiniMap(ConsoleViewModel* model, QWidget* parent = nullptr);
  /// @brief Metres shown from the robot to the nearest edge.
  void setRangeM(double range_m) { range_m_ = range_m; }
  /// @brief 160 px tall by default, more when the side panel has room: it gives way first
  /// in a short window (the map is drawn square in the middle of whatever it gets).
  QSize sizeHint() const override { return {280, 160}; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  ConsoleViewModel* model_;
  double range_m_ = 4.0;
};

}  // namespace clickgo::console
