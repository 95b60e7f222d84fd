/// @file test_h264.cpp
/// @brief The H.264 stream contract on simulator and noisy frames: one Annex B access unit
/// per frame (NAL types read here, not by the library), keyframe flag exactly on IDR, SPS and
/// PPS before IDR slices, constrained baseline, the IDR period, keyframe requests, bitrate,
/// run-time changes, size changes, odd sizes, no empty pictures; ffprobe if installed.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <random>

#include "clickgo/video/annexb.hpp"
#include "video_test_support.hpp"

namespace clickgo::video::test {
namespace {

EncoderSettings h264(int bitrate_kbps = 1000, double keyframe_interval_s = 1.0) {
  EncoderSettings s;
  s.encoding = Encoding::h264;
  s.bitrate_kbps = bitrate_kbps;
  s.keyframe_interval_s = keyframe_interval_s;
  return s;
}

bool contains(const std::vector<int>& v, int x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

/// Everything the contract says of one picture, read with the tests' own NAL reader.
void expectContract(const EncodedPicture& p, const std::string& label) {
  ASSERT_TRUE(p.ok()) << label << ": " << p.error;
  ASSERT_FALSE(p.skipped) << label;
  ASSERT_GE(p.bytes.size(), 5u) << label;
  EXPECT_EQ(p.encoding, Encoding::h264);
  // Annex B: the bytes begin with a start code.
  const bool start_code =
      (p.bytes[0] == 0 && p.bytes[1] == 0 && p.bytes[2] == 1) ||
      (p.bytes[0] == 0 && p.bytes[1] == 0 && p.bytes[2] == 0 && p.bytes[3] == 1);
  EXPECT_TRUE(start_code) << label;
  const std::vector<int> types = nalTypesOf(p.bytes);
  ASSERT_FALSE(types.empty()) << label;
  EXPECT_FALSE(contains(types, -1)) << label << ": a unit with forbidden_zero_bit";
  // One slice per picture; everything else before it.
  const auto slices =
      std::count_if(types.begin(), types.end(), [](int t) { return t == 1 || t == 5; });
  EXPECT_EQ(slices, 1) << label;
  const bool slice_last = types.back() == 1 || types.back() == 5;
  EXPECT_TRUE(slice_last) << label << ": units after the slice";
  for (int t : types) {
    EXPECT_TRUE(t == 1 || t == 5 || t == 6 || t == 7 || t == 8 || t == 9) << label << " type " << t;
  }
  // Keyframe exactly on IDR; an IDR with SPS and PPS before its slice.
  const bool idr = contains(types, 5);
  EXPECT_EQ(p.keyframe, idr) << label;
  if (idr) {
    EXPECT_TRUE(contains(types, 7) && contains(types, 8)) << label;
    const std::vector<std::uint8_t> sps = spsPayload(p.bytes);
    ASSERT_GE(sps.size(), 3u) << label;
    EXPECT_EQ(sps[0], 66) << label << ": profile_idc is not baseline";
    EXPECT_NE(sps[1] & 0x40, 0) << label << ": constraint_set1_flag (constrained baseline)";
  }
  // And the library agrees with the reading here.
  EXPECT_EQ(annexb::checkAccessUnit(p.bytes.data(), p.bytes.size()), "") << label;
  EXPECT_EQ(annexb::isIdr(p.bytes.data(), p.bytes.size()), idr) << label;
}

std::vector<double> keyframeStamps(const std::vector<EncodedPicture>& pictures) {
  std::vector<double> out;
  for (const EncodedPicture& p : pictures) {
    if (p.keyframe) {
      out.push_back(p.stamp_s);
    }
  }
  return out;
}

TEST(H264, EveryPictureIsOneAnnexBAccessUnitOfTheContract) {
  const auto frames = simFrames(90);
  auto enc = makeEncoder(h264());
  EXPECT_EQ(enc->encoding(), Encoding::h264);
  const auto pictures = encodeAll(*enc, frames);
  ASSERT_EQ(pictures.size(), frames.size());
  for (std::size_t i = 0; i < pictures.size(); ++i) {
    expectContract(pictures[i], "picture " + std::to_string(i));
    EXPECT_EQ(pictures[i].stamp_s, frames[i].stamp_s);
    EXPECT_EQ(pictures[i].width_px, 640);
    EXPECT_EQ(pictures[i].height_px, 480);
    EXPECT_GT(pictures[i].encode_time_s, 0.0);
  }
  EXPECT_TRUE(pictures[0].keyframe);
}

TEST(H264, KeyframeFlagExactlyOnIdrOnNoisyFramesAndRequests) {
  const auto frames = noisyFrames(60, {320, 240});
  auto enc = makeEncoder(h264(800, 0.5));
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (i % 7 == 3) {
      enc->requestKeyframe();
    }
    expectContract(enc->encode(frames[i].bgr, frames[i].stamp_s), "picture " + std::to_string(i));
  }
}

TEST(H264, IdrPeriodIsAtMostTheKeyframeInterval) {
  const auto frames = noisyFrames(150, {160, 120}, 3.0);
  for (double interval_s : {1.0, 0.5, 2.0, 0.1}) {
    auto enc = makeEncoder(h264(300, interval_s));
    const auto stamps = keyframeStamps(encodeAll(*enc, frames));
    ASSERT_FALSE(stamps.empty());
    EXPECT_EQ(stamps.front(), 0.0);
    for (std::size_t i = 1; i < stamps.size(); ++i) {
      const double gap_s = stamps[i] - stamps[i - 1];
      EXPECT_LE(gap_s, interval_s + 1e-9) << interval_s;
      EXPECT_GE(gap_s, interval_s - 1.0 / 30.0 - 1e-9) << interval_s << ": IDRs too often";
    }
    const double last_gap_s = frames.back().stamp_s - stamps.back();
    EXPECT_LT(last_gap_s, interval_s) << interval_s;
  }
}

TEST(H264, IdrPeriodFollowsTheStampsAndTheFrameRate) {
  // 15 fps stamps with 3 ms of jitter, frame rate set to 15: IDRs still at most 1 s apart
  // (within the jitter).
  auto frames = noisyFrames(90, {160, 120}, 3.0, 15.0);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(-0.003, 0.003);
  for (std::size_t i = 1; i < frames.size(); ++i) {
    frames[i].stamp_s += jitter(rng);
  }
  auto enc = makeEncoder(h264(300));
  enc->setFrameRate(15.0);
  const auto stamps = keyframeStamps(encodeAll(*enc, frames));
  ASSERT_GE(stamps.size(), 5u);
  for (std::size_t i = 1; i < stamps.size(); ++i) {
    EXPECT_LE(stamps[i] - stamps[i - 1], 1.0 + 0.006);
    EXPECT_GE(stamps[i] - stamps[i - 1], 1.0 - 1.0 / 15.0 - 0.006);
  }
  // Stamps that go backwards (a restarted clock): an IDR at once.
  const EncodedPicture back = enc->encode(frames[5].bgr, 0.2);
  expectContract(back, "backwards");
  EXPECT_TRUE(back.keyframe);
}

TEST(H264, RequestKeyframeMakesTheNextPictureIdr) {
  const auto frames = simFrames(50);
  auto enc = makeEncoder(h264(1000, 100.0));  // no periodic IDR within the test
  const std::vector<std::size_t> requests = {5, 6, 17, 40};
  std::vector<std::size_t> keyframes;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (std::find(requests.begin(), requests.end(), i) != requests.end()) {
      enc->requestKeyframe();
      enc->requestKeyframe();  // twice is once
    }
    const EncodedPicture p = enc->encode(frames[i].bgr, frames[i].stamp_s);
    expectContract(p, "picture " + std::to_string(i));
    if (p.keyframe) {
      keyframes.push_back(i);
    }
  }
  EXPECT_EQ(keyframes, (std::vector<std::size_t>{0, 5, 6, 17, 40}));
}

TEST(H264, RoundTripPsnrOnMovingSimulatorFramesWithoutFrameDelay) {
  const auto frames = simFrames(90);
  auto enc = makeEncoder(h264(1000));
  Decoder dec;
  EXPECT_TRUE(dec.waitingForKeyframe());
  double sum_db = 0.0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const EncodedPicture p = enc->encode(frames[i].bgr, frames[i].stamp_s);
    ASSERT_TRUE(p.ok()) << p.error;
    std::string error;
    const auto image = dec.decode(Encoding::h264, p.bytes, &error);
    ASSERT_TRUE(image) << "picture " << i << ": " << error;  // out of the call it went into
    EXPECT_FALSE(dec.waitingForKeyframe());
    ASSERT_EQ(image->size(), frames[i].bgr.size());
    ASSERT_EQ(image->type(), CV_8UC3);
    const double db = psnrY(frames[i].bgr, *image);
    EXPECT_GE(db, 36.0) << "picture " << i;
    sum_db += db;
    if (i > 0) {  // it is this frame, not the one before (the camera moves)
      EXPECT_GT(db, psnrY(frames[i - 1].bgr, *image) + 3.0) << "picture " << i;
    }
  }
  EXPECT_GE(sum_db / static_cast<double>(frames.size()), 38.0);
}

TEST(H264, DecoderStartingMidStreamWaitsForTheNextIdr) {
  const auto frames = simFrames(70);
  const auto pictures = encodeAll(*makeEncoder(h264(1000)), frames);
  ASSERT_TRUE(pictures[30].keyframe);
  Decoder late;
  for (std::size_t i = 10; i < pictures.size(); ++i) {
    std::string error;
    const auto image = late.decode(Encoding::h264, pictures[i].bytes, &error);
    if (i < 30) {
      EXPECT_FALSE(image) << i;
      EXPECT_NE(error.find("waiting for a keyframe"), std::string::npos) << error;
      EXPECT_TRUE(late.waitingForKeyframe());
    } else {
      ASSERT_TRUE(image) << i << ": " << error;
      EXPECT_FALSE(late.waitingForKeyframe());
      EXPECT_GE(psnrY(frames[i].bgr, *image), 36.0) << i;
    }
  }
}

TEST(H264, BitrateWithinAThirdOfTheTargetOverNinetyFrames) {
  const auto frames = simFrames(90);
  for (int kbps : {500, 1000}) {
    const auto pictures = encodeAll(*makeEncoder(h264(kbps)), frames);
    const double measured = bitrate_kbps(pictures, 30.0);
    EXPECT_GE(measured, 0.65 * kbps) << kbps;
    EXPECT_LE(measured, 1.35 * kbps) << kbps;
    std::printf("[ info ] target %d kbit/s: %.0f kbit/s over 90 simulator frames\n", kbps,
                measured);
  }
}

TEST(H264, BitrateAndFrameRateChangeAtRunTime) {
  const auto frames = noisyFrames(210, {320, 240}, 4.0);
  auto enc = makeEncoder(h264(1000, 1.0));
  std::vector<EncodedPicture> first;
  for (std::size_t i = 0; i < 90; ++i) {
    first.push_back(enc->encode(frames[i].bgr, frames[i].stamp_s));
  }
  enc->setBitrate(300);
  std::vector<EncodedPicture> second;
  for (std::size_t i = 90; i < 210; ++i) {
    EncodedPicture p = enc->encode(frames[i].bgr, frames[i].stamp_s);
    expectContract(p, "after setBitrate " + std::to_string(i));
    if (i >= 120) {
      second.push_back(std::move(p));
    }
  }
  const double before = bitrate_kbps(first, 30.0);
  const double after = bitrate_kbps(second, 30.0);
  EXPECT_NEAR(before, 1000.0, 350.0);
  EXPECT_NEAR(after, 300.0, 105.0);
  // The same at 15 fps: the target holds per second, so pictures get about twice as big.
  auto slow = makeEncoder(h264(300, 1.0));
  slow->setFrameRate(15.0);
  const auto slow_frames = noisyFrames(90, {320, 240}, 4.0, 15.0);
  const double at_15 = bitrate_kbps(encodeAll(*slow, slow_frames), 15.0);
  EXPECT_NEAR(at_15, 300.0, 105.0);
  std::printf("[ info ] 1000 -> 300 kbit/s: %.0f then %.0f kbit/s; 300 kbit/s at 15 fps: %.0f\n",
              before, after, at_15);
}

TEST(H264, SizeChangesReinitialiseWithAnIdrTheDecoderFollows) {
  const auto frames = simFrames(80);
  auto enc = makeEncoder(h264(1000, 100.0));
  Decoder dec;
  struct Phase {
    std::size_t first;
    double scale;
    cv::Size input, output;
  };
  const std::vector<Phase> phases = {{0, 1.0, {640, 480}, {640, 480}},
                                     {20, 0.5, {640, 480}, {320, 240}},
                                     {40, 0.5, {320, 240}, {160, 120}},
                                     {60, 0.5, {640, 480}, {320, 240}}};
  cv::Mat small;
  for (const Phase& ph : phases) {
    enc->setScale(ph.scale);
    for (std::size_t i = ph.first; i < ph.first + 20; ++i) {
      cv::Mat input = frames[i].bgr;
      if (ph.input != input.size()) {
        cv::resize(input, small, ph.input, 0, 0, cv::INTER_AREA);
        input = small;
      }
      const EncodedPicture p = enc->encode(input, frames[i].stamp_s);
      expectContract(p, "picture " + std::to_string(i));
      EXPECT_EQ(p.keyframe, i == ph.first) << i;
      EXPECT_EQ(cv::Size(p.width_px, p.height_px), ph.output) << i;
      std::string error;
      const auto image = dec.decode(Encoding::h264, p.bytes, &error);
      ASSERT_TRUE(image) << i << ": " << error;
      EXPECT_EQ(image->size(), ph.output) << i;
    }
  }
}

TEST(H264, NoEmptyPictureForAnyFrameEvenFarOverTheBudget) {
  // Scene cuts on every frame between the simulator and fresh noise, at 50 kbit/s: openh264
  // with its default frame skipping drops frames here; with it off every frame is a picture.
  const auto sim = simFrames(30);
  const auto noise = noisyFrames(30, {640, 480}, 25.0);
  auto enc = makeEncoder(h264(kMinBitrate_kbps, 1.0));
  std::vector<EncodedPicture> pictures;
  for (std::size_t i = 0; i < 60; ++i) {
    const Frame& f = (i % 2 == 0) ? sim[i / 2] : noise[i / 2];
    pictures.push_back(enc->encode(f.bgr, static_cast<double>(i) / 30.0));
    expectContract(pictures.back(), "picture " + std::to_string(i));
    EXPECT_FALSE(pictures.back().skipped);
    EXPECT_FALSE(pictures.back().bytes.empty());
  }
  std::printf(
      "[ info ] 50 kbit/s target on scene cuts: %.0f kbit/s, %zu IDRs in 60 pictures "
      "(none skipped)\n",
      bitrate_kbps(pictures, 30.0), keyframeStamps(pictures).size());
}

TEST(H264, OddSizesLoseTheirLastColumnAndRow) {
  const auto frames = noisyFrames(3, {641, 481}, 2.0);
  auto enc = makeEncoder(h264(2000));
  Decoder dec;
  for (const Frame& f : frames) {
    const EncodedPicture p = enc->encode(f.bgr, f.stamp_s);
    expectContract(p, "641 x 481");
    EXPECT_EQ(p.width_px, 640);
    EXPECT_EQ(p.height_px, 480);
    const auto image = dec.decode(Encoding::h264, p.bytes);
    ASSERT_TRUE(image);
    EXPECT_GE(psnrY(f.bgr(cv::Rect(0, 0, 640, 480)), *image), 30.0);
  }
  // A scaled size is rounded down to even: 640 x 480 x 0.33 = 211.2 x 158.4 -> 210 x 158.
  enc->setScale(0.33);
  EncodedPicture p = enc->encode(frames[0].bgr(cv::Rect(0, 0, 640, 480)), 1.0);
  expectContract(p, "scale 0.33");
  EXPECT_EQ(cv::Size(p.width_px, p.height_px), cv::Size(210, 158));
  EXPECT_TRUE(p.keyframe);
  // The smallest picture is 16 x 16; below it, an error result.
  auto tiny = makeEncoder(h264());
  p = tiny->encode(cv::Mat(17, 17, CV_8UC3, cv::Scalar(10, 200, 30)), 0.0);
  expectContract(p, "17 x 17");
  EXPECT_EQ(cv::Size(p.width_px, p.height_px), cv::Size(16, 16));
  EXPECT_EQ(dec.decode(Encoding::h264, p.bytes)->size(), cv::Size(16, 16));
  for (const cv::Size size : {cv::Size(15, 15), cv::Size(200, 15), cv::Size(15, 200)}) {
    p = tiny->encode(cv::Mat(size, CV_8UC3, cv::Scalar::all(7)), 1.0);
    EXPECT_FALSE(p.ok());
    EXPECT_NE(p.error.find("16 x 16"), std::string::npos) << p.error;
  }
}

TEST(H264, NoisySyntheticFramesAndStridedInputRoundTrip) {
  const auto frames = noisyFrames(60, {640, 480}, 8.0);
  auto enc = makeEncoder(h264(1000));
  Decoder dec;
  double sum_db = 0.0;
  for (const Frame& f : frames) {
    const cv::Mat roi = f.bgr(cv::Rect(3, 5, 600, 440));  // not continuous
    const EncodedPicture p = enc->encode(roi, f.stamp_s);
    expectContract(p, "noisy");
    const auto image = dec.decode(Encoding::h264, p.bytes);
    ASSERT_TRUE(image);
    sum_db += psnrY(roi, *image);
  }
  // Fresh noise on every frame costs bits; the picture under it is there.
  EXPECT_GE(sum_db / static_cast<double>(frames.size()), 26.0);
  std::printf("[ info ] noisy 600 x 440 at 1000 kbit/s: PSNR-Y %.1f dB\n",
              sum_db / static_cast<double>(frames.size()));
}

void writeStream(const std::string& path, const std::vector<EncodedPicture>& pictures,
                 std::size_t first = 0) {
  std::ofstream out(path, std::ios::binary);
  for (std::size_t i = first; i < pictures.size(); ++i) {
    out.write(reinterpret_cast<const char*>(pictures[i].bytes.data()),
              static_cast<std::streamsize>(pictures[i].bytes.size()));
  }
}

TEST(H264, FfmpegDecodesTheConcatenatedStreamAlsoFromAnIdrMidStream) {
  // libavcodec's own H.264 decoder (through OpenCV's videoio), independent of openh264.
  const auto frames = simFrames(60);
  const auto pictures = encodeAll(*makeEncoder(h264(1000)), frames);
  ASSERT_TRUE(pictures[30].keyframe);
  for (std::size_t first : {std::size_t{0}, std::size_t{30}}) {
    const std::string path = tempPath("stream_" + std::to_string(first) + ".h264");
    writeStream(path, pictures, first);
    cv::VideoCapture capture(path, cv::CAP_FFMPEG);
    if (!capture.isOpened()) {
      std::remove(path.c_str());
      GTEST_SKIP() << "OpenCV has no FFmpeg backend here";
    }
    std::size_t count = 0;
    cv::Mat image;
    while (capture.read(image)) {
      const std::size_t i = first + count++;
      ASSERT_LT(i, frames.size());
      ASSERT_EQ(image.size(), cv::Size(640, 480));
      EXPECT_GE(psnrY(frames[i].bgr, image), 35.0) << "picture " << i;
    }
    std::remove(path.c_str());
    EXPECT_EQ(count, pictures.size() - first) << "from picture " << first;
  }
}

TEST(H264, FfprobeDecodesTheConcatenatedStream) {
  if (std::system("command -v ffprobe > /dev/null 2>&1") != 0) {
    GTEST_SKIP() << "ffprobe is not installed";
  }
  const auto frames = simFrames(45);
  const auto pictures = encodeAll(*makeEncoder(h264(1000)), frames);
  const std::string path = tempPath("stream.h264");
  writeStream(path, pictures);
  const std::string command =
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=nb_read_frames,width,height -of csv=p=0 " +
      path + " 2>&1";
  std::string output;
  if (FILE* pipe = ::popen(command.c_str(), "r")) {
    char buffer[256];
    while (std::fgets(buffer, sizeof(buffer), pipe) != nullptr) {
      output += buffer;
    }
    ::pclose(pipe);
  }
  std::remove(path.c_str());
  EXPECT_NE(output.find("640,480"), std::string::npos) << output;
  EXPECT_NE(output.find("45"), std::string::npos) << output;  // every picture a frame
  EXPECT_EQ(output.find("rror"), std::string::npos) << output;
}

}  // namespace
}  // namespace clickgo::video::test
