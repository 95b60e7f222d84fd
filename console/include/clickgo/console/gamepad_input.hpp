#pragma once
/// @file gamepad_input.hpp
/// @brief Optional gamepad (Qt Gamepad): left stick drives while L1 (the deadman) is held.
/// Does nothing when Qt Gamepad is not built in or no device is connected.

#include <QObject>
#include <QString>

namespace clickgo::console {

class GamepadInput : public QObject {
  Q_OBJECT

 public:
  explicit GamepadInput(QObject* parent = nullptr);
  ~GamepadInput() override;
  /// @brief Name of the connected gamepad, empty if none.
  QString deviceName() const { return name_; }

 signals:
  /// @brief stick_x right positive, stick_y up positive, both in [-1, 1].
  void stateChanged(bool deadman, double stick_x, double stick_y);
  void deviceChanged(const QString& name);

 private:
  void attachFirst();
  void emitState();

  class QObject* pad_ = nullptr;
  QString name_;
};

}  // namespace clickgo::console
