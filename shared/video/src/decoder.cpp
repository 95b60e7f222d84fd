/// @file decoder.cpp
/// @brief JPEG (OpenCV, after a header check) and H.264 (openh264 DecodeFrameNoDelay, error
/// concealment off) decoding to BGR; see decoder.hpp.

#include "clickgo/video/decoder.hpp"

#include <wels/codec_api.h>

#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "clickgo/video/annexb.hpp"

namespace clickgo::video {
namespace {

/// Bytes of zeros kept after the access unit handed to openh264 (over-reads stay inside).
constexpr std::size_t kPadding = 64;

void keepLastMessage(void* context, int level, const char* message) {
  if (context != nullptr && message != nullptr && level <= WELS_LOG_WARNING) {
    *static_cast<std::string*>(context) = message;
  }
}

std::string sizeText(int width_px, int height_px) {
  return std::to_string(width_px) + " x " + std::to_string(height_px);
}

/// Reads the picture size from a JPEG's frame header; "" or what is wrong.
std::string readJpegSize(const std::uint8_t* d, std::size_t n, int* width_px, int* height_px) {
  if (n < 4 || d[0] != 0xFF || d[1] != 0xD8) {
    return "not a JPEG (no SOI marker)";
  }
  std::size_t end = n;
  while (end > 4 && d[end - 1] == 0) {
    --end;  // padding after the EOI marker
  }
  if (d[end - 2] != 0xFF || d[end - 1] != 0xD9) {
    return "JPEG truncated (no EOI marker at the end)";
  }
  std::size_t i = 2;
  while (i + 4 <= n) {
    if (d[i] != 0xFF) {
      return "JPEG header damaged (no marker at byte " + std::to_string(i) + ")";
    }
    const std::uint8_t marker = d[i + 1];
    if (marker == 0xFF) {
      ++i;  // fill byte
      continue;
    }
    if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) {
      i += 2;  // TEM, RSTn: no length
      continue;
    }
    if (marker == 0xD8 || marker == 0xD9 || marker == 0x00) {
      return "JPEG header damaged (marker FF " + std::to_string(marker) + ")";
    }
    const std::size_t length = (std::size_t{d[i + 2]} << 8) | d[i + 3];
    if (length < 2 || i + 2 + length > n) {
      return "JPEG segment runs past the end";
    }
    const bool sof =
        marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (sof) {
      if (length < 8) {
        return "JPEG frame header too short";
      }
      *height_px = (d[i + 5] << 8) | d[i + 6];
      *width_px = (d[i + 7] << 8) | d[i + 8];
      return "";
    }
    if (marker == 0xDA) {
      return "JPEG scan before any frame header";
    }
    i += 2 + length;
  }
  return "JPEG header ends before a frame header";
}

}  // namespace

struct Decoder::Impl {
  ISVCDecoder* h264 = nullptr;
  bool waiting = true;
  std::string last_message;
  std::vector<std::uint8_t> buffer;

  ~Impl() { destroyH264(); }

  void destroyH264() {
    if (h264 != nullptr) {
      h264->Uninitialize();
      WelsDestroyDecoder(h264);
    }
    h264 = nullptr;
  }

  std::string createH264() {
    if (WelsCreateDecoder(&h264) != 0 || h264 == nullptr) {
      h264 = nullptr;
      return "openh264: WelsCreateDecoder failed";
    }
    void* context = &last_message;
    WelsTraceCallback callback = &keepLastMessage;
    int level = WELS_LOG_WARNING;
    h264->SetOption(DECODER_OPTION_TRACE_CALLBACK_CONTEXT, &context);
    h264->SetOption(DECODER_OPTION_TRACE_CALLBACK, &callback);
    h264->SetOption(DECODER_OPTION_TRACE_LEVEL, &level);
    SDecodingParam param{};
    param.sVideoProperty.size = sizeof(param.sVideoProperty);
    param.sVideoProperty.eVideoBsType = VIDEO_BITSTREAM_AVC;
    param.eEcActiveIdc = ERROR_CON_DISABLE;  // never show a picture with errors
    param.uiTargetDqLayer = 0xff;
    param.bParseOnly = false;
    if (h264->Initialize(&param) != 0) {
      WelsDestroyDecoder(h264);
      h264 = nullptr;
      return "openh264: decoder Initialize failed";
    }
    return "";
  }

  std::optional<cv::Mat> decodeJpeg(const std::uint8_t* data, std::size_t size,
                                    std::string& error) {
    int width_px = 0;
    int height_px = 0;
    error = readJpegSize(data, size, &width_px, &height_px);
    if (!error.empty()) {
      return std::nullopt;
    }
    if (width_px <= 0 || height_px <= 0 || width_px > kMaxWidth_px || height_px > kMaxHeight_px) {
      error = "JPEG of " + sizeText(width_px, height_px) + " is outside 1 x 1 to " +
              sizeText(kMaxWidth_px, kMaxHeight_px);
      return std::nullopt;
    }
    const cv::Mat bytes(1, static_cast<int>(size), CV_8UC1, const_cast<std::uint8_t*>(data));
    cv::Mat bgr = cv::imdecode(bytes, cv::IMREAD_COLOR | cv::IMREAD_IGNORE_ORIENTATION);
    if (bgr.empty() || bgr.type() != CV_8UC3) {
      error = "OpenCV could not decode the JPEG";
      return std::nullopt;
    }
    if (bgr.cols != width_px || bgr.rows != height_px) {
      error = "JPEG decoded to " + sizeText(bgr.cols, bgr.rows) + ", its header says " +
              sizeText(width_px, height_px);
      return std::nullopt;
    }
    return bgr;
  }

  /// The access unit could not be decoded: wait for the next IDR with a fresh decoder.
  std::optional<cv::Mat> undecodable(std::string& error, const std::string& why) {
    error = why;
    waiting = true;
    destroyH264();
    return std::nullopt;
  }

  std::optional<cv::Mat> decodeH264(const std::uint8_t* data, std::size_t size,
                                    std::string& error) {
    const std::vector<annexb::NalUnit> units = annexb::splitNalUnits(data, size);
    if (!annexb::startsWithStartCode(data, size) || units.empty()) {
      return undecodable(error, "not an H.264 Annex B access unit (no start code first)");
    }
    bool idr = false;
    bool slices = false;
    for (const annexb::NalUnit& u : units) {
      if (u.forbidden_bit) {
        return undecodable(error, "damaged H.264 NAL unit (forbidden_zero_bit set)");
      }
      idr = idr || u.type == annexb::kNalIdr;
      slices = slices || annexb::isVcl(u.type);
    }
    if (slices && !idr && waiting) {
      error = "waiting for a keyframe (IDR)";
      return std::nullopt;
    }
    if (h264 == nullptr) {
      error = createH264();
      if (!error.empty()) {
        return std::nullopt;
      }
    }
    buffer.assign(data, data + size);
    buffer.resize(size + kPadding, 0);
    unsigned char* planes[3] = {nullptr, nullptr, nullptr};
    SBufferInfo info{};
    last_message.clear();
    const DECODING_STATE state =
        h264->DecodeFrameNoDelay(buffer.data(), static_cast<int>(size), planes, &info);
    if (state != dsErrorFree) {
      char code[16];
      std::snprintf(code, sizeof(code), "0x%x", static_cast<unsigned>(state));
      return undecodable(error, std::string("openh264 could not decode the access unit (") + code +
                                    (last_message.empty() ? "" : ": " + last_message) + ")");
    }
    if (info.iBufferStatus != 1) {
      if (!slices) {
        error = "no picture in the access unit (" + annexb::describe(data, size) + ")";
        return std::nullopt;  // parameter sets alone: kept by openh264 for the next IDR
      }
      return undecodable(error, "openh264 gave no picture for the access unit");
    }
    const int width_px = info.UsrData.sSystemBuffer.iWidth;
    const int height_px = info.UsrData.sSystemBuffer.iHeight;
    const int stride_y = info.UsrData.sSystemBuffer.iStride[0];
    const int stride_uv = info.UsrData.sSystemBuffer.iStride[1];
    if (width_px <= 0 || height_px <= 0 || width_px > kMaxWidth_px || height_px > kMaxHeight_px ||
        width_px % 2 != 0 || height_px % 2 != 0 || stride_y < width_px ||
        stride_uv < width_px / 2 || planes[0] == nullptr || planes[1] == nullptr ||
        planes[2] == nullptr) {
      return undecodable(error, "openh264 gave a picture of " + sizeText(width_px, height_px) +
                                    " that is not even-sized within " +
                                    sizeText(kMaxWidth_px, kMaxHeight_px));
    }
    cv::Mat i420(height_px * 3 / 2, width_px, CV_8UC1);
    const int half_w = width_px / 2;
    const int half_h = height_px / 2;
    for (int r = 0; r < height_px; ++r) {
      std::copy_n(planes[0] + static_cast<std::ptrdiff_t>(r) * stride_y, width_px, i420.ptr(r));
    }
    std::uint8_t* u = i420.ptr(height_px);
    std::uint8_t* v = u + static_cast<std::ptrdiff_t>(half_w) * half_h;
    for (int r = 0; r < half_h; ++r) {
      const std::ptrdiff_t row = static_cast<std::ptrdiff_t>(r) * stride_uv;
      std::copy_n(planes[1] + row, half_w, u + static_cast<std::ptrdiff_t>(r) * half_w);
      std::copy_n(planes[2] + row, half_w, v + static_cast<std::ptrdiff_t>(r) * half_w);
    }
    cv::Mat bgr;
    cv::cvtColor(i420, bgr, cv::COLOR_YUV2BGR_I420);
    waiting = false;
    return bgr;
  }
};

Decoder::Decoder() : impl_(std::make_unique<Impl>()) {}
Decoder::~Decoder() = default;
Decoder::Decoder(Decoder&&) noexcept = default;
Decoder& Decoder::operator=(Decoder&&) noexcept = default;

std::optional<cv::Mat> Decoder::decode(Encoding encoding, const std::uint8_t* data,
                                       std::size_t size, std::string* error) {
  if (!impl_) {
    impl_ = std::make_unique<Impl>();  // a moved-from decoder starts afresh
  }
  std::string why;
  std::optional<cv::Mat> out;
  if (encoding != Encoding::jpeg && encoding != Encoding::h264) {
    why = "unknown encoding";
  } else if (data == nullptr || size == 0) {
    why = "no bytes";
  } else if (size > kMaxPictureBytes) {
    why = std::to_string(size) + " bytes is more than the " + std::to_string(kMaxPictureBytes) +
          " a picture may have";
    if (encoding == Encoding::h264) {
      impl_->undecodable(why, why);  // a picture is lost: the next ones lack their reference
    }
  } else {
    try {
      out = encoding == Encoding::h264 ? impl_->decodeH264(data, size, why)
                                       : impl_->decodeJpeg(data, size, why);
    } catch (const std::exception& e) {
      out.reset();
      why = std::string("decoding failed: ") + e.what();
      if (encoding == Encoding::h264) {
        impl_->waiting = true;
        impl_->destroyH264();
      }
    }
  }
  if (error != nullptr) {
    *error = out ? std::string() : why;
  }
  return out;
}

std::optional<cv::Mat> Decoder::decode(Encoding encoding, const std::vector<std::uint8_t>& bytes,
                                       std::string* error) {
  return decode(encoding, bytes.data(), bytes.size(), error);
}

bool Decoder::waitingForKeyframe() const {
  return !impl_ || impl_->waiting;
}

void Decoder::reset() {
  if (impl_) {
    impl_->waiting = true;
    impl_->destroyH264();
  }
}

}  // namespace clickgo::video
