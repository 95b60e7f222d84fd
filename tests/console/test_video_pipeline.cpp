// The console's video path: JPEG and H.264 decoded in order, lost samples and a console that
// joins late asking for a keyframe, pictures sent smaller shown at the camera's size, and the
// link reports.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "clickgo/console/video_pipeline.hpp"
#include "clickgo/video/encoder.hpp"

namespace clickgo::console {
namespace {

/// A moving test picture: a gradient with a box that slides.
cv::Mat picture(int i, int w = 320, int h = 240) {
  cv::Mat m(h, w, CV_8UC3);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      m.at<cv::Vec3b>(y, x) = {static_cast<uchar>(x), static_cast<uchar>(y), 128};
    }
  }
  cv::rectangle(m, {(i * 4) % (w - 40), 60, 40, 40}, {0, 0, 255}, cv::FILLED);
  return m;
}

/// Frames of an encoder, numbered like the agent's.
class Source {
 public:
  explicit Source(video::Encoding e, double scale = 1.0) {
    video::EncoderSettings s;
    s.encoding = e;
    s.bitrate_kbps = 500;
    s.scale = scale;
    encoder_ = video::makeEncoder(s);
  }
  transport::VideoFrame next() {
    const cv::Mat bgr = picture(static_cast<int>(seq_));
    const auto pic = encoder_->encode(bgr, seq_ / 30.0);
    EXPECT_TRUE(pic.ok()) << pic.error;
    transport::VideoFrame f;
    f.frame_id = 100 + seq_;
    f.seq = ++seq_;
    f.stamp_s = seq_ / 30.0;
    f.width_px = bgr.cols;
    f.height_px = bgr.rows;
    f.encoding = video::encodingName(encoder_->encoding());
    f.keyframe = pic.keyframe;
    f.data = pic.bytes;
    return f;
  }
  video::Encoder& encoder() { return *encoder_; }

 private:
  std::unique_ptr<video::Encoder> encoder_;
  std::uint64_t seq_ = 0;
};

TEST(VideoPipeline, H264IsDecodedInOrderAndTheNewestShown) {
  VideoPipeline p;
  Source src(video::Encoding::h264);
  EXPECT_TRUE(p.push(src.next(), 0.0, std::nullopt));  // IDR
  for (int i = 0; i < 9; ++i) {
    EXPECT_FALSE(p.push(src.next(), 0.01 * i, std::nullopt)) << "a decode is pending already";
  }
  std::string why;
  const auto shown = p.decode(0.2, &why);
  ASSERT_TRUE(shown) << why;
  EXPECT_TRUE(why.empty()) << why;
  EXPECT_EQ(shown->meta.seq, 10u);
  EXPECT_EQ(shown->image.width(), 320);
  EXPECT_EQ(shown->meta.data.size(), 0u) << "bytes dropped once decoded";
  EXPECT_EQ(p.counters().decoded, 10u);
  // The picture is the input's (the box is red where it was drawn).
  const QRgb c = shown->image.pixel(9 * 4 + 20, 80);
  EXPECT_GT(qRed(c), 200);
  EXPECT_LT(qGreen(c), 60);
  // Nothing lost: no keyframe request.
  const auto r = p.report(2.0, 0.1);
  ASSERT_TRUE(r);
  EXPECT_FALSE(r->keyframe_request);
  EXPECT_EQ(r->frames_received, 10u);
}

TEST(VideoPipeline, AConsoleThatJoinsMidStreamAsksForAKeyframeAndWaits) {
  VideoPipeline p;
  Source src(video::Encoding::h264);
  (void)src.next();  // the IDR this console missed
  p.push(src.next(), 0.0, std::nullopt);
  std::string why;
  EXPECT_FALSE(p.decode(0.0, &why));
  EXPECT_NE(why.find("keyframe"), std::string::npos) << why;
  const auto r = p.report(0.01, -1.0);
  ASSERT_TRUE(r) << "a keyframe request goes at once";
  EXPECT_TRUE(r->keyframe_request);
  EXPECT_FALSE(p.report(0.2, -1.0)) << "not again within 0.5 s";
  src.encoder().requestKeyframe();
  p.push(src.next(), 0.3, std::nullopt);
  EXPECT_TRUE(p.decode(0.3, &why)) << why;
  const auto later = p.report(1.5, -1.0);
  ASSERT_TRUE(later);
  EXPECT_FALSE(later->keyframe_request) << "decoding again";
}

TEST(VideoPipeline, ALostSampleStopsTheH264PicturesUntilAKeyframe) {
  VideoPipeline p;
  Source src(video::Encoding::h264);
  p.push(src.next(), 0.0, std::nullopt);
  ASSERT_TRUE(p.decode(0.0, nullptr));
  (void)src.next();  // lost on the way
  p.push(src.next(), 0.1, std::nullopt);
  std::string why;
  EXPECT_FALSE(p.decode(0.1, &why)) << "a picture after a lost one is not shown";
  EXPECT_EQ(p.counters().lost, 1u);
  const auto r = p.report(0.11, 0.1);
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->keyframe_request);
  src.encoder().requestKeyframe();
  p.push(src.next(), 0.2, std::nullopt);
  EXPECT_TRUE(p.decode(0.2, &why)) << why;
}

TEST(VideoPipeline, JpegKeepsOnlyTheNewestAndAPictureSentSmallerIsShownAtCameraSize) {
  VideoPipeline p;
  Source src(video::Encoding::jpeg, 0.5);
  for (int i = 0; i < 3; ++i) {
    p.push(src.next(), 0.0, std::nullopt);
  }
  std::string why;
  const auto shown = p.decode(0.0, &why);
  ASSERT_TRUE(shown) << why;
  EXPECT_EQ(shown->meta.seq, 3u);
  EXPECT_EQ(p.counters().decoded, 1u) << "older JPEG pictures are not decoded";
  EXPECT_EQ(shown->image.width(), 320) << "sent 160 wide, shown at the camera's 320";
  EXPECT_EQ(shown->image.height(), 240);
}

TEST(VideoPipeline, GarbageIsAnErrorNotACrash) {
  VideoPipeline p;
  transport::VideoFrame f;
  f.seq = 1;
  f.encoding = "h264";
  f.data = {0, 0, 0, 1, 0x65, 0xff, 0x00, 0x13};
  p.push(f, 0.0, std::nullopt);
  std::string why;
  EXPECT_FALSE(p.decode(0.0, &why));
  EXPECT_FALSE(why.empty());
  f.seq = 2;
  f.encoding = "jpeg";
  f.data = {0xff, 0xd8, 0xff};
  p.push(f, 0.0, std::nullopt);
  EXPECT_FALSE(p.decode(0.0, &why));
  EXPECT_NE(why.find("frame"), std::string::npos) << why;
}

}  // namespace
}  // namespace clickgo::console
