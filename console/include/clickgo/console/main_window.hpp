#pragma once
/// @file main_window.hpp
/// @brief The console window: video, side panel (robot picker, mode toggle, buttons,
/// status, mini-map, key help; it scrolls when the window is too short), keyboard handling,
/// settings. Text is at least 13 pt.

#include <QMainWindow>

class QComboBox;
class QLabel;
class QPushButton;
class QSettings;

namespace clickgo::console {

class ConsoleViewModel;
class VideoView;
class MiniMap;

class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  explicit MainWindow(ConsoleViewModel* model, QWidget* parent = nullptr);
  ~MainWindow() override;
  VideoView* videoView() const { return video_; }
  MiniMap* miniMap() const { return map_; }
  QPushButton* modeButton() const { return mode_button_; }
  QComboBox* robotPicker() const { return picker_; }
  /// @brief Take control (Ctrl+T): enabled while another console or nobody drives.
  QPushButton* takeControlButton() const { return take_control_button_; }
  /// @brief Status texts (for tests and accessibility).
  QString linkText() const;
  QString videoText() const;
  QString navText() const;
  /// @brief "You are driving" / "Watching — NAME is driving" / "Nobody is driving" (rich
  /// text; the latter two say how to take control).
  QString controlText() const;
  /// @brief The status line about ignored samples from another program (tests).
  QLabel* ignoredLabel() const { return ignored_label_; }
  QLabel* controlLabel() const { return control_label_; }
  /// @brief The status box's navigation label (tests: it must show the whole text).
  QLabel* navLabel() const { return nav_label_; }
  /// @brief Handles a console key; true if it was one (used by the event filter).
  /// Shift + arrows move the keyboard floor cursor, Shift + Page Up / Page Down turn its
  /// final heading (one step per press, no auto-repeat), Enter sends the goal there.
  bool handleKey(int key, bool press, bool auto_repeat,
                 Qt::KeyboardModifiers modifiers = Qt::NoModifier);
  /// @brief Restores geometry, mode and the preferred (last) robot from QSettings; saves
  /// them on close.
  void restoreSettings();

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;
  void closeEvent(QCloseEvent* event) override;
  void changeEvent(QEvent* event) override;

 private:
  void refresh();
  void rebuildPicker();

  ConsoleViewModel* model_;
  VideoView* video_ = nullptr;
  MiniMap* map_ = nullptr;
  QComboBox* picker_ = nullptr;
  QPushButton* mode_button_ = nullptr;
  QPushButton* take_control_button_ = nullptr;
  QLabel* control_label_ = nullptr;
  QLabel* ignored_label_ = nullptr;
  QLabel* link_label_ = nullptr;
  QLabel* video_label_ = nullptr;
  QLabel* nav_label_ = nullptr;
  QLabel* speed_label_ = nullptr;
  QLabel* notice_label_ = nullptr;
  bool updating_picker_ = false;
};

}  // namespace clickgo::console
