/// @file bench_video.cpp
/// @brief Figures of clickgo::video on 640 x 480 simulator frames at 30 fps (the robot turning,
/// the camera panning, a person walking): bitrate, picture sizes, encode and decode time,
/// PSNR-Y, for JPEG q80 and H.264 at 500 and 1000 kbit/s. Not a test; run by hand:
///   bench_video [frames (300)] [-v: a line per picture]

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "video_test_support.hpp"

namespace {

using clickgo::video::Decoder;
using clickgo::video::EncodedPicture;
using clickgo::video::EncoderSettings;
using clickgo::video::Encoding;

double percentile_ms(std::vector<double> seconds, double p) {
  if (seconds.empty()) {
    return 0.0;
  }
  std::sort(seconds.begin(), seconds.end());
  const auto i = static_cast<std::size_t>(p * static_cast<double>(seconds.size() - 1) + 0.5);
  return 1000.0 * seconds[std::min(i, seconds.size() - 1)];
}

bool g_verbose = false;

void row(const char* name, const EncoderSettings& settings,
         const std::vector<clickgo::video::test::Frame>& frames, double rate_hz) {
  auto encoder = clickgo::video::makeEncoder(settings);
  Decoder decoder;
  std::vector<double> encode_s, decode_s;
  double psnr_sum = 0.0, psnr_min = 99.0;
  std::size_t bytes = 0, max_bytes = 0, key_bytes = 0, keyframes = 0, decoded = 0, failed = 0;
  for (const auto& f : frames) {
    const EncodedPicture p = encoder->encode(f.bgr, f.stamp_s);
    if (!p.ok()) {
      ++failed;
      continue;
    }
    encode_s.push_back(p.encode_time_s);
    bytes += p.bytes.size();
    max_bytes = std::max(max_bytes, p.bytes.size());
    if (p.keyframe) {
      ++keyframes;
      key_bytes += p.bytes.size();
    }
    const auto start = std::chrono::steady_clock::now();
    const auto image = decoder.decode(settings.encoding, p.bytes);
    decode_s.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    if (image) {
      ++decoded;
      const double psnr = clickgo::video::test::psnrY(f.bgr, *image);
      psnr_sum += psnr;
      psnr_min = std::min(psnr_min, psnr);
      if (g_verbose) {
        std::printf("  %s %3zu %6zu bytes %s %5.2f ms %5.1f dB\n", name, decoded - 1,
                    p.bytes.size(), p.keyframe ? "IDR" : "   ", 1000.0 * p.encode_time_s, psnr);
      }
    }
  }
  const double kbps =
      8.0 * static_cast<double>(bytes) / (static_cast<double>(frames.size()) / rate_hz) / 1000.0;
  std::printf(
      "| %-17s | %7.0f | %9zu | %9zu | %6.2f | %6.2f | %6.2f | %6.2f | %5.1f (%4.1f) |%s\n", name,
      kbps, max_bytes, keyframes ? key_bytes / keyframes : 0, percentile_ms(encode_s, 0.5),
      percentile_ms(encode_s, 0.99), percentile_ms(decode_s, 0.5), percentile_ms(decode_s, 0.99),
      decoded ? psnr_sum / static_cast<double>(decoded) : 0.0, psnr_min,
      failed || decoded != frames.size()
          ? (" " + std::to_string(failed) + " failed, " + std::to_string(decoded) + " decoded")
                .c_str()
          : "");
}

}  // namespace

int main(int argc, char** argv) {
  int count = 300;
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "-v") {
      g_verbose = true;
    } else {
      count = std::max(1, std::atoi(argv[i]));
    }
  }
  const double rate_hz = 30.0;
  std::printf(
      "clickgo::video on %d simulator frames, 640 x 480 at %.0f fps (office world, "
      "webot turning left and right, camera panning)\n\n",
      count, rate_hz);
  const auto frames = clickgo::video::test::simFrames(count, rate_hz);

  std::printf(
      "| codec / setting   |  kbit/s | max bytes | key bytes | enc50  | enc99  | dec50  "
      "| dec99  | PSNR-Y (min) |\n");
  std::printf(
      "|-------------------|---------|-----------|-----------|--------|--------|--------"
      "|--------|--------------|\n");
  EncoderSettings jpeg;
  jpeg.encoding = Encoding::jpeg;
  jpeg.jpeg_quality = 80;
  row("JPEG q80", jpeg, frames, rate_hz);
  for (int kbps : {500, 1000}) {
    EncoderSettings h264;
    h264.encoding = Encoding::h264;
    h264.bitrate_kbps = kbps;
    h264.frame_rate_hz = rate_hz;
    h264.keyframe_interval_s = 1.0;
    row(("H.264 " + std::to_string(kbps) + " kbit/s").c_str(), h264, frames, rate_hz);
  }
  std::printf(
      "\nms per picture (p50 / p99); key bytes = mean keyframe size (H.264: IDR every "
      "1 s); PSNR-Y in dB, mean (min)\n");
  return 0;
}
