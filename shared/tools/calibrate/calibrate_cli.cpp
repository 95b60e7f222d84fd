#include "calibrate_cli.hpp"

#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "calibration.hpp"
#include "clickgo/core/robot_config.hpp"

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
  int parse(int argc, char** argv);
  /// Prints "clickgo-calibrate: error: MESSAGE" (and the JSON refusal); returns exit 2.
  int refuse(const std::string& code, const std::string& message);
  void report(const std::string& line) { std::fprintf(report_, "%s\n", line.c_str()); }
  /// Reads picture i and, when it has the `expected` size (any: nullopt), searches it.
  ImageResult readAndDetect(size_t i, std::optional<cv::Size> expected) const;
  std::vector<ImageResult> readAndDetectAll() const;
  std::string showPath(size_t i) const;
  bool writeJson(const Json& j);

  std::FILE* out_;
  std::FILE* err_;
  std::FILE* report_ = nullptr;
  Options o_;
};

int Cli::parse(int argc, char** argv) {
  CLI::App app{
      "clickgo-calibrate: camera calibration from pictures of a printed checkerboard; writes "
      "the ROS camera_info YAML a robot file's camera.calibration names (SPEC §1). Exit codes: "
      "0 ok, 2 bad usage, unusable pictures or a degenerate result, 1 output not written.",
      "clickgo-calibrate"};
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
  } catch (const CLI::ParseError& e) {
    std::fprintf(err_, "clickgo-calibrate: %s\nRun with --help for usage.\n", e.what());
    return kCalibrateUsage;
  }
  return -1;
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

int Cli::run(int argc, char** argv) {
  if (const int code = parse(argc, argv); code >= 0) {
    return code;
  }
  report_ = (o_.out_file.empty() || o_.json_file == "-") ? err_ : out_;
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

  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
  // Missing files first (cheap), then the pictures that do not decode.
  std::string unreadable;
  for (const auto& file : o_.images) {
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) {
      unreadable += "\n  " + file + (fs::exists(file, ec) ? " is not a file" : " does not exist");
    }
  }
  std::vector<ImageResult> results;
  if (unreadable.empty()) {
    results = readAndDetectAll();
    for (size_t i = 0; i < results.size(); ++i) {
      if (!results[i].problem.empty()) {
        unreadable += "\n  " + o_.images[i] + " " + results[i].problem;
      }
    }
  }
  if (!unreadable.empty()) {
    return refuse("unreadable_image", "cannot read these images:" + unreadable);
  }
  const cv::Size size = results[0].size;
  std::string mismatched;
  for (size_t i = 1; i < results.size(); ++i) {
    if (results[i].size != size) {
      mismatched += "\n  " + o_.images[i] + " is " + sizeText(results[i].size);
    }
  }
  if (!mismatched.empty()) {
    return refuse("size_mismatch",
                  "all pictures must come from one camera at one resolution, but " + o_.images[0] +
                      " is " + sizeText(size) + " and" + mismatched);
  }

  report("clickgo-calibrate: " + std::to_string(o_.images.size()) + " pictures " + sizeText(size) +
         ", board " + std::to_string(o_.board.cols) + "x" + std::to_string(o_.board.rows) +
         " inner corners, " + num("%g", o_.board.square_m) + " m squares");
  std::vector<std::vector<cv::Point2f>> views;
  std::vector<std::string> view_names;
  std::vector<size_t> view_index(results.size(), SIZE_MAX);
  std::vector<std::string> not_found;
  for (size_t i = 0; i < results.size(); ++i) {
    if (!results[i].show_error.empty()) {
      return refuse("bad_usage", "--show: " + results[i].show_error);
    }
    if (results[i].corners.empty()) {
      not_found.push_back(o_.images[i]);
    } else {
      view_index[i] = views.size();
      views.push_back(results[i].corners);
      view_names.push_back(o_.images[i]);
    }
  }
  if (views.size() < static_cast<size_t>(o_.min_views)) {
    std::string msg = "only " + std::to_string(views.size()) + " of " +
                      std::to_string(o_.images.size()) +
                      " pictures show the whole board (at least " + std::to_string(o_.min_views) +
                      " are required; " + kViewsAdvice + ")";
    if (!not_found.empty()) {
      msg += ". Board not found in:";
      for (const auto& f : not_found) {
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

  const CalibrationResult r = calibrate(views, o_.board, size);
  Json images = Json::array();
  for (size_t i = 0; i < results.size(); ++i) {
    const bool found = view_index[i] != SIZE_MAX;
    const int digits = static_cast<int>(std::to_string(results.size()).size());
    char tag_buf[48];
    std::snprintf(tag_buf, sizeof tag_buf, "  [%*zu/%zu] ", digits, i + 1, results.size());
    const std::string tag = tag_buf;
    if (found) {
      const double e = r.view_rms_px[view_index[i]];
      report(tag + o_.images[i] + ": board found, reprojection error " + num("%.3f", e) +
             " px, tilt " + num("%.0f", r.view_tilt_deg[view_index[i]]) + " deg");
      images.push_back({{"file", o_.images[i]},
                        {"found", true},
                        {"rms_px", e},
                        {"tilt_deg", r.view_tilt_deg[view_index[i]]}});
    } else {
      report(tag + o_.images[i] + ": board NOT found, skipped");
      images.push_back({{"file", o_.images[i]}, {"found", false}});
    }
  }
  const std::vector<std::string> degenerate = degenerateReasons(r, o_.max_rms_px);
  if (!degenerate.empty()) {
    std::string msg = "the calibration is not usable, nothing written:";
    for (const auto& d : degenerate) {
      msg += "\n  " + d;
    }
    return refuse("degenerate", msg);
  }

  const Coverage coverage = coverageOf(views, size);
  const std::vector<std::string> warnings = qualityWarnings(r, coverage, view_names);
  const auto& d = r.distortion;
  report("Result from " + std::to_string(views.size()) + " views (" +
         std::to_string(not_found.size()) + " skipped), " + sizeText(size) + ":");
  report("  fx " + num("%.2f", r.fx) + " +/- " + num("%.2f", r.intrinsics_std[0]) + "  fy " +
         num("%.2f", r.fy) + " +/- " + num("%.2f", r.intrinsics_std[1]) + " px");
  report("  cx " + num("%.2f", r.cx) + " +/- " + num("%.2f", r.intrinsics_std[2]) + "  cy " +
         num("%.2f", r.cy) + " +/- " + num("%.2f", r.intrinsics_std[3]) + " px");
  report("  k1 " + num("%.5f", d[0]) + "  k2 " + num("%.5f", d[1]) + "  p1 " + num("%.5f", d[2]) +
         "  p2 " + num("%.5f", d[3]) + "  k3 " + num("%.5f", d[4]));
  report("  RMS reprojection error " + num("%.3f", r.rms_px) + " px (" +
         (r.rms_px < 0.5   ? "good: below 0.5 px"
          : r.rms_px < 1.0 ? "acceptable: 0.5-1 px"
                           : "poor: above 1 px, check the pictures") +
         ")");
  const auto& cc = coverage.cell_corners;
  report("  corners per third of the image (columns left..right, rows top..bottom):");
  for (int row = 0; row < 3; ++row) {
    report("    " + num("%6.0f", cc[static_cast<size_t>(row * 3)]) +
           num("%6.0f", cc[static_cast<size_t>(row * 3 + 1)]) +
           num("%6.0f", cc[static_cast<size_t>(row * 3 + 2)]));
  }
  for (const auto& w : warnings) {
    std::fprintf(err_, "clickgo-calibrate: warning: %s\n", w.c_str());
  }
  std::fflush(err_);

  const std::string yaml = cameraInfoYaml(
      r, o_.camera_name,
      {"camera_info written by clickgo-calibrate from " + std::to_string(views.size()) +
       " views of a " + std::to_string(o_.board.cols) + "x" + std::to_string(o_.board.rows) +
       " board (" + num("%g", o_.board.square_m) + " m squares), RMS reprojection error " +
       num("%.3f", r.rms_px) + " px."});
  if (o_.out_file.empty()) {
    std::fputs(yaml.c_str(), out_);
    std::fflush(out_);
  } else {
    std::ofstream f(o_.out_file);
    f << yaml;
    f.close();
    if (!f) {
      std::fprintf(err_, "clickgo-calibrate: error: cannot write --out %s\n", o_.out_file.c_str());
      return kCalibrateFail;
    }
    // Read it back with the loader every ClickGo program uses.
    try {
      const core::CameraIntrinsics k = core::loadCameraInfo(o_.out_file);
      if (k.width_px != r.width_px || std::abs(k.fx - r.fx) > 1e-6 * r.fx) {
        throw std::runtime_error("values differ after reading back");
      }
    } catch (const std::exception& e) {
      std::fprintf(err_, "clickgo-calibrate: error: %s does not read back: %s\n",
                   o_.out_file.c_str(), e.what());
      return kCalibrateFail;
    }
    report("Wrote " + o_.out_file +
           ". Name it in your robot file as camera.calibration, then check a few clicks with "
           "clickgo-project (docs/CALIBRATE.md).");
  }
  if (!o_.json_file.empty()) {
    Json j{
        {"ok", true},
        {"image_width", r.width_px},
        {"image_height", r.height_px},
        {"board",
         {{"cols", o_.board.cols}, {"rows", o_.board.rows}, {"square_m", o_.board.square_m}}},
        {"views_used", views.size()},
        {"views_skipped", not_found.size()},
        {"fx", r.fx},
        {"fy", r.fy},
        {"cx", r.cx},
        {"cy", r.cy},
        {"distortion", std::vector<double>(d.begin(), d.end())},
        {"std_fx_fy_cx_cy", std::vector<double>(r.intrinsics_std.begin(), r.intrinsics_std.end())},
        {"std_distortion", std::vector<double>(r.distortion_std.begin(), r.distortion_std.end())},
        {"rms_px", r.rms_px},
        {"coverage_cells", std::vector<int>(cc.begin(), cc.end())},
        {"coverage_max_radius_fraction", coverage.max_radius_fraction},
        {"images", images},
        {"warnings", warnings}};
    if (!o_.out_file.empty()) {
      j["out"] = o_.out_file;
    }
    if (!writeJson(j)) {
      return kCalibrateFail;
    }
  }
  return kCalibrateOk;
}

}  // namespace

int runCalibrateCli(int argc, char** argv, std::FILE* out, std::FILE* err) {
  Cli cli(out, err);
  return cli.run(argc, argv);
}

}  // namespace clickgo::tools
