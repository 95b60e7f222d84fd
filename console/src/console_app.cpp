#include "clickgo/console/console_app.hpp"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <QApplication>
#include <QFile>
#include <QIcon>
#include <QTextStream>
#include <QTimer>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "clickgo/console/dds_bridge.hpp"
#include "clickgo/console/gamepad_input.hpp"
#include "clickgo/console/main_window.hpp"
#include "clickgo/console/view_model.hpp"
#include "clickgo/core/robot_config.hpp"
#include "clickgo/core/version.hpp"
#include "clickgo/transport/shutdown.hpp"

// Resources of a static library are registered by hand (outside any namespace).
static void initConsoleResources() {
  Q_INIT_RESOURCE(console);
}

namespace clickgo::console {

namespace {

void wire(ConsoleViewModel& vm, DdsBridge* bridge) {
  QObject::connect(bridge, &DdsBridge::robotAnnounced, &vm, &ConsoleViewModel::onRobotAnnounced);
  QObject::connect(bridge, &DdsBridge::robotGone, &vm, &ConsoleViewModel::onRobotGone);
  QObject::connect(bridge, &DdsBridge::connected, &vm, &ConsoleViewModel::onConnected);
  QObject::connect(bridge, &DdsBridge::robotDescription, &vm,
                   &ConsoleViewModel::onRobotDescription);
  QObject::connect(bridge, &DdsBridge::frame, &vm, &ConsoleViewModel::onFrame);
  QObject::connect(bridge, &DdsBridge::odometry, &vm, &ConsoleViewModel::onOdometry);
  QObject::connect(bridge, &DdsBridge::scan, &vm, &ConsoleViewModel::onScan);
  QObject::connect(bridge, &DdsBridge::navStatus, &vm, &ConsoleViewModel::onNavStatus);
  QObject::connect(bridge, &DdsBridge::path, &vm, &ConsoleViewModel::onPath);
  QObject::connect(bridge, &DdsBridge::heartbeat, &vm, &ConsoleViewModel::onHeartbeat);
  QObject::connect(bridge, &DdsBridge::ownParticipant, &vm, &ConsoleViewModel::setOwnParticipant);
  QObject::connect(bridge, &DdsBridge::ignoredSamples, &vm, &ConsoleViewModel::onIgnoredSamples);
  QObject::connect(bridge, &DdsBridge::error, &vm, &ConsoleViewModel::showNotice);
  QObject::connect(&vm, &ConsoleViewModel::goalCommand, bridge, &DdsBridge::sendGoal);
  QObject::connect(&vm, &ConsoleViewModel::velocityCommand, bridge, &DdsBridge::sendVelocity);
  QObject::connect(&vm, &ConsoleViewModel::controlCommand, bridge, &DdsBridge::sendControl);
  QObject::connect(&vm, &ConsoleViewModel::connectRobot, bridge, &DdsBridge::connectRobot);
}

/// $USER@hostname (the name the agent shows for the console in control).
std::string defaultConsoleName() {
  const char* user = std::getenv("USER");
  char host[256] = {};
  if (::gethostname(host, sizeof host - 1) != 0) {
    host[0] = '\0';
  }
  std::string name = user != nullptr && *user != '\0' ? user : "operator";
  if (host[0] != '\0') {
    name += std::string("@") + host;
  }
  return name.substr(0, 64);
}

/// The value of --name in the arguments as given (before Qt removes its own).
std::optional<std::string> consoleNameArgument(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--name" && i + 1 < argc) {
      return std::string(argv[i + 1]);
    }
    if (a.rfind("--name=", 0) == 0) {
      return a.substr(7);
    }
  }
  return std::nullopt;
}

}  // namespace

int runConsole(int argc, char** argv) {
  // Before any DDS participant exists: a signal during start-up must not kill the process
  // with its shared-memory files still there (the flag is acted on once the loop runs).
  transport::installShutdownHandlers();
  // Qt's X11 platform takes "-name NAME" (and so "--name NAME") for itself and removes it:
  // keep ours before QApplication sees the arguments.
  const auto name_argument = consoleNameArgument(argc, argv);
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--version") {  // no display needed for that
      std::printf("%s\n", core::versionLine("clickgo-console").c_str());
      return 0;
    }
  }
  QApplication app(argc, argv);  // removes Qt's own arguments (-platform, ...)
  QApplication::setOrganizationName("ClickGo");
  QApplication::setApplicationName("clickgo-console");
  initConsoleResources();
  QApplication::setWindowIcon(QIcon(":/clickgo/clickgo.png"));
  QFont font = QApplication::font();
  font.setPointSizeF(std::max(13.0, font.pointSizeF()));
  QApplication::setFont(font);

  CLI::App cli{"ClickGo operator console"};
  cli.set_version_flag("--version", clickgo::core::versionLine("clickgo-console"));
  std::string robot_id;
  int domain = 0;
  std::string security;
  bool loopback = false;
  std::string latency_log;
  double quit_after_s = 0.0;
  std::string console_name = defaultConsoleName();
  cli.add_option("--robot-id", robot_id, "Robot to connect to (default: the first discovered)");
  cli.add_option("--name", console_name,
                 "This console's name, shown to the other consoles while it drives "
                 "(default: $USER@hostname)")
      ->check([](const std::string& v) -> std::string {
        if (v.empty() || v.size() > 64) {
          return "a name of 1 to 64 characters";
        }
        for (unsigned char c : v) {
          if (c < 0x20 || c == 0x7f) {
            return "no control characters in a name";
          }
        }
        return {};
      });
  cli.add_option("--domain", domain, "DDS domain id (0..232)")->check(CLI::Range(0, 232));
  cli.add_option("--security", security, "DDS Security directory (see docs/SECURITY.md)")
      ->check(CLI::ExistingDirectory);
  cli.add_flag("--loopback", loopback, "DDS over 127.0.0.1 and shared memory only");
  std::string link_file;
  cli.add_option("--link", link_file,
                 "Link profile (YAML, see resources/links): TCP/TLS or a discovery server for "
                 "the internet; default: the LAN (UDP, multicast)");
  cli.add_option("--latency-log", latency_log,
                 "Append 'frame_id latency_s' of every painted frame to FILE (figures)");
  cli.add_option("--quit-after", quit_after_s, "Quit after S seconds (figures, tests)");
  try {
    std::vector<std::string> args;  // CLI11 wants them last to first
    if (name_argument) {
      bool kept = false;  // not taken by Qt (another platform than xcb)
      for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        kept = kept || a == "--name" || a.rfind("--name=", 0) == 0;
      }
      if (!kept) {
        args = {*name_argument, "--name"};
      }
    }
    for (int i = argc - 1; i >= 1; --i) {
      args.emplace_back(argv[i]);
    }
    cli.parse(args);
  } catch (const CLI::ParseError& e) {
    return cli.exit(e) == 0 ? 0 : 2;
  }

  BridgeOptions bo;
  if (!link_file.empty()) {
    try {
      bo.link = transport::loadLinkProfile(link_file);
    } catch (const core::ConfigError& e) {
      std::fprintf(stderr, "clickgo-console: configuration error: %s\n", e.what());
      return 2;
    }
  }
  registerConsoleMetaTypes();
  ConsoleViewModel vm;
  bo.domain_id = domain;
  bo.security_dir = security;
  bo.robot_id = robot_id;
  bo.loopback_only = loopback;
  bo.console_name = console_name;
  DdsBridge::Threaded bridge(bo);
  wire(vm, bridge.bridge());
  if (!robot_id.empty()) {
    vm.onConnected(QString::fromStdString(robot_id));
  }

  std::unique_ptr<QFile> log;
  std::unique_ptr<QTextStream> log_stream;
  if (!latency_log.empty()) {
    log = std::make_unique<QFile>(QString::fromStdString(latency_log));
    if (!log->open(QIODevice::WriteOnly | QIODevice::Append | QIODevice::Text)) {
      std::fprintf(stderr, "clickgo-console: cannot write %s\n", latency_log.c_str());
      return 2;
    }
    log_stream = std::make_unique<QTextStream>(log.get());
    QObject::connect(&vm, &ConsoleViewModel::framePaintedLatency, &vm,
                     [&](std::uint64_t id, double latency_s) {
                       *log_stream << id << ' ' << latency_s << '\n';
                       log_stream->flush();
                     });
  }

  // Who drives, on stdout when it changes ("control: You are driving"): for logs and
  // scripted runs.
  QString last_control;
  QObject::connect(&vm, &ConsoleViewModel::changed, &vm, [&vm, &last_control] {
    const QString t = vm.controlText();
    if (t != last_control) {
      last_control = t;
      std::printf("control: %s\n", t.toUtf8().constData());
      std::fflush(stdout);
    }
  });

  MainWindow window(&vm);
  GamepadInput gamepad;
  QObject::connect(&gamepad, &GamepadInput::stateChanged, &vm, &ConsoleViewModel::setGamepad);
  QObject::connect(&gamepad, &GamepadInput::deviceChanged, &vm, [&vm](const QString& name) {
    if (!name.isEmpty()) {
      vm.showNotice(QObject::tr("Gamepad %1: hold L1 and use the left stick to drive.").arg(name));
    }
  });
  window.restoreSettings();
  window.show();
  vm.start();
  bridge.start();
  if (quit_after_s > 0.0) {
    QTimer::singleShot(static_cast<int>(quit_after_s * 1000.0), &app, &QApplication::quit);
  }
  // SIGINT/SIGTERM (handlers installed first thing in runConsole): leave the event loop and
  // tear DDS down like a closed window does, so that no shared-memory file outlives us.
  QTimer shutdown_poll;
  QObject::connect(&shutdown_poll, &QTimer::timeout, &app, [] {
    if (transport::shutdownRequested()) {
      QApplication::quit();
    }
  });
  shutdown_poll.start(100);
  const int rc = app.exec();
  vm.releaseControl();  // release_control first, then the zero command (bridge.stop)
  vm.releaseAllKeys();
  bridge.stop();  // sends a zero command, deletes the DDS entities, joins the thread
  if (log_stream) {
    log_stream->flush();
  }
  return rc;
}

}  // namespace clickgo::console
