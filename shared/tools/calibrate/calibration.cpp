#include "calibration.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "clickgo/core/camera_model.hpp"

namespace clickgo::tools {
namespace {

constexpr double kPiDeg = 180.0 / 3.14159265358979323846;
/// Images larger than this (longest side, px) are searched at reduced size, then refined.
constexpr int kMaxSearchSidePx = 1600;

bool parsePositiveInt(const std::string& s, int& v) {
  const char* b = s.data();
  const char* e = s.data() + s.size();
  const auto r = std::from_chars(b, e, v);
  return b != e && r.ec == std::errc() && r.ptr == e && v > 0;
}

std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

/// A YAML number as ROS writes it (10 significant digits, far finer than any calibration),
/// always with a dot in the mantissa: YAML 1.1 readers (PyYAML, used by ROS's Python tools)
/// take "1e-05" for a string, "1.0e-05" for a float.
std::string yamlNumber(double v) {
  std::string s = fmt("%.10g", v);
  const auto e = s.find_first_of("eE");
  const std::string mantissa = s.substr(0, e);
  if (mantissa.find('.') == std::string::npos &&
      mantissa.find_first_of("ni") == std::string::npos) {
    s.insert(e == std::string::npos ? s.size() : e, ".0");
  }
  return s;
}

std::string yamlMatrix(const std::string& key, int rows, int cols, const std::vector<double>& d) {
  std::string s = key + ":\n  rows: " + std::to_string(rows) + "\n  cols: " + std::to_string(cols) +
                  "\n  data: [";
  for (size_t i = 0; i < d.size(); ++i) {
    s += (i > 0 ? ", " : "") + yamlNumber(d[i]);
  }
  return s + "]\n";
}

/// Smallest distance between neighbouring corners of a detected board (px).
double minCornerSpacingPx(const std::vector<cv::Point2f>& c, int cols, int rows) {
  double best = std::numeric_limits<double>::infinity();
  for (int r = 0; r < rows; ++r) {
    for (int k = 0; k < cols; ++k) {
      const cv::Point2f p = c[static_cast<size_t>(r * cols + k)];
      if (k + 1 < cols) {
        best = std::min(best, cv::norm(p - c[static_cast<size_t>(r * cols + k + 1)]));
      }
      if (r + 1 < rows) {
        best = std::min(best, cv::norm(p - c[static_cast<size_t>((r + 1) * cols + k)]));
      }
    }
  }
  return best;
}

double median(std::vector<double> v) {
  if (v.empty()) {
    return 0.0;
  }
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

bool parseBoardSize(const std::string& text, int& cols, int& rows, std::string& why) {
  const size_t x = text.find_first_of("xX");
  if (x == std::string::npos || !parsePositiveInt(text.substr(0, x), cols) ||
      !parsePositiveInt(text.substr(x + 1), rows)) {
    why = "'" + text + "' is not COLSxROWS (inner corners, e.g. 9x6 for a board of 10x7 squares)";
    return false;
  }
  if (cols < 2 || rows < 2) {
    why = "'" + text +
          "' has fewer than 2 inner corners along a side; count the corners where four "
          "squares meet (a board of 10x7 squares has 9x6)";
    return false;
  }
  return true;
}

std::vector<cv::Point3f> boardObjectPoints(const BoardSpec& board) {
  std::vector<cv::Point3f> p;
  p.reserve(static_cast<size_t>(board.cols * board.rows));
  for (int r = 0; r < board.rows; ++r) {
    for (int c = 0; c < board.cols; ++c) {
      p.emplace_back(static_cast<float>(c * board.square_m), static_cast<float>(r * board.square_m),
                     0.0f);
    }
  }
  return p;
}

std::vector<cv::Point2f> detectBoard(const cv::Mat& gray, const BoardSpec& board,
                                     Detector detector) {
  CV_Assert(gray.type() == CV_8UC1);
  if (detector == Detector::kAuto) {
    std::vector<cv::Point2f> c = detectBoard(gray, board, Detector::kClassic);
    return c.empty() ? detectBoard(gray, board, Detector::kSectorBased) : c;
  }
  const cv::Size pattern(board.cols, board.rows);
  // Search a reduced copy of a large picture (phone cameras), refine on the full one.
  const int side = std::max(gray.cols, gray.rows);
  const double scale = side > kMaxSearchSidePx ? static_cast<double>(kMaxSearchSidePx) / side : 1.0;
  cv::Mat search = gray;
  if (scale < 1.0) {
    cv::resize(gray, search, cv::Size(), scale, scale, cv::INTER_AREA);
  }
  std::vector<cv::Point2f> corners;
  bool found = false;
  if (detector == Detector::kSectorBased) {
    found = cv::findChessboardCornersSB(
        search, pattern, corners,
        cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_EXHAUSTIVE | cv::CALIB_CB_ACCURACY);
  } else {
    found = cv::findChessboardCorners(
        search, pattern, corners,
        cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_FAST_CHECK);
  }
  if (!found || corners.size() != static_cast<size_t>(board.cols * board.rows)) {
    return {};
  }
  for (auto& c : corners) {
    c *= static_cast<float>(1.0 / scale);
  }
  // Both detectors' corners are refined the same way: on synthetic pictures this brings the
  // sector-based detector from ~0.12 px to the classic one's ~0.04 px (docs/CALIBRATE.md).
  // The refinement window must stay clear of the neighbouring corners.
  const double spacing_px = minCornerSpacingPx(corners, board.cols, board.rows);
  const int half = std::clamp(static_cast<int>(spacing_px * 0.4), 2, 11);
  cv::cornerSubPix(gray, corners, cv::Size(half, half), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 60, 1e-4));
  return corners;
}

CalibrationResult calibrate(const std::vector<std::vector<cv::Point2f>>& views,
                            const BoardSpec& board, cv::Size image_size) {
  const std::vector<std::vector<cv::Point3f>> objects(views.size(), boardObjectPoints(board));
  cv::Mat k;
  cv::Mat d;
  std::vector<cv::Mat> rvecs;
  std::vector<cv::Mat> tvecs;
  cv::Mat std_intrinsics;
  cv::Mat std_extrinsics;
  cv::Mat per_view;
  CalibrationResult r;
  r.width_px = image_size.width;
  r.height_px = image_size.height;
  r.rms_px = cv::calibrateCamera(
      objects, views, image_size, k, d, rvecs, tvecs, std_intrinsics, std_extrinsics, per_view, 0,
      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, DBL_EPSILON));
  k.convertTo(k, CV_64F);
  d.convertTo(d, CV_64F);
  r.fx = k.at<double>(0, 0);
  r.fy = k.at<double>(1, 1);
  r.cx = k.at<double>(0, 2);
  r.cy = k.at<double>(1, 2);
  for (int i = 0; i < 5; ++i) {
    r.distortion[static_cast<size_t>(i)] = i < static_cast<int>(d.total()) ? d.at<double>(i) : 0.0;
  }
  std_intrinsics.convertTo(std_intrinsics, CV_64F);
  for (int i = 0; i < 4 && i < static_cast<int>(std_intrinsics.total()); ++i) {
    r.intrinsics_std[static_cast<size_t>(i)] = std_intrinsics.at<double>(i);
  }
  for (int i = 0; i < 5 && i + 4 < static_cast<int>(std_intrinsics.total()); ++i) {
    r.distortion_std[static_cast<size_t>(i)] = std_intrinsics.at<double>(i + 4);
  }
  per_view.convertTo(per_view, CV_64F);
  for (size_t i = 0; i < views.size(); ++i) {
    r.view_rms_px.push_back(per_view.at<double>(static_cast<int>(i)));
    cv::Matx33d rot;
    cv::Rodrigues(rvecs[i], rot);
    r.view_tilt_deg.push_back(std::acos(std::min(1.0, std::abs(rot(2, 2)))) * kPiDeg);
  }
  bool finite = std::isfinite(r.rms_px) && cv::checkRange(k) && cv::checkRange(d);
  if (finite) {
    const cv::Mat p = cv::getOptimalNewCameraMatrix(k, d, image_size, 0.0);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        r.projection(i, j) = p.at<double>(i, j);
      }
    }
  }
  return r;
}

Coverage coverageOf(const std::vector<std::vector<cv::Point2f>>& views, cv::Size image_size) {
  Coverage c;
  const double w = image_size.width;
  const double h = image_size.height;
  const double half_diag = 0.5 * std::hypot(w, h);
  for (const auto& view : views) {
    for (const auto& p : view) {
      const int col = std::clamp(static_cast<int>(3.0 * p.x / w), 0, 2);
      const int row = std::clamp(static_cast<int>(3.0 * p.y / h), 0, 2);
      ++c.cell_corners[static_cast<size_t>(row * 3 + col)];
      c.max_radius_fraction =
          std::max(c.max_radius_fraction, std::hypot(p.x - 0.5 * w, p.y - 0.5 * h) / half_diag);
    }
  }
  return c;
}

const char* cellName(int cell) {
  static const char* const kNames[9] = {"top-left",    "top",    "top-right",
                                        "left",        "centre", "right",
                                        "bottom-left", "bottom", "bottom-right"};
  return cell >= 0 && cell < 9 ? kNames[cell] : "?";
}

std::vector<std::string> degenerateReasons(const CalibrationResult& r, double max_rms_px) {
  std::vector<std::string> why;
  const std::vector<double> all{r.fx,
                                r.fy,
                                r.cx,
                                r.cy,
                                r.distortion[0],
                                r.distortion[1],
                                r.distortion[2],
                                r.distortion[3],
                                r.distortion[4],
                                r.rms_px};
  if (!std::all_of(all.begin(), all.end(), [](double v) { return std::isfinite(v); })) {
    why.push_back(
        "the solution is not finite (fx " + fmt("%g", r.fx) + ", fy " + fmt("%g", r.fy) + ", RMS " +
        fmt("%g", r.rms_px) +
        "): the views do not determine the camera; take 10-20 pictures with the board tilted in "
        "different directions and at different places in the image");
    return why;
  }
  if (!(r.fx > 0.0) || !(r.fy > 0.0)) {
    why.push_back("the focal lengths are not positive (fx " + fmt("%g", r.fx) + ", fy " +
                  fmt("%g", r.fy) + "): the views are degenerate; tilt the board between pictures");
  }
  if (r.cx < 0.0 || r.cx > r.width_px || r.cy < 0.0 || r.cy > r.height_px) {
    why.push_back("the principal point (" + fmt("%.1f", r.cx) + ", " + fmt("%.1f", r.cy) +
                  ") lies outside the " + std::to_string(r.width_px) + "x" +
                  std::to_string(r.height_px) +
                  " image: the views are degenerate; tilt the board 30-45 degrees in some "
                  "pictures and cover the whole image");
  }
  if (r.rms_px > max_rms_px) {
    why.push_back("the RMS reprojection error " + fmt("%.2f", r.rms_px) + " px is above " +
                  fmt("%g", max_rms_px) +
                  " px: the corners do not fit one camera. Check that every picture comes from "
                  "this camera at the same resolution, zoom and focus, that the board is flat and "
                  "--board is right, and remove the pictures with the largest errors above");
  }
  return why;
}

std::vector<std::string> qualityWarnings(const CalibrationResult& r, const Coverage& coverage,
                                         const std::vector<std::string>& view_names) {
  std::vector<std::string> warn;
  std::string empty;
  for (int cell = 0; cell < 9; ++cell) {
    if (cell != 4 && coverage.cell_corners[static_cast<size_t>(cell)] == 0) {
      empty += (empty.empty() ? "" : ", ") + std::string(cellName(cell));
    }
  }
  if (!empty.empty()) {
    warn.push_back("no board corners in the " + empty +
                   " part of the image (outer thirds): the lens distortion there is guessed, not "
                   "measured. Take more pictures with the board near those edges and corners");
  } else if (coverage.max_radius_fraction < 0.7) {
    warn.push_back("the corners reach only " + fmt("%.0f", 100.0 * coverage.max_radius_fraction) +
                   " % of the way to the image corners: the distortion near the corners is "
                   "guessed. Take pictures with the board right in the image corners");
  }
  const size_t n = r.view_rms_px.size();
  if (n < 10) {
    warn.push_back("only " + std::to_string(n) +
                   " usable views: 10-20 pictures at varied angles give a reliable result");
  }
  const double max_tilt_deg =
      r.view_tilt_deg.empty() ? 0.0
                              : *std::max_element(r.view_tilt_deg.begin(), r.view_tilt_deg.end());
  if (max_tilt_deg < 20.0) {
    warn.push_back("every view faces the camera nearly head-on (largest tilt " +
                   fmt("%.0f", max_tilt_deg) +
                   " degrees): the focal length is poorly determined. Tilt the board 30-45 "
                   "degrees left, right, up and down in some pictures");
  }
  const double med = median(r.view_rms_px);
  for (size_t i = 0; i < n && i < view_names.size(); ++i) {
    if (r.view_rms_px[i] > std::max(3.0 * med, 0.5)) {
      warn.push_back(view_names[i] + ": reprojection error " + fmt("%.2f", r.view_rms_px[i]) +
                     " px, far above the others (median " + fmt("%.2f", med) +
                     " px). It may be blurred or the board bent: look at it, remove it if so and "
                     "run again");
    }
  }
  const double fx_rel = r.intrinsics_std[0] / r.fx;
  const double fy_rel = r.intrinsics_std[1] / r.fy;
  if (std::max(fx_rel, fy_rel) > 0.01) {
    warn.push_back("the focal length is uncertain (fx +/- " + fmt("%.1f", r.intrinsics_std[0]) +
                   " px, " + fmt("%.1f", 100.0 * fx_rel) +
                   " %): add pictures with more tilt and at different distances");
  }
  const double c_std = std::max(r.intrinsics_std[2], r.intrinsics_std[3]);
  if (c_std > 0.01 * std::max(r.width_px, r.height_px)) {
    warn.push_back("the image centre (cx, cy) is uncertain (+/- " + fmt("%.1f", c_std) +
                   " px): add pictures with the board tilted in different directions");
  }
  if (std::abs(r.fx / r.fy - 1.0) > 0.05) {
    warn.push_back("fx and fy differ by " + fmt("%.1f", 100.0 * std::abs(r.fx / r.fy - 1.0)) +
                   " %, unusual for a camera with square pixels: check that the pictures were "
                   "not resized or cropped, and add more varied views");
  }
  // The lens model must be invertible over the whole image for pixel -> floor
  // (docs/CONTRACT.md §Geometry).
  const core::CameraModel model(static_cast<const core::CameraIntrinsics&>(r));
  const double w = r.width_px - 1.0;
  const double h = r.height_px - 1.0;
  const core::Pixel probes[] = {{0, 0},     {w, 0},     {0, h},     {w, h},
                                {w / 2, 0}, {w / 2, h}, {0, h / 2}, {w, h / 2}};
  for (const auto& p : probes) {
    if (!model.pixelToNormalized(p)) {
      warn.push_back(
          "the fitted lens model folds back (cannot be inverted) near the image border, so "
          "clicks there will be refused: the distortion was extrapolated beyond the board. Take "
          "pictures with the board in the corners and along the edges of the image");
      break;
    }
  }
  return warn;
}

std::string cameraInfoYaml(const CalibrationResult& r, const std::string& camera_name,
                           const std::vector<std::string>& comment) {
  std::string s;
  for (const auto& line : comment) {
    s += "# " + line + "\n";
  }
  YAML::Emitter name;
  name << camera_name;
  s += "image_width: " + std::to_string(r.width_px) + "\n";
  s += "image_height: " + std::to_string(r.height_px) + "\n";
  s += "camera_name: " + std::string(name.c_str()) + "\n";
  s += yamlMatrix("camera_matrix", 3, 3, {r.fx, 0.0, r.cx, 0.0, r.fy, r.cy, 0.0, 0.0, 1.0});
  s += "distortion_model: plumb_bob\n";
  s += yamlMatrix("distortion_coefficients", 1, 5,
                  std::vector<double>(r.distortion.begin(), r.distortion.end()));
  s += yamlMatrix("rectification_matrix", 3, 3, {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0});
  std::vector<double> p;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 4; ++j) {
      p.push_back(r.projection(i, j));
    }
  }
  s += yamlMatrix("projection_matrix", 3, 4, p);
  return s;
}

}  // namespace clickgo::tools
