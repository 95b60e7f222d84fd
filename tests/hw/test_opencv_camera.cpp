// OpenCvCamera against video files written here with cv::VideoWriter (MJPG in .avi).
#include <gtest/gtest.h>

#include <chrono>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <thread>

#include "clickgo/hw/opencv_camera.hpp"
#include "temp_dir.hpp"

using clickgo::hw::OpenCvCamera;
using clickgo::hw::OpenCvCameraOptions;
using clickgo::hw::SizeMismatch;
using clickgo::test_support::TempDir;

namespace {

double steadyNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
double systemNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

constexpr int kBits = 6;

/// Frame k: a grey background and kBits large squares along the top, white for a 1 bit.
cv::Mat patternFrame(int k, int w, int h) {
  cv::Mat m(h, w, CV_8UC3, cv::Scalar(60, 90, 120));
  const int side = w / (kBits + 2);
  for (int b = 0; b < kBits; ++b) {
    const cv::Scalar c = ((k >> b) & 1) ? cv::Scalar(255, 255, 255) : cv::Scalar(0, 0, 0);
    cv::rectangle(m, cv::Rect(side / 2 + b * side, h / 8, side - 4, side - 4), c, cv::FILLED);
  }
  return m;
}

int decodeFrame(const cv::Mat& m) {
  const int w = m.cols, h = m.rows;
  const int side = w / (kBits + 2);
  int k = 0;
  for (int b = 0; b < kBits; ++b) {
    const cv::Rect r(side / 2 + b * side + side / 4, h / 8 + side / 4, side / 2 - 4, side / 2 - 4);
    const cv::Scalar mean = cv::mean(m(r));
    if (mean[0] > 128) k |= 1 << b;
  }
  return k;
}

/// Writes n pattern frames; "" when this machine's OpenCV cannot write MJPG/AVI.
std::string writeVideo(const TempDir& dir, const std::string& name, int n, int w, int h,
                       double fps = 30.0) {
  const std::string path = dir.file(name);
  cv::VideoWriter vw(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps, cv::Size(w, h));
  if (!vw.isOpened()) return "";
  for (int k = 0; k < n; ++k) vw.write(patternFrame(k, w, h));
  vw.release();
  return path;
}

clickgo::core::CameraIntrinsics calib640() {
  clickgo::core::CameraIntrinsics k;
  k.camera_name = "test";
  k.width_px = 640;
  k.height_px = 480;
  k.fx = 500;
  k.fy = 502;
  k.cx = 319.5;
  k.cy = 239.5;
  k.distortion = {0.1, -0.05, 0.001, 0.002, 0.0};
  return k;
}

}  // namespace

TEST(OpenCvCamera, PlaysAFileAtTheCalibrationSizeAndLoops) {
  TempDir dir("clickgo_hw_cam");
  const std::string path = writeVideo(dir, "ok.avi", 20, 640, 480);
  if (path.empty()) GTEST_SKIP() << "cv::VideoWriter cannot write MJPG/AVI here";
  OpenCvCameraOptions opt;
  opt.source = path;
  opt.calibration = calib640();
  OpenCvCamera cam(opt);
  const double t_before = systemNow();
  ASSERT_NO_THROW(cam.open());
  EXPECT_TRUE(cam.isFile());
  ASSERT_TRUE(cam.intrinsics().has_value());
  EXPECT_DOUBLE_EQ(cam.intrinsics()->fx, 500.0);

  std::uint64_t last_id = 0;
  double last_stamp = 0.0;
  int last_k = -1, wraps = 0, frames = 0;
  const double until = steadyNow() + 2.0;  // 20 frames at 30 fps: about 3 loops
  while (steadyNow() < until) {
    if (auto f = cam.takeFrame()) {
      ++frames;
      EXPECT_GT(f->frame_id, last_id);
      EXPECT_GE(f->stamp_s, last_stamp);
      EXPECT_GE(f->stamp_s, t_before - 0.01);
      EXPECT_EQ(f->bgr.type(), CV_8UC3);
      EXPECT_EQ(f->bgr.cols, 640);
      EXPECT_EQ(f->bgr.rows, 480);
      EXPECT_TRUE(f->joints_deg.empty());
      const int k = decodeFrame(f->bgr);
      EXPECT_GE(k, 0);
      EXPECT_LT(k, 20);
      if (k < last_k) ++wraps;
      last_k = k;
      last_id = f->frame_id;
      last_stamp = f->stamp_s;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_GT(frames, 20);
  EXPECT_GE(wraps, 1) << "the file loops";
  EXPECT_GE(cam.counters().loops, 1u);
  EXPECT_FALSE(cam.ended());
  const auto st = cam.stats();
  EXPECT_EQ(st.width_px, 640);
  EXPECT_EQ(st.height_px, 480);
  EXPECT_GT(st.rate_hz, 15.0);  // paced at the file's 30 fps
  EXPECT_LT(st.rate_hz, 45.0);
  EXPECT_GE(st.samples, static_cast<std::uint64_t>(frames));
}

TEST(OpenCvCamera, FrameContentIsInOrder) {
  TempDir dir("clickgo_hw_cam");
  const std::string path = writeVideo(dir, "order.avi", 30, 640, 480, 10.0);
  if (path.empty()) GTEST_SKIP() << "cv::VideoWriter cannot write MJPG/AVI here";
  OpenCvCameraOptions opt;
  opt.source = path;
  opt.loop_file = false;
  OpenCvCamera cam(opt);
  ASSERT_NO_THROW(cam.open());
  std::vector<int> seen;
  const double until = steadyNow() + 6.0;
  while (steadyNow() < until && !(cam.ended() && seen.size() >= 1)) {
    if (auto f = cam.takeFrame()) seen.push_back(decodeFrame(f->bgr));
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  if (auto f = cam.takeFrame()) seen.push_back(decodeFrame(f->bgr));
  ASSERT_GE(seen.size(), 25u);  // 10 fps: the 2 ms poll sees (nearly) every frame
  EXPECT_EQ(seen.front(), 0);
  EXPECT_EQ(seen.back(), 29);
  for (std::size_t i = 1; i < seen.size(); ++i) EXPECT_GT(seen[i], seen[i - 1]);
  EXPECT_TRUE(cam.ended()) << "loop_file = false: the file ends";
  EXPECT_EQ(cam.counters().loops, 0u);
}

TEST(OpenCvCamera, WrongSizeIsRefusedNamingBothSizes) {
  TempDir dir("clickgo_hw_cam");
  const std::string path = writeVideo(dir, "small.avi", 5, 320, 240);
  if (path.empty()) GTEST_SKIP() << "cv::VideoWriter cannot write MJPG/AVI here";
  OpenCvCameraOptions opt;
  opt.source = path;
  opt.calibration = calib640();
  OpenCvCamera cam(opt);
  try {
    cam.open();
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("320x240"), std::string::npos) << m;
    EXPECT_NE(m.find("640x480"), std::string::npos) << m;
    EXPECT_NE(m.find(path), std::string::npos) << m;
  }
  EXPECT_FALSE(cam.takeFrame().has_value());
}

TEST(OpenCvCamera, ScalingIsAnExplicitOptInForTheSameAspectOnly) {
  TempDir dir("clickgo_hw_cam");
  const std::string path = writeVideo(dir, "small.avi", 5, 320, 240);
  if (path.empty()) GTEST_SKIP() << "cv::VideoWriter cannot write MJPG/AVI here";
  OpenCvCameraOptions opt;
  opt.source = path;
  opt.calibration = calib640();
  opt.on_size_mismatch = SizeMismatch::ScaleIntrinsics;
  OpenCvCamera cam(opt);
  ASSERT_NO_THROW(cam.open());
  const auto k = cam.intrinsics();
  ASSERT_TRUE(k.has_value());
  EXPECT_EQ(k->width_px, 320);
  EXPECT_DOUBLE_EQ(k->fx, 250.0);
  EXPECT_DOUBLE_EQ(k->fy, 251.0);
  EXPECT_DOUBLE_EQ(k->cx, 159.5);
  EXPECT_DOUBLE_EQ(k->cy, 119.5);
  EXPECT_EQ(k->distortion, calib640().distortion);
  // Another aspect ratio is refused even with the opt-in.
  EXPECT_THROW(OpenCvCamera::intrinsicsForSize(calib640(), 640, 360,
                                               SizeMismatch::ScaleIntrinsics, "x"),
               std::runtime_error);
}

TEST(OpenCvCamera, NotAVideoThrowsNamingTheSource) {
  TempDir dir("clickgo_hw_cam");
  const std::string text = dir.write("notes.avi", "this is not a video\n");
  for (const std::string& src : {text, dir.file("missing.avi"), std::string("/dev/video97")}) {
    OpenCvCameraOptions opt;
    opt.source = src;
    opt.open_timeout_s = 2.0;
    OpenCvCamera cam(opt);
    try {
      cam.open();
      FAIL() << "no throw for " << src;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(src), std::string::npos) << e.what();
    }
  }
}
