// Real widgets on the offscreen platform: the video view and the main window.
#include <gtest/gtest.h>

#include <QApplication>
#include <QKeyEvent>
#include <QLabel>
#include <QMouseEvent>
#include <QPushButton>
#include <QSettings>
#include <QSignalSpy>
#include <QTest>
#include <QTextDocument>
#include <cmath>
#include <cstdlib>

#include "clickgo/console/main_window.hpp"
#include "clickgo/console/video_view.hpp"
#include "console_test_util.hpp"

using namespace clickgo;
using namespace clickgo::console;
using clickgo::console::test::Rig;

namespace {

void sendKey(QWidget* to, QEvent::Type type, int k, Qt::KeyboardModifiers m, bool repeat = false) {
  QKeyEvent ev(type, k, m, QString(), repeat);
  QApplication::sendEvent(to, &ev);
}

void sendMouse(QWidget* w, QEvent::Type type, const QPoint& pos) {
  const Qt::MouseButton b = type == QEvent::MouseMove ? Qt::NoButton : Qt::LeftButton;
  const Qt::MouseButtons held = type == QEvent::MouseButtonPress ? Qt::LeftButton : Qt::NoButton;
  QMouseEvent ev(type, pos, w->mapToGlobal(pos), b, held, Qt::NoModifier);
  QApplication::sendEvent(w, &ev);
}

void sendKey(QWidget* w, QEvent::Type type, int key, bool auto_repeat = false) {
  sendKey(w, type, key, Qt::NoModifier, auto_repeat);
}

/// Counts the pixels of exactly this colour (overlay line cores are drawn unblended).
int countColour(const QImage& img, QRgb rgb) {
  int n = 0;
  for (int y = 0; y < img.height(); ++y) {
    const auto* line = reinterpret_cast<const QRgb*>(img.constScanLine(y));
    for (int x = 0; x < img.width(); ++x) {
      n += (line[x] & 0xffffff) == (rgb & 0xffffff) ? 1 : 0;
    }
  }
  return n;
}

/// The widget pixel that shows frame pixel (u, v) when a W x H frame is fitted in the view.
QPoint widgetPixelFor(const QSize& view, int fw, int fh, double u, double v) {
  const double s = std::min(view.width() / double(fw), view.height() / double(fh));
  const double x0 = (view.width() - fw * s) / 2.0;
  const double y0 = (view.height() - fh * s) / 2.0;
  return {static_cast<int>(std::floor(x0 + (u + 0.5) * s)),
          static_cast<int>(std::floor(y0 + (v + 0.5) * s))};
}

}  // namespace

TEST(VideoView, ClickAtAnyWindowSizeBecomesTheRightFramePixel) {
  Rig r;
  VideoView view(&r.vm);
  view.show();
  QSignalSpy goals(&r.vm, &ConsoleViewModel::goalCommand);
  const core::Pixel target = r.pixelOf(2.0, 0.4);
  const int fw = r.robot.camera.width_px;
  const int fh = r.robot.camera.height_px;
  int expected = 0;
  for (const QSize size :
       {QSize(640, 480), QSize(1280, 720), QSize(500, 900), QSize(333, 250), QSize(1920, 1080)}) {
    view.resize(size);
    const QPoint at = widgetPixelFor(size, fw, fh, target.u, target.v);
    sendMouse(&view, QEvent::MouseMove, at);
    sendMouse(&view, QEvent::MouseButtonPress, at);
    sendMouse(&view, QEvent::MouseButtonRelease, at);
    ASSERT_EQ(goals.count(), ++expected) << size.width() << "x" << size.height();
    const auto g = goals.last().at(0).value<transport::CmdGoal>();
    const double s = std::min(size.width() / double(fw), size.height() / double(fh));
    const double tol = 0.5 / s + 1e-6;  // one widget pixel is 1/s frame pixels
    EXPECT_NEAR(g.u_px, target.u, tol) << size.width() << "x" << size.height();
    EXPECT_NEAR(g.v_px, target.v, tol) << size.width() << "x" << size.height();
    r.advance(0.05);
  }
  // Clicks on the black bars are not clicks on the picture.
  view.resize(1200, 400);
  sendMouse(&view, QEvent::MouseButtonPress, {5, 200});
  sendMouse(&view, QEvent::MouseButtonRelease, {5, 200});
  EXPECT_EQ(goals.count(), expected);
}

TEST(VideoView, HoverShowsGreenOrRedFootprintWithTheReason) {
  Rig r;
  r.vm.onScan(r.wallScan(2.5));
  VideoView view(&r.vm);
  view.resize(640, 480);  // scale 1: frame pixel k at widget pixel k
  view.show();
  const QRgb green = qRgb(0, 220, 90);
  const QRgb red = qRgb(255, 60, 60);
  struct Case {
    core::Pixel px;
    core::Refusal expected;
  };
  const auto far_px = r.projector().floorToPixel({r.robot.max_range_m + 1.0, 0.0}).pixel;
  for (const Case& c :
       {Case{r.pixelOf(1.5, 0.0), core::Refusal::none},
        Case{{320.0, 2.0}, core::Refusal::above_horizon}, Case{far_px, core::Refusal::beyond_range},
        Case{r.pixelOf(3.2, 0.0), core::Refusal::on_obstacle}}) {
    sendMouse(&view, QEvent::MouseMove,
              QPoint(static_cast<int>(std::lround(c.px.u)), static_cast<int>(std::lround(c.px.v))));
    EXPECT_EQ(r.vm.hover().hit.refusal, c.expected) << core::refusalCode(c.expected);
    const QImage img = view.grab().toImage().convertToFormat(QImage::Format_RGB32);
    const auto o = r.vm.videoOverlays();
    if (c.expected == core::Refusal::none) {
      EXPECT_GT(countColour(img, green), 50);
      EXPECT_EQ(countColour(img, red), 0);
      EXPECT_EQ(o.hover_text, "Click to drive here");
    } else {
      EXPECT_GT(countColour(img, red), 20);  // the footprint outline or the label's edge
      EXPECT_EQ(countColour(img, green), 0);
      EXPECT_EQ(o.hover_text,
                core::refusalMessage(c.expected, r.robot.max_range_m));  // words, not colour
    }
  }
  sendMouse(&view, QEvent::MouseMove, {-5, -5});
  QEvent leave(QEvent::Leave);
  QApplication::sendEvent(&view, &leave);
  EXPECT_FALSE(r.vm.hover().active);
}

TEST(VideoView, AcceptedPreviewStaysGreenOnARedFloorMark) {
  // A red floor mark under the accepted footprint: a half-transparent green fill mixed with
  // it into brown. The preview must keep a pure green outline, show a tick, and not darken
  // the floor inside.
  Rig r;
  auto f = test::makeFrame(r.robot, 2, r.t_s);
  const QColor floor(220, 30, 30);
  f.image.fill(floor);
  r.vm.onFrame(f);
  VideoView view(&r.vm);
  view.resize(640, 480);  // scale 1
  view.show();
  const core::Pixel at = r.pixelOf(1.5, 0.0);
  sendMouse(&view, QEvent::MouseMove,
            QPoint(static_cast<int>(std::lround(at.u)), static_cast<int>(std::lround(at.v))));
  ASSERT_TRUE(r.vm.videoOverlays().hover_ok);
  const QImage img = view.grab().toImage().convertToFormat(QImage::Format_RGB32);
  if (const char* dir = std::getenv("CLICKGO_TEST_SNAPSHOT_DIR")) {
    img.save(QString(dir) + "/preview_on_red.png");
  }
  EXPECT_GT(countColour(img, qRgb(0, 220, 90)), 200);     // the outline's core
  EXPECT_GT(countColour(img, qRgb(255, 255, 255)), 100);  // its white halo

  const auto fp = r.vm.videoOverlays().hover_footprint;
  ASSERT_EQ(fp.size(), 1u);
  QPolygonF poly;
  QPointF centre;
  for (const auto& p : fp[0]) {
    poly << QPointF(p.u + 0.5, p.v + 0.5);
    centre += QPointF(p.u + 0.5, p.v + 0.5);
  }
  centre /= poly.size();
  int inside = 0, darker = 0, tick_green = 0;
  for (int y = 0; y < img.height(); ++y) {
    for (int x = 0; x < img.width(); ++x) {
      const QPointF q(x + 0.5, y + 0.5);
      if (!poly.containsPoint(q, Qt::OddEvenFill)) {
        continue;
      }
      const QColor c(img.pixel(x, y));
      ++inside;
      // Brown is the red floor darkened and yellowed: less red than the floor, more green
      // than blue, not one of the pure overlay colours.
      darker += (c.red() < floor.red() - 25 && c.red() > 60 && c.green() > c.blue() + 8) ? 1 : 0;
      const double d = std::hypot(q.x() - centre.x(), q.y() - centre.y());
      tick_green += (d < 30.0 && (img.pixel(x, y) & 0xffffff) == (qRgb(0, 220, 90) & 0xffffff));
    }
  }
  ASSERT_GT(inside, 500);
  EXPECT_LT(darker, inside / 20) << darker << " of " << inside << " pixels turned brown";
  EXPECT_GT(tick_green, 30) << "no tick in the footprint";
}

TEST(VideoView, LostLinkShowsTheBanner) {
  Rig r;
  VideoView view(&r.vm);
  view.resize(800, 600);
  view.show();
  const QRgb banner_line = qRgb(255, 200, 0);
  EXPECT_EQ(countColour(view.grab().toImage().convertToFormat(QImage::Format_RGB32), banner_line),
            0);
  r.t_s += 3.0;  // no heartbeat, no frame
  r.vm.tick();
  EXPECT_EQ(r.vm.linkState(), LinkState::lost);
  const QImage img = view.grab().toImage().convertToFormat(QImage::Format_RGB32);
  EXPECT_GT(countColour(img, banner_line), 400);  // the banner's underline across the view
  EXPECT_TRUE(r.vm.bannerText().contains("lost"));
}

TEST(VideoView, ALongNoticeGetsABoxAsTallAsItsLines) {
  Rig r;
  VideoView view(&r.vm);
  view.resize(640, 480);  // scale 1, no black bars: the floor colour everywhere
  view.show();
  r.vm.showNotice(
      "The robot refused the goal: something is in the way of the footprint at that point, "
      "so click on free floor a little nearer, or turn the final heading with Shift + Page Up "
      "or Shift + Page Down and press Enter again.");
  const QImage img = view.grab().toImage().convertToFormat(QImage::Format_RGB32);
  QRect box;   // the notice's dark box (black at 210/255 over the floor)
  QRect text;  // its white letters
  for (int y = 0; y < img.height(); ++y) {
    for (int x = 0; x < img.width(); ++x) {
      const QColor c(img.pixel(x, y));
      if (c.red() < 40 && c.green() < 40 && c.blue() < 40) {
        box |= QRect(x, y, 1, 1);
      } else if (c.red() > 250 && c.green() > 250 && c.blue() > 250) {
        text |= QRect(x, y, 1, 1);
      }
    }
  }
  ASSERT_FALSE(text.isEmpty());
  EXPECT_GT(text.height(), 2 * QFontMetrics(view.font()).height());  // it wraps
  EXPECT_TRUE(box.contains(text)) << "text " << text.top() << ".." << text.bottom() << ", box "
                                  << box.top() << ".." << box.bottom();
  EXPECT_LE(box.bottom(), img.height() - 1);
}

TEST(MainWindow, KeysSwitchModesAndProduceCommands) {
  Rig r;
  MainWindow w(&r.vm);
  w.show();
  EXPECT_TRUE(w.windowTitle().startsWith("ClickGo"));
  EXPECT_EQ(r.vm.mode(), Mode::click);
  QSignalSpy vel(&r.vm, &ConsoleViewModel::velocityCommand);
  QSignalSpy ctl(&r.vm, &ConsoleViewModel::controlCommand);
  QWidget* target = w.videoView();

  sendKey(target, QEvent::KeyPress, Qt::Key_Up);
  EXPECT_EQ(r.vm.mode(), Mode::joystick);
  EXPECT_TRUE(w.modeButton()->text().contains("JOYSTICK"));
  ASSERT_GE(vel.count(), 1);
  auto v = vel.last().at(0).value<transport::CmdVelocity>();
  EXPECT_GT(v.v_mps, 0.0);
  EXPECT_DOUBLE_EQ(v.w_radps, 0.0);
  EXPECT_TRUE(v.deadman);
  // X11 auto-repeat: release+press pairs marked auto-repeat must not stop the robot.
  for (int i = 0; i < 5; ++i) {
    sendKey(target, QEvent::KeyRelease, Qt::Key_Up, true);
    sendKey(target, QEvent::KeyPress, Qt::Key_Up, true);
  }
  for (const auto& args : vel) {
    EXPECT_TRUE(args.at(0).value<transport::CmdVelocity>().deadman);
  }
  sendKey(target, QEvent::KeyPress, Qt::Key_A);  // W/A/S/D too: add a left turn
  v = vel.last().at(0).value<transport::CmdVelocity>();
  EXPECT_GT(v.w_radps, 0.0);
  sendKey(target, QEvent::KeyRelease, Qt::Key_A);
  sendKey(target, QEvent::KeyRelease, Qt::Key_Up);
  v = vel.last().at(0).value<transport::CmdVelocity>();
  EXPECT_DOUBLE_EQ(v.v_mps, 0.0);
  EXPECT_DOUBLE_EQ(v.w_radps, 0.0);
  EXPECT_FALSE(v.deadman);

  ctl.clear();
  sendKey(target, QEvent::KeyPress, Qt::Key_Tab);
  sendKey(target, QEvent::KeyRelease, Qt::Key_Tab);
  EXPECT_EQ(r.vm.mode(), Mode::click);
  EXPECT_TRUE(w.modeButton()->text().contains("CLICK"));
  sendKey(target, QEvent::KeyPress, Qt::Key_Space);
  sendKey(target, QEvent::KeyPress, Qt::Key_Escape);
  sendKey(target, QEvent::KeyPress, Qt::Key_PageDown);
  std::vector<transport::CmdControl> got;
  for (const auto& args : ctl) {
    got.push_back(args.at(0).value<transport::CmdControl>());
  }
  ASSERT_EQ(got.size(), 4u);
  EXPECT_EQ(got[0].command, transport::CmdControl::Command::set_mode);
  EXPECT_EQ(got[0].mode, "click");
  EXPECT_EQ(got[1].command, transport::CmdControl::Command::stop);
  EXPECT_EQ(got[2].command, transport::CmdControl::Command::cancel);
  EXPECT_EQ(got[3].command, transport::CmdControl::Command::set_joints);
  EXPECT_DOUBLE_EQ(got[3].joints_deg.at("tilt"), r.robot.joints_deg.at("tilt") + 5.0);
}

TEST(MainWindow, LosingFocusWhileDrivingSendsTheZeroCommand) {
  Rig r;
  MainWindow w(&r.vm);
  w.show();
  QSignalSpy vel(&r.vm, &ConsoleViewModel::velocityCommand);
  sendKey(w.videoView(), QEvent::KeyPress, Qt::Key_Down);
  ASSERT_GE(vel.count(), 1);
  EXPECT_LT(vel.last().at(0).value<transport::CmdVelocity>().v_mps, 0.0);
  r.vm.releaseAllKeys();  // what the window does on deactivation
  const auto z = vel.last().at(0).value<transport::CmdVelocity>();
  EXPECT_DOUBLE_EQ(z.v_mps, 0.0);
  EXPECT_FALSE(z.deadman);
}

TEST(MainWindow, StatusShowsASubMillisecondRoundTrip) {
  Rig r;
  MainWindow w(&r.vm);
  r.vm.onHeartbeat(true, 0.00035, 0.0);  // loopback: 0.35 ms
  EXPECT_TRUE(w.linkText().contains("round trip 0.4 ms")) << w.linkText().toStdString();
  r.vm.onHeartbeat(true, 0.00002, 0.0);
  // "<" is escaped for the rich-text label, so it shows instead of starting a tag.
  EXPECT_TRUE(w.linkText().contains("round trip &lt; 0.1 ms")) << w.linkText().toStdString();
}

TEST(MainWindow, ShiftArrowsMoveTheFloorCursorAndEnterSendsTheGoal) {
  Rig r;
  MainWindow w(&r.vm);
  w.resize(1280, 800);
  w.show();
  QSignalSpy goals(&r.vm, &ConsoleViewModel::goalCommand);
  QSignalSpy vel(&r.vm, &ConsoleViewModel::velocityCommand);
  QWidget* target = w.videoView();
  auto key = [&](QEvent::Type type, int k, Qt::KeyboardModifiers m, bool repeat = false) {
    sendKey(target, type, k, m, repeat);
  };
  key(QEvent::KeyPress, Qt::Key_Up, Qt::ShiftModifier);  // shows the cursor 1.5 m ahead
  key(QEvent::KeyRelease, Qt::Key_Up, Qt::ShiftModifier);
  ASSERT_TRUE(r.vm.floorCursor());
  for (int i = 0; i < 4; ++i) {  // auto-repeat moves it on: 4 x 10 cm ahead
    key(QEvent::KeyPress, Qt::Key_Up, Qt::ShiftModifier, i > 0);
  }
  key(QEvent::KeyRelease, Qt::Key_Up, Qt::ShiftModifier);
  key(QEvent::KeyPress, Qt::Key_Left, Qt::ShiftModifier);
  key(QEvent::KeyRelease, Qt::Key_Left, Qt::ShiftModifier);
  EXPECT_NEAR(r.vm.floorCursor()->x(), 1.9, 1e-9);
  EXPECT_NEAR(r.vm.floorCursor()->y(), 0.1, 1e-9);
  EXPECT_EQ(r.vm.mode(), Mode::click);
  EXPECT_EQ(vel.count(), 0);  // Shift + arrows never drive
  // The cursor is drawn: a white ring, and the green footprint at the cursor.
  const QImage img = target->grab().toImage().convertToFormat(QImage::Format_RGB32);
  EXPECT_GT(countColour(img, qRgb(0, 220, 90)), 50);
  key(QEvent::KeyPress, Qt::Key_Return, Qt::NoModifier);
  key(QEvent::KeyRelease, Qt::Key_Return, Qt::NoModifier);
  ASSERT_EQ(goals.count(), 1);
  const auto g = goals.at(0).at(0).value<transport::CmdGoal>();
  const core::Pixel px = r.pixelOf(1.9, 0.1);
  EXPECT_NEAR(g.u_px, px.u, 1e-6);
  EXPECT_NEAR(g.v_px, px.v, 1e-6);
  EXPECT_FALSE(r.vm.floorCursor());
  // Enter again without a cursor shows it, and sends nothing.
  key(QEvent::KeyPress, Qt::Key_Enter, Qt::KeypadModifier);
  EXPECT_EQ(goals.count(), 1);
  EXPECT_TRUE(r.vm.floorCursor());
  // Plain arrows still drive and take the cursor away.
  key(QEvent::KeyPress, Qt::Key_Up, Qt::NoModifier);
  EXPECT_EQ(r.vm.mode(), Mode::joystick);
  EXPECT_FALSE(r.vm.floorCursor());
  ASSERT_GE(vel.count(), 1);
  EXPECT_GT(vel.last().at(0).value<transport::CmdVelocity>().v_mps, 0.0);
  // Released with Shift now down: it still stops.
  key(QEvent::KeyRelease, Qt::Key_Up, Qt::ShiftModifier);
  EXPECT_FALSE(vel.last().at(0).value<transport::CmdVelocity>().deadman);
  EXPECT_DOUBLE_EQ(vel.last().at(0).value<transport::CmdVelocity>().v_mps, 0.0);
}

TEST(MainWindow, LastRobotIsSavedAndPreferredNextTime) {
  {
    QSettings s;
    s.remove("console/last_robot");
  }
  {
    Rig r;  // connected to webot-1
    MainWindow w(&r.vm);
    w.show();
    w.close();  // saves the settings
  }
  double t = 50.0;
  ConsoleViewModel vm([&t] { return t; });
  MainWindow w(&vm);
  w.restoreSettings();
  EXPECT_EQ(vm.preferredRobot(), "webot-1");
  QSignalSpy connect_to(&vm, &ConsoleViewModel::connectRobot);
  transport::RobotAnnouncement a;
  a.robot_id = "other";
  vm.onRobotAnnounced(a);
  a.robot_id = "webot-1";
  t += 0.5;
  vm.onRobotAnnounced(a);
  ASSERT_EQ(connect_to.count(), 1);
  EXPECT_EQ(connect_to.at(0).at(0).toString(), "webot-1");
  QSettings().remove("console/last_robot");
}

TEST(VideoView, PointerAtRestLeavesTheKeyboardCursorAlone) {
  Rig r;
  VideoView view(&r.vm);
  view.resize(640, 480);
  view.show();
  const core::Pixel a = r.pixelOf(2.0, 0.3);
  const QPoint at(static_cast<int>(std::lround(a.u)), static_cast<int>(std::lround(a.v)));
  sendMouse(&view, QEvent::MouseMove, at);
  ASSERT_TRUE(r.vm.moveFloorCursor(0, 0));
  sendMouse(&view, QEvent::MouseMove, at);  // synthetic: the pointer did not move
  EXPECT_TRUE(r.vm.floorCursor());
  sendMouse(&view, QEvent::MouseMove, at + QPoint(3, 0));  // a real move: the pointer leads
  EXPECT_FALSE(r.vm.floorCursor());
  EXPECT_TRUE(r.vm.hover().active);
}

TEST(MainWindow, ShiftPageUpDownTurnTheFloorCursorAndEnterSendsThatHeading) {
  Rig r;
  MainWindow w(&r.vm);
  w.resize(1280, 800);
  w.show();
  QSignalSpy goals(&r.vm, &ConsoleViewModel::goalCommand);
  QSignalSpy ctl(&r.vm, &ConsoleViewModel::controlCommand);
  VideoView* view = w.videoView();
  auto key = [&](QEvent::Type type, int k, Qt::KeyboardModifiers m, bool repeat = false) {
    sendKey(view, type, k, m, repeat);
  };
  auto press = [&](int k, Qt::KeyboardModifiers m) {
    key(QEvent::KeyPress, k, m);
    key(QEvent::KeyRelease, k, m);
  };
  press(Qt::Key_Up, Qt::ShiftModifier);  // the cursor, 1.5 m ahead, keeping the heading
  ASSERT_TRUE(r.vm.floorCursor());
  EXPECT_FALSE(view->previewLabelText().contains("Final heading"));
  const QImage before = view->grab().toImage().convertToFormat(QImage::Format_RGB32);
  for (int i = 0; i < 3; ++i) {
    press(Qt::Key_PageUp, Qt::ShiftModifier);  // 15 deg left each
  }
  key(QEvent::KeyPress, Qt::Key_PageUp, Qt::ShiftModifier, true);  // auto-repeat: no step
  EXPECT_DOUBLE_EQ(r.vm.floorCursorTurnDeg(), 45.0);
  press(Qt::Key_PageDown, Qt::ShiftModifier);  // 15 deg back to the right
  EXPECT_DOUBLE_EQ(r.vm.floorCursorTurnDeg(), 30.0);
  for (const auto& args : ctl) {  // Shift + Page Up / Down never tilt the camera
    EXPECT_NE(args.at(0).value<transport::CmdControl>().command,
              transport::CmdControl::Command::set_joints);
  }
  // The label says it in words; the drag's green arrow is drawn along the heading.
  const QString label = view->previewLabelText();
  EXPECT_TRUE(label.contains(QString::fromUtf8("Press Enter to drive here")))
      << label.toStdString();
  EXPECT_TRUE(label.contains(QString::fromUtf8("Final heading: turned 30° left")))
      << label.toStdString();
  const auto o = r.vm.videoOverlays();
  ASSERT_FALSE(o.drag_arrow.empty());
  const QImage img = view->grab().toImage().convertToFormat(QImage::Format_RGB32);
  const FrameLayout l = view->layout();
  const auto& shaft = o.drag_arrow[0];
  ASSERT_GE(shaft.size(), 2u);
  const core::Pixel tip = frameToWidget(l, shaft.back());  // its point, beyond the footprint
  auto greenNear = [](const QImage& im, const core::Pixel& at) {
    int n = 0;
    for (int dy = -3; dy <= 3; ++dy) {
      for (int dx = -3; dx <= 3; ++dx) {
        const int x = static_cast<int>(std::lround(at.u)) + dx;
        const int y = static_cast<int>(std::lround(at.v)) + dy;
        n += im.valid(x, y) && (im.pixel(x, y) & 0xffffff) == (qRgb(0, 220, 90) & 0xffffff);
      }
    }
    return n;
  };
  EXPECT_GT(greenNear(img, tip), 3) << "no heading arrow drawn at its tip";
  EXPECT_EQ(greenNear(before, tip), 0) << "green there before the turn: the test sees nothing";
  // Enter: the goal at the cursor, with that final heading (the robot faces 0 here).
  press(Qt::Key_Return, Qt::NoModifier);
  ASSERT_EQ(goals.count(), 1);
  const auto g = goals.at(0).at(0).value<transport::CmdGoal>();
  EXPECT_TRUE(g.has_heading);
  EXPECT_NEAR(g.heading_rad, core::degToRad(30.0), 1e-9);
  const core::Pixel px = r.pixelOf(1.5, 0.0);
  EXPECT_NEAR(g.u_px, px.u, 1e-6);
  EXPECT_NEAR(g.v_px, px.v, 1e-6);
  // A sent goal and Esc reset it: the next cursor keeps the heading.
  press(Qt::Key_Up, Qt::ShiftModifier);
  EXPECT_DOUBLE_EQ(r.vm.floorCursorTurnDeg(), 0.0);
  press(Qt::Key_PageDown, Qt::ShiftModifier);
  EXPECT_DOUBLE_EQ(r.vm.floorCursorTurnDeg(), -15.0);
  EXPECT_TRUE(view->previewLabelText().contains(QString::fromUtf8("turned 15° right")));
  press(Qt::Key_Escape, Qt::NoModifier);
  EXPECT_FALSE(r.vm.floorCursor());
  press(Qt::Key_Up, Qt::ShiftModifier);
  EXPECT_DOUBLE_EQ(r.vm.floorCursorTurnDeg(), 0.0);
  EXPECT_TRUE(r.vm.videoOverlays().drag_arrow.empty());
  // Page Up alone still tilts the camera, and does not turn the cursor.
  ctl.clear();
  press(Qt::Key_PageUp, Qt::NoModifier);
  ASSERT_EQ(ctl.count(), 1);
  EXPECT_EQ(ctl.at(0).at(0).value<transport::CmdControl>().command,
            transport::CmdControl::Command::set_joints);
  EXPECT_DOUBLE_EQ(r.vm.floorCursorTurnDeg(), 0.0);
}

TEST(MainWindow, LongNavigationReasonWrapsAndStaysWholeInASmallWindow) {
  Rig r;
  MainWindow w(&r.vm);
  w.resize(1024, 700);
  w.show();
  auto s = test::drivingStatus(core::NavState::navigating);
  s.goal_id = 7;
  s.distance_left_m = 1.4;
  s.reason =
      "slowing down: an obstacle 0.6 m ahead on the left, replanning around it towards the "
      "goal (see /var/log/clickgo/navigation_state_machine_replanning.jsonl)";
  r.vm.onNavStatus(s);
  r.vm.showNotice("Goal sent: 1.4 m ahead, 0.0 m to the left.");
  QApplication::processEvents();
  ASSERT_EQ(w.size(), QSize(1024, 700));
  QLabel* label = w.navLabel();
  EXPECT_GE(label->font().pointSizeF(), 13.0);
  // The text is whole: every word of the reason is in it (break chances are invisible).
  QTextDocument doc;
  doc.setHtml(label->text());
  const QString shown = doc.toPlainText().remove(QChar(0x200B));
  EXPECT_TRUE(shown.contains("Driving to the goal, 1.4 m left")) << shown.toStdString();
  EXPECT_TRUE(shown.contains(QString::fromStdString(s.reason))) << shown.toStdString();
  // It wraps: tall enough for all its lines at its width, no token wider than the label.
  EXPECT_TRUE(label->wordWrap());
  EXPECT_GE(label->height(), label->heightForWidth(label->width()));
  EXPECT_GT(label->height(), 3 * label->fontMetrics().height());  // several lines
  EXPECT_LE(label->minimumSizeHint().width(), label->width());
  // And on screen: nothing of it clipped by the box, the panel or the window.
  EXPECT_EQ(label->visibleRegion().boundingRect(), label->rect());
  const QRect in_window(label->mapTo(&w, QPoint(0, 0)), label->size());
  EXPECT_TRUE(w.rect().contains(in_window));
}
