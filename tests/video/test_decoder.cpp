/// @file test_decoder.cpp
/// @brief The decoder's keyframe wait (after an undecodable picture, reset(), parameter sets
/// on their own) and bad bytes: thousands of random strings, truncations and bit flips of
/// real access units and JPEGs, oversized and empty input, the wrong encoding. Nothing
/// crashes or throws, and the decoder recovers at the next IDR.

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <random>

#include "clickgo/video/annexb.hpp"
#include "video_test_support.hpp"

namespace clickgo::video::test {
namespace {

using Bytes = std::vector<std::uint8_t>;

EncoderSettings h264(int bitrate_kbps = 600) {
  EncoderSettings s;
  s.encoding = Encoding::h264;
  s.bitrate_kbps = bitrate_kbps;
  s.keyframe_interval_s = 0.5;
  return s;
}

/// 320 x 240 simulator frames (small, so that thousands of decodes stay quick).
std::vector<Frame> smallSimFrames(int count) {
  auto frames = simFrames(count);
  for (Frame& f : frames) {
    cv::resize(f.bgr, f.bgr, {320, 240}, 0, 0, cv::INTER_AREA);
  }
  return frames;
}

std::vector<Bytes> encodeBytes(const EncoderSettings& s, const std::vector<Frame>& frames) {
  std::vector<Bytes> out;
  for (const EncodedPicture& p : encodeAll(*makeEncoder(s), frames)) {
    EXPECT_TRUE(p.ok()) << p.error;
    out.push_back(p.bytes);
  }
  return out;
}

/// Decodes and checks the result is sane either way; true if a picture came out.
bool decodeSane(Decoder& dec, Encoding encoding, const Bytes& bytes,
                std::string* error_out = nullptr) {
  std::string error = "unchanged";
  std::optional<cv::Mat> image;
  EXPECT_NO_THROW(image = dec.decode(encoding, bytes.data(), bytes.size(), &error));
  if (image) {
    EXPECT_EQ(error, "");
    EXPECT_EQ(image->type(), CV_8UC3);
    EXPECT_GT(image->cols, 0);
    EXPECT_LE(image->cols, kMaxWidth_px);
    EXPECT_LE(image->rows, kMaxHeight_px);
  } else {
    EXPECT_FALSE(error.empty());
    EXPECT_NE(error, "unchanged");
  }
  if (error_out != nullptr) {
    *error_out = error;
  }
  return image.has_value();
}

/// Decodes the stream from its first picture; every picture must come out.
void expectRecovers(Decoder& dec, const std::vector<Bytes>& stream, const std::string& label) {
  for (std::size_t i = 0; i < stream.size(); ++i) {
    std::string error;
    ASSERT_TRUE(dec.decode(Encoding::h264, stream[i], &error))
        << label << ", picture " << i << ": " << error;
  }
  EXPECT_FALSE(dec.waitingForKeyframe()) << label;
}

TEST(VideoDecoder, WaitsAgainAfterAnUndecodablePictureUntilTheNextIdr) {
  const auto frames = smallSimFrames(40);
  const auto stream = encodeBytes(h264(), frames);  // IDRs at 0, 15, 30
  ASSERT_TRUE(annexb::isIdr(stream[15].data(), stream[15].size()));
  Decoder dec;
  for (std::size_t i = 0; i < 5; ++i) {
    ASSERT_TRUE(dec.decode(Encoding::h264, stream[i]));
  }
  // Picture 5 arrives as garbage after a start code: undecodable, the wait begins.
  Bytes broken = {0, 0, 0, 1, 0x41};
  broken.insert(broken.end(), 300, 0xA5);
  std::string error;
  EXPECT_FALSE(dec.decode(Encoding::h264, broken, &error));
  EXPECT_FALSE(error.empty());
  EXPECT_TRUE(dec.waitingForKeyframe());
  for (std::size_t i = 6; i < 15; ++i) {
    EXPECT_FALSE(dec.decode(Encoding::h264, stream[i], &error)) << i;
    EXPECT_NE(error.find("waiting for a keyframe"), std::string::npos) << error;
  }
  for (std::size_t i = 15; i < stream.size(); ++i) {
    const auto image = dec.decode(Encoding::h264, stream[i], &error);
    ASSERT_TRUE(image) << i << ": " << error;
    EXPECT_GE(psnrY(frames[i].bgr, *image), 34.0) << i;
  }
  // reset(): waits again.
  dec.reset();
  EXPECT_TRUE(dec.waitingForKeyframe());
  EXPECT_FALSE(dec.decode(Encoding::h264, stream[31], &error));
  EXPECT_NE(error.find("waiting for a keyframe"), std::string::npos);
  EXPECT_TRUE(dec.decode(Encoding::h264, stream[30]));
}

TEST(VideoDecoder, ParameterSetsOnTheirOwnAreKeptForTheIdr) {
  const auto frames = smallSimFrames(3);
  const auto stream = encodeBytes(h264(), frames);
  const auto units = annexb::splitNalUnits(stream[0].data(), stream[0].size());
  const auto slice = std::find_if(units.begin(), units.end(),
                                  [](const annexb::NalUnit& u) { return annexb::isVcl(u.type); });
  ASSERT_NE(slice, units.end());
  const std::size_t cut = slice->offset - slice->start_code_size;
  const Bytes params(stream[0].begin(), stream[0].begin() + static_cast<std::ptrdiff_t>(cut));
  const Bytes idr(stream[0].begin() + static_cast<std::ptrdiff_t>(cut), stream[0].end());
  Decoder dec;
  std::string error;
  EXPECT_FALSE(dec.decode(Encoding::h264, params, &error));
  EXPECT_NE(error.find("no picture"), std::string::npos) << error;
  EXPECT_TRUE(dec.waitingForKeyframe());
  const auto image = dec.decode(Encoding::h264, idr, &error);
  ASSERT_TRUE(image) << error;
  EXPECT_GE(psnrY(frames[0].bgr, *image), 34.0);
  EXPECT_TRUE(dec.decode(Encoding::h264, stream[1]));
}

TEST(VideoDecoder, EmptyHugeAndWrongEncodingRefused) {
  const auto frames = smallSimFrames(2);
  const auto h264_stream = encodeBytes(h264(), frames);
  EncoderSettings jpeg_settings;
  const auto jpeg = encodeBytes(jpeg_settings, frames);
  Decoder dec;
  std::string error;
  EXPECT_FALSE(dec.decode(Encoding::h264, nullptr, 0, &error));
  EXPECT_EQ(error, "no bytes");
  EXPECT_FALSE(dec.decode(Encoding::jpeg, Bytes{}, &error));
  EXPECT_EQ(error, "no bytes");
  EXPECT_FALSE(dec.decode(static_cast<Encoding>(9), jpeg[0], &error));
  EXPECT_EQ(error, "unknown encoding");
  Bytes huge(kMaxPictureBytes + 1, 0);
  huge[3] = 1;
  huge[4] = 0x65;
  EXPECT_FALSE(dec.decode(Encoding::h264, huge, &error));
  EXPECT_NE(error.find("bytes is more than"), std::string::npos) << error;
  EXPECT_FALSE(dec.decode(Encoding::jpeg, huge, &error));
  EXPECT_NE(error.find("bytes is more than"), std::string::npos) << error;
  // The wrong encoding: refused, and the H.264 stream then starts at its IDR.
  EXPECT_FALSE(dec.decode(Encoding::h264, jpeg[0], &error));
  EXPECT_NE(error.find("Annex B"), std::string::npos) << error;
  EXPECT_FALSE(dec.decode(Encoding::jpeg, h264_stream[0], &error));
  EXPECT_NE(error.find("not a JPEG"), std::string::npos) << error;
  EXPECT_TRUE(dec.decode(Encoding::h264, h264_stream[0], &error)) << error;
  EXPECT_TRUE(dec.decode(Encoding::jpeg, jpeg[1], &error)) << error;
  // A moved decoder goes on; the moved-from one starts afresh.
  Decoder moved = std::move(dec);
  EXPECT_TRUE(moved.decode(Encoding::h264, h264_stream[1], &error)) << error;
  EXPECT_TRUE(dec.waitingForKeyframe());  // NOLINT(bugprone-use-after-move): documented
  EXPECT_TRUE(dec.decode(Encoding::h264, h264_stream[0], &error)) << error;
}

TEST(VideoDecoder, H264RandomBytesTruncationsAndBitFlipsNeverCrash) {
  const auto frames = smallSimFrames(45);
  EncoderSettings settings = h264();
  settings.keyframe_interval_s = 0.25;  // an IDR every 8 pictures: quick to come back
  const auto stream = encodeBytes(settings, frames);
  std::mt19937 rng(20240611);
  std::uniform_int_distribution<int> byte(0, 255);
  Decoder dec;
  int cases = 0, decoded = 0;
  // Random strings, half of them behind a start code and a slice-like header.
  for (int i = 0; i < 1500; ++i) {
    Bytes b(std::uniform_int_distribution<std::size_t>(1, 4000)(rng));
    for (auto& x : b) {
      x = static_cast<std::uint8_t>(byte(rng));
    }
    if (i % 2 == 0 && b.size() > 5) {
      b[0] = b[1] = b[2] = 0;
      b[3] = 1;
      const std::uint8_t headers[] = {0x67, 0x68, 0x65, 0x41, 0x06, 0x09};
      b[4] = headers[i / 2 % 6];
    }
    decoded += decodeSane(dec, Encoding::h264, b) ? 1 : 0;
    ++cases;
  }
  // Real access units damaged in stream order (truncated, bits flipped, spliced with
  // another, a random unit inserted), each given to a decoder that has decoded the pictures
  // before it (after a failure it is brought back from the last IDR), so that the damage
  // reaches openh264 with the references in place.
  int reached = 0;
  std::size_t last_idr = 0;
  for (int round = 0; round < 40; ++round) {
    for (std::size_t k = 0; k < stream.size(); ++k) {
      if (annexb::isIdr(stream[k].data(), stream[k].size())) {
        last_idr = k;
      }
      if (dec.waitingForKeyframe()) {
        for (std::size_t j = last_idr; j < k; ++j) {
          decodeSane(dec, Encoding::h264, stream[j]);
        }
      }
      Bytes b = stream[k];
      switch ((round + static_cast<int>(k)) % 4) {
        case 0:
          b.resize(std::uniform_int_distribution<std::size_t>(1, b.size() - 1)(rng));
          break;
        case 1:
          for (int f = std::uniform_int_distribution<int>(1, 8)(rng); f > 0; --f) {
            b[std::uniform_int_distribution<std::size_t>(0, b.size() - 1)(rng)] ^=
                static_cast<std::uint8_t>(1u << byte(rng) % 8);
          }
          break;
        case 2: {
          const Bytes& other = stream[(k + 7) % stream.size()];
          const std::size_t at = std::uniform_int_distribution<std::size_t>(0, b.size())(rng);
          b.resize(at);
          b.insert(b.end(), other.begin() + static_cast<std::ptrdiff_t>(other.size() / 2),
                   other.end());
          break;
        }
        default: {
          const std::size_t at = std::uniform_int_distribution<std::size_t>(0, b.size())(rng);
          Bytes unit = {0, 0, 1, static_cast<std::uint8_t>(byte(rng) & 0x7f)};
          for (int n = std::uniform_int_distribution<int>(0, 60)(rng); n > 0; --n) {
            unit.push_back(static_cast<std::uint8_t>(byte(rng)));
          }
          b.insert(b.begin() + static_cast<std::ptrdiff_t>(at), unit.begin(), unit.end());
          break;
        }
      }
      std::string error;
      decoded += decodeSane(dec, Encoding::h264, b, &error) ? 1 : 0;
      reached += error.find("waiting") == std::string::npos ? 1 : 0;
      ++cases;
    }
  }
  std::printf(
      "[ info ] %d damaged H.264 inputs (%d past the keyframe wait), %d gave a "
      "picture anyway\n",
      cases, reached, decoded);
  EXPECT_GE(cases, 3000);
  EXPECT_GE(reached, 1500);
  // The decoder is fine after all that: the stream decodes from its first IDR.
  dec.reset();
  expectRecovers(dec, stream, "after the damaged inputs");
  // And a decoder that only ever saw damage decodes it too.
  Decoder fresh;
  for (std::size_t k = 0; k < stream.size(); ++k) {
    Bytes b = stream[k];
    b.resize(b.size() / 2);
    decodeSane(fresh, Encoding::h264, b);
  }
  fresh.reset();
  expectRecovers(fresh, stream, "after truncations only");
}

TEST(VideoDecoder, JpegGarbageTruncationsAndBitFlipsNeverCrash) {
  const auto frames = smallSimFrames(10);
  EncoderSettings s;
  s.jpeg_quality = 70;
  const auto jpegs = encodeBytes(s, frames);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> byte(0, 255);
  Decoder dec;
  int cases = 0, decoded = 0, truncated_decoded = 0;
  withQuietStderr([&] {  // libjpeg warns on stderr about corrupt data
    for (int i = 0; i < 500; ++i) {
      Bytes b(std::uniform_int_distribution<std::size_t>(1, 3000)(rng));
      for (auto& x : b) {
        x = static_cast<std::uint8_t>(byte(rng));
      }
      if (i % 2 == 0 && b.size() > 4) {
        b[0] = 0xFF;
        b[1] = 0xD8;
        b[b.size() - 2] = 0xFF;
        b[b.size() - 1] = 0xD9;
      }
      decoded += decodeSane(dec, Encoding::jpeg, b) ? 1 : 0;
      ++cases;
    }
    for (const Bytes& jpeg : jpegs) {
      for (int n = 0; n < 60; ++n) {
        Bytes b = jpeg;
        b.resize(std::uniform_int_distribution<std::size_t>(1, b.size() - 1)(rng));
        truncated_decoded += decodeSane(dec, Encoding::jpeg, b) ? 1 : 0;
        ++cases;
        b = jpeg;
        for (int f = std::uniform_int_distribution<int>(1, 8)(rng); f > 0; --f) {
          b[std::uniform_int_distribution<std::size_t>(0, b.size() - 1)(rng)] ^=
              static_cast<std::uint8_t>(1u << byte(rng) % 8);
        }
        decoded += decodeSane(dec, Encoding::jpeg, b) ? 1 : 0;
        ++cases;
      }
    }
  });
  EXPECT_EQ(truncated_decoded, 0);  // a truncated JPEG is refused (no EOI at the end)
  EXPECT_GE(cases, 1500);
  std::printf("[ info ] %d damaged JPEG inputs, %d bit-flipped ones gave a picture anyway\n", cases,
              decoded);
  // A header that claims a huge picture is refused before decoding.
  Bytes big = jpegs[0];
  for (std::size_t i = 2; i + 9 < big.size(); ++i) {
    if (big[i] == 0xFF && big[i + 1] == 0xC0) {
      big[i + 5] = big[i + 6] = big[i + 7] = big[i + 8] = 0xFF;  // 65535 x 65535
      break;
    }
  }
  std::string error;
  EXPECT_FALSE(dec.decode(Encoding::jpeg, big, &error));
  EXPECT_NE(error.find("65535 x 65535"), std::string::npos) << error;
  EXPECT_TRUE(dec.decode(Encoding::jpeg, jpegs[0], &error)) << error;
  // Zero padding after the EOI marker (some hardware encoders) is fine.
  Bytes padded = jpegs[0];
  padded.insert(padded.end(), 5, 0);
  EXPECT_TRUE(dec.decode(Encoding::jpeg, padded, &error)) << error;
}

}  // namespace
}  // namespace clickgo::video::test
