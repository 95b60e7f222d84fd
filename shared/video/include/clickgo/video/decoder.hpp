#pragma once
/// @file decoder.hpp
/// @brief Decodes the pictures of one `clickgo/video` stream to BGR images.
///
/// JPEG goes through OpenCV (after a check of the markers and the size in the header);
/// H.264 through openh264's DecodeFrameNoDelay, one Annex B access unit per call, so a
/// picture comes out of the call its bytes went into (streams without B-frames, as Encoder
/// makes them). Error concealment is off: a picture with errors is never shown.
///
/// H.264 state: the decoder waits for a keyframe at the start, after reset() and after any
/// access unit it could not decode; while it waits, non-IDR access units are refused with
/// "waiting for a keyframe" without being decoded (their references are missing), and the
/// first IDR that decodes ends the wait.
///
/// Anything undecodable (garbage, truncated or oversized bytes, the wrong encoding) gives
/// nullopt and the reason; decode() never throws and never crashes on bad bytes.
///
/// Threading: one Decoder per stream and thread; it is not thread-safe. Decoders on
/// different threads are independent.

#include <cstdint>
#include <memory>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <string>
#include <vector>

#include "clickgo/video/encoding.hpp"

namespace clickgo::video {

class Decoder {
 public:
  Decoder();
  ~Decoder();
  Decoder(Decoder&&) noexcept;
  Decoder& operator=(Decoder&&) noexcept;
  Decoder(const Decoder&) = delete;
  Decoder& operator=(const Decoder&) = delete;

  /// @brief Decodes one picture to a new CV_8UC3 BGR image; nullopt if there is none, with
  /// the reason in *error (when error is not null; cleared on success).
  std::optional<cv::Mat> decode(Encoding encoding, const std::uint8_t* data, std::size_t size,
                                std::string* error = nullptr);
  /// @brief decode() of a whole buffer.
  std::optional<cv::Mat> decode(Encoding encoding, const std::vector<std::uint8_t>& bytes,
                                std::string* error = nullptr);

  /// @brief H.264: true at the start, after reset() and after an undecodable access unit,
  /// until an IDR decodes.
  bool waitingForKeyframe() const;
  /// @brief Forgets the H.264 stream (e.g. another publisher): waits for an IDR again.
  void reset();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace clickgo::video
