#pragma once
/// @file video_test_support.hpp
/// @brief Frames for the codec tests and the bench (simulator camera, noisy synthetic), PSNR,
/// and an Annex B reader of the tests' own (independent of clickgo::video::annexb).

#include <cstdint>
#include <functional>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "clickgo/video/decoder.hpp"
#include "clickgo/video/encoder.hpp"

namespace clickgo::video::test {

/// @brief A frame and its capture stamp.
struct Frame {
  cv::Mat bgr;
  double stamp_s = 0.0;
};

/// @brief Simulator camera frames (webot in the office world, 640 x 480, a person walking)
/// at rate_hz, while the robot creeps forward (0.05 m/s) turning left and right (up to
/// 0.4 rad/s, 10 s period) and the camera pans back and forth (20 deg, 4 s period), so the
/// office stays in view. Deterministic.
std::vector<Frame> simFrames(int count, double rate_hz = 30.0);

/// @brief Synthetic frames: gradients, discs and bars sliding 2 px a frame, with fresh
/// Gaussian noise (sigma_px grey levels) on every frame. Deterministic for a seed.
std::vector<Frame> noisyFrames(int count, cv::Size size = {640, 480}, double sigma = 8.0,
                               double rate_hz = 30.0, unsigned seed = 1);

/// @brief PSNR of the luma (BT.601 Y of both BGR images), dB; 99 when identical.
double psnrY(const cv::Mat& a, const cv::Mat& b);

/// @brief The NAL unit types of an Annex B byte string in order, read here byte by byte
/// (00 00 01 start codes; a unit's first byte & 0x1f). -1 for a damaged unit.
std::vector<int> nalTypesOf(const std::vector<std::uint8_t>& bytes);

/// @brief The first SPS unit's bytes after its header (profile_idc, constraint flags,
/// level_idc, ...); empty if none.
std::vector<std::uint8_t> spsPayload(const std::vector<std::uint8_t>& bytes);

/// @brief Encodes every frame; the pictures in order.
std::vector<EncodedPicture> encodeAll(Encoder& encoder, const std::vector<Frame>& frames);

/// @brief Sum of the picture sizes over their duration (count / rate_hz), kbit/s.
double bitrate_kbps(const std::vector<EncodedPicture>& pictures, double rate_hz);

/// @brief Runs fn with stderr sent to /dev/null (libjpeg and friends talk on bad data).
void withQuietStderr(const std::function<void()>& fn);

/// @brief A path in the temp directory, unique to this process (for files given to ffprobe).
std::string tempPath(const std::string& name);

}  // namespace clickgo::video::test
