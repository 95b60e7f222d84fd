#pragma once
/// @file encoder.hpp
/// @brief Picture encoders for the `clickgo/video` topic: JPEG (OpenCV) and H.264 (openh264).
///
/// The H.264 stream is what a standard decoder (ffmpeg, a hardware decoder, Decoder below)
/// takes without any side information:
/// - every encoded picture is exactly one Annex B access unit (start codes; SPS, PPS, SEI or
///   AUD before the slices), one per input frame, no frame delay: constrained baseline (no
///   B-frames), one slice per picture, CAVLC;
/// - keyframe is set exactly on IDR access units, and every IDR carries SPS and PPS in-band,
///   so a decoder can start at any keyframe;
/// - an IDR comes at least every keyframe_interval_s (by the frame stamps: a picture is IDR
///   when the next one, one 1/frame_rate_hz later, would be more than keyframe_interval_s
///   after the last IDR; so on a steady frame clock IDRs are keyframe_interval_s apart or
///   less), at once after requestKeyframe(), on the first picture, after a size change and
///   when the stamps go backwards; openh264 may add IDRs of its own (scene changes) and
///   those are flagged too;
/// - rate control is on (openh264 RC_BITRATE_MODE at bitrate_kbps and frame_rate_hz, QP 12
///   to 51) and frame skipping is off: every frame gives a picture. On camera pictures the
///   target holds to a few per cent over a second or two; an IDR is 3 to 5 average pictures.
///   With skipping off QP is the only lever: a jump in detail gives one big picture (5 to 10
///   average ones) that the next few pictures pay back, and a target the content cannot
///   meet even at QP 51 (noise at 50 kbit/s) is exceeded. Should openh264 still skip a
///   frame, the picture says skipped = true (no bytes) and a keyframe it was to be is moved
///   to the next frame.
/// - odd sizes: H.264 4:2:0 needs even width and height, so an odd last column or row is
///   dropped (at scale 1; a scaled size is rounded down to even); width_px / height_px
///   say what was encoded. JPEG encodes any size as it is.
///
/// Threading: encode() is called from one thread at a time. requestKeyframe(), setBitrate(),
/// setFrameRate(), setScale() and settings() may be called from any thread, also while
/// encode() runs; they take effect at the next encode().

#include <cstdint>
#include <memory>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "clickgo/video/encoding.hpp"

namespace clickgo::video {

/// Range of EncoderSettings::bitrate_kbps (kbit/s, 1 kbit = 1000 bit).
constexpr int kMinBitrate_kbps = 50;
constexpr int kMaxBitrate_kbps = 50000;
/// Range of EncoderSettings::frame_rate_hz (openh264 takes 1 to 60 frames per second).
constexpr double kMinFrameRate_hz = 1.0;
constexpr double kMaxFrameRate_hz = 60.0;
/// Largest EncoderSettings::keyframe_interval_s.
constexpr double kMaxKeyframeInterval_s = 3600.0;

/// @brief What an encoder is made with. makeEncoder() and the setters check every value.
struct EncoderSettings {
  Encoding encoding = Encoding::jpeg;
  int jpeg_quality = 80;             ///< JPEG only: 1 (smallest) to 100 (best)
  int bitrate_kbps = 1000;           ///< H.264 only: target, [kMinBitrate_kbps, kMaxBitrate_kbps]
  double frame_rate_hz = 30.0;       ///< H.264 only: the input rate rate control plans for
  double keyframe_interval_s = 1.0;  ///< H.264 only: longest gap between IDRs, (0, 3600]
  double scale = 1.0;                ///< output size = input size x scale (INTER_AREA), in (0, 1]
};

/// @brief Throws std::invalid_argument naming the first bad setting and its range.
void validateSettings(const EncoderSettings& settings);

/// @brief One encoded picture (or why there is none).
struct EncodedPicture {
  std::vector<std::uint8_t> bytes;  ///< a JPEG file, or exactly one Annex B access unit
  Encoding encoding = Encoding::jpeg;
  bool keyframe = false;  ///< JPEG: always; H.264: exactly on IDR access units
  /// H.264: openh264 skipped the frame although frame skip is off (bytes empty). Not
  /// expected; told so that it is never silent.
  bool skipped = false;
  int width_px = 0;            ///< encoded size (after scale and the even-size crop of H.264)
  int height_px = 0;           ///< encoded size
  double stamp_s = 0.0;        ///< the stamp the frame came with
  double encode_time_s = 0.0;  ///< wall time of encode() (scaling, colour conversion, codec)
  std::string error;           ///< non-empty: the frame was not encoded (bytes empty); why

  /// @brief True when bytes hold a picture.
  bool ok() const { return error.empty() && !skipped; }
};

/// @brief An encoder of one picture stream. See the file comment for the H.264 contract
/// and the threading rules.
class Encoder {
 public:
  virtual ~Encoder() = default;
  /// @brief Encodes one frame. bgr: CV_8UC3 (BGR), at most kMaxWidth_px x kMaxHeight_px, any
  /// stride; stamp_s: its capture time (finite; the H.264 IDR period runs on it). A bad
  /// frame gives a picture with error set, never an exception.
  virtual EncodedPicture encode(const cv::Mat& bgr, double stamp_s) = 0;
  /// @brief The next encoded picture is a keyframe (H.264: IDR; JPEG: always anyway).
  virtual void requestKeyframe() = 0;
  /// @brief New H.264 target bitrate (JPEG: kept, unused). Throws std::invalid_argument
  /// outside [kMinBitrate_kbps, kMaxBitrate_kbps].
  virtual void setBitrate(int bitrate_kbps) = 0;
  /// @brief New H.264 frame rate for rate control and the keyframe timing (JPEG: kept,
  /// unused). Throws std::invalid_argument outside [kMinFrameRate_hz, kMaxFrameRate_hz].
  virtual void setFrameRate(double frame_rate_hz) = 0;
  /// @brief New output scale, (0, 1]; throws std::invalid_argument otherwise. A size change
  /// re-initialises the H.264 encoder; the next picture is IDR.
  virtual void setScale(double scale) = 0;
  /// @brief The settings as they are now (with the setters' changes).
  virtual EncoderSettings settings() const = 0;
  /// @brief settings().encoding.
  virtual Encoding encoding() const = 0;
};

/// @brief Makes a JPEG or H.264 encoder; throws std::invalid_argument on a bad setting
/// (validateSettings) and std::runtime_error if openh264 cannot make an encoder.
std::unique_ptr<Encoder> makeEncoder(const EncoderSettings& settings);

}  // namespace clickgo::video
