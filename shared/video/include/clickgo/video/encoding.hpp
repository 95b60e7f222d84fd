#pragma once
/// @file encoding.hpp
/// @brief The picture encodings of the `clickgo/video` topic and the limits both codecs keep.

#include <cstddef>
#include <optional>
#include <string_view>

namespace clickgo::video {

/// @brief How one picture is encoded: a JPEG file, or one H.264 Annex B access unit.
enum class Encoding { jpeg, h264 };

/// "jpeg" / "h264".
const char* encodingName(Encoding encoding);
/// Parses "jpeg" / "h264" (exactly, lower case); nullopt otherwise.
std::optional<Encoding> parseEncoding(std::string_view name);

/// Largest picture either codec takes or gives (width and height, pixels).
constexpr int kMaxWidth_px = 4096;
constexpr int kMaxHeight_px = 4096;
/// Smallest picture the H.264 encoder takes (after scaling and cropping to even sizes).
constexpr int kMinH264Size_px = 16;
/// Largest encoded picture the decoder accepts; anything bigger is refused unread.
constexpr std::size_t kMaxPictureBytes = 16u << 20;

}  // namespace clickgo::video
