// Fuzz target: the console's picture decode (clickgo::video::Decoder, shared/video): the first
// byte picks JPEG or H.264 and how many access units the rest is cut into (one decoder for
// all of them, as the console keeps one per stream). decode() must refuse bad bytes with a
// reason: it never throws, never crashes.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <opencv2/core.hpp>
#include <string>

#include "clickgo/video/decoder.hpp"
#include "clickgo/video/encoder.hpp"

namespace {

void writeSeed(const std::string& path, std::uint8_t head, const std::vector<std::uint8_t>& b) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f != nullptr) {
    std::fputc(head, f);
    std::fwrite(b.data(), 1, b.size(), f);
    std::fclose(f);
  }
}

}  // namespace

/// CLICKGO_FUZZ_SEEDS=DIR: writes seed inputs (a small JPEG; an H.264 IDR and the P picture
/// after it, in one input) made with ClickGo's own encoders to DIR, then fuzzes as usual.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* dir = std::getenv("CLICKGO_FUZZ_SEEDS");
  if (dir == nullptr) {
    return 0;
  }
  cv::Mat img(48, 64, CV_8UC3);
  cv::randu(img, 0, 255);
  for (const auto enc : {clickgo::video::Encoding::jpeg, clickgo::video::Encoding::h264}) {
    clickgo::video::EncoderSettings s;
    s.encoding = enc;
    auto e = clickgo::video::makeEncoder(s);
    std::vector<std::uint8_t> bytes = e->encode(img, 0.0).bytes;
    if (enc == clickgo::video::Encoding::h264) {
      const auto p = e->encode(img, 0.04).bytes;  // 2 parts: head bit 1 (h264), (1 << 1)
      bytes.insert(bytes.end(), p.begin(), p.end());
      writeSeed(std::string(dir) + "/h264_idr_p", 0x03, bytes);
    } else {
      writeSeed(std::string(dir) + "/jpeg", 0x00, bytes);
    }
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) {
    return 0;
  }
  const bool h264 = (data[0] & 1) != 0;
  const std::size_t parts = 1 + ((data[0] >> 1) & 3);
  ++data;
  --size;
  clickgo::video::Decoder decoder;
  std::string why;
  const std::size_t step = size / parts + 1;
  for (std::size_t at = 0; at < size; at += step) {
    const std::size_t n = std::min(step, size - at);
    (void)decoder.decode(h264 ? clickgo::video::Encoding::h264 : clickgo::video::Encoding::jpeg,
                         data + at, n, &why);
  }
  return 0;
}
