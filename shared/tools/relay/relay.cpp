#include "relay.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <deque>
#include <mutex>
#include <set>
#include <stdexcept>
#include <type_traits>

#include "clickgo/transport/node.hpp"

namespace clickgo::relay {

namespace {

using namespace clickgo::transport;

double steadyNow_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// The relay's participant on the robot's side: readers of the robot's streams, writers of
/// the active console's commands. Entities go before the node (reverse order of members).
struct RobotSide {
  std::unique_ptr<Node> node;
  std::string participant;
  std::vector<std::shared_ptr<void>> readers;
  std::unique_ptr<Writer<Heartbeat>> heartbeat;
  std::unique_ptr<Writer<CmdVelocity>> velocity;
  std::unique_ptr<Writer<CmdGoal>> goal;
  std::unique_ptr<Writer<CmdControl>> control;
  std::unique_ptr<Writer<LinkReport>> report;

  ~RobotSide() {
    readers.clear();  // no callback into the relay from here on
  }
  Writer<Heartbeat>& writer(const Heartbeat*) { return *heartbeat; }
  Writer<CmdVelocity>& writer(const CmdVelocity*) { return *velocity; }
  Writer<CmdGoal>& writer(const CmdGoal*) { return *goal; }
  Writer<CmdControl>& writer(const CmdControl*) { return *control; }
  Writer<LinkReport>& writer(const LinkReport*) { return *report; }
};

template <class M>
bool isStop(const M&) {
  return false;
}
bool isStop(const CmdControl& c) {
  return c.command == CmdControl::Command::stop;
}

NodeOptions listenerOptions(const RelayOptions& o, int port, const std::string& name) {
  NodeOptions n;
  n.domain_id = o.domain_id;
  n.robot_id = o.robot_id;
  n.participant_name = name;
  n.security_dir = o.security_dir;
  n.shared_memory = false;
  n.link.transport = LinkTransport::tcp;
  n.link.tcp.listen_port = port;
  n.link.tcp.wan_address = o.wan_address;
  n.link.tls = o.tls;
  return n;
}

}  // namespace

void checkRelayOptions(const RelayOptions& o) {
  const auto bad = [](const std::string& what) { throw std::invalid_argument(what); };
  if (o.robot_id.empty()) {
    bad("--robot-id: the robot whose topics the relay forwards is required");
  }
  if (o.robot_port < 1 || o.robot_port > 65535) {
    bad("--robot-port: must be in 1..65535");
  }
  if (o.console_port < 1 || o.console_port > 65535) {
    bad("--console-port: must be in 1..65535");
  }
  if (o.console_port == o.robot_port) {
    bad("--console-port: must differ from --robot-port");
  }
  if (!(o.hold_s >= 0.0 && o.hold_s <= 3600.0)) {
    bad("--hold: must be 0..3600 s");
  }
  if (o.domain_id < 0 || o.domain_id > 232) {
    bad("--domain: must be 0..232");
  }
  if (o.tls.enabled && (o.tls.cert_file.empty() || o.tls.key_file.empty())) {
    bad("--tls-cert, --tls-key: a listening node needs both");
  }
}

class Relay::Impl {
 public:
  Impl(const RelayOptions& o, std::function<void(const RelayEvent&)> on_event)
      : options_(o), on_event_(std::move(on_event)) {
    checkRelayOptions(o);
    makeConsoleSide();
    robot_ = makeRobotSide();
    queue({"relay", "ready", ""});
  }

  ~Impl() {
    robot_.reset();  // its readers first, then its node
    console_readers_.clear();
    console_node_.reset();
  }

  void poll(double now_s) {
    std::shared_ptr<RobotSide> old;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!active_.empty() && !active_connected_ && gone_since_s_ >= 0.0 &&
          now_s - gone_since_s_ > options_.hold_s) {
        pending_.push_back({"console", "released", active_});
        active_.clear();
        remake_ = true;
      }
      if (remake_) {
        old = std::move(robot_);
      }
    }
    if (old) {
      old.reset();  // outside the lock: its callbacks take it
      std::shared_ptr<RobotSide> fresh;
      try {
        fresh = makeRobotSide();
      } catch (const std::exception& e) {
        queue({"relay", std::string("error: ") + e.what(), ""});  // tried again next poll
      }
      std::lock_guard<std::mutex> lock(mutex_);
      robot_ = std::move(fresh);
      remake_ = !robot_;
    }
    std::deque<RelayEvent> events;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      events.swap(pending_);
    }
    for (const auto& e : events) {
      if (on_event_) {
        on_event_(e);
      }
    }
  }

  RelayStats stats() const {
    RelayStats s;
    s.to_consoles = to_consoles_.load();
    s.to_robot = to_robot_.load();
    s.dropped = dropped_.load();
    std::lock_guard<std::mutex> lock(mutex_);
    s.active = !active_.empty();
    return s;
  }

 private:
  // --- consoles -> robot -----------------------------------------------------------------

  template <class M>
  void toRobot(const M& m, const Sender& from) {
    if (from.participant == console_self_) {
      return;  // the relay's own heartbeats to the consoles
    }
    std::shared_ptr<RobotSide> robot;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (active_.empty()) {
        active_ = from.participant;
        active_connected_ = true;
        gone_since_s_ = -1.0;
        pending_.push_back({"console", "active", active_});
      }
      if (from.participant == active_) {
        if (!active_connected_) {
          active_connected_ = true;  // back within hold_s: nothing changes for the agent
          gone_since_s_ = -1.0;
          pending_.push_back({"console", "active", active_});
        }
        robot = remake_ ? nullptr : robot_;
      } else if (!active_connected_) {
        // The active console is gone and another one writes: it takes the place, on a new
        // participant (the agent must see the old console leave).
        pending_.push_back({"console", "released", active_});
        active_ = from.participant;
        active_connected_ = true;
        gone_since_s_ = -1.0;
        remake_ = true;
        pending_.push_back({"console", "active", active_});
      } else if (isStop(m)) {
        robot = remake_ ? nullptr : robot_;  // stop always wins, from any console
      } else {
        ++dropped_;
        if (watchers_.insert(from.participant).second) {
          pending_.push_back({"console", "watching", from.participant});
        }
      }
    }
    if (robot && robot->writer(static_cast<const M*>(nullptr)).write(m)) {
      ++to_robot_;
    }
  }

  void consoleGone(const Sender& from) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (from.participant == active_ && active_connected_) {
      active_connected_ = false;
      gone_since_s_ = steadyNow_s();
      pending_.push_back({"console", "left", active_});
    }
    watchers_.erase(from.participant);
  }

  template <class M>
  void readFromConsoles() {
    ReaderCallbacks<M> cb;
    cb.on_sample = [this](const M& m, const Sender& from) { toRobot(m, from); };
    cb.on_writer_gone = [this](const Sender& from) {
      if (from.participant != console_self_) {
        consoleGone(from);
      }
    };
    console_readers_.push_back(std::shared_ptr<void>(console_node_->createReader<M>(cb)));
  }

  void makeConsoleSide() {
    console_node_ = std::make_unique<Node>(
        listenerOptions(options_, options_.console_port, "clickgo-relay-consoles"));
    console_self_ = console_node_->participantId();
    robots_out_ = console_node_->createWriter<RobotAnnouncement>();
    video_out_ = console_node_->createWriter<VideoFrame>();
    description_out_ = console_node_->createWriter<RobotDescription>();
    odometry_out_ = console_node_->createWriter<Odometry>();
    scan_out_ = console_node_->createWriter<Scan>();
    status_out_ = console_node_->createWriter<NavStatus>();
    path_out_ = console_node_->createWriter<Path>();
    heartbeat_out_ = console_node_->createWriter<Heartbeat>();
    readFromConsoles<Heartbeat>();
    readFromConsoles<CmdVelocity>();
    readFromConsoles<CmdGoal>();
    readFromConsoles<CmdControl>();
    readFromConsoles<LinkReport>();
  }

  // --- robot -> consoles -----------------------------------------------------------------

  /// The agent names consoles by the participant that wrote to it: the relay's. Back to the
  /// active console's own participant, which is what that console compares with.
  std::string consoleOf(const std::string& participant, const std::string& robot_side) const {
    if (participant.empty() || participant != robot_side) {
      return participant;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    return active_.empty() ? participant : active_;
  }

  template <class M>
  void forward(Writer<M>& out, const M& m, const std::string&) {
    if (out.write(m)) {
      ++to_consoles_;
    }
  }
  void forward(Writer<NavStatus>& out, const NavStatus& m, const std::string& robot_side) {
    NavStatus t = m;
    t.controller_participant = consoleOf(m.controller_participant, robot_side);
    t.refused_participant = consoleOf(m.refused_participant, robot_side);
    if (out.write(t)) {
      ++to_consoles_;
    }
  }

  template <class M>
  void readFromRobot(RobotSide* side, Writer<M>* out) {
    ReaderCallbacks<M> cb;
    const std::string self = side->participant;
    cb.on_sample = [this, out, self](const M& m, const Sender& from) {
      if (from.participant != self) {  // the relay's own heartbeats to the robot
        forward(*out, m, self);
      }
    };
    if constexpr (std::is_same_v<M, Heartbeat>) {
      cb.on_matched = [this](int writers) {
        // The relay's own heartbeat writer counts as one.
        std::lock_guard<std::mutex> lock(mutex_);
        if ((writers > 1) != robot_up_) {
          robot_up_ = writers > 1;
          pending_.push_back({"robot", robot_up_ ? "up" : "lost", ""});
        }
      };
    }
    side->readers.push_back(std::shared_ptr<void>(side->node->createReader<M>(cb)));
  }

  std::shared_ptr<RobotSide> makeRobotSide() {
    auto side = std::make_shared<RobotSide>();
    side->node = std::make_unique<Node>(
        listenerOptions(options_, options_.robot_port, "clickgo-relay-robot"));
    side->participant = side->node->participantId();
    side->heartbeat = side->node->createWriter<Heartbeat>();
    side->velocity = side->node->createWriter<CmdVelocity>();
    side->goal = side->node->createWriter<CmdGoal>();
    side->control = side->node->createWriter<CmdControl>();
    side->report = side->node->createWriter<LinkReport>();
    readFromRobot<RobotAnnouncement>(side.get(), robots_out_.get());
    readFromRobot<VideoFrame>(side.get(), video_out_.get());
    readFromRobot<RobotDescription>(side.get(), description_out_.get());
    readFromRobot<Odometry>(side.get(), odometry_out_.get());
    readFromRobot<Scan>(side.get(), scan_out_.get());
    readFromRobot<NavStatus>(side.get(), status_out_.get());
    readFromRobot<Path>(side.get(), path_out_.get());
    readFromRobot<Heartbeat>(side.get(), heartbeat_out_.get());
    return side;
  }

  void queue(const RelayEvent& e) {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_.push_back(e);
  }

  RelayOptions options_;
  std::function<void(const RelayEvent&)> on_event_;

  mutable std::mutex mutex_;
  std::string active_;  ///< participant of the active console; empty = none
  bool active_connected_ = false;
  double gone_since_s_ = -1.0;
  bool remake_ = false;  ///< poll() makes the robot side again
  std::set<std::string> watchers_;
  std::deque<RelayEvent> pending_;
  bool robot_up_ = false;
  std::atomic<std::uint64_t> to_consoles_{0}, to_robot_{0}, dropped_{0};

  // Destroyed explicitly in ~Impl: the robot side, the console readers, the console node.
  std::unique_ptr<Node> console_node_;
  std::string console_self_;
  std::unique_ptr<Writer<RobotAnnouncement>> robots_out_;
  std::unique_ptr<Writer<VideoFrame>> video_out_;
  std::unique_ptr<Writer<RobotDescription>> description_out_;
  std::unique_ptr<Writer<Odometry>> odometry_out_;
  std::unique_ptr<Writer<Scan>> scan_out_;
  std::unique_ptr<Writer<NavStatus>> status_out_;
  std::unique_ptr<Writer<Path>> path_out_;
  std::unique_ptr<Writer<Heartbeat>> heartbeat_out_;
  std::vector<std::shared_ptr<void>> console_readers_;
  std::shared_ptr<RobotSide> robot_;  ///< null while it is made again
};

Relay::Relay(const RelayOptions& options, std::function<void(const RelayEvent&)> on_event)
    : impl_(std::make_unique<Impl>(options, std::move(on_event))) {}
Relay::~Relay() = default;
void Relay::poll(double now_s) {
  impl_->poll(now_s);
}
RelayStats Relay::stats() const {
  return impl_->stats();
}

}  // namespace clickgo::relay
