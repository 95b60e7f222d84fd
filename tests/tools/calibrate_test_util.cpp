#include "calibrate_test_util.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <stdexcept>

#include "calibrate_cli.hpp"

namespace clickgo::test {

std::string readFile(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::vector<std::string> writeViews(const TempDir& dir, const BoardRenderer& renderer,
                                    const tools::BoardSpec& board,
                                    const std::vector<BoardPose>& poses, double noise_gray,
                                    const std::string& prefix) {
  std::vector<std::string> paths;
  for (size_t i = 0; i < poses.size(); ++i) {
    char name[64];
    std::snprintf(name, sizeof name, "%s_%02zu.png", prefix.c_str(), i + 1);
    paths.push_back(dir.file(name));
    const cv::Mat img = renderer.render(board, poses[i], noise_gray, static_cast<unsigned>(i + 1));
    if (!cv::imwrite(paths.back(), img, {cv::IMWRITE_PNG_COMPRESSION, 1})) {
      throw std::runtime_error("cannot write " + paths.back());
    }
  }
  return paths;
}

std::string quoted(const std::vector<std::string>& paths) {
  std::string s;
  for (const auto& p : paths) {
    s += " '" + p + "'";
  }
  return s;
}

RunResult runCalibrate(const TempDir& dir, const std::string& args,
                       const std::vector<std::string>& images) {
  const std::string out = dir.file("stdout.txt");
  const std::string err = dir.file("stderr.txt");
  const std::string cmd = std::string("'") + CLICKGO_CALIBRATE_BIN + "' " + args + quoted(images) +
                          " >'" + out + "' 2>'" + err + "' </dev/null";
  const int status = std::system(cmd.c_str());
  RunResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = readFile(out);
  r.err = readFile(err);
  return r;
}

namespace {

std::string readAll(std::FILE* f) {
  std::string s;
  std::rewind(f);
  char buf[4096];
  size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) {
    s.append(buf, n);
  }
  std::fclose(f);
  return s;
}

}  // namespace

RunResult runCalibrateInProcess(const std::vector<std::string>& args) {
  std::vector<std::string> storage{"clickgo-calibrate"};
  storage.insert(storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : storage) {
    argv.push_back(a.data());
  }
  argv.push_back(nullptr);
  std::FILE* out = std::tmpfile();
  std::FILE* err = std::tmpfile();
  RunResult r;
  r.code = tools::runCalibrateCli(static_cast<int>(storage.size()), argv.data(), out, err);
  r.out = readAll(out);
  r.err = readAll(err);
  return r;
}

}  // namespace clickgo::test
