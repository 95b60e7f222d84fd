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
  QSize sizeHint() const override { return {280, 280}; }
  bool hasHeightForWidth() const override { return true; }
  int heightForWidth(int w) const override { return w; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  ConsoleViewModel* model_;
  double range_m_ = 4.0;
};

}  // namespace clickgo::console
