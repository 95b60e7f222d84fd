#pragma once
/// @file opencv_camera.hpp
/// @brief A camera through OpenCV's cv::VideoCapture as an agent::CameraSource: a V4L2 device
/// ("/dev/video0", or a number: a device index), a video file, an RTSP/HTTP URL or a
/// GStreamer pipeline (any other string is handed to cv::VideoCapture as is).
///
/// A capture thread grabs continuously and keeps only the newest frame (8UC3 BGR), stamped
/// with the system clock at grab; frame ids count up from 1 and never repeat, across the
/// loops of a file too. A video file loops by default (loop_file = false: it ends, ended()
/// turns true and no more frames come); files are paced at their own frame rate (or the
/// requested fps) so they play like a camera.
///
/// Resolution vs calibration: the calibration (camera_info) is only right at the image size
/// it was made at. By default a frame of another size is REFUSED: open() throws with a
/// message naming both sizes, and a later frame of another size (a camera changing mode) is
/// dropped and counted. Scaling the intrinsics is only right when the camera scales the whole
/// sensor (binning, resize); many cameras reach other sizes by cropping the sensor (or crop
/// and scale), which moves the principal point and keeps the focal length, and nothing in
/// the image says which one happened. So scaling is an explicit opt-in
/// (SizeMismatch::ScaleIntrinsics, for a camera known to scale), and even then only for the
/// same aspect ratio; a different aspect ratio is always refused.
///
/// Threads: takeFrame(), stats(), intrinsics() are thread-safe and never block on the device.
/// open() blocks until the source has given its first frame (or failed).

#include <atomic>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "clickgo/agent/streams.hpp"
#include "clickgo/core/camera_model.hpp"

namespace cv {
class VideoCapture;
}

namespace clickgo::hw {

enum class SizeMismatch {
  Refuse,           ///< default: a frame whose size is not the calibration's is refused
  ScaleIntrinsics,  ///< same aspect ratio: fx, fy, cx, cy scaled (only for a camera that scales)
};

struct OpenCvCameraOptions {
  std::string source = "/dev/video0";  ///< device path, index ("0"), file, URL or pipeline
  int width_px = 0;                    ///< requested size (0: the source's default)
  int height_px = 0;
  double fps = 0.0;                    ///< requested rate (0: the source's default)
  /// The calibration; its width_px/height_px are the size it is valid at. Unset (or a zero
  /// size): no check, intrinsics() is nullopt.
  std::optional<core::CameraIntrinsics> calibration;
  SizeMismatch on_size_mismatch = SizeMismatch::Refuse;
  bool loop_file = true;   ///< a video file starts over at its end (false: it ends)
  double open_timeout_s = 10.0;  ///< open(): how long to wait for the first frame
};

/// @brief What the capture thread saw besides frames (for logs and tests).
struct OpenCvCameraCounters {
  std::uint64_t frames = 0;         ///< frames delivered to the newest-frame slot
  std::uint64_t refused_size = 0;   ///< frames of the wrong size (dropped)
  std::uint64_t read_failures = 0;  ///< grabs that gave nothing (device hiccup, end of file)
  std::uint64_t replaced = 0;       ///< frames replaced before anyone took them
  std::uint64_t loops = 0;          ///< times a video file started over
};

class OpenCvCamera : public agent::CameraSource {
 public:
  explicit OpenCvCamera(OpenCvCameraOptions options);
  ~OpenCvCamera() override;
  OpenCvCamera(const OpenCvCamera&) = delete;
  OpenCvCamera& operator=(const OpenCvCamera&) = delete;

  /// @brief Opens the source, requests the size and rate, reads the first frame and checks
  /// its size against the calibration, then starts the capture thread. Throws
  /// std::runtime_error naming the source when it cannot open or read it, and naming both
  /// sizes when the first frame's size is refused. Once only.
  void open();
  /// @brief Stops the capture thread and releases the source (the destructor does it).
  void close();

  std::optional<agent::CameraFrame> takeFrame() override;
  agent::StreamStats stats() const override;
  OpenCvCameraCounters counters() const;
  /// @brief The intrinsics valid for the delivered frames (the calibration, or it scaled to
  /// the frame size with ScaleIntrinsics); nullopt without a calibration.
  std::optional<core::CameraIntrinsics> intrinsics() const;
  /// @brief True when the source is a video file.
  bool isFile() const { return is_file_; }
  /// @brief A file that does not loop has ended (or a stream has failed for good).
  bool ended() const { return ended_.load(); }
  /// @brief The last refusal or read problem, for the log ("" when none).
  std::string lastProblem() const;

  /// @brief The size check alone: the intrinsics for a frame of width x height, or a
  /// std::runtime_error naming both sizes (and the source) when it is refused.
  static core::CameraIntrinsics intrinsicsForSize(const core::CameraIntrinsics& calibration,
                                                  int width_px, int height_px,
                                                  SizeMismatch policy,
                                                  const std::string& source);

 private:
  void run();
  bool acceptSize(int width_px, int height_px);

  OpenCvCameraOptions options_;
  std::unique_ptr<cv::VideoCapture> cap_;
  bool is_file_ = false;
  double pace_fps_ = 0.0;
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::atomic<bool> ended_{false};
  mutable std::mutex mutex_;
  std::optional<agent::CameraFrame> latest_;
  std::optional<core::CameraIntrinsics> intrinsics_;
  int accepted_w_ = 0, accepted_h_ = 0;
  std::uint64_t next_id_ = 1;
  OpenCvCameraCounters counters_;
  std::deque<double> arrivals_;
  std::optional<double> last_local_s_;
  int last_w_ = 0, last_h_ = 0;
  std::string last_problem_;
  std::optional<agent::CameraFrame> first_;  ///< the frame open() read, handed to the thread
};

}  // namespace clickgo::hw
