#include "clickgo/console/main_window.hpp"

#include <QApplication>
#include <QCloseEvent>
#include <QComboBox>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QKeyEvent>
#include <QLabel>
#include <QPushButton>
#include <QScrollArea>
#include <QSettings>
#include <QTimer>
#include <QVBoxLayout>
#include <cmath>

#include "clickgo/console/mini_map.hpp"
#include "clickgo/console/status_text.hpp"
#include "clickgo/console/video_view.hpp"
#include "clickgo/console/view_model.hpp"

namespace clickgo::console {

namespace {

QPushButton* bigButton(const QString& text, QWidget* parent) {
  auto* b = new QPushButton(text, parent);
  b->setFocusPolicy(Qt::NoFocus);  // keys belong to the console, not to buttons
  b->setMinimumHeight(44);
  return b;
}

}  // namespace

MainWindow::MainWindow(ConsoleViewModel* model, QWidget* parent)
    : QMainWindow(parent), model_(model) {
  setWindowTitle(tr("ClickGo console"));
  QFont text_font = font();  // text at least 13 pt, whatever the desktop's default
  if (text_font.pointSizeF() < 13.0) {
    text_font.setPointSizeF(13.0);
    setFont(text_font);
  }
  auto* central = new QWidget(this);
  auto* row = new QHBoxLayout(central);
  video_ = new VideoView(model_, central);
  row->addWidget(video_, 1);

  // The side panel scrolls (vertically only) when the window is too short for it: its texts
  // wrap and keep the height they need instead of being squeezed and clipped.
  auto* side_scroll = new QScrollArea(central);
  side_scroll->setFrameShape(QFrame::NoFrame);
  side_scroll->setFocusPolicy(Qt::NoFocus);  // keys belong to the console
  side_scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  side_scroll->setWidgetResizable(true);
  side_scroll->setFixedWidth(330);
  auto* side = new QWidget(side_scroll);
  auto* col = new QVBoxLayout(side);
  col->setContentsMargins(4, 0, 4, 0);

  auto* robot_label = new QLabel(tr("&Robot:"), side);
  picker_ = new QComboBox(side);
  picker_->setFocusPolicy(Qt::ClickFocus);
  picker_->setAccessibleName(tr("Robot picker"));
  robot_label->setBuddy(picker_);  // Alt+R reaches it from the keyboard
  col->addWidget(robot_label);
  col->addWidget(picker_);

  // Who drives: "You are driving", "Watching — op1 is driving", "Nobody is driving".
  control_label_ = new QLabel(side);
  control_label_->setWordWrap(true);
  control_label_->setTextFormat(Qt::RichText);
  control_label_->setAccessibleName(tr("Who is driving"));
  col->addWidget(control_label_);
  take_control_button_ = bigButton(tr("Take control\n(Ctrl+T)"), side);
  take_control_button_->setAccessibleName(tr("Take control"));
  col->addWidget(take_control_button_);

  mode_button_ = bigButton(QString(), side);
  mode_button_->setCheckable(true);
  mode_button_->setMinimumHeight(56);
  col->addWidget(mode_button_);

  auto* buttons = new QHBoxLayout();
  auto* stop = bigButton(tr("■ Stop\n(Space)"), side);
  stop->setStyleSheet("QPushButton { font-weight: bold; }");
  auto* cancel = bigButton(tr("✖ Cancel goal\n(Esc)"), side);
  buttons->addWidget(stop);
  buttons->addWidget(cancel);
  col->addLayout(buttons);
  auto* tilts = new QHBoxLayout();
  auto* up = bigButton(tr("▲ Look up\n(Page Up)"), side);
  auto* down = bigButton(tr("▼ Look down\n(Page Down)"), side);
  tilts->addWidget(up);
  tilts->addWidget(down);
  col->addLayout(tilts);

  auto* status = new QGroupBox(tr("Status"), side);
  auto* sl = new QVBoxLayout(status);
  link_label_ = new QLabel(status);
  video_label_ = new QLabel(status);
  nav_label_ = new QLabel(status);
  speed_label_ = new QLabel(status);
  ignored_label_ = new QLabel(status);
  for (QLabel* l : {link_label_, video_label_, nav_label_, speed_label_, ignored_label_}) {
    l->setWordWrap(true);
    l->setTextFormat(Qt::RichText);
    sl->addWidget(l);
  }
  col->addWidget(status);

  auto* help = new QLabel(
      tr("<b>Keys</b>: arrows or W A S D drive while held · Space stop · Esc cancel goal · "
         "Tab click / joystick · Page Up / Down camera · <b>Shift + arrows</b> floor cursor, "
         "<b>Shift + Page Up / Down</b> turn it 15° left / right, <b>Enter</b> drive there"),
      side);
  help->setWordWrap(true);
  col->addWidget(help);
  notice_label_ = new QLabel(side);
  notice_label_->setWordWrap(true);
  col->addWidget(notice_label_);
  // The mini-map last: it grows into the room left, and is what a short window hides first.
  map_ = new MiniMap(model_, side);
  col->addWidget(map_, 1);
  side_scroll->setWidget(side);
  row->addWidget(side_scroll);
  setCentralWidget(central);

  connect(mode_button_, &QPushButton::clicked, model_, [this] { model_->toggleMode(); });
  connect(take_control_button_, &QPushButton::clicked, model_, [this] { model_->takeControl(); });
  connect(stop, &QPushButton::clicked, model_, [this] { model_->stop(); });
  connect(cancel, &QPushButton::clicked, model_, [this] { model_->escape(); });  // as Esc
  connect(up, &QPushButton::clicked, model_, [this] { handleKey(Qt::Key_PageUp, true, false); });
  connect(down, &QPushButton::clicked, model_,
          [this] { handleKey(Qt::Key_PageDown, true, false); });
  connect(picker_, qOverload<int>(&QComboBox::activated), this, [this](int index) {
    if (!updating_picker_ && index >= 0) {
      model_->selectRobot(picker_->itemData(index).toString());
      video_->setFocus();
    }
  });
  connect(model_, &ConsoleViewModel::changed, this, &MainWindow::refresh);
  auto* timer = new QTimer(this);  // rates and timeouts change without events
  connect(timer, &QTimer::timeout, this, &MainWindow::refresh);
  timer->start(250);

  qApp->installEventFilter(this);
  video_->setFocus();
  refresh();
}

MainWindow::~MainWindow() {
  qApp->removeEventFilter(this);
}

void MainWindow::restoreSettings() {
  QSettings s;
  if (s.contains("window/geometry")) {
    restoreGeometry(s.value("window/geometry").toByteArray());
  } else {
    resize(1280, 800);
  }
  if (s.value("console/mode").toString() == "joystick") {
    model_->setMode(Mode::joystick);
  }
  if (model_->connectedRobotId().isEmpty()) {  // --robot-id wins
    model_->setPreferredRobot(s.value("console/last_robot").toString());
  }
}

void MainWindow::closeEvent(QCloseEvent* event) {
  model_->releaseControl();  // first: release_control goes out before the zero command
  model_->releaseAllKeys();
  QSettings s;
  s.setValue("window/geometry", saveGeometry());
  s.setValue("console/mode", modeName(model_->mode()));
  if (!model_->connectedRobotId().isEmpty()) {
    s.setValue("console/last_robot", model_->connectedRobotId());
  }
  QMainWindow::closeEvent(event);
}

void MainWindow::changeEvent(QEvent* event) {
  if (event->type() == QEvent::ActivationChange && !isActiveWindow()) {
    model_->releaseAllKeys();  // a key released in another window never reaches us
  }
  QMainWindow::changeEvent(event);
}

bool MainWindow::handleKey(int key, bool press, bool auto_repeat, Qt::KeyboardModifiers modifiers) {
  const bool arrow =
      key == Qt::Key_Up || key == Qt::Key_Down || key == Qt::Key_Left || key == Qt::Key_Right;
  const bool page = key == Qt::Key_PageUp || key == Qt::Key_PageDown;
  if (page && (modifiers & Qt::ShiftModifier)) {
    // Shift + Page Up / Down turn the floor cursor's final heading, one step per press (a
    // held key does not spin it round); Page Up / Down alone tilt the camera.
    if (press && !auto_repeat) {
      model_->turnFloorCursor(key == Qt::Key_PageUp ? 1 : -1);
    }
    return true;
  }
  if (arrow && press && (modifiers & Qt::ShiftModifier)) {
    // Keyboard click-to-go: Shift + arrows move the floor cursor (auto-repeat moves it on).
    // Releases go on below, so an arrow held for driving before Shift still stops.
    const int ahead = key == Qt::Key_Up ? 1 : key == Qt::Key_Down ? -1 : 0;
    const int left = key == Qt::Key_Left ? 1 : key == Qt::Key_Right ? -1 : 0;
    model_->moveFloorCursor(ahead, left);
    return true;
  }
  if (key == Qt::Key_Return || key == Qt::Key_Enter) {
    if (press && !auto_repeat) {
      model_->sendFloorCursorGoal();
    }
    return true;
  }
  std::optional<DriveKey> drive;
  switch (key) {
    case Qt::Key_Up:
    case Qt::Key_W:
      drive = DriveKey::forward;
      break;
    case Qt::Key_Down:
    case Qt::Key_S:
      drive = DriveKey::backward;
      break;
    case Qt::Key_Left:
    case Qt::Key_A:
      drive = DriveKey::left;
      break;
    case Qt::Key_Right:
    case Qt::Key_D:
      drive = DriveKey::right;
      break;
    default:
      break;
  }
  if (drive) {
    if (!auto_repeat) {  // auto-repeat presses and releases are not real ones
      press ? model_->keyPressed(*drive) : model_->keyReleased(*drive);
    }
    return true;
  }
  if (!press || auto_repeat) {
    return key == Qt::Key_Space || key == Qt::Key_Escape || key == Qt::Key_Tab ||
           key == Qt::Key_Backtab || key == Qt::Key_PageUp || key == Qt::Key_PageDown;
  }
  switch (key) {
    case Qt::Key_Space:
      model_->stop();
      return true;
    case Qt::Key_Escape:
      model_->escape();  // removes the floor cursor and cancels the goal
      return true;
    case Qt::Key_Tab:
    case Qt::Key_Backtab:
      model_->toggleMode();
      return true;
    case Qt::Key_PageUp:
      model_->lookDown(-1);
      return true;
    case Qt::Key_PageDown:
      model_->lookDown(+1);
      return true;
    default:
      return false;
  }
}

bool MainWindow::eventFilter(QObject* watched, QEvent* event) {
  if (event->type() != QEvent::KeyPress && event->type() != QEvent::KeyRelease) {
    return QMainWindow::eventFilter(watched, event);
  }
  auto* w = qobject_cast<QWidget*>(watched);
  if (w == nullptr || w->window() != this || QApplication::activePopupWidget() != nullptr) {
    return QMainWindow::eventFilter(watched, event);
  }
  auto* ke = static_cast<QKeyEvent*>(event);
  if (ke->key() == Qt::Key_T && (ke->modifiers() & Qt::ControlModifier) &&
      !(ke->modifiers() & Qt::AltModifier)) {
    // Ctrl+T: Take control. Here rather than as a shortcut: Qt fires shortcuts only in the
    // active window, and keys reach this one without a window manager making it active.
    if (event->type() == QEvent::KeyPress && !ke->isAutoRepeat()) {
      take_control_button_->isEnabled() ? model_->takeControl()
                                        : model_->showNotice(tr("You are driving already."));
    }
    return true;
  }
  if (ke->modifiers() & (Qt::ControlModifier | Qt::AltModifier)) {
    return QMainWindow::eventFilter(watched, event);  // shortcuts (Alt+R)
  }
  if (focusWidget() == picker_) {
    // The picker keeps its arrows; Esc or Tab gives the keys back to the video.
    if (ke->key() == Qt::Key_Escape || ke->key() == Qt::Key_Tab) {
      if (event->type() == QEvent::KeyPress) {
        video_->setFocus();
      }
      return true;
    }
    return QMainWindow::eventFilter(watched, event);
  }
  if (handleKey(ke->key(), event->type() == QEvent::KeyPress, ke->isAutoRepeat(),
                ke->modifiers())) {
    return true;
  }
  return QMainWindow::eventFilter(watched, event);
}

QString MainWindow::linkText() const {
  switch (model_->linkState()) {
    case LinkState::up:
      return tr("Link: <b>up</b>, round trip %1")
          .arg(formatMilliseconds(model_->rttS()).toHtmlEscaped());
    case LinkState::lost:
      return tr("Link: <b><font color='#b00000'>LOST</font></b>");
    case LinkState::waiting:
    default:
      return model_->connectedRobotId().isEmpty() ? tr("Link: looking for robots…")
                                                  : tr("Link: connecting…");
  }
}

QString MainWindow::videoText() const {
  if (model_->videoLost()) {
    return model_->hasFrame() ? tr("Video: <b><font color='#b00000'>LOST</font></b> (frozen)")
                              : tr("Video: waiting…");
  }
  const auto lat = model_->videoLatencyS();
  QString t =
      tr("Video: %1 frames/s, %2 kbit/s, delay %3")
          .arg(model_->videoRateHz(), 0, 'f', 0)
          .arg(model_->videoKbps(), 0, 'f', 0)
          .arg(lat ? formatMilliseconds(*lat).toHtmlEscaped() : tr("(clock not synced yet)"));
  if (const QString note = model_->videoNote(); !note.isEmpty()) {
    // The robot lowered the video to fit a slow link: say how and why.
    t += QStringLiteral("<br>") +
         tr("Reduced to fit the link: %1").arg(breakableText(note).toHtmlEscaped());
  }
  return t;
}

QString MainWindow::navText() const {
  if (!model_->hasNavStatus()) {
    return tr("Navigation: —");
  }
  const auto& n = model_->navStatus();
  QString t = tr("Navigation: <b>%1</b>").arg(navStateWords(n.state));
  if (model_->goalActive()) {
    t += tr(", %1 m left").arg(n.distance_left_m, 0, 'f', 1);
  }
  if (!n.reason.empty() && n.reason != core::navStateName(n.state)) {  // "cancelled" twice
    // Long tokens get break chances: the label wraps the whole reason, no word is cut off.
    t += QStringLiteral("<br>") + breakableText(QString::fromStdString(n.reason)).toHtmlEscaped();
  }
  return t;
}

QString MainWindow::controlText() const {
  const QString t = model_->controlText();
  if (t.isEmpty()) {
    return {};
  }
  const bool me = model_->controlState() == ControlState::driving;
  return QStringLiteral("<b>%1</b>%2")
      .arg(breakableText(t).toHtmlEscaped(),
           me ? QString() : QStringLiteral("<br>") + tr("Press Take control (Ctrl+T) to drive."));
}

void MainWindow::rebuildPicker() {
  updating_picker_ = true;
  const auto& robots = model_->robots();
  bool same = picker_->count() == static_cast<int>(robots.size());
  for (int i = 0; same && i < picker_->count(); ++i) {
    same = picker_->itemData(i).toString().toStdString() == robots[i].robot_id;
  }
  if (!same) {
    picker_->clear();
    for (const auto& r : robots) {
      picker_->addItem(
          QString::fromStdString(r.name.empty() ? r.robot_id : r.name + " (" + r.robot_id + ")"),
          QString::fromStdString(r.robot_id));
    }
  }
  const int idx = picker_->findData(model_->connectedRobotId());
  if (idx >= 0) {
    picker_->setCurrentIndex(idx);
  } else if (!model_->connectedRobotId().isEmpty() && picker_->count() == 0) {
    picker_->addItem(model_->connectedRobotId(), model_->connectedRobotId());
  }
  updating_picker_ = false;
}

void MainWindow::refresh() {
  const bool click = model_->mode() == Mode::click;
  mode_button_->setChecked(!click);
  mode_button_->setText(click ? tr("Mode: CLICK TO GO\n(Tab: switch to joystick)")
                              : tr("Mode: JOYSTICK\n(Tab: switch to click to go)"));
  link_label_->setText(linkText());
  video_label_->setText(videoText());
  nav_label_->setText(navText());
  const auto& o = model_->odometry();
  speed_label_->setText(tr("Speed: %1 m/s, turning %2 °/s")
                            .arg(std::abs(o.v_mps) < 0.005 ? 0.0 : o.v_mps, 0, 'f', 2)
                            .arg(core::radToDeg(o.w_radps), 0, 'f', 0));
  notice_label_->setText(model_->lastNotice());
  control_label_->setText(controlText());
  const ControlState c = model_->controlState();
  take_control_button_->setEnabled(c == ControlState::watching || c == ControlState::free);
  const QString ignored = model_->ignoredText();
  ignored_label_->setVisible(!ignored.isEmpty());
  ignored_label_->setText(ignored.isEmpty() ? QString()
                                            : QStringLiteral("<font color='#b00000'>%1</font>")
                                                  .arg(breakableText(ignored).toHtmlEscaped()));
  rebuildPicker();
  const QString id = model_->connectedRobotId();
  setWindowTitle(id.isEmpty() ? tr("ClickGo console") : tr("ClickGo console — %1").arg(id));
}

}  // namespace clickgo::console
