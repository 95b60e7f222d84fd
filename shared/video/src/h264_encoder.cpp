/// @file h264_encoder.cpp
/// @brief The openh264 encoder: constrained baseline, one slice, no frame delay, no frame
/// skipping, IDRs on our own clock (see encoder.hpp for the contract).

#include <wels/codec_api.h>

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "clickgo/video/annexb.hpp"
#include "encoder_base.hpp"

namespace clickgo::video::detail {
namespace {

/// openh264's trace callback: keeps the last warning or error (for error messages).
void keepLastMessage(void* context, int level, const char* message) {
  if (context != nullptr && message != nullptr && level <= WELS_LOG_WARNING) {
    *static_cast<std::string*>(context) = message;
  }
}

class H264Encoder final : public EncoderBase {
 public:
  explicit H264Encoder(const EncoderSettings& settings) : EncoderBase(settings) {
    if (!create()) {
      throw std::runtime_error("openh264: WelsCreateSVCEncoder failed");
    }
  }
  ~H264Encoder() override { destroy(); }
  H264Encoder(const H264Encoder&) = delete;
  H264Encoder& operator=(const H264Encoder&) = delete;

  EncodedPicture encode(const cv::Mat& bgr, double stamp_s) override {
    const auto start = std::chrono::steady_clock::now();
    EncodedPicture out;
    out.encoding = Encoding::h264;
    out.stamp_s = stamp_s;
    bool requested = false;
    const EncoderSettings s = takeSettings(&requested);
    if (encodeInto(out, bgr, stamp_s, s, requested) && !out.keyframe) {
      requestKeyframe();  // a keyframe that did not come is the next picture's
    }
    if (!out.ok()) {
      out.bytes.clear();
      out.keyframe = false;
    }
    out.encode_time_s = secondsSince(start);
    return out;
  }

 private:
  bool create() {
    if (WelsCreateSVCEncoder(&enc_) != 0 || enc_ == nullptr) {
      enc_ = nullptr;
      return false;
    }
    void* context = &last_message_;
    WelsTraceCallback callback = &keepLastMessage;
    int level = WELS_LOG_WARNING;
    enc_->SetOption(ENCODER_OPTION_TRACE_CALLBACK_CONTEXT, &context);
    enc_->SetOption(ENCODER_OPTION_TRACE_CALLBACK, &callback);
    enc_->SetOption(ENCODER_OPTION_TRACE_LEVEL, &level);
    return true;
  }

  void destroy() {
    if (enc_ != nullptr) {
      if (initialised_) {
        enc_->Uninitialize();
      }
      WelsDestroySVCEncoder(enc_);
    }
    enc_ = nullptr;
    initialised_ = false;
  }

  std::string failure(const std::string& what, int code) const {
    std::string text = "openh264: " + what + " failed (" + std::to_string(code) + ")";
    if (!last_message_.empty()) {
      text += ": " + last_message_;
    }
    return text;
  }

  /// (Re)creates the encoder for frames of this size; false with out.error on failure.
  bool initialise(const cv::Size& size, const EncoderSettings& s, EncodedPicture& out) {
    destroy();
    if (!create()) {
      out.error = "openh264: WelsCreateSVCEncoder failed";
      return false;
    }
    SEncParamExt p;
    enc_->GetDefaultParams(&p);
    p.iUsageType = CAMERA_VIDEO_REAL_TIME;
    p.iPicWidth = size.width;
    p.iPicHeight = size.height;
    p.iTargetBitrate = s.bitrate_kbps * 1000;
    p.iMaxBitrate = UNSPECIFIED_BIT_RATE;
    p.iRCMode = RC_BITRATE_MODE;
    p.fMaxFrameRate = static_cast<float>(s.frame_rate_hz);
    p.iTemporalLayerNum = 1;
    p.iSpatialLayerNum = 1;
    p.iComplexityMode = LOW_COMPLEXITY;
    p.uiIntraPeriod = 0;  // no IDR period of openh264's own: ForceIntraFrame on our clock
    p.iNumRefFrame = 1;
    p.eSpsPpsIdStrategy = CONSTANT_ID;
    p.bPrefixNalAddingCtrl = false;
    p.bEnableSSEI = false;
    p.bSimulcastAVC = false;
    p.iPaddingFlag = 0;
    p.iEntropyCodingModeFlag = 0;  // CAVLC (baseline)
    p.bEnableFrameSkip = false;
    // Without skipping, QP is rate control's only lever: let it go up to 51 (openh264 stops
    // at 42 by default, and then overshoots low targets on hard pictures many times).
    p.iMinQp = 12;
    p.iMaxQp = 51;
    p.bEnableLongTermReference = false;
    p.iMultipleThreadIdc = 1;
    p.bUseLoadBalancing = false;
    p.bEnableDenoise = false;
    p.bEnableFrameCroppingFlag = true;
    SSpatialLayerConfig& layer = p.sSpatialLayers[0];
    layer.iVideoWidth = size.width;
    layer.iVideoHeight = size.height;
    layer.fFrameRate = p.fMaxFrameRate;
    layer.iSpatialBitrate = p.iTargetBitrate;
    layer.iMaxSpatialBitrate = UNSPECIFIED_BIT_RATE;
    layer.uiProfileIdc = PRO_BASELINE;
    layer.uiLevelIdc = LEVEL_UNKNOWN;
    layer.sSliceArgument.uiSliceMode = SM_SINGLE_SLICE;
    layer.sSliceArgument.uiSliceNum = 1;
    // What OpenCV's BGR -> I420 is: BT.601 matrix, limited range (sRGB camera pictures).
    layer.bVideoSignalTypePresent = true;
    layer.uiVideoFormat = VF_UNDEF;
    layer.bFullRange = false;
    layer.bColorDescriptionPresent = true;
    layer.uiColorPrimaries = CP_BT709;
    layer.uiTransferCharacteristics = TRC_IEC61966_2_1;
    layer.uiColorMatrix = CM_SMPTE170M;
    last_message_.clear();
    const int rv = enc_->InitializeExt(&p);
    if (rv != cmResultSuccess) {
      out.error = failure(
          "InitializeExt " + std::to_string(size.width) + " x " + std::to_string(size.height), rv);
      return false;
    }
    int format = videoFormatI420;
    enc_->SetOption(ENCODER_OPTION_DATAFORMAT, &format);
    initialised_ = true;
    size_ = size;
    bitrate_kbps_ = s.bitrate_kbps;
    frame_rate_hz_ = s.frame_rate_hz;
    return true;
  }

  /// Passes bitrate and frame rate changes on; false if openh264 refused them.
  bool applyRates(const EncoderSettings& s) {
    if (s.bitrate_kbps != bitrate_kbps_) {
      SBitrateInfo info{};
      info.iLayer = SPATIAL_LAYER_ALL;
      info.iBitrate = s.bitrate_kbps * 1000;
      if (enc_->SetOption(ENCODER_OPTION_BITRATE, &info) != cmResultSuccess) {
        return false;
      }
      bitrate_kbps_ = s.bitrate_kbps;
    }
    if (s.frame_rate_hz != frame_rate_hz_) {
      float rate_hz = static_cast<float>(s.frame_rate_hz);
      if (enc_->SetOption(ENCODER_OPTION_FRAME_RATE, &rate_hz) != cmResultSuccess) {
        return false;
      }
      frame_rate_hz_ = s.frame_rate_hz;
    }
    return true;
  }

  /// openh264's clock (ms): starts at 0 and always moves on, whatever the stamps do.
  long long nextTimestamp_ms(double stamp_s, double period_s) {
    if (have_stamp_) {
      const double dt_s = stamp_s - last_stamp_s_;
      timestamp_ms_ += std::max(1LL, std::llround(1000.0 * (dt_s > 0.0 ? dt_s : period_s)));
    }
    have_stamp_ = true;
    last_stamp_s_ = stamp_s;
    return timestamp_ms_;
  }

  /// Encodes into out; returns whether the picture was to be a keyframe.
  bool encodeInto(EncodedPicture& out, const cv::Mat& bgr, double stamp_s, const EncoderSettings& s,
                  bool requested) {
    bool force = requested;
    out.error = checkFrame(bgr, stamp_s);
    if (!out.error.empty()) {
      return force;
    }
    const cv::Size size = outputSize(bgr.size(), s.scale, true);
    if (size.width < kMinH264Size_px || size.height < kMinH264Size_px) {
      out.error = "frame " + std::to_string(bgr.cols) + " x " + std::to_string(bgr.rows) +
                  " would be encoded as " + std::to_string(size.width) + " x " +
                  std::to_string(size.height) + ", smaller than the " +
                  std::to_string(kMinH264Size_px) + " x " + std::to_string(kMinH264Size_px) +
                  " H.264 takes";
      return force;
    }
    if (!initialised_ || size != size_ || !applyRates(s)) {
      if (!initialise(size, s, out)) {
        return force;
      }
      force = true;
    }
    try {
      const cv::Mat frame = fitFrame(bgr, size, scaled_);
      cv::cvtColor(frame, i420_, cv::COLOR_BGR2YUV_I420);
    } catch (const cv::Exception& e) {
      out.error = std::string("OpenCV: ") + e.what();
      return force;
    }
    const double period_s = 1.0 / s.frame_rate_hz;
    if (!have_idr_ || stamp_s < last_idr_stamp_s_ ||
        stamp_s + period_s - last_idr_stamp_s_ > s.keyframe_interval_s + 1e-6) {
      force = true;  // the next frame would come too late for the keyframe interval
    }
    if (force) {
      enc_->ForceIntraFrame(true);
    }

    SSourcePicture pic{};
    pic.iColorFormat = videoFormatI420;
    pic.iPicWidth = size.width;
    pic.iPicHeight = size.height;
    pic.iStride[0] = size.width;
    pic.iStride[1] = pic.iStride[2] = size.width / 2;
    pic.pData[0] = i420_.data;
    pic.pData[1] = pic.pData[0] + size.area();
    pic.pData[2] = pic.pData[1] + size.area() / 4;
    pic.uiTimeStamp = nextTimestamp_ms(stamp_s, period_s);
    SFrameBSInfo info{};
    last_message_.clear();
    const int rv = enc_->EncodeFrame(&pic, &info);
    if (rv != cmResultSuccess) {
      out.error = failure("EncodeFrame", rv);
      size_ = cv::Size();  // start afresh with the next frame
      return force;
    }
    if (info.eFrameType == videoFrameTypeSkip) {
      out.skipped = true;
      return force;
    }
    for (int i = 0; i < info.iLayerNum; ++i) {
      const SLayerBSInfo& layer = info.sLayerInfo[i];
      std::size_t bytes = 0;
      for (int n = 0; n < layer.iNalCount; ++n) {
        bytes += static_cast<std::size_t>(layer.pNalLengthInByte[n]);
      }
      out.bytes.insert(out.bytes.end(), layer.pBsBuf, layer.pBsBuf + bytes);
    }
    if (out.bytes.empty()) {
      out.skipped = true;  // no bytes and not called a skip: still a skip
      return force;
    }
    out.width_px = size.width;
    out.height_px = size.height;
    out.keyframe = annexb::isIdr(out.bytes.data(), out.bytes.size());
    if (out.keyframe) {
      have_idr_ = true;
      last_idr_stamp_s_ = stamp_s;
    }
    return force;
  }

  ISVCEncoder* enc_ = nullptr;
  bool initialised_ = false;
  cv::Size size_;
  int bitrate_kbps_ = 0;
  double frame_rate_hz_ = 0.0;
  bool have_idr_ = false;
  double last_idr_stamp_s_ = 0.0;
  bool have_stamp_ = false;
  double last_stamp_s_ = 0.0;
  long long timestamp_ms_ = 0;
  std::string last_message_;
  cv::Mat scaled_;
  cv::Mat i420_;
};

}  // namespace

std::unique_ptr<Encoder> makeH264Encoder(const EncoderSettings& settings) {
  return std::make_unique<H264Encoder>(settings);
}

}  // namespace clickgo::video::detail
