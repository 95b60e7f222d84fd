#include "clickgo/console/dds_bridge.hpp"

#include <unistd.h>

#include <QImage>
#include <QThread>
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
    node.reset();
  }
};

DdsBridge::DdsBridge(BridgeOptions options, ClockFn clock, QObject* parent)
    : QObject(parent),
      options_(std::move(options)),
      clock_(clock ? std::move(clock) : ClockFn(transport::wireNow_s)),
      hb_(makeConsoleId()) {
  registerConsoleMetaTypes();
}

DdsBridge::~DdsBridge() {
  shutdown();
}

void DdsBridge::start() {
  try {
    transport::NodeOptions o;
    o.domain_id = options_.domain_id;
    o.security_dir = options_.security_dir;
    o.loopback_only = options_.loopback_only;
    o.participant_name = hb_.id() + "-discovery";
    discovery_node_ = std::make_unique<transport::Node>(o);
    transport::ReaderCallbacks<transport::RobotAnnouncement> cb;
    cb.on_data = [this](const transport::RobotAnnouncement& a) { emit robotAnnounced(a); };
    cb.on_instance_gone = [this](const std::string& id) {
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
  std::lock_guard<std::mutex> lock(mutex_);
  pending_frame_.reset();
  hb_.reset();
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
  try {
    transport::NodeOptions o;
    o.domain_id = options_.domain_id;
    o.security_dir = options_.security_dir;
    o.loopback_only = options_.loopback_only;
    o.robot_id = id;
    o.participant_name = hb_.id();
    link->node = std::make_unique<transport::Node>(o);
    auto& n = *link->node;
    auto live = [this, gen] { return generation_.load() == gen; };

    transport::ReaderCallbacks<transport::VideoFrame> video;
    video.on_data = [this, live](const transport::VideoFrame& f) {
      if (!live()) {
        return;
      }
      bool post = false;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        pending_frame_ = f;  // keep only the newest frame
        pending_receive_s_ = clock_();
        post = !decode_posted_;
        decode_posted_ = true;
      }
      if (post) {
        QMetaObject::invokeMethod(this, "decodePending", Qt::QueuedConnection);
      }
    };
    link->video = n.createReader<transport::VideoFrame>(std::move(video));

    transport::ReaderCallbacks<transport::RobotDescription> desc;
    desc.on_data = [this, live](const transport::RobotDescription& d) {
      if (live()) {
        emit robotDescription(d);
      }
    };
    link->description = n.createReader<transport::RobotDescription>(std::move(desc));

    transport::ReaderCallbacks<transport::Odometry> odo;
    odo.on_data = [this, live](const transport::Odometry& m) {
      if (live()) {
        emit odometry(m);
      }
    };
    link->odometry = n.createReader<transport::Odometry>(std::move(odo));

    transport::ReaderCallbacks<transport::Scan> sc;
    sc.on_data = [this, live](const transport::Scan& m) {
      if (live()) {
        emit scan(m);
      }
    };
    link->scan = n.createReader<transport::Scan>(std::move(sc));

    transport::ReaderCallbacks<transport::NavStatus> ns;
    ns.on_data = [this, live](const transport::NavStatus& m) {
      if (live()) {
        emit navStatus(m);
      }
    };
    link->nav_status = n.createReader<transport::NavStatus>(std::move(ns));

    transport::ReaderCallbacks<transport::Path> pa;
    pa.on_data = [this, live](const transport::Path& m) {
      if (live()) {
        emit path(m);
      }
    };
    link->path = n.createReader<transport::Path>(std::move(pa));

    transport::ReaderCallbacks<transport::Heartbeat> hb;
    hb.on_data = [this, live, id](const transport::Heartbeat& m) {
      if (!live() || m.sender_id.rfind("console-", 0) == 0) {
        return;  // another console on the same robot, or ourselves
      }
      std::optional<LinkSample> s;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        s = hb_.onReceive(m, clock_());
      }
      emit heartbeat(s.has_value(), s ? hb_.sync().rttS() : 0.0, s ? hb_.sync().offsetS() : 0.0);
    };
    link->heartbeat_in = n.createReader<transport::Heartbeat>(std::move(hb));
    link->heartbeat_out = n.createWriter<transport::Heartbeat>();
    link->cmd_velocity = n.createWriter<transport::CmdVelocity>();
    link->cmd_goal = n.createWriter<transport::CmdGoal>();
    link->cmd_control = n.createWriter<transport::CmdControl>();
  } catch (const std::exception& e) {
    emit error(tr("Cannot connect to robot %1: %2").arg(robot_id).arg(e.what()));
    return;
  }
  link_ = std::move(link);
  emit connected(robot_id);
}

void DdsBridge::decodePending() {
  std::optional<transport::VideoFrame> f;
  double receive_s = 0.0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    f.swap(pending_frame_);
    receive_s = pending_receive_s_;
    decode_posted_ = false;
  }
  if (!f) {
    return;
  }
  ShownFrame out;
  QImage img = QImage::fromData(f->jpeg.data(), static_cast<int>(f->jpeg.size()), "JPG");
  if (img.isNull()) {
    emit error(tr("A video frame could not be decoded (frame %1).").arg(f->frame_id));
    return;
  }
  if (img.format() != QImage::Format_RGB32) {
    img = img.convertToFormat(QImage::Format_RGB32);
  }
  out.image = std::move(img);
  f->jpeg.clear();
  f->jpeg.shrink_to_fit();
  if (f->width_px <= 0 || f->height_px <= 0) {
    f->width_px = out.image.width();
    f->height_px = out.image.height();
  }
  out.meta = std::move(*f);
  out.receive_s = receive_s;
  out.decoded_s = clock_();
  emit frame(out);
}

void DdsBridge::sendHeartbeat() {
  if (!link_ || !link_->heartbeat_out) {
    return;
  }
  transport::Heartbeat hb;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    hb = hb_.makeHeartbeat(clock_());
  }
  link_->heartbeat_out->write(hb);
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
