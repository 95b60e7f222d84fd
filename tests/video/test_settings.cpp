/// @file test_settings.cpp
/// @brief Encoding names, settings checks that name the setting, the setters, and bad
/// frames (empty, not BGR, too big, bad stamps) as error results for both encoders.

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <thread>

#include "video_test_support.hpp"

namespace clickgo::video::test {
namespace {

/// The message of the std::invalid_argument fn throws ("" if none).
template <typename Fn>
std::string invalidArgument(Fn fn) {
  try {
    fn();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

EncoderSettings h264Settings() {
  EncoderSettings s;
  s.encoding = Encoding::h264;
  return s;
}

TEST(Video, EncodingNamesRoundTrip) {
  for (Encoding e : {Encoding::jpeg, Encoding::h264}) {
    EXPECT_EQ(parseEncoding(encodingName(e)), e);
  }
  EXPECT_STREQ(encodingName(Encoding::jpeg), "jpeg");
  EXPECT_STREQ(encodingName(Encoding::h264), "h264");
  for (const char* bad : {"", "JPEG", "H264", "h265", "jpg", "h264 "}) {
    EXPECT_FALSE(parseEncoding(bad).has_value()) << bad;
  }
}

TEST(Video, BadSettingsThrowNamingTheSetting) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    const char* name;
    void (*spoil)(EncoderSettings&, double);
    double value;
  };
  const Case cases[] = {
      {"jpeg_quality", [](EncoderSettings& s, double v) { s.jpeg_quality = int(v); }, 0},
      {"jpeg_quality", [](EncoderSettings& s, double v) { s.jpeg_quality = int(v); }, 101},
      {"bitrate_kbps", [](EncoderSettings& s, double v) { s.bitrate_kbps = int(v); }, 0},
      {"bitrate_kbps", [](EncoderSettings& s, double v) { s.bitrate_kbps = int(v); }, -5},
      {"bitrate_kbps", [](EncoderSettings& s, double v) { s.bitrate_kbps = int(v); }, 50001},
      {"frame_rate_hz", [](EncoderSettings& s, double v) { s.frame_rate_hz = v; }, 0.0},
      {"frame_rate_hz", [](EncoderSettings& s, double v) { s.frame_rate_hz = v; }, 61.0},
      {"frame_rate_hz", [](EncoderSettings& s, double v) { s.frame_rate_hz = v; }, nan},
      {"keyframe_interval_s", [](EncoderSettings& s, double v) { s.keyframe_interval_s = v; }, 0},
      {"keyframe_interval_s", [](EncoderSettings& s, double v) { s.keyframe_interval_s = v; }, -1},
      {"keyframe_interval_s", [](EncoderSettings& s, double v) { s.keyframe_interval_s = v; }, nan},
      {"scale", [](EncoderSettings& s, double v) { s.scale = v; }, 0.0},
      {"scale", [](EncoderSettings& s, double v) { s.scale = v; }, 1.5},
      {"scale", [](EncoderSettings& s, double v) { s.scale = v; }, nan},
  };
  for (Encoding e : {Encoding::jpeg, Encoding::h264}) {
    for (const Case& c : cases) {
      EncoderSettings s;
      s.encoding = e;
      c.spoil(s, c.value);
      const std::string what = invalidArgument([&] { makeEncoder(s); });
      EXPECT_NE(what.find(c.name), std::string::npos) << c.name << " = " << c.value << ": " << what;
    }
  }
  EncoderSettings s;
  s.encoding = static_cast<Encoding>(7);
  EXPECT_NE(invalidArgument([&] { makeEncoder(s); }).find("encoding"), std::string::npos);
  EXPECT_NO_THROW(validateSettings(EncoderSettings{}));
  EXPECT_NO_THROW(validateSettings(h264Settings()));
}

TEST(Video, SettersCheckAndKeepTheirValues) {
  for (EncoderSettings s : {EncoderSettings{}, h264Settings()}) {
    auto enc = makeEncoder(s);
    EXPECT_EQ(enc->encoding(), s.encoding);
    EXPECT_NE(invalidArgument([&] { enc->setBitrate(10); }).find("bitrate_kbps"),
              std::string::npos);
    EXPECT_NE(invalidArgument([&] { enc->setFrameRate(0.5); }).find("frame_rate_hz"),
              std::string::npos);
    EXPECT_NE(invalidArgument([&] { enc->setFrameRate(std::nan("")); }).find("frame_rate_hz"),
              std::string::npos);
    EXPECT_NE(invalidArgument([&] { enc->setScale(0.0); }).find("scale"), std::string::npos);
    EXPECT_NE(invalidArgument([&] { enc->setScale(2.0); }).find("scale"), std::string::npos);
    EXPECT_EQ(enc->settings().bitrate_kbps, s.bitrate_kbps);  // refused values change nothing
    enc->setBitrate(700);
    enc->setFrameRate(15.0);
    enc->setScale(0.5);
    EXPECT_EQ(enc->settings().bitrate_kbps, 700);
    EXPECT_EQ(enc->settings().frame_rate_hz, 15.0);
    EXPECT_EQ(enc->settings().scale, 0.5);
  }
}

TEST(Video, BadFramesGiveErrorResultsNotExceptions) {
  const cv::Mat good(48, 64, CV_8UC3, cv::Scalar(40, 90, 200));
  struct Case {
    const char* what;
    cv::Mat frame;
    double stamp_s;
    const char* expected;
  };
  const std::vector<Case> cases = {
      {"empty", cv::Mat(), 0.0, "empty"},
      {"grey", cv::Mat(48, 64, CV_8UC1, cv::Scalar(9)), 0.0, "CV_8UC1"},
      {"16-bit", cv::Mat(48, 64, CV_16UC3, cv::Scalar(9)), 0.0, "CV_16UC3"},
      {"BGRA", cv::Mat(48, 64, CV_8UC4, cv::Scalar(9)), 0.0, "CV_8UC4"},
      {"float", cv::Mat(48, 64, CV_32FC3, cv::Scalar(9)), 0.0, "CV_32FC3"},
      {"too wide", cv::Mat(16, kMaxWidth_px + 2, CV_8UC3, cv::Scalar(9)), 0.0, "larger"},
      {"NaN stamp", good, std::nan(""), "stamp_s"},
      {"infinite stamp", good, std::numeric_limits<double>::infinity(), "stamp_s"},
  };
  for (EncoderSettings s : {EncoderSettings{}, h264Settings()}) {
    auto enc = makeEncoder(s);
    for (const Case& c : cases) {
      EncodedPicture p;
      ASSERT_NO_THROW(p = enc->encode(c.frame, c.stamp_s)) << c.what;
      EXPECT_FALSE(p.ok()) << c.what;
      EXPECT_TRUE(p.bytes.empty()) << c.what;
      EXPECT_FALSE(p.keyframe) << c.what;
      EXPECT_NE(p.error.find(c.expected), std::string::npos)
          << encodingName(s.encoding) << " " << c.what << ": " << p.error;
    }
    // The encoder is still fine, and the first real H.264 picture is an IDR.
    const EncodedPicture p = enc->encode(good, 1.0);
    ASSERT_TRUE(p.ok()) << p.error;
    EXPECT_TRUE(p.keyframe);
    EXPECT_EQ(p.width_px, 64);
    EXPECT_EQ(p.height_px, 48);
  }
  // A 3-D Mat is no image either.
  const int dims[] = {4, 4, 4};
  auto enc = makeEncoder(h264Settings());
  EXPECT_NE(enc->encode(cv::Mat(3, dims, CV_8UC3), 0.0).error.find("2-D"), std::string::npos);
}

TEST(Video, ExtremeBitratesAndFrameRatesAreTaken) {
  for (const cv::Size size : {cv::Size(64, 48), cv::Size(640, 480)}) {
    const auto frames = noisyFrames(12, size, 4.0);
    for (int kbps : {kMinBitrate_kbps, kMaxBitrate_kbps}) {
      for (double hz : {kMinFrameRate_hz, kMaxFrameRate_hz}) {
        EncoderSettings s = h264Settings();
        s.bitrate_kbps = kbps;
        s.frame_rate_hz = hz;
        auto enc = makeEncoder(s);
        for (std::size_t i = 0; i < frames.size(); ++i) {
          if (i == 4) {  // and the other extreme at run time
            enc->setBitrate(kMinBitrate_kbps + kMaxBitrate_kbps - kbps);
            enc->setFrameRate(kMinFrameRate_hz + kMaxFrameRate_hz - hz);
          }
          const EncodedPicture p = enc->encode(frames[i].bgr, static_cast<double>(i) / hz);
          EXPECT_TRUE(p.ok()) << size.width << " px " << kbps << " kbit/s " << hz << " Hz, " << i
                              << ": " << p.error;
        }
      }
    }
  }
}

TEST(Video, SettersFromAnotherThreadWhileEncoding) {
  auto enc = makeEncoder(h264Settings());
  const auto frames = noisyFrames(60, {160, 120}, 4.0);
  std::atomic<bool> done{false};
  std::thread other([&] {
    int i = 0;
    while (!done) {
      enc->setBitrate(i % 2 ? 300 : 800);
      enc->setFrameRate(i % 2 ? 25.0 : 30.0);
      enc->requestKeyframe();
      (void)enc->settings();
      ++i;
      std::this_thread::yield();
    }
  });
  int keyframes = 0;
  for (const Frame& f : frames) {
    const EncodedPicture p = enc->encode(f.bgr, f.stamp_s);
    ASSERT_TRUE(p.ok()) << p.error;
    keyframes += p.keyframe ? 1 : 0;
  }
  done = true;
  other.join();
  EXPECT_GE(keyframes, 1);
}

}  // namespace
}  // namespace clickgo::video::test
