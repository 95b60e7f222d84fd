// Hostile configuration files through the real programs: clickgo-project --robot and
// clickgo-agent --robot / --world / --hardware / --link given a FIFO, /dev/zero, a directory,
// a dangling symbolic link, a 2 MB file, a duplicated key or an unknown key. Each must exit 2
// at once (bounded here by a generous 10 s: a FIFO used to hang until killed, /dev/zero to
// eat memory) with the file, and for a key the dotted key, named on stderr.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "process_util.hpp"
#include "temp_dir.hpp"

namespace clickgo::test {
namespace {

using test_support::TempDir;

constexpr double kBound_s = 10.0;  // generous: the refusal takes milliseconds

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) {
    text.replace(pos, from.size(), to);
  }
  return text;
}

struct RunResult {
  int status = -1;
  double elapsed_s = 0.0;
  std::string err;
};

RunResult run(const std::vector<std::string>& argv, const TempDir& dir) {
  test_support::SpawnOptions o;
  o.stdout_file = dir.file("stdout.txt");
  o.stderr_file = dir.file("stderr.txt");
  o.die_with_parent = true;
  // The agent's navigator cache goes to the scratch directory, never to the user's.
  o.env = {{"XDG_CACHE_HOME", dir.file("cache")}};
  const double t0 = test_support::steadyNow();
  test_support::Child child = test_support::spawn(argv, o);
  RunResult r;
  r.status = child.waitExit(kBound_s);
  r.elapsed_s = test_support::steadyNow() - t0;
  r.err = slurp(o.stderr_file);
  return r;
}

/// One hostile file: how to make it in a scratch directory and what stderr must name.
struct Hostile {
  std::string name;
  std::string (*make)(const TempDir&);
  std::string key;  ///< the dotted key the message names (empty: only the file)
};

std::string robotText() {
  return slurp(std::string(CLICKGO_TEST_RESOURCES) + "/robots/webot.yaml");
}

/// The Webot preset copied (with its camera file) into dir, as robot.yaml, after edit.
std::string webotCopy(const TempDir& dir, const std::string& text) {
  dir.write("webot_camera.yaml",
            slurp(std::string(CLICKGO_TEST_RESOURCES) + "/robots/webot_camera.yaml"));
  return dir.write("robot.yaml", text);
}

std::string makeFifo(const TempDir& dir) {
  const std::string p = dir.file("fifo.yaml");
  EXPECT_EQ(::mkfifo(p.c_str(), 0600), 0);
  return p;
}
std::string makeDevZero(const TempDir&) {
  return "/dev/zero";
}
std::string makeDirectory(const TempDir& dir) {
  const std::string p = dir.file("adir.yaml");
  EXPECT_EQ(::mkdir(p.c_str(), 0700), 0);
  return p;
}
std::string makeDanglingLink(const TempDir& dir) {
  const std::string p = dir.file("link.yaml");
  EXPECT_EQ(::symlink(dir.file("nothere.yaml").c_str(), p.c_str()), 0);
  return p;
}
std::string makeBigFile(const TempDir& dir) {
  // A valid robot file after 2 MB of comment lines: refused for its size alone.
  std::string text;
  const std::string line(99, '#');
  while (text.size() < 2 * 1024 * 1024) {
    text += line + "\n";
  }
  return webotCopy(dir, text + robotText());
}
std::string makeDuplicateKey(const TempDir& dir) {
  const std::string text = robotText();
  const std::string line = "  max_speed_mps: ";
  const auto pos = text.find(line);
  EXPECT_NE(pos, std::string::npos);
  return webotCopy(dir, text.substr(0, pos) + "  max_speed_mps: 3.0\n" + text.substr(pos));
}
std::string makeUnknownKey(const TempDir& dir) {
  return webotCopy(dir, replaced(robotText(), "  max_speed_mps: ",
                                 "  max_reverse_speed_mps: 0.1\n  max_speed_mps: "));
}
std::string makeUnknownCameraKey(const TempDir& dir) {
  const std::string robot = webotCopy(dir, robotText());
  std::string cam = slurp(dir.file("webot_camera.yaml"));
  cam += "distortion_coefficient: {rows: 1, cols: 5, data: [0, 0, 0, 0, 0]}\n";
  dir.write("webot_camera.yaml", cam);
  return robot;
}

void PrintTo(const Hostile& h, std::ostream* os) {
  *os << h.name;
}

const std::vector<Hostile>& hostiles() {
  static const std::vector<Hostile> h = {
      {"Fifo", makeFifo, ""},
      {"DevZero", makeDevZero, ""},
      {"Directory", makeDirectory, ""},
      {"DanglingLink", makeDanglingLink, ""},
      {"TwoMegabytes", makeBigFile, ""},
      {"DuplicateKey", makeDuplicateKey, "robot.max_speed_mps"},
      {"UnknownKey", makeUnknownKey, "robot.max_reverse_speed_mps"},
      {"UnknownCameraKey", makeUnknownCameraKey, "distortion_coefficient"},
  };
  return h;
}

void expectRefused(const RunResult& r, const std::string& file, const std::string& key) {
  ASSERT_NE(r.status, -1) << "still running after " << kBound_s << " s\n" << r.err;
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find(file), std::string::npos) << "file not named:\n" << r.err;
  if (!key.empty()) {
    EXPECT_NE(r.err.find(key), std::string::npos) << "key not named:\n" << r.err;
  }
  std::cout << "refused in " << r.elapsed_s << " s:\n" << r.err;
}

class HostileRobotFile : public ::testing::TestWithParam<Hostile> {};

/// The file the message must name: the robot file, or its camera file.
std::string namedFile(const Hostile& h, const std::string& robot, const TempDir& dir) {
  return h.name == "UnknownCameraKey" ? dir.file("webot_camera.yaml") : robot;
}

TEST_P(HostileRobotFile, ProjectExitsTwoAtOnceNamingIt) {
  TempDir dir("clickgo_hostile");
  const std::string robot = GetParam().make(dir);
  const RunResult r = run({CLICKGO_PROJECT_BIN, "--robot", robot, "--pixel", "320", "240"}, dir);
  expectRefused(r, namedFile(GetParam(), robot, dir), GetParam().key);
}

TEST_P(HostileRobotFile, AgentExitsTwoAtOnceNamingIt) {
  TempDir dir("clickgo_hostile");
  const std::string robot = GetParam().make(dir);
  const RunResult r =
      run({CLICKGO_AGENT_BIN, "--robot", robot, "--world", "open_space", "--domain", "229"}, dir);
  expectRefused(r, namedFile(GetParam(), robot, dir), GetParam().key);
}

INSTANTIATE_TEST_SUITE_P(Hardening, HostileRobotFile, ::testing::ValuesIn(hostiles()),
                         [](const auto& info) { return info.param.name; });

/// The agent's other files: the world, the hardware file and the link profile.
struct OtherFile {
  std::string name;
  std::string option;
  std::string (*make)(const TempDir&);
};

void PrintTo(const OtherFile& f, std::ostream* os) {
  *os << f.name;
}

class HostileAgentFile : public ::testing::TestWithParam<OtherFile> {};

TEST_P(HostileAgentFile, AgentExitsTwoAtOnceNamingIt) {
  TempDir dir("clickgo_hostile");
  const std::string file = GetParam().make(dir);
  std::vector<std::string> argv = {CLICKGO_AGENT_BIN, "--robot", "webot", "--domain", "229"};
  if (GetParam().option != "--world" && GetParam().option != "--hardware") {
    argv.insert(argv.end(), {"--world", "open_space"});
  }
  argv.insert(argv.end(), {GetParam().option, file});
  const RunResult r = run(argv, dir);
  expectRefused(r, file, "");
}

INSTANTIATE_TEST_SUITE_P(Hardening, HostileAgentFile,
                         ::testing::Values(OtherFile{"WorldFifo", "--world", makeFifo},
                                           OtherFile{"WorldDirectory", "--world", makeDirectory},
                                           OtherFile{"HardwareDevZero", "--hardware", makeDevZero},
                                           OtherFile{"HardwareFifo", "--hardware", makeFifo},
                                           OtherFile{"LinkFifo", "--link", makeFifo},
                                           OtherFile{"LinkDanglingLink", "--link",
                                                     makeDanglingLink}),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace clickgo::test
