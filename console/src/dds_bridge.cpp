#include "clickgo/console/dds_bridge.hpp"

#include <unistd.h>

#include <QImage>
#include <QThread>
#include <algorithm>
#include <chrono>
#include <random>

#include "clickgo/transport/node.hpp"

namespace clickgo::console {

namespace {

std::string makeConsoleId() {
  std::random_device rd;
  return "console-" + std::to_string(::getpid()) + "-" + std::to_string(rd() % 100000);
}
}  // namespace

/// The entities of one robot's partition.
struct DdsBridge::RobotLink {
  std::string robot_id;
  std::unique_ptr<transport::Node> node;
  std::unique_ptr<transport::Reader<transport::VideoFrame>> video;
  std::unique_ptr<transport::Reader<transport::RobotDescription>> description;
  std::unique_ptr<transport::Reader<transport::Odometry>> odometry;
  std::unique_ptr<transport::Reader<transport::Scan>> scan;
  std::unique_ptr<transport::Reader<transport::NavStatus>> nav_status;
  std::unique_ptr<transport::Reader<transport::Path>> path;
  std::unique_ptr<transport::Reader<transport::Heartbeat>> heartbeat_in;
  std::unique_ptr<transport::Writer<transport::Heartbeat>> heartbeat_out;
  std::unique_ptr<transport::Writer<transport::CmdVelocity>> cmd_velocity;
  std::unique_ptr<transport::Writer<transport::CmdGoal>> cmd_goal;
  std::unique_ptr<transport::Writer<transport::CmdControl>> cmd_control;
  std::unique_ptr<transport::Writer<transport::LinkReport>> link_report;

  ~RobotLink() {
    // Entities first, then the participant.
    video.reset();
    description.reset();
    odometry.reset();
    scan.reset();
    nav_status.reset();
    path.reset();
    heartbeat_in.reset();
    heartbeat_out.reset();
    cmd_velocity.reset();
    cmd_goal.reset();
    cmd_control.reset();
    link_report.reset();
    node.reset();
  }
};

DdsBridge::DdsBridge(BridgeOptions options, ClockFn clock, QObject* parent)
    : QObject(parent),
      options_(std::move(options)),
      clock_(clock ? std::move(clock) : ClockFn(transport::wireNow_s)),
      participant_name_(makeConsoleId()),
      hb_(options_.console_name),
      announcers_(!options_.security_dir.empty()) {
  registerConsoleMetaTypes();
  ignored_reported_s_.fill(-1e300);
}

DdsBridge::~DdsBridge() {
  shutdown();
}

std::string DdsBridge::robotParticipantId() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return own_participant_;
}

std::uint64_t DdsBridge::ignoredCount(transport::TopicId topic) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return ignored_.at(static_cast<std::size_t>(topic));
}

void DdsBridge::onAnnouncement(const transport::RobotAnnouncement& a,
                               const transport::Sender& sender) {
  RobotAnnouncers::Verdict v;
  bool warn = false;
  std::optional<std::string> first;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    v = announcers_.onAnnouncement(a, sender);
    if (v != RobotAnnouncers::Verdict::accepted) {
      warn = announcers_.firstRefusal(a.robot_id, sender.participant);
      first = announcers_.announcer(a.robot_id);
    }
  }
  const QString id = QString::fromStdString(a.robot_id);
  switch (v) {
    case RobotAnnouncers::Verdict::accepted: {
      emit robotAnnounced(a);
      // The connected robot's description, if its node was heard before this announcement.
      std::optional<transport::RobotDescription> d;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        const auto it = pending_descriptions_.find(sender.participant);
        if (it != pending_descriptions_.end() && link_robot_id_ == a.robot_id) {
          d = std::move(it->second);
          pending_descriptions_.erase(it);
        }
      }
      if (d) {
        emit robotDescription(*d);
      }
      return;
    }
    case RobotAnnouncers::Verdict::duplicate:
      if (warn) {
        emit error(tr("Two programs say they are robot %1: the console keeps the first one and "
                      "ignores the other.")
                       .arg(id));
      }
      return;
    case RobotAnnouncers::Verdict::bad_certificate:
      if (warn) {
        emit error(
            tr("A program says it is robot %1 without robot %1's certificate: ignored.").arg(id));
      }
      return;
  }
}

void DdsBridge::start() {
  try {
    transport::NodeOptions o;
    o.domain_id = options_.domain_id;
    o.security_dir = options_.security_dir;
    o.loopback_only = options_.loopback_only;
    o.link = options_.link;
    o.participant_name = participant_name_ + "-discovery";
    discovery_node_ = std::make_unique<transport::Node>(o);
    transport::ReaderCallbacks<transport::RobotAnnouncement> cb;
    cb.on_sample = [this](const transport::RobotAnnouncement& a, const transport::Sender& s) {
      onAnnouncement(a, s);
    };
    cb.on_writer_gone = [this](const transport::Sender& s) {
      std::vector<std::string> gone;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        gone = announcers_.onWriterGone(s);
      }
      for (const auto& id : gone) {
        emit robotGone(QString::fromStdString(id));
      }
    };
    cb.on_instance_gone = [this](const std::string& id) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        announcers_.onInstanceGone(id);
      }
      emit robotGone(QString::fromStdString(id));
    };
    robots_reader_ = discovery_node_->createReader<transport::RobotAnnouncement>(std::move(cb));
  } catch (const std::exception& e) {
    emit error(tr("Cannot join DDS domain %1: %2").arg(options_.domain_id).arg(e.what()));
  }
  heartbeat_timer_ = std::make_unique<QTimer>();
  heartbeat_timer_->setInterval(static_cast<int>(options_.heartbeat_period_s * 1000.0));
  connect(heartbeat_timer_.get(), &QTimer::timeout, this, &DdsBridge::sendHeartbeat);
  heartbeat_timer_->start();
  if (!options_.robot_id.empty()) {
    connectRobot(QString::fromStdString(options_.robot_id));
  }
}

void DdsBridge::disconnectRobot() {
  ++generation_;
  if (link_ && link_->cmd_velocity) {
    transport::CmdVelocity zero;
    zero.stamp_s = clock_();
    zero.deadman = false;
    link_->cmd_velocity->write(zero);
  }
  link_.reset();
  video_.reset();  // the readers are gone: nothing pushes any more
  std::lock_guard<std::mutex> lock(mutex_);
  hb_.reset();
  own_participant_.clear();
  link_robot_id_.clear();
  robot_heard_s_ = -1.0;
  pending_descriptions_.clear();
  ignored_.fill(0);
  ignored_reported_s_.fill(-1e300);
}

bool DdsBridge::fromRobot(transport::TopicId topic, const std::string& robot_id,
                          const transport::Sender& sender,
                          const transport::RobotDescription* pending) {
  const auto t = static_cast<std::size_t>(topic);
  std::uint64_t total = 0;
  std::optional<transport::RobotAnnouncement> back;
  bool report = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto robot = announcers_.announcer(robot_id);
    if (!robot) {
      if (pending != nullptr) {
        // The robot's node may be heard before its announcement: keep what it sends only
        // once (its description), to be passed on if the announcer turns out to be it.
        if (pending_descriptions_.size() >= kPendingKept) {
          pending_descriptions_.clear();
        }
        pending_descriptions_[sender.participant] = *pending;
      }
      return false;  // not announced (yet): nobody to believe
    }
    if (sender.participant == *robot) {
      back = announcers_.revive(robot_id, sender.participant);
    } else if (sender.participant == own_participant_) {
      return false;  // our own heartbeats come back to us
    } else {
      total = ++ignored_.at(t);
      // Other consoles' heartbeats are ignored but not worth a word.
      const double now = clock_();
      report = topic != transport::TopicId::heartbeat &&
               now - ignored_reported_s_.at(t) >= options_.ignored_report_period_s;
      if (report) {
        ignored_reported_s_.at(t) = now;
      }
    }
  }
  if (back) {
    emit robotAnnounced(*back);  // it had been given up for gone (frozen a while): back
  }
  if (total == 0) {
    return true;  // the robot's
  }
  if (report) {
    const std::string name = transport::topicName(topic);
    const auto slash = name.find('/');
    emit ignoredSamples(
        QString::fromStdString(slash == std::string::npos ? name : name.substr(slash + 1)),
        QString::fromStdString(robot_id), static_cast<quint64>(total));
  }
  return false;
}

void DdsBridge::connectRobot(const QString& robot_id) {
  const std::string id = robot_id.toStdString();
  if (link_ && link_->robot_id == id) {
    return;
  }
  disconnectRobot();
  const std::uint64_t gen = generation_.load();
  auto link = std::make_unique<RobotLink>();
  link->robot_id = id;
  using transport::TopicId;
  try {
    transport::NodeOptions o;
    o.domain_id = options_.domain_id;
    o.security_dir = options_.security_dir;
    o.loopback_only = options_.loopback_only;
    o.link = options_.link;
    o.robot_id = id;
    o.participant_name = participant_name_;
    link->node = std::make_unique<transport::Node>(o);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      own_participant_ = link->node->participantId();
      link_robot_id_ = id;
    }
    auto& n = *link->node;
    // A sample counts when this link is still the current one and the robot wrote it.
    auto take = [this, gen, id](TopicId topic, const transport::Sender& s) {
      return generation_.load() == gen && fromRobot(topic, id, s);
    };

    transport::ReaderCallbacks<transport::VideoFrame> video;
    video.on_sample = [this, take](const transport::VideoFrame& f, const transport::Sender& s) {
      if (!take(TopicId::video, s)) {
        return;
      }
      std::optional<double> offset;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (hb_.sync().valid()) {
          offset = hb_.sync().offsetS();
        }
      }
      if (video_.push(f, clock_(), offset)) {
        QMetaObject::invokeMethod(this, "decodePending", Qt::QueuedConnection);
      }
    };
    link->video = n.createReader<transport::VideoFrame>(std::move(video));

    transport::ReaderCallbacks<transport::RobotDescription> desc;
    desc.on_sample = [this, gen, id](const transport::RobotDescription& d,
                                     const transport::Sender& s) {
      if (generation_.load() == gen && fromRobot(TopicId::robot_description, id, s, &d)) {
        emit robotDescription(d);
      }
    };
    link->description = n.createReader<transport::RobotDescription>(std::move(desc));

    transport::ReaderCallbacks<transport::Odometry> odo;
    odo.on_sample = [this, take](const transport::Odometry& m, const transport::Sender& s) {
      if (take(TopicId::odometry, s)) {
        emit odometry(m);
      }
    };
    link->odometry = n.createReader<transport::Odometry>(std::move(odo));

    transport::ReaderCallbacks<transport::Scan> sc;
    sc.on_sample = [this, take](const transport::Scan& m, const transport::Sender& s) {
      if (take(TopicId::scan, s)) {
        emit scan(m);
      }
    };
    link->scan = n.createReader<transport::Scan>(std::move(sc));

    transport::ReaderCallbacks<transport::NavStatus> ns;
    ns.on_sample = [this, take](const transport::NavStatus& m, const transport::Sender& s) {
      if (take(TopicId::nav_status, s)) {
        emit navStatus(m);
      }
    };
    link->nav_status = n.createReader<transport::NavStatus>(std::move(ns));

    transport::ReaderCallbacks<transport::Path> pa;
    pa.on_sample = [this, take](const transport::Path& m, const transport::Sender& s) {
      if (take(TopicId::path, s)) {
        emit path(m);
      }
    };
    link->path = n.createReader<transport::Path>(std::move(pa));

    transport::ReaderCallbacks<transport::Heartbeat> hb;
    hb.on_sample = [this, take](const transport::Heartbeat& m, const transport::Sender& s) {
      if (!take(TopicId::heartbeat, s)) {
        return;
      }
      std::optional<transport::LinkSample> sample;
      double rtt = 0.0;
      double offset = 0.0;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        robot_heard_s_ = clock_();
        // The robot sends one heartbeat per console it hears; only the ones answering ours
        // are about our link (the others echo another console's stamps).
        if (!hb_.answersOurs(m)) {
          return;
        }
        sample = hb_.onReceive(m, clock_());
        rtt = hb_.sync().rttS();
        offset = hb_.sync().offsetS();
      }
      emit heartbeat(sample.has_value(), sample ? rtt : 0.0, sample ? offset : 0.0);
    };
    link->heartbeat_in = n.createReader<transport::Heartbeat>(std::move(hb));
    link->heartbeat_out = n.createWriter<transport::Heartbeat>();
    link->cmd_velocity = n.createWriter<transport::CmdVelocity>();
    link->cmd_goal = n.createWriter<transport::CmdGoal>();
    link->cmd_control = n.createWriter<transport::CmdControl>();
    link->link_report = n.createWriter<transport::LinkReport>();
  } catch (const std::exception& e) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      own_participant_.clear();
      link_robot_id_.clear();
    }
    emit error(tr("Cannot connect to robot %1: %2").arg(robot_id).arg(e.what()));
    return;
  }
  const QString participant = QString::fromStdString(link->node->participantId());
  link_ = std::move(link);
  emit connected(robot_id);
  emit ownParticipant(robot_id, participant);
}

void DdsBridge::decodePending() {
  std::string why;
  auto shown = video_.decode(clock_(), &why);
  if (!why.empty()) {
    // Said once a second at most: a lost H.264 picture spoils the ones up to the next
    // keyframe, which the next link report asks for.
    const double now = clock_();
    if (now - last_decode_error_s_ >= 1.0) {
      last_decode_error_s_ = now;
      emit error(tr("A video picture could not be decoded (%1).").arg(QString::fromStdString(why)));
    }
  }
  if (shown) {
    emit frame(*shown);
  }
}

void DdsBridge::relinkIfDeaf() {
  const transport::LinkProfile& p = options_.link;
  if (!link_ || p.transport != transport::LinkTransport::tcp || p.tcp.listen_port != 0) {
    return;
  }
  double heard = -1.0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    heard = robot_heard_s_;
  }
  const double now = clock_();
  if (heard < 0.0 || now - heard < options_.relink_after_s ||
      now - last_relink_s_ < options_.relink_period_s) {
    return;
  }
  last_relink_s_ = now;
  const QString id = QString::fromStdString(link_->robot_id);
  emit error(tr("No word from robot %1 for %2 s: connecting to it again.")
                 .arg(id)
                 .arg(now - heard, 0, 'f', 0));
  disconnectRobot();
  connectRobot(id);
  std::lock_guard<std::mutex> lock(mutex_);
  if (robot_heard_s_ < 0.0) {
    robot_heard_s_ = heard;  // still silent: try again after relink_period_s
  }
}

void DdsBridge::sendHeartbeat() {
  relinkIfDeaf();
  if (!link_ || !link_->heartbeat_out) {
    return;
  }
  transport::Heartbeat hb;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    hb = hb_.makeHeartbeat(clock_());
  }
  link_->heartbeat_out->write(hb);
  double rtt_s = -1.0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (hb_.sync().valid()) {
      rtt_s = hb_.sync().rttS();
    }
  }
  if (const auto report = video_.report(clock_(), rtt_s); report && link_->link_report) {
    link_->link_report->write(*report);
  }
}

void DdsBridge::sendGoal(const transport::CmdGoal& goal) {
  if (link_ && link_->cmd_goal) {
    link_->cmd_goal->write(goal);
  }
}

void DdsBridge::sendVelocity(const transport::CmdVelocity& cmd) {
  if (link_ && link_->cmd_velocity) {
    link_->cmd_velocity->write(cmd);
  }
}

void DdsBridge::sendControl(const transport::CmdControl& cmd) {
  if (link_ && link_->cmd_control) {
    link_->cmd_control->write(cmd);
  }
}

void DdsBridge::shutdown() {
  heartbeat_timer_.reset();
  disconnectRobot();
  robots_reader_.reset();
  discovery_node_.reset();
}

// ---------------------------------------------------------------- Threaded

DdsBridge::Threaded::Threaded(BridgeOptions options, ClockFn clock)
    : thread_(std::make_unique<QThread>()),
      bridge_(new DdsBridge(std::move(options), std::move(clock))) {
  thread_->setObjectName("clickgo-dds-bridge");
  bridge_->moveToThread(thread_.get());
  QObject::connect(thread_.get(), &QThread::started, bridge_, &DdsBridge::start);
}

DdsBridge::Threaded::~Threaded() {
  stop();
}

void DdsBridge::Threaded::start() {
  thread_->start();
}

void DdsBridge::Threaded::stop() {
  if (bridge_ == nullptr) {
    return;
  }
  if (thread_->isRunning()) {
    QMetaObject::invokeMethod(bridge_, "shutdown", Qt::BlockingQueuedConnection);
    thread_->quit();
    thread_->wait();
  }
  delete bridge_;  // its thread has ended (or never ran)
  bridge_ = nullptr;
}

}  // namespace clickgo::console
