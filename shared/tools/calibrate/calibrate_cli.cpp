#include "calibrate_cli.hpp"

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <string>
#include <vector>

#include "calibration.hpp"
#include "clickgo/core/robot_config.hpp"
#include "clickgo/core/version.hpp"

namespace clickgo::tools {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

constexpr const char* kViewsAdvice =
    "10-20 pictures of the whole board at varied angles and places in the image are needed";

struct Options {
  std::string board_text;
  BoardSpec board;
  std::string out_file;
  std::string camera_name = "camera";
  std::string show_dir;
  std::string json_file;
  std::string detector_name = "auto";
  Detector detector = Detector::kAuto;
  int min_views = 8;
  double max_rms_px = 2.0;
  std::vector<std::string> images;
};

/// What reading and searching one picture gave.
struct ImageResult {
  std::string problem;  ///< why it cannot be read (empty when read)
  cv::Size size;
  std::vector<cv::Point2f> corners;  ///< empty when the board was not found
  std::string show_error;            ///< why the --show picture could not be written
};

std::string sizeText(cv::Size s) {
  return std::to_string(s.width) + "x" + std::to_string(s.height);
}

std::string num(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

class Cli {
 public:
  Cli(std::FILE* out, std::FILE* err) : out_(out), err_(err) {}
  int run(int argc, char** argv);

 private:
  /// Each step returns an exit code to stop with, or kContinue.
  static constexpr int kContinue = -1;
  int parse(int argc, char** argv);
  int checkOptions();
  int loadPictures();
  int collectViews();
  int writeYaml(const CalibrationResult& r);
  /// Prints "clickgo-calibrate: error: MESSAGE" (and the JSON refusal); returns exit 2.
  int refuse(const std::string& code, const std::string& message);
  void report(const std::string& line) { std::fprintf(report_, "%s\n", line.c_str()); }
  /// One line per picture: found (with its error and tilt when `r` is given) or not.
  void reportPictures(const CalibrationResult* r);
  void reportResult(const CalibrationResult& r, const Coverage& coverage);
  Json summary(const CalibrationResult& r, const Coverage& coverage,
               const std::vector<std::string>& warnings) const;
  /// Reads picture i and, when it has the `expected` size (any: nullopt), searches it.
  ImageResult readAndDetect(size_t i, std::optional<cv::Size> expected) const;
  std::vector<ImageResult> readAndDetectAll() const;
  std::string showPath(size_t i) const;
  bool writeJson(const Json& j);

  std::FILE* out_;
  std::FILE* err_;
  std::FILE* report_ = nullptr;
  Options o_;
  std::vector<ImageResult> pictures_;
  cv::Size size_;
  std::vector<std::vector<cv::Point2f>> views_;  ///< corners of the pictures with a board
  std::vector<std::string> view_names_;
  std::vector<size_t> view_of_picture_;  ///< index into views_, SIZE_MAX when not found
  std::vector<std::string> not_found_;
};

int Cli::parse(int argc, char** argv) {
  CLI::App app{
      "clickgo-calibrate: camera calibration from pictures of a printed checkerboard; writes "
      "the ROS camera_info YAML a robot file's camera.calibration names (docs/CONTRACT.md "
      "§Camera calibration file). Exit codes: "
      "0 ok, 2 bad usage, unusable pictures or a degenerate result, 1 output not written.",
      "clickgo-calibrate"};
  app.set_version_flag("--version", clickgo::core::versionLine("clickgo-calibrate"));
  app.add_option("--board", o_.board_text,
                 "inner corners COLSxROWS, e.g. 9x6 for a board of 10x7 squares")
      ->required();
  app.add_option("--square-m", o_.board.square_m, "side of one square in metres, e.g. 0.025")
      ->required();
  app.add_option("--out", o_.out_file, "camera_info YAML to write (default: standard output)");
  app.add_option("--camera-name", o_.camera_name, "camera_name in the file")->capture_default_str();
  app.add_option("--show", o_.show_dir,
                 "folder to write each picture into with the detected corners drawn");
  app.add_option("--json", o_.json_file, "machine-readable summary to FILE ('-': standard output)");
  app.add_option("--detector", o_.detector_name,
                 "corner detector: classic (findChessboardCorners), sb "
                 "(findChessboardCornersSB: finds more boards, much slower) or auto (classic, "
                 "then sb where classic finds nothing)")
      ->check(CLI::IsMember({"auto", "classic", "sb"}))
      ->capture_default_str();
  app.add_option("--min-views", o_.min_views, "refuse with fewer usable pictures than this")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--max-rms-px", o_.max_rms_px,
                 "refuse a result whose RMS reprojection error is above this (px)")
      ->capture_default_str();
  app.add_option("IMAGE", o_.images, "checkerboard pictures (PNG, JPEG, ...), one camera");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::fprintf(out_, "%s", app.help().c_str());
    return kCalibrateOk;
  } catch (const CLI::CallForVersion& e) {
    std::fprintf(out_, "%s\n", e.what());
    return kCalibrateOk;
  } catch (const CLI::ParseError& e) {
    std::fprintf(err_, "clickgo-calibrate: %s\nRun with --help for usage.\n", e.what());
    return kCalibrateUsage;
  }
  return kContinue;
}

int Cli::refuse(const std::string& code, const std::string& message) {
  std::fprintf(err_, "clickgo-calibrate: error: %s\n", message.c_str());
  std::fflush(err_);
  if (!o_.json_file.empty()) {
    writeJson(Json{{"ok", false}, {"error", code}, {"message", message}});
  }
  return kCalibrateUsage;
}

bool Cli::writeJson(const Json& j) {
  const std::string text = j.dump(2) + "\n";
  if (o_.json_file == "-") {
    std::fputs(text.c_str(), out_);
    std::fflush(out_);
    return true;
  }
  std::ofstream f(o_.json_file);
  f << text;
  f.close();
  if (!f) {
    std::fprintf(err_, "clickgo-calibrate: error: cannot write --json %s\n", o_.json_file.c_str());
    return false;
  }
  return true;
}

std::string Cli::showPath(size_t i) const {
  // <stem>_corners.png; an index is added when two inputs share a stem.
  std::map<std::string, int> seen;
  std::string name;
  for (size_t k = 0; k <= i; ++k) {
    const std::string stem = fs::path(o_.images[k]).stem().string();
    const int n = seen[stem]++;
    name = stem + (n > 0 ? "_" + std::to_string(n + 1) : "") + "_corners.png";
  }
  return (fs::path(o_.show_dir) / name).string();
}

ImageResult Cli::readAndDetect(size_t i, std::optional<cv::Size> expected) const {
  const std::string& file = o_.images[i];
  ImageResult r;
  std::error_code ec;
  if (!fs::exists(file, ec)) {
    r.problem = "does not exist";
    return r;
  }
  if (!fs::is_regular_file(file, ec)) {
    r.problem = "is not a file";
    return r;
  }
  const bool show = !o_.show_dir.empty();
  const cv::Mat image = cv::imread(file, show ? cv::IMREAD_COLOR : cv::IMREAD_GRAYSCALE);
  if (image.empty()) {
    r.problem = "cannot be read as an image (use PNG, JPEG, BMP or TIFF)";
    return r;
  }
  r.size = image.size();
  if (expected && r.size != *expected) {
    return r;  // refused before any search
  }
  cv::Mat gray = image;
  if (show) {
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  }
  r.corners = detectBoard(gray, o_.board, o_.detector);
  if (show) {
    cv::Mat drawn = image.clone();
    const bool found = !r.corners.empty();
    if (found) {
      cv::drawChessboardCorners(drawn, cv::Size(o_.board.cols, o_.board.rows), r.corners, true);
    }
    const double text_scale = std::max(0.5, image.cols / 1000.0);
    cv::putText(drawn, found ? "board found" : "board NOT found",
                cv::Point(10, static_cast<int>(30 * text_scale)), cv::FONT_HERSHEY_SIMPLEX,
                text_scale, found ? cv::Scalar(0, 200, 0) : cv::Scalar(0, 0, 255),
                std::max(1, static_cast<int>(2 * text_scale)));
    const std::string path = showPath(i);
    bool written = false;
    try {
      written = cv::imwrite(path, drawn);
    } catch (const cv::Exception&) {
      written = false;
    }
    if (!written) {
      r.show_error = "cannot write " + path;
    }
  }
  return r;
}

std::vector<ImageResult> Cli::readAndDetectAll() const {
  // The first picture sets the size; the others are searched in parallel, and only when they
  // have that size (a mismatch is refused without spending time on the search).
  std::vector<ImageResult> results(o_.images.size());
  results[0] = readAndDetect(0, std::nullopt);
  const cv::Size expected = results[0].size;  // 0x0 when unreadable: nothing is searched
  cv::parallel_for_(cv::Range(1, static_cast<int>(o_.images.size())), [&](const cv::Range& range) {
    for (int i = range.start; i < range.end; ++i) {
      results[static_cast<size_t>(i)] = readAndDetect(static_cast<size_t>(i), expected);
    }
  });
  return results;
}

int Cli::checkOptions() {
  std::string why;
  if (!parseBoardSize(o_.board_text, o_.board.cols, o_.board.rows, why)) {
    return refuse("bad_usage", "--board " + why);
  }
  if (!std::isfinite(o_.board.square_m) || !(o_.board.square_m > 0.0)) {
    return refuse("bad_usage", "--square-m must be the side of one square in metres (> 0), got " +
                                   num("%g", o_.board.square_m));
  }
  if (!std::isfinite(o_.max_rms_px) || !(o_.max_rms_px > 0.0)) {
    return refuse("bad_usage", "--max-rms-px must be > 0, got " + num("%g", o_.max_rms_px));
  }
  if (o_.out_file.empty() && o_.json_file == "-") {
    return refuse("bad_usage",
                  "--json - and the YAML cannot both go to standard output: give --out FILE");
  }
  if (o_.camera_name.empty()) {
    return refuse("bad_usage", "--camera-name must not be empty");
  }
  o_.detector = o_.detector_name == "sb"        ? Detector::kSectorBased
                : o_.detector_name == "classic" ? Detector::kClassic
                                                : Detector::kAuto;
  if (o_.images.empty()) {
    return refuse("no_images",
                  "no images given: list the checkerboard pictures after the options, e.g. "
                  "clickgo-calibrate --board 9x6 --square-m 0.025 --out camera.yaml pictures/*.png "
                  "(" +
                      std::string(kViewsAdvice) + ")");
  }
  if (!o_.show_dir.empty()) {
    std::error_code ec;
    fs::create_directories(o_.show_dir, ec);
    if (ec || !fs::is_directory(o_.show_dir)) {
      return refuse("bad_usage", "--show " + o_.show_dir + ": cannot create the folder");
    }
  }
  return kContinue;
}

int Cli::loadPictures() {
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
  // Missing files first (cheap), then the pictures that do not decode.
  std::string unreadable;
  for (const auto& file : o_.images) {
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) {
      unreadable += "\n  " + file + (fs::exists(file, ec) ? " is not a file" : " does not exist");
    }
  }
  if (unreadable.empty()) {
    pictures_ = readAndDetectAll();
    for (size_t i = 0; i < pictures_.size(); ++i) {
      if (!pictures_[i].problem.empty()) {
        unreadable += "\n  " + o_.images[i] + " " + pictures_[i].problem;
      }
    }
  }
  if (!unreadable.empty()) {
    return refuse("unreadable_image", "cannot read these images:" + unreadable);
  }
  size_ = pictures_[0].size;
  std::string mismatched;
  for (size_t i = 1; i < pictures_.size(); ++i) {
    if (pictures_[i].size != size_) {
      mismatched += "\n  " + o_.images[i] + " is " + sizeText(pictures_[i].size);
    }
  }
  if (!mismatched.empty()) {
    return refuse("size_mismatch",
                  "all pictures must come from one camera at one resolution, but " + o_.images[0] +
                      " is " + sizeText(size_) + " and" + mismatched);
  }
  for (const auto& p : pictures_) {
    if (!p.show_error.empty()) {
      return refuse("bad_usage", "--show: " + p.show_error);
    }
  }
  return kContinue;
}

int Cli::collectViews() {
  view_of_picture_.assign(pictures_.size(), SIZE_MAX);
  for (size_t i = 0; i < pictures_.size(); ++i) {
    if (pictures_[i].corners.empty()) {
      not_found_.push_back(o_.images[i]);
    } else {
      view_of_picture_[i] = views_.size();
      views_.push_back(pictures_[i].corners);
      view_names_.push_back(o_.images[i]);
    }
  }
  if (views_.size() >= static_cast<size_t>(o_.min_views)) {
    return kContinue;
  }
  reportPictures(nullptr);
  std::string msg = "only " + std::to_string(views_.size()) + " of " +
                    std::to_string(o_.images.size()) + " pictures show the whole board (at least " +
                    std::to_string(o_.min_views) + " are required; " + kViewsAdvice + ")";
  if (!not_found_.empty()) {
    msg += ". Board not found in:";
    for (const auto& f : not_found_) {
      msg += "\n  " + f;
    }
    msg += "\nCheck that --board " + o_.board_text +
           " counts INNER corners (squares - 1 along each side), that the whole board with "
           "its white border is in the picture, and that the picture is sharp";
    if (!o_.show_dir.empty()) {
      msg += " (see the pictures in " + o_.show_dir + ")";
    }
  }
  return refuse("too_few_views", msg);
}

void Cli::reportPictures(const CalibrationResult* r) {
  const int digits = static_cast<int>(std::to_string(pictures_.size()).size());
  for (size_t i = 0; i < pictures_.size(); ++i) {
    char tag[48];
    std::snprintf(tag, sizeof tag, "  [%*zu/%zu] ", digits, i + 1, pictures_.size());
    const size_t v = view_of_picture_[i];
    if (v == SIZE_MAX) {
      report(tag + o_.images[i] + ": board NOT found, skipped");
    } else if (r == nullptr) {
      report(tag + o_.images[i] + ": board found");
    } else {
      report(tag + o_.images[i] + ": board found, reprojection error " +
             num("%.3f", r->view_rms_px[v]) + " px, tilt " + num("%.0f", r->view_tilt_deg[v]) +
             " deg");
    }
  }
}

void Cli::reportResult(const CalibrationResult& r, const Coverage& coverage) {
  const auto& d = r.distortion;
  const auto& sd = r.intrinsics_std;
  report("Result from " + std::to_string(views_.size()) + " views (" +
         std::to_string(not_found_.size()) + " skipped), " + sizeText(size_) + ":");
  report("  fx " + num("%.2f", r.fx) + " +/- " + num("%.2f", sd[0]) + "  fy " + num("%.2f", r.fy) +
         " +/- " + num("%.2f", sd[1]) + " px");
  report("  cx " + num("%.2f", r.cx) + " +/- " + num("%.2f", sd[2]) + "  cy " + num("%.2f", r.cy) +
         " +/- " + num("%.2f", sd[3]) + " px");
  report("  k1 " + num("%.5f", d[0]) + "  k2 " + num("%.5f", d[1]) + "  p1 " + num("%.5f", d[2]) +
         "  p2 " + num("%.5f", d[3]) + "  k3 " + num("%.5f", d[4]));
  report("  RMS reprojection error " + num("%.3f", r.rms_px) + " px (" +
         (r.rms_px < 0.5   ? "good: below 0.5 px"
          : r.rms_px < 1.0 ? "acceptable: 0.5-1 px"
                           : "poor: above 1 px, check the pictures") +
         ")");
  const auto& cc = coverage.cell_corners;
  report("  corners per third of the image (columns left..right, rows top..bottom):");
  for (size_t row = 0; row < 3; ++row) {
    report("    " + num("%6.0f", cc[row * 3]) + num("%6.0f", cc[row * 3 + 1]) +
           num("%6.0f", cc[row * 3 + 2]));
  }
}

int Cli::writeYaml(const CalibrationResult& r) {
  const std::string yaml = cameraInfoYaml(
      r, o_.camera_name,
      {"camera_info written by clickgo-calibrate from " + std::to_string(views_.size()) +
       " views of a " + std::to_string(o_.board.cols) + "x" + std::to_string(o_.board.rows) +
       " board (" + num("%g", o_.board.square_m) + " m squares), RMS reprojection error " +
       num("%.3f", r.rms_px) + " px."});
  if (o_.out_file.empty()) {
    std::fputs(yaml.c_str(), out_);
    std::fflush(out_);
    return kContinue;
  }
  // Written beside the target and renamed over it only once it reads back: a robot's previous
  // calibration is never replaced by a bad or half-written file.
  const std::string tmp = o_.out_file + ".clickgo-calibrate.tmp";
  std::ofstream f(tmp);
  f << yaml;
  f.close();
  if (!f) {
    std::remove(tmp.c_str());
    std::fprintf(err_, "clickgo-calibrate: error: cannot write --out %s\n", o_.out_file.c_str());
    return kCalibrateFail;
  }
  // Read it back with the loader every ClickGo program uses.
  try {
    const core::CameraIntrinsics k = core::loadCameraInfo(tmp);
    const auto& d = r.distortion;
    const auto& kd = k.distortion;
    const double got[] = {k.fx, k.fy, k.cx, k.cy, kd[0], kd[1], kd[2], kd[3], kd[4]};
    const double want[] = {r.fx, r.fy, r.cx, r.cy, d[0], d[1], d[2], d[3], d[4]};
    bool same =
        k.width_px == r.width_px && k.height_px == r.height_px && k.camera_name == o_.camera_name;
    for (size_t i = 0; i < std::size(got); ++i) {
      same = same && std::abs(got[i] - want[i]) <= 1e-8 * (1.0 + std::abs(want[i]));
    }
    if (!same) {
      throw std::runtime_error("the values read back differ from the result");
    }
  } catch (const std::exception& e) {
    std::remove(tmp.c_str());
    std::fprintf(err_, "clickgo-calibrate: error: %s does not read back: %s\n", o_.out_file.c_str(),
                 e.what());
    return kCalibrateFail;
  }
  if (std::rename(tmp.c_str(), o_.out_file.c_str()) != 0) {
    std::remove(tmp.c_str());
    std::fprintf(err_, "clickgo-calibrate: error: cannot write --out %s\n", o_.out_file.c_str());
    return kCalibrateFail;
  }
  report("Wrote " + o_.out_file +
         ". Name it in your robot file as camera.calibration, then check a few clicks with "
         "clickgo-project (docs/CALIBRATE.md).");
  return kContinue;
}

Json Cli::summary(const CalibrationResult& r, const Coverage& coverage,
                  const std::vector<std::string>& warnings) const {
  Json images = Json::array();
  for (size_t i = 0; i < pictures_.size(); ++i) {
    const size_t v = view_of_picture_[i];
    if (v == SIZE_MAX) {
      images.push_back({{"file", o_.images[i]}, {"found", false}});
    } else {
      images.push_back({{"file", o_.images[i]},
                        {"found", true},
                        {"rms_px", r.view_rms_px[v]},
                        {"tilt_deg", r.view_tilt_deg[v]}});
    }
  }
  const auto vec = [](const auto& a) { return std::vector<double>(a.begin(), a.end()); };
  Json j{{"ok", true},
         {"image_width", r.width_px},
         {"image_height", r.height_px},
         {"board",
          {{"cols", o_.board.cols}, {"rows", o_.board.rows}, {"square_m", o_.board.square_m}}},
         {"views_used", views_.size()},
         {"views_skipped", not_found_.size()},
         {"fx", r.fx},
         {"fy", r.fy},
         {"cx", r.cx},
         {"cy", r.cy},
         {"distortion", vec(r.distortion)},
         {"std_fx_fy_cx_cy", vec(r.intrinsics_std)},
         {"std_distortion", vec(r.distortion_std)},
         {"rms_px", r.rms_px},
         {"coverage_cells",
          std::vector<int>(coverage.cell_corners.begin(), coverage.cell_corners.end())},
         {"coverage_max_radius_fraction", coverage.max_radius_fraction},
         {"images", images},
         {"warnings", warnings}};
  if (!o_.out_file.empty()) {
    j["out"] = o_.out_file;
  }
  return j;
}

int Cli::run(int argc, char** argv) {
  if (const int code = parse(argc, argv); code != kContinue) {
    return code;
  }
  report_ = (o_.out_file.empty() || o_.json_file == "-") ? err_ : out_;
  if (const int code = checkOptions(); code != kContinue) {
    return code;
  }
  if (const int code = loadPictures(); code != kContinue) {
    return code;
  }
  report("clickgo-calibrate: " + std::to_string(o_.images.size()) + " pictures " + sizeText(size_) +
         ", board " + std::to_string(o_.board.cols) + "x" + std::to_string(o_.board.rows) +
         " inner corners, " + num("%g", o_.board.square_m) + " m squares");
  if (const int code = collectViews(); code != kContinue) {
    return code;
  }

  const CalibrationResult r = calibrate(views_, o_.board, size_);
  reportPictures(&r);
  const std::vector<std::string> degenerate = degenerateReasons(r, o_.max_rms_px);
  if (!degenerate.empty()) {
    std::string msg = "the calibration is not usable, nothing written:";
    for (const auto& d : degenerate) {
      msg += "\n  " + d;
    }
    return refuse("degenerate", msg);
  }
  const Coverage coverage = coverageOf(views_, size_);
  const std::vector<std::string> warnings = qualityWarnings(r, coverage, view_names_);
  reportResult(r, coverage);
  for (const auto& w : warnings) {
    std::fprintf(err_, "clickgo-calibrate: warning: %s\n", w.c_str());
  }
  std::fflush(err_);
  if (const int code = writeYaml(r); code != kContinue) {
    return code;
  }
  if (!o_.json_file.empty() && !writeJson(summary(r, coverage, warnings))) {
    return kCalibrateFail;
  }
  return kCalibrateOk;
}

}  // namespace

int runCalibrateCli(int argc, char** argv, std::FILE* out, std::FILE* err) {
  Cli cli(out, err);
  return cli.run(argc, argv);
}

}  // namespace clickgo::tools
