// One console drives, the others watch: the view-model's control state, what it sends and
// holds back, the words it says; and which announcer of a robot the console believes.
#include <gtest/gtest.h>

#include <QApplication>
#include <QKeyEvent>
#include <QLabel>
#include <QPushButton>
#include <QSignalSpy>
#include <QTextDocument>
#include <string>
#include <vector>

#include "clickgo/console/main_window.hpp"
#include "clickgo/console/robot_trust.hpp"
#include "clickgo/console/status_text.hpp"
#include "clickgo/console/video_view.hpp"
#include "console_test_util.hpp"

using namespace clickgo;
using namespace clickgo::console;
using clickgo::console::test::Rig;
using Command = transport::CmdControl::Command;

namespace {

std::vector<Command> commandsOf(const QSignalSpy& spy) {
  std::vector<Command> out;
  for (const auto& args : spy) {
    out.push_back(args.at(0).value<transport::CmdControl>().command);
  }
  return out;
}

int countOf(const QSignalSpy& spy, Command c) {
  int n = 0;
  for (Command x : commandsOf(spy)) {
    n += x == c ? 1 : 0;
  }
  return n;
}

QString plain(const QString& rich) {
  QTextDocument doc;
  doc.setHtml(rich);
  return doc.toPlainText().remove(QChar(0x200B));
}

/// A rig whose robot says another console ("op1@desk") is driving.
void watch(Rig& r, core::NavState state = core::NavState::idle) {
  r.vm.onNavStatus(test::statusWith(test::kOther, "op1@desk", state));
}

}  // namespace

TEST(Control, DrivingWatchingAndFreeInWords) {
  Rig r;
  EXPECT_EQ(r.vm.controlState(), ControlState::driving);
  EXPECT_TRUE(r.vm.driving());
  EXPECT_EQ(r.vm.controlText(), "You are driving");
  watch(r);
  EXPECT_EQ(r.vm.controlState(), ControlState::watching);
  EXPECT_EQ(r.vm.controlText(), QString::fromUtf8("Watching — op1@desk is driving"));
  EXPECT_TRUE(r.vm.lastNotice().contains("op1@desk took control"));
  r.vm.onNavStatus(test::statusWith("", ""));
  EXPECT_EQ(r.vm.controlState(), ControlState::free);
  EXPECT_EQ(r.vm.controlText(), "Nobody is driving");
  // The same name on another participant is another console: the participant decides.
  r.vm.onNavStatus(test::statusWith(test::kOther, "me@desk"));
  EXPECT_EQ(r.vm.controlState(), ControlState::watching);
}

TEST(Control, UnknownUntilTheRobotsStatusAndOwnParticipantAreKnown) {
  double t = 50.0;
  ConsoleViewModel vm([&t] { return t; });
  vm.onConnected("webot-1");
  EXPECT_EQ(vm.controlState(), ControlState::unknown);
  EXPECT_TRUE(vm.controlText().contains("Waiting"));
  vm.onNavStatus(test::drivingStatus());
  EXPECT_EQ(vm.controlState(), ControlState::unknown);  // whose participant is kSelf?
  vm.setOwnParticipant("other-robot", test::kSelf);     // a robot left meanwhile: ignored
  EXPECT_EQ(vm.controlState(), ControlState::unknown);
  vm.setOwnParticipant("webot-1", test::kSelf);
  EXPECT_EQ(vm.controlState(), ControlState::driving);
}

TEST(Control, TakesControlByItselfOnceWhenNobodyDrives) {
  double t = 50.0;
  ConsoleViewModel vm([&t] { return t; });
  QSignalSpy ctl(&vm, &ConsoleViewModel::controlCommand);
  vm.onConnected("webot-1");
  vm.setOwnParticipant("webot-1", test::kSelf);
  vm.onNavStatus(test::statusWith("", ""));
  vm.tick();
  EXPECT_EQ(ctl.count(), 0) << "not before the link is up";
  vm.onHeartbeat(true, 0.003, 0.0);
  vm.tick();
  ASSERT_EQ(ctl.count(), 1);
  EXPECT_EQ(commandsOf(ctl)[0], Command::take_control);
  // Still free a while later (the grant not there yet, or refused): no second request.
  for (int i = 0; i < 20; ++i) {
    t += 0.1;
    vm.onHeartbeat(false, 0, 0);
    vm.onNavStatus(test::statusWith("", ""));
    vm.tick();
  }
  EXPECT_EQ(ctl.count(), 1);
  // Granted.
  vm.onNavStatus(test::drivingStatus());
  EXPECT_EQ(vm.controlText(), "You are driving");
  EXPECT_TRUE(vm.lastNotice().contains("You are driving webot-1"));
}

TEST(Control, DoesNotTakeControlByItselfFromAnotherConsole) {
  double t = 50.0;
  ConsoleViewModel vm([&t] { return t; });
  QSignalSpy ctl(&vm, &ConsoleViewModel::controlCommand);
  vm.onConnected("webot-1");
  vm.setOwnParticipant("webot-1", test::kSelf);
  vm.onHeartbeat(true, 0.003, 0.0);
  vm.onNavStatus(test::statusWith(test::kOther, "op1@desk"));
  vm.tick();
  EXPECT_EQ(ctl.count(), 0);
  // op1 quits: the robot is free, but this console only watched; it does not grab it.
  t += 1.0;
  vm.onHeartbeat(false, 0, 0);
  vm.onNavStatus(test::statusWith("", ""));
  vm.tick();
  EXPECT_EQ(ctl.count(), 0);
  EXPECT_EQ(vm.controlText(), "Nobody is driving");
  // A new connection decides again.
  vm.onConnected("webot-2");
  vm.setOwnParticipant("webot-2", test::kSelf);
  vm.onHeartbeat(true, 0.003, 0.0);
  vm.onNavStatus(test::statusWith("", ""));
  EXPECT_EQ(countOf(ctl, Command::take_control), 1);
}

TEST(Control, WhileWatchingClicksAndKeysSendNothingButStopDoes) {
  Rig r;
  watch(r, core::NavState::navigating);
  QSignalSpy goals(&r.vm, &ConsoleViewModel::goalCommand);
  QSignalSpy vel(&r.vm, &ConsoleViewModel::velocityCommand);
  QSignalSpy ctl(&r.vm, &ConsoleViewModel::controlCommand);
  // The preview still works.
  r.vm.hoverAt(r.pixelOf(2.0, 0.0));
  EXPECT_TRUE(r.vm.hover().active);
  EXPECT_TRUE(r.vm.videoOverlays().hover_ok);
  // A click says how to drive and sends nothing.
  EXPECT_FALSE(r.vm.clickAt(r.pixelOf(2.0, 0.0)));
  EXPECT_EQ(r.vm.lastNotice(), "You are watching: press Take control to drive.");
  r.vm.pressAt(r.pixelOf(2.0, 0.0));
  EXPECT_FALSE(r.vm.releaseAt(r.pixelOf(2.0, 0.5)));
  // The floor cursor can be shown and moved, but Enter sends nothing.
  ASSERT_TRUE(r.vm.moveFloorCursor(0, 0));
  EXPECT_FALSE(r.vm.sendFloorCursorGoal());
  EXPECT_TRUE(r.vm.lastNotice().contains("You are watching"));
  // Drive keys, Tab, camera tilt and Esc: nothing either.
  r.vm.keyPressed(DriveKey::forward);
  EXPECT_TRUE(r.vm.lastNotice().contains("You are watching"));
  for (int i = 0; i < 5; ++i) {
    r.advance(0.05);
  }
  r.vm.keyReleased(DriveKey::forward);
  r.vm.toggleMode();
  EXPECT_EQ(r.vm.mode(), Mode::click);
  r.vm.lookDown(+1);
  r.vm.escape();
  r.vm.cancelGoal();
  r.vm.setGamepad(true, 0.0, 1.0);
  r.advance(0.05);
  EXPECT_EQ(goals.count(), 0);
  EXPECT_EQ(vel.count(), 0);
  EXPECT_EQ(ctl.count(), 0);
  // Stop always works, for everyone.
  r.vm.stop();
  ASSERT_EQ(ctl.count(), 1);
  EXPECT_EQ(commandsOf(ctl)[0], Command::stop);
  EXPECT_EQ(vel.count(), 0);  // a zero velocity would only be refused
}

TEST(Control, TakeControlSendsItAndThenTheConsoleDrives) {
  Rig r;
  watch(r);
  QSignalSpy ctl(&r.vm, &ConsoleViewModel::controlCommand);
  QSignalSpy goals(&r.vm, &ConsoleViewModel::goalCommand);
  r.vm.takeControl();
  ASSERT_EQ(ctl.count(), 1);
  EXPECT_EQ(commandsOf(ctl)[0], Command::take_control);
  EXPECT_TRUE(r.vm.lastNotice().contains("Asking the robot for control"));
  // Refused while op1's link is up: the words name who drives.
  r.vm.onNavStatus([] {
    auto s = test::statusWith(test::kOther, "op1@desk");
    s.refusal = "in_control_elsewhere";
    return s;
  }());
  EXPECT_TRUE(r.vm.lastNotice().startsWith("op1@desk is driving:"))
      << r.vm.lastNotice().toStdString();
  // Granted later (op1's link lost).
  r.vm.takeControl();
  r.vm.onNavStatus(test::drivingStatus());
  EXPECT_TRUE(r.vm.driving());
  EXPECT_TRUE(r.vm.clickAt(r.pixelOf(2.0, 0.0)));
  EXPECT_EQ(goals.count(), 1);
  // Already driving: the button does nothing.
  ctl.clear();
  r.vm.takeControl();
  EXPECT_EQ(ctl.count(), 0);
}

TEST(Control, GainingControlBringsTheRobotToTheShownMode) {
  Rig r;
  watch(r);
  r.vm.setMode(Mode::joystick);  // shown here (restored settings), not sent while watching
  QSignalSpy ctl(&r.vm, &ConsoleViewModel::controlCommand);
  auto s = test::drivingStatus();
  s.mode = core::ControlMode::click;
  r.vm.onNavStatus(s);
  ASSERT_EQ(ctl.count(), 1);
  const auto c = ctl.at(0).at(0).value<transport::CmdControl>();
  EXPECT_EQ(c.command, Command::set_mode);
  EXPECT_EQ(c.mode, "joystick");
}

TEST(Control, LosingControlDropsHeldKeys) {
  Rig r;
  QSignalSpy vel(&r.vm, &ConsoleViewModel::velocityCommand);
  r.vm.keyPressed(DriveKey::forward);
  ASSERT_GE(vel.count(), 1);
  watch(r);  // op1 took over (this console's link was lost)
  EXPECT_FALSE(r.vm.drive().active());
  const int n = vel.count();
  for (int i = 0; i < 10; ++i) {
    r.advance(0.05);
  }
  EXPECT_EQ(vel.count(), n);
  EXPECT_TRUE(r.vm.lastNotice().contains("op1@desk took control: you are watching now"));
}

TEST(Control, ReleasesControlOnQuitAndOnARobotSwitchFirst) {
  Rig r;
  std::vector<std::string> events;  // in the order the bridge would get them
  QObject::connect(&r.vm, &ConsoleViewModel::controlCommand, [&](const transport::CmdControl& c) {
    events.push_back(c.command == Command::release_control ? "release" : "control");
  });
  QObject::connect(&r.vm, &ConsoleViewModel::velocityCommand,
                   [&](const transport::CmdVelocity&) { events.push_back("velocity"); });
  QObject::connect(&r.vm, &ConsoleViewModel::connectRobot,
                   [&](const QString& id) { events.push_back("connect " + id.toStdString()); });
  r.vm.keyPressed(DriveKey::forward);
  events.clear();
  // Quit: release_control, then nothing more from the view-model (the bridge sends the zero).
  r.vm.releaseControl();
  r.vm.releaseAllKeys();
  ASSERT_EQ(events, std::vector<std::string>{"release"});
  r.vm.releaseControl();  // once
  EXPECT_EQ(events.size(), 1u);
  // A robot switch while driving: release_control goes to the old robot first.
  Rig s;
  events.clear();
  QObject::connect(&s.vm, &ConsoleViewModel::controlCommand, [&](const transport::CmdControl& c) {
    events.push_back(c.command == Command::release_control ? "release" : "control");
  });
  QObject::connect(&s.vm, &ConsoleViewModel::connectRobot,
                   [&](const QString& id) { events.push_back("connect " + id.toStdString()); });
  s.vm.selectRobot("webot-2");
  EXPECT_EQ(events, (std::vector<std::string>{"release", "connect webot-2"}));
  // Watching: nothing to release.
  Rig w;
  watch(w);
  QSignalSpy ctl(&w.vm, &ConsoleViewModel::controlCommand);
  w.vm.releaseControl();
  EXPECT_EQ(ctl.count(), 0);
}

TEST(Control, RefusalsInPlainWordsOnlyForThisConsolesCommands) {
  Rig r;
  auto refused = [&](const std::string& code) {
    auto s = test::drivingStatus();
    s.goal_id = 9;
    s.refusal = code;
    return s;
  };
  r.vm.showNotice("-");
  r.vm.onNavStatus(refused("future_stamp"));
  EXPECT_EQ(r.vm.lastNotice(), "-") << "this console sent nothing: another console's refusal";
  r.vm.onNavStatus(test::drivingStatus());
  r.vm.stop();
  r.vm.onNavStatus(refused("future_stamp"));
  EXPECT_TRUE(r.vm.lastNotice().startsWith("This computer's clock is ahead of the robot's"))
      << r.vm.lastNotice().toStdString();
  r.vm.onNavStatus(test::drivingStatus());
  r.vm.stop();
  r.vm.onNavStatus(refused("on_obstacle"));  // a goal's geometric refusal, as before
  EXPECT_TRUE(r.vm.lastNotice().startsWith("The robot refused the goal:"));
  r.t_s += 5.0;  // long after the last command
  r.vm.showNotice("-");
  r.vm.onNavStatus(test::drivingStatus());
  r.vm.onNavStatus(refused("rate_limited"));
  EXPECT_EQ(r.vm.lastNotice(), "-");
}

TEST(Control, ARefusalNamingAConsoleIsShownOnThatConsoleOnly) {
  Rig r;
  auto refused = [&](const std::string& participant) {
    auto s = test::drivingStatus();
    s.goal_id = 9;
    s.refusal = "not_in_control";
    s.refused_participant = participant;
    return s;
  };
  r.vm.stop();  // this console has just sent something: the timing rule would show it
  r.vm.showNotice("-");
  r.vm.onNavStatus(refused(test::kOther));
  EXPECT_EQ(r.vm.lastNotice(), "-") << "another console's refusal, named as such";
  r.vm.onNavStatus(test::drivingStatus());
  r.t_s += 5.0;  // long after the last command: the agent says whose it was
  r.vm.onNavStatus(refused(test::kSelf));
  EXPECT_NE(r.vm.lastNotice(), "-");
}

TEST(Control, EveryCommandRefusalHasWords) {
  using core::CommandRefusal;
  for (CommandRefusal c :
       {CommandRefusal::invalid_message, CommandRefusal::stale_command,
        CommandRefusal::future_stamp, CommandRefusal::duplicate, CommandRefusal::not_in_control,
        CommandRefusal::in_control_elsewhere, CommandRefusal::rate_limited}) {
    const QString w = commandRefusalWords(c, "op1");
    EXPECT_FALSE(w.contains('_')) << w.toStdString();  // words, not the code
    EXPECT_GT(w.size(), 30) << core::commandRefusalCode(c);
  }
  EXPECT_TRUE(commandRefusalWords(CommandRefusal::in_control_elsewhere, "op1")
                  .startsWith("op1 is driving: "));
  EXPECT_TRUE(
      commandRefusalWords(CommandRefusal::not_in_control, "op1").startsWith("op1 is driving: "));
  EXPECT_TRUE(commandRefusalWords(CommandRefusal::not_in_control, "").contains("Take control"));
}

TEST(Control, IgnoredSamplesAreSaidForAWhile) {
  Rig r;
  EXPECT_TRUE(r.vm.ignoredText().isEmpty());
  r.vm.onIgnoredSamples("video", "webot-1", 3);
  EXPECT_EQ(r.vm.ignoredText(), "Ignoring video from another program in robot webot-1's group");
  r.vm.onIgnoredSamples("nav_status", "webot-1", 1);
  EXPECT_EQ(r.vm.ignoredText(),
            "Ignoring navigation status and video from another program in robot webot-1's group");
  r.vm.onIgnoredSamples("scan", "another-robot", 1);  // not the robot shown: not said
  EXPECT_FALSE(r.vm.ignoredText().contains("lidar"));
  r.t_s += 7.0;
  EXPECT_TRUE(r.vm.ignoredText().isEmpty());
}

TEST(RobotTrust, CommonNameOfBothSubjectForms) {
  EXPECT_EQ(subjectCommonName("CN=webot_1,O=ClickGo"), "webot_1");
  EXPECT_EQ(subjectCommonName("/O=ClickGo/CN=webot_1"), "webot_1");
  EXPECT_EQ(subjectCommonName("O=ClickGo, cn = webot_1 "), "webot_1");
  EXPECT_EQ(subjectCommonName("CN=a\\,b,O=x"), "a,b");
  EXPECT_EQ(subjectCommonName("O=CN=webot_1"), std::nullopt);  // an O that looks like a CN
  EXPECT_EQ(subjectCommonName("CN=a,CN=b"), std::nullopt);
  EXPECT_EQ(subjectCommonName(""), std::nullopt);
  EXPECT_EQ(subjectCommonName("O=ClickGo"), std::nullopt);
}

TEST(RobotTrust, TheFirstAnnouncerKeepsTheRobotWhileItLives) {
  RobotAnnouncers book;
  const transport::Sender p{"p", ""};
  const transport::Sender q{"q", ""};
  transport::RobotAnnouncement a;
  a.robot_id = "webot_1";
  a.name = "first";
  EXPECT_EQ(book.onAnnouncement(a, p), RobotAnnouncers::Verdict::accepted);
  EXPECT_EQ(book.onAnnouncement(a, p), RobotAnnouncers::Verdict::accepted);
  EXPECT_EQ(book.onAnnouncement(a, q), RobotAnnouncers::Verdict::duplicate);
  EXPECT_TRUE(book.firstRefusal("webot_1", "q"));
  EXPECT_FALSE(book.firstRefusal("webot_1", "q"));  // warned once
  EXPECT_EQ(book.announcer("webot_1"), "p");
  EXPECT_EQ(book.onWriterGone(q), std::vector<std::string>{});
  EXPECT_EQ(book.announcer("webot_1"), "p");
  // p's writer is lost (stopped, killed, or frozen past its lease): still the one believed...
  EXPECT_EQ(book.onWriterGone(p), std::vector<std::string>{"webot_1"});
  EXPECT_EQ(book.announcer("webot_1"), "p");
  // ... and when it speaks again it is back, announcement and all (it is written only once).
  const auto back = book.revive("webot_1", "p");
  ASSERT_TRUE(back);
  EXPECT_EQ(back->name, "first");
  EXPECT_FALSE(book.revive("webot_1", "p"));  // alive already
  EXPECT_FALSE(book.revive("webot_1", "q"));
  // Gone for good and restarted as another participant: the new one is believed.
  book.onInstanceGone("webot_1");
  EXPECT_EQ(book.onAnnouncement(a, q), RobotAnnouncers::Verdict::accepted);
  EXPECT_EQ(book.announcer("webot_1"), "q");
  EXPECT_EQ(book.onAnnouncement(a, p), RobotAnnouncers::Verdict::duplicate);
}

TEST(RobotTrust, WithSecurityOnlyTheRobotsOwnCertificateAnnounces) {
  RobotAnnouncers book(true);
  transport::RobotAnnouncement one;
  one.robot_id = "webot_1";
  transport::RobotAnnouncement two;
  two.robot_id = "webot_2";
  EXPECT_EQ(book.onAnnouncement(one, {"p", ""}), RobotAnnouncers::Verdict::bad_certificate);
  EXPECT_EQ(book.onAnnouncement(one, {"p", "CN=op1,O=ClickGo"}),
            RobotAnnouncers::Verdict::bad_certificate);
  EXPECT_EQ(book.onAnnouncement(one, {"p", "CN=webot_2,O=ClickGo"}),
            RobotAnnouncers::Verdict::bad_certificate);
  EXPECT_EQ(book.announcer("webot_1"), std::nullopt);
  EXPECT_EQ(book.onAnnouncement(one, {"r", "CN=webot_1,O=ClickGo"}),
            RobotAnnouncers::Verdict::accepted);
  EXPECT_EQ(book.onAnnouncement(two, {"s", "/O=ClickGo/CN=webot_2"}),
            RobotAnnouncers::Verdict::accepted);
  EXPECT_EQ(book.announcer("webot_1"), "r");
}

TEST(ControlWindow, TheWindowSaysWhoDrivesAndTakeControlAsksForIt) {
  Rig r;
  MainWindow w(&r.vm);
  w.resize(1280, 800);
  w.show();
  QApplication::processEvents();
  QPushButton* take = w.takeControlButton();
  ASSERT_NE(take, nullptr);
  EXPECT_TRUE(take->text().contains("Ctrl+T"));
  EXPECT_TRUE(plain(w.controlLabel()->text()).startsWith("You are driving"));
  EXPECT_FALSE(take->isEnabled());
  {
    QSignalSpy none(&r.vm, &ConsoleViewModel::controlCommand);
    QKeyEvent ctrl_t(QEvent::KeyPress, Qt::Key_T, Qt::ControlModifier);
    QApplication::sendEvent(w.videoView(), &ctrl_t);
    EXPECT_EQ(none.count(), 0);  // driving already
  }
  watch(r);
  QApplication::processEvents();
  EXPECT_TRUE(plain(w.controlLabel()->text())
                  .contains(QString::fromUtf8("Watching — op1@desk is driving")));
  EXPECT_TRUE(plain(w.controlLabel()->text()).contains("Take control"));
  EXPECT_TRUE(take->isEnabled());
  // The hover label of a watcher does not promise a drive.
  r.vm.hoverAt(r.pixelOf(2.0, 0.0));
  EXPECT_TRUE(w.videoView()->previewLabelText().contains("press Take control to drive"));
  QSignalSpy ctl(&r.vm, &ConsoleViewModel::controlCommand);
  QSignalSpy vel(&r.vm, &ConsoleViewModel::velocityCommand);
  // Keys through the real window: Up drives nothing and says why; Space still stops.
  QKeyEvent up(QEvent::KeyPress, Qt::Key_Up, Qt::NoModifier);
  QApplication::sendEvent(w.videoView(), &up);
  QKeyEvent up_release(QEvent::KeyRelease, Qt::Key_Up, Qt::NoModifier);
  QApplication::sendEvent(w.videoView(), &up_release);
  EXPECT_EQ(vel.count(), 0);
  EXPECT_TRUE(r.vm.lastNotice().contains("You are watching: press Take control to drive"));
  QKeyEvent space(QEvent::KeyPress, Qt::Key_Space, Qt::NoModifier);
  QApplication::sendEvent(w.videoView(), &space);
  ASSERT_EQ(ctl.count(), 1);
  EXPECT_EQ(commandsOf(ctl)[0], Command::stop);
  take->click();
  ASSERT_EQ(ctl.count(), 2);
  EXPECT_EQ(commandsOf(ctl)[1], Command::take_control);
  // Ctrl+T through the window's key handling does the same (once per press).
  QKeyEvent ctrl_t(QEvent::KeyPress, Qt::Key_T, Qt::ControlModifier);
  QApplication::sendEvent(w.videoView(), &ctrl_t);
  QKeyEvent ctrl_t_repeat(QEvent::KeyPress, Qt::Key_T, Qt::ControlModifier, QString(), true);
  QApplication::sendEvent(w.videoView(), &ctrl_t_repeat);
  ASSERT_EQ(ctl.count(), 3);
  EXPECT_EQ(commandsOf(ctl)[2], Command::take_control);
  // Nobody driving: the button stays.
  r.vm.onNavStatus(test::statusWith("", ""));
  QApplication::processEvents();
  EXPECT_TRUE(plain(w.controlLabel()->text()).startsWith("Nobody is driving"));
  EXPECT_TRUE(take->isEnabled());
  // Samples of another program: said in the status box.
  EXPECT_FALSE(w.ignoredLabel()->isVisible());
  r.vm.onIgnoredSamples("video", "webot-1", 4);
  QApplication::processEvents();
  EXPECT_TRUE(w.ignoredLabel()->isVisible());
  EXPECT_EQ(plain(w.ignoredLabel()->text()),
            "Ignoring video from another program in robot webot-1's group");
}
