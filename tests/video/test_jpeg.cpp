/// @file test_jpeg.cpp
/// @brief JPEG through the Encoder interface: round trips on simulator and noisy frames,
/// every picture a keyframe, quality, scale and odd sizes.

#include <gtest/gtest.h>

#include "video_test_support.hpp"

namespace clickgo::video::test {
namespace {

EncoderSettings jpeg(int quality) {
  EncoderSettings s;
  s.encoding = Encoding::jpeg;
  s.jpeg_quality = quality;
  return s;
}

TEST(Jpeg, RoundTripOnMovingSimulatorFrames) {
  const auto frames = simFrames(30);
  auto enc = makeEncoder(jpeg(80));
  EXPECT_EQ(enc->encoding(), Encoding::jpeg);
  Decoder dec;
  for (const Frame& f : frames) {
    const EncodedPicture p = enc->encode(f.bgr, f.stamp_s);
    ASSERT_TRUE(p.ok()) << p.error;
    EXPECT_TRUE(p.keyframe);
    EXPECT_EQ(p.encoding, Encoding::jpeg);
    EXPECT_EQ(p.width_px, 640);
    EXPECT_EQ(p.height_px, 480);
    EXPECT_EQ(p.stamp_s, f.stamp_s);
    EXPECT_GT(p.encode_time_s, 0.0);
    ASSERT_GE(p.bytes.size(), 4u);
    EXPECT_EQ(p.bytes[0], 0xFF);
    EXPECT_EQ(p.bytes[1], 0xD8);
    std::string error;
    const auto image = dec.decode(Encoding::jpeg, p.bytes, &error);
    ASSERT_TRUE(image) << error;
    EXPECT_EQ(error, "");
    EXPECT_EQ(image->size(), f.bgr.size());
    EXPECT_EQ(image->type(), CV_8UC3);
    EXPECT_GE(psnrY(f.bgr, *image), 38.0);
  }
  // requestKeyframe, setBitrate, setFrameRate: accepted, nothing to do for JPEG.
  enc->requestKeyframe();
  enc->setBitrate(200);
  enc->setFrameRate(10.0);
  EXPECT_TRUE(enc->encode(frames[0].bgr, 5.0).keyframe);
}

TEST(Jpeg, QualitySetsSizeAndFidelity) {
  const auto frames = noisyFrames(1, {320, 240}, 6.0);
  const EncodedPicture low = makeEncoder(jpeg(30))->encode(frames[0].bgr, 0.0);
  const EncodedPicture high = makeEncoder(jpeg(95))->encode(frames[0].bgr, 0.0);
  ASSERT_TRUE(low.ok() && high.ok());
  EXPECT_LT(low.bytes.size() * 2, high.bytes.size());
  Decoder dec;
  const double psnr_low = psnrY(frames[0].bgr, *dec.decode(Encoding::jpeg, low.bytes));
  const double psnr_high = psnrY(frames[0].bgr, *dec.decode(Encoding::jpeg, high.bytes));
  EXPECT_GT(psnr_high, psnr_low + 3.0);
  EXPECT_GT(psnr_low, 25.0);  // noise costs fidelity, the picture is still there
}

TEST(Jpeg, OddSizesAsTheyAreAndScale) {
  const auto frames = noisyFrames(1, {641, 481}, 2.0);
  auto enc = makeEncoder(jpeg(80));
  Decoder dec;
  EncodedPicture p = enc->encode(frames[0].bgr, 0.0);
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p.width_px, 641);
  EXPECT_EQ(p.height_px, 481);
  EXPECT_EQ(dec.decode(Encoding::jpeg, p.bytes)->size(), cv::Size(641, 481));
  enc->setScale(0.5);
  p = enc->encode(frames[0].bgr, 0.1);
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p.width_px, 321);  // lround(320.5)
  EXPECT_EQ(p.height_px, 241);
  EXPECT_EQ(dec.decode(Encoding::jpeg, p.bytes)->size(), cv::Size(321, 241));
  // A 1 x 1 picture is a picture.
  p = makeEncoder(jpeg(80))->encode(cv::Mat(1, 1, CV_8UC3, cv::Scalar(1, 2, 3)), 0.0);
  ASSERT_TRUE(p.ok()) << p.error;
  EXPECT_EQ(dec.decode(Encoding::jpeg, p.bytes)->size(), cv::Size(1, 1));
}

TEST(Jpeg, RoiAndStridedInput) {
  const auto frames = simFrames(1);
  const cv::Mat roi = frames[0].bgr(cv::Rect(11, 7, 300, 200));  // not continuous
  ASSERT_FALSE(roi.isContinuous());
  const EncodedPicture p = makeEncoder(jpeg(90))->encode(roi, 0.0);
  ASSERT_TRUE(p.ok());
  Decoder dec;
  EXPECT_GE(psnrY(roi, *dec.decode(Encoding::jpeg, p.bytes)), 38.0);
}

}  // namespace
}  // namespace clickgo::video::test
