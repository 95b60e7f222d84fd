#pragma once
/// @file calibration.hpp
/// @brief Checkerboard camera calibration (pinhole + plumb_bob, OpenCV's calibrateCamera) and
/// the camera_info YAML of docs/CONTRACT.md §Camera calibration file: the library under
/// clickgo-calibrate, so tests can use it.

#include <array>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "clickgo/core/camera_model.hpp"

namespace clickgo::tools {

/// @brief A printed checkerboard: inner corners (squares - 1 along each side) and square size.
struct BoardSpec {
  int cols = 0;  ///< inner corners along a row
  int rows = 0;  ///< inner corners along a column
  double square_m = 0.0;
};

/// @brief Parses "COLSxROWS" (inner corners, e.g. "9x6"); false with a reason on failure.
bool parseBoardSize(const std::string& text, int& cols, int& rows, std::string& why);

/// @brief The board's corners in its own plane (z = 0), row by row, metres.
std::vector<cv::Point3f> boardObjectPoints(const BoardSpec& board);

/// @brief Corner detectors: OpenCV's classic findChessboardCorners, the sector-based
/// findChessboardCornersSB (finds more boards, ~300x slower), or auto: classic, then
/// sector-based where classic finds nothing. Corners are refined with cornerSubPix in each case.
enum class Detector { kAuto, kClassic, kSectorBased };

/// @brief Finds the board's inner corners (subpixel) in an 8-bit gray image; empty when the
/// whole board is not found.
std::vector<cv::Point2f> detectBoard(const cv::Mat& gray, const BoardSpec& board,
                                     Detector detector);

/// @brief What calibrateCamera found: the intrinsics (the core's camera_info fields), their
/// uncertainties and the fit's quality.
struct CalibrationResult : core::CameraIntrinsics {
  std::array<double, 4> intrinsics_std{};         ///< 1-sigma of fx fy cx cy (px)
  std::array<double, 5> distortion_std{};         ///< 1-sigma of k1 k2 p1 p2 k3
  double rms_px = 0.0;                            ///< RMS reprojection error over all corners
  std::vector<double> view_rms_px;                ///< per view, same order as the input views
  std::vector<double> view_tilt_deg;              ///< angle between board normal and optical axis
  cv::Matx34d projection = cv::Matx34d::zeros();  ///< ROS P: optimal new K (alpha 0) | 0
};

/// @brief Runs cv::calibrateCamera with 5 plumb_bob coefficients on the detected views.
CalibrationResult calibrate(const std::vector<std::vector<cv::Point2f>>& views,
                            const BoardSpec& board, cv::Size image_size);

/// @brief How well the detected corners cover the image, on a 3x3 grid of thirds.
struct Coverage {
  std::array<int, 9> cell_corners{};  ///< corners per cell, row-major from the top-left
  /// Largest corner distance from the image centre, as a fraction of the half diagonal.
  double max_radius_fraction = 0.0;
};
Coverage coverageOf(const std::vector<std::vector<cv::Point2f>>& views, cv::Size image_size);
/// @brief "top-left", "top", ... "bottom-right" for a cell index of Coverage.
const char* cellName(int cell);

/// @brief Why a result must not be written (empty when it is usable): non-finite numbers,
/// focal lengths <= 0, principal point outside the image, RMS above max_rms_px.
std::vector<std::string> degenerateReasons(const CalibrationResult& result, double max_rms_px);

/// @brief Advice for a usable result: poor coverage (distortion poorly determined there),
/// little tilt, few views, single bad views, large uncertainties, a lens model that folds
/// inside the image. Each item is a sentence that says what to do.
std::vector<std::string> qualityWarnings(const CalibrationResult& result, const Coverage& coverage,
                                         const std::vector<std::string>& view_names);

/// @brief The camera_info YAML of docs/CONTRACT.md §Camera calibration file (plus
/// rectification_matrix = identity and projection_matrix); `comment` lines go first, each prefixed
/// with "# ".
std::string cameraInfoYaml(const CalibrationResult& result, const std::string& camera_name,
                           const std::vector<std::string>& comment);

}  // namespace clickgo::tools
