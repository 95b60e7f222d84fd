// The bridge believes only the robot: real Fast DDS participants on a private domain. P
// announces the robot and publishes its streams; Q, another program in the same partition,
// publishes video, navigation status and heartbeats that copy the console's stamps. None of
// Q's samples reach the GUI, and the GUI is told about them; P's all do. With DDS Security
// (scripts/dds-certs.sh) an announcement counts only with the robot's own certificate.
#include <gtest/gtest.h>
#include <unistd.h>

#include <QBuffer>
#include <QCoreApplication>
#include <QImage>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <thread>
#include <vector>

#include "clickgo/console/dds_bridge.hpp"
#include "clickgo/console/robot_trust.hpp"
#include "clickgo/core/robot_config.hpp"
#include "clickgo/transport/node.hpp"

using namespace clickgo;
using namespace clickgo::console;

namespace {

/// Domains 20..49 belong to these tests (the console process test has 50..99).
int privateDomain(int offset) {
  return 20 + static_cast<int>((::getpid() + offset) % 30);
}

std::vector<std::uint8_t> smallJpeg() {
  QImage img(64, 48, QImage::Format_RGB32);
  img.fill(QColor(90, 120, 150));
  QByteArray bytes;
  QBuffer buffer(&bytes);
  buffer.open(QIODevice::WriteOnly);
  img.save(&buffer, "JPG");
  return {bytes.begin(), bytes.end()};
}

/// Runs the GUI thread's event loop until pred holds (the bridge's signals are queued here).
bool spinUntil(const std::function<bool()>& pred, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end) {
    QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
    if (pred()) {
      return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return pred();
}

/// A program in the robot's partition: writes video, status and heartbeats, and answers the
/// console's heartbeats (with its clock `clock_shift_s` off, so its answers can be told).
struct Publisher {
  transport::Node node;
  std::unique_ptr<transport::Writer<transport::VideoFrame>> video;
  std::unique_ptr<transport::Writer<transport::NavStatus>> status;
  std::unique_ptr<transport::Writer<transport::Heartbeat>> hb_out;
  std::unique_ptr<transport::Reader<transport::Heartbeat>> hb_in;
  std::unique_ptr<transport::Writer<transport::RobotAnnouncement>> announce;
  std::uint64_t id_base;
  double clock_shift_s;
  std::atomic<std::uint64_t> seq{0};

  Publisher(int domain, const std::string& robot_id, const std::string& name,
            std::uint64_t id_base_, double clock_shift, const std::string& security_dir = "")
      : node([&] {
          transport::NodeOptions o;
          o.domain_id = domain;
          o.robot_id = robot_id;
          o.participant_name = name;
          o.loopback_only = true;
          o.security_dir = security_dir;
          return o;
        }()),
        id_base(id_base_),
        clock_shift_s(clock_shift) {
    video = node.createWriter<transport::VideoFrame>();
    status = node.createWriter<transport::NavStatus>();
    hb_out = node.createWriter<transport::Heartbeat>();
    transport::ReaderCallbacks<transport::Heartbeat> cb;
    const std::string self = node.participantId();
    cb.on_sample = [this, self, robot_id](const transport::Heartbeat& m,
                                          const transport::Sender& s) {
      if (s.participant == self || m.sender_id == robot_id) {
        return;  // our own, or the other program's
      }
      transport::Heartbeat echo;
      echo.sender_id = robot_id;
      echo.seq = id_base + ++seq;
      const double now = transport::wireNow_s() + clock_shift_s;
      echo.send_stamp_s = now;
      echo.echo_seq = m.seq;
      echo.echo_send_stamp_s = m.send_stamp_s;
      echo.echo_receive_stamp_s = now;
      hb_out->write(echo);
    };
    hb_in = node.createReader<transport::Heartbeat>(std::move(cb));
  }

  void publish(std::uint64_t i, const std::vector<std::uint8_t>& jpeg) {
    transport::VideoFrame f;
    f.frame_id = id_base + i;
    f.stamp_s = transport::wireNow_s();
    f.width_px = 64;
    f.height_px = 48;
    f.data = jpeg;
    video->write(f);
    transport::NavStatus s;
    s.stamp_s = f.stamp_s;
    s.goal_id = id_base + i;
    s.state = core::NavState::navigating;
    status->write(s);
  }
};

/// What the bridge handed to the GUI thread.
struct Received {
  std::vector<std::uint64_t> frames;
  std::vector<std::uint64_t> statuses;
  std::vector<double> offsets;  ///< of heartbeat samples
  int heartbeats = 0;
  std::vector<std::pair<QString, quint64>> ignored;  ///< (topic, total) reports
  std::vector<QString> errors;
  std::vector<QString> announced;
  QString participant;

  void attach(DdsBridge* b, QObject* ctx) {
    QObject::connect(b, &DdsBridge::frame, ctx,
                     [this](const ShownFrame& f) { frames.push_back(f.meta.frame_id); });
    QObject::connect(b, &DdsBridge::navStatus, ctx,
                     [this](const transport::NavStatus& s) { statuses.push_back(s.goal_id); });
    QObject::connect(b, &DdsBridge::heartbeat, ctx, [this](bool has, double, double offset) {
      ++heartbeats;
      if (has) {
        offsets.push_back(offset);
      }
    });
    QObject::connect(b, &DdsBridge::ignoredSamples, ctx,
                     [this](const QString& topic, const QString&, quint64 total) {
                       ignored.emplace_back(topic, total);
                     });
    QObject::connect(b, &DdsBridge::error, ctx, [this](const QString& e) { errors.push_back(e); });
    QObject::connect(b, &DdsBridge::robotAnnounced, ctx,
                     [this](const transport::RobotAnnouncement& a) {
                       announced.push_back(QString::fromStdString(a.robot_id));
                     });
    QObject::connect(b, &DdsBridge::ownParticipant, ctx,
                     [this](const QString&, const QString& p) { participant = p; });
  }
  int reportsOf(const QString& topic) const {
    int n = 0;
    for (const auto& r : ignored) {
      n += r.first == topic ? 1 : 0;
    }
    return n;
  }
};

constexpr std::uint64_t kRobotIds = 1000;
constexpr std::uint64_t kRogueIds = 500000;

}  // namespace

TEST(BridgeTrust, OnlyTheAnnouncersSamplesGetThroughAndTheOthersAreReported) {
  const int domain = privateDomain(0);
  const std::string robot_id = "trust" + std::to_string(::getpid());
  Publisher robot(domain, robot_id, "robot-P", kRobotIds, 0.0);
  Publisher rogue(domain, robot_id, "rogue-Q", kRogueIds, 1000.0);  // clock 1000 s ahead
  robot.announce = robot.node.createWriter<transport::RobotAnnouncement>();
  transport::RobotAnnouncement a;
  a.robot_id = robot_id;
  a.name = "webot";
  robot.announce->write(a);

  BridgeOptions bo;
  bo.domain_id = domain;
  bo.robot_id = robot_id;
  bo.loopback_only = true;
  bo.console_name = "tester";
  bo.ignored_report_period_s = 1.0;
  DdsBridge::Threaded bridge(bo);
  QObject ctx;
  Received got;
  got.attach(bridge.bridge(), &ctx);
  bridge.start();

  ASSERT_TRUE(spinUntil([&] { return !got.announced.empty(); }, 10.0)) << "no announcement";
  const auto jpeg = smallJpeg();
  std::uint64_t i = 0;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(4);
  while (std::chrono::steady_clock::now() < end) {
    ++i;
    robot.publish(i, jpeg);
    rogue.publish(i, jpeg);
    spinUntil([] { return false; }, 0.05);
  }
  spinUntil([] { return false; }, 0.5);

  // P's samples came through...
  EXPECT_GT(got.frames.size(), 10u);
  EXPECT_GT(got.statuses.size(), 10u);
  EXPECT_FALSE(got.offsets.empty()) << "no heartbeat sample from the robot";
  // ... and none of Q's.
  for (auto f : got.frames) {
    EXPECT_LT(f, kRogueIds) << "a frame of the other program was shown";
  }
  for (auto s : got.statuses) {
    EXPECT_LT(s, kRogueIds) << "a status of the other program was passed on";
  }
  for (double o : got.offsets) {
    EXPECT_LT(std::abs(o), 1.0) << "a heartbeat answer of the other program was used";
  }
  // Counted, and reported for the robot's own streams, at most once per period.
  EXPECT_GT(bridge.bridge()->ignoredCount(transport::TopicId::video), 10u);
  EXPECT_GT(bridge.bridge()->ignoredCount(transport::TopicId::nav_status), 10u);
  EXPECT_GT(bridge.bridge()->ignoredCount(transport::TopicId::heartbeat), 5u);
  EXPECT_GE(got.reportsOf("video"), 1);
  EXPECT_LE(got.reportsOf("video"), 6);  // ~4.5 s at one report per second, not one per frame
  EXPECT_GE(got.reportsOf("nav_status"), 1);
  EXPECT_EQ(got.reportsOf("heartbeat"), 0) << "other consoles' heartbeats are not news";
  // The console's own participant, for "am I in control?".
  EXPECT_EQ(got.participant.size(), 24);
  EXPECT_EQ(got.participant.toStdString(), bridge.bridge()->robotParticipantId());
  EXPECT_NE(got.participant.toStdString(), robot.node.participantId());
  bridge.stop();
}

TEST(BridgeTrust, ASecondAnnouncerOfTheSameRobotIsIgnoredAndWarnedAbout) {
  const int domain = privateDomain(7);
  const std::string robot_id = "twin" + std::to_string(::getpid());
  Publisher robot(domain, robot_id, "robot-P", kRobotIds, 0.0);
  robot.announce = robot.node.createWriter<transport::RobotAnnouncement>();
  transport::RobotAnnouncement a;
  a.robot_id = robot_id;
  robot.announce->write(a);

  BridgeOptions bo;
  bo.domain_id = domain;
  bo.robot_id = robot_id;
  bo.loopback_only = true;
  DdsBridge::Threaded bridge(bo);
  QObject ctx;
  Received got;
  got.attach(bridge.bridge(), &ctx);
  bridge.start();
  ASSERT_TRUE(spinUntil([&] { return !got.announced.empty(); }, 10.0));

  // A second program says it is the same robot.
  Publisher twin(domain, robot_id, "robot-twin", kRogueIds, 0.0);
  twin.announce = twin.node.createWriter<transport::RobotAnnouncement>();
  twin.announce->write(a);
  ASSERT_TRUE(spinUntil([&] { return !got.errors.empty(); }, 10.0)) << "no warning";
  EXPECT_TRUE(got.errors.front().contains("Two programs say they are robot " +
                                          QString::fromStdString(robot_id)))
      << got.errors.front().toStdString();
  const auto jpeg = smallJpeg();
  for (std::uint64_t i = 1; i <= 40; ++i) {
    robot.publish(i, jpeg);
    twin.publish(i, jpeg);
    spinUntil([] { return false; }, 0.05);
  }
  spinUntil([] { return false; }, 0.5);
  EXPECT_GT(got.frames.size(), 5u);
  for (auto f : got.frames) {
    EXPECT_LT(f, kRogueIds) << "the first announcer keeps the robot";
  }
  EXPECT_GE(got.reportsOf("video"), 1);
  EXPECT_EQ(got.errors.size(), 1u) << "warned once, not per announcement";
  bridge.stop();
}

TEST(BridgeTrust, WithSecurityTheRobotsOwnCertificateAnnouncesIt) {
  if (std::system("command -v openssl > /dev/null 2>&1") != 0) {
    GTEST_SKIP() << "openssl not installed: cannot make test certificates";
  }
  const std::string robot_id = "sec" + std::to_string(::getpid());
  const auto dir = std::filesystem::temp_directory_path() / ("clickgo_console_certs_" + robot_id);
  const std::string cmd = std::string(CLICKGO_SOURCE_DIR) + "/scripts/dds-certs.sh " +
                          dir.string() + " agent:" + robot_id + " agent:" + robot_id +
                          "_other console:op1=" + robot_id + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const int domain = privateDomain(13);
  {
    // Another robot of the same CA says it is this one: it may announce (it is an agent),
    // but its certificate names the other robot.
    Publisher impostor(domain, robot_id + "_other", "robot-other", kRogueIds, 0.0,
                       (dir / (robot_id + "_other")).string());
    impostor.announce = impostor.node.createWriter<transport::RobotAnnouncement>();
    transport::RobotAnnouncement a;
    a.robot_id = robot_id;
    impostor.announce->write(a);
    Publisher robot(domain, robot_id, "robot-P", kRobotIds, 0.0, (dir / robot_id).string());
    robot.announce = robot.node.createWriter<transport::RobotAnnouncement>();

    // What subject a console sees for the robot (the form the CN parser must read).
    std::mutex m;
    std::string subject;
    transport::NodeOptions o;
    o.domain_id = domain;
    o.loopback_only = true;
    o.security_dir = (dir / "op1").string();
    transport::Node look(o);
    transport::ReaderCallbacks<transport::RobotAnnouncement> cb;
    const std::string robot_participant = robot.node.participantId();
    cb.on_sample = [&](const transport::RobotAnnouncement&, const transport::Sender& s) {
      if (s.participant == robot_participant) {
        std::lock_guard<std::mutex> lock(m);
        subject = s.subject;
      }
    };
    auto reader = look.createReader<transport::RobotAnnouncement>(cb);

    BridgeOptions bo;
    bo.domain_id = domain;
    bo.robot_id = robot_id;
    bo.loopback_only = true;
    bo.security_dir = (dir / "op1").string();
    DdsBridge::Threaded bridge(bo);
    QObject ctx;
    Received got;
    got.attach(bridge.bridge(), &ctx);
    bridge.start();
    ASSERT_TRUE(spinUntil([&] { return !got.errors.empty(); }, 15.0)) << "no warning";
    EXPECT_TRUE(got.errors.front().contains("without robot " + QString::fromStdString(robot_id) +
                                            "'s certificate"))
        << got.errors.front().toStdString();
    EXPECT_TRUE(got.announced.empty()) << "the impostor's announcement was taken";
    // The robot itself, again until taken (secure discovery of its writer may still be under
    // way on a busy machine).
    const bool taken = spinUntil(
        [&] {
          robot.announce->write(a);
          return spinUntil([&] { return !got.announced.empty(); }, 0.5);
        },
        15.0);
    EXPECT_TRUE(taken) << "the robot's announcement was not accepted with its own certificate";
    const auto jpeg = smallJpeg();
    for (std::uint64_t i = 1; i <= 20 && got.frames.empty(); ++i) {
      robot.publish(i, jpeg);
      spinUntil([] { return false; }, 0.1);
    }
    EXPECT_FALSE(got.frames.empty()) << "no video from the secured robot";
    spinUntil(
        [&] {
          std::lock_guard<std::mutex> lock(m);
          return !subject.empty();
        },
        5.0);
    {
      std::lock_guard<std::mutex> lock(m);
      std::printf("[info] subject of the robot's participant as a console sees it: \"%s\"\n",
                  subject.c_str());
      EXPECT_EQ(subjectCommonName(subject), robot_id) << subject;
    }
    bridge.stop();
  }
  std::filesystem::remove_all(dir);
}

TEST(BridgeTrust, TheRobotsDescriptionHeardBeforeItsAnnouncementIsNotLost) {
  // The description is written once (transient local): a console whose robot node hears it
  // before the discovery node hears the announcement must still show it, and only the
  // announcer's.
  const int domain = privateDomain(19);
  const std::string robot_id = "early" + std::to_string(::getpid());
  Publisher robot(domain, robot_id, "robot-P", kRobotIds, 0.0);
  Publisher rogue(domain, robot_id, "rogue-Q", kRogueIds, 0.0);
  auto describe = [&](Publisher& p, const std::string& name) {
    auto w = p.node.createWriter<transport::RobotDescription>();
    transport::RobotDescription d;
    d.robot_id = robot_id;
    d.robot = core::loadRobotConfig(std::string(CLICKGO_TEST_RESOURCE_DIR) + "/robots/webot.yaml");
    d.robot.name = name;
    w->write(d);
    return w;
  };
  auto rogue_description = describe(rogue, "rogue");
  auto robot_description = describe(robot, "robot");

  BridgeOptions bo;
  bo.domain_id = domain;
  bo.robot_id = robot_id;
  bo.loopback_only = true;
  DdsBridge::Threaded bridge(bo);
  QObject ctx;
  Received got;
  got.attach(bridge.bridge(), &ctx);
  std::vector<std::string> descriptions;
  QObject::connect(
      bridge.bridge(), &DdsBridge::robotDescription, &ctx,
      [&](const transport::RobotDescription& d) { descriptions.push_back(d.robot.name); });
  bridge.start();
  spinUntil([] { return false; }, 2.0);  // both descriptions heard, no announcement yet
  EXPECT_TRUE(descriptions.empty());
  robot.announce = robot.node.createWriter<transport::RobotAnnouncement>();
  transport::RobotAnnouncement a;
  a.robot_id = robot_id;
  robot.announce->write(a);
  ASSERT_TRUE(spinUntil([&] { return !descriptions.empty(); }, 10.0))
      << "the description heard before the announcement was lost";
  spinUntil([] { return false; }, 0.5);
  EXPECT_EQ(descriptions, std::vector<std::string>{"robot"});
  bridge.stop();
}
