#include "clickgo/console/gamepad_input.hpp"

#ifdef CLICKGO_HAVE_QT_GAMEPAD
#include <QGamepad>
#include <QGamepadManager>
#endif

namespace clickgo::console {

GamepadInput::GamepadInput(QObject* parent) : QObject(parent) {
#ifdef CLICKGO_HAVE_QT_GAMEPAD
  auto* mgr = QGamepadManager::instance();
  connect(mgr, &QGamepadManager::connectedGamepadsChanged, this, &GamepadInput::attachFirst);
  attachFirst();
#endif
}

GamepadInput::~GamepadInput() = default;

void GamepadInput::attachFirst() {
#ifdef CLICKGO_HAVE_QT_GAMEPAD
  const auto pads = QGamepadManager::instance()->connectedGamepads();
  delete pad_;
  pad_ = nullptr;
  name_.clear();
  if (!pads.isEmpty()) {
    auto* pad = new QGamepad(pads.first(), this);
    pad_ = pad;
    name_ = pad->name().isEmpty() ? tr("gamepad") : pad->name();
    connect(pad, &QGamepad::axisLeftXChanged, this, &GamepadInput::emitState);
    connect(pad, &QGamepad::axisLeftYChanged, this, &GamepadInput::emitState);
    connect(pad, &QGamepad::buttonL1Changed, this, &GamepadInput::emitState);
  }
  emit deviceChanged(name_);
  emitState();
#endif
}

void GamepadInput::emitState() {
#ifdef CLICKGO_HAVE_QT_GAMEPAD
  auto* pad = qobject_cast<QGamepad*>(pad_);
  if (pad == nullptr) {
    emit stateChanged(false, 0.0, 0.0);
    return;
  }
  // Qt's stick y is positive downwards.
  emit stateChanged(pad->buttonL1(), pad->axisLeftX(), -pad->axisLeftY());
#endif
}

}  // namespace clickgo::console
