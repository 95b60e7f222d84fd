#include "video_test_support.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <random>

#include "clickgo/core/robot_config.hpp"
#include "clickgo/sim/simulator.hpp"

namespace clickgo::video::test {

std::vector<Frame> simFrames(int count, double rate_hz) {
  const std::string resources = CLICKGO_RESOURCE_DIR;
  sim::Simulator sim(sim::loadWorld(resources + "/worlds/office.yaml"),
                     core::loadRobotConfig(resources + "/robots/webot.yaml"), sim::SimOptions{});
  std::vector<Frame> frames;
  frames.reserve(static_cast<std::size_t>(count));
  const double dt_s = 1.0 / rate_hz;
  for (int i = 0; i < count; ++i) {
    const double t_s = i * dt_s;
    sim.commandVelocity(0.05, 0.4 * std::sin(2.0 * M_PI * t_s / 10.0));
    sim.commandJoints({{"pan", 20.0 * std::sin(2.0 * M_PI * t_s / 4.0)}, {"tilt", 20.0}});
    if (i > 0) {
      sim.step(dt_s);
    }
    frames.push_back({sim.renderNow(), t_s});
  }
  return frames;
}

std::vector<Frame> noisyFrames(int count, cv::Size size, double sigma, double rate_hz,
                               unsigned seed) {
  // A base wide enough for the view to slide over it without wrapping around.
  cv::Mat base(size.height, size.width + 2 * count + 2, CV_8UC3);
  for (int r = 0; r < base.rows; ++r) {
    for (int c = 0; c < base.cols; ++c) {
      base.at<cv::Vec3b>(r, c) = cv::Vec3b(static_cast<std::uint8_t>(c * 255 / base.cols),
                                           static_cast<std::uint8_t>(r * 255 / base.rows),
                                           static_cast<std::uint8_t>((r + c) % 256));
    }
  }
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> x(0, base.cols - 1), y(0, base.rows - 1), v(0, 255);
  for (int i = 0; i < 40; ++i) {
    const cv::Scalar colour(v(rng), v(rng), v(rng));
    cv::circle(base, {x(rng), y(rng)}, 5 + v(rng) / 4, colour, cv::FILLED, cv::LINE_AA);
    cv::rectangle(base, cv::Rect(x(rng), y(rng), 4 + v(rng) / 8, 40), colour, cv::FILLED);
  }
  std::vector<Frame> frames;
  for (int i = 0; i < count; ++i) {
    const int shift = 2 * i;
    cv::Mat frame = base(cv::Rect(shift, 0, size.width, size.height)).clone();
    cv::Mat noise(size, CV_16SC3);
    cv::theRNG().state = seed * 1000003ULL + static_cast<unsigned>(i);
    cv::randn(noise, cv::Scalar::all(0), cv::Scalar::all(sigma));
    cv::Mat sum;
    frame.convertTo(sum, CV_16SC3);
    sum += noise;
    sum.convertTo(frame, CV_8UC3);
    frames.push_back({frame, i / rate_hz});
  }
  return frames;
}

double psnrY(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat ya, yb;
  cv::cvtColor(a, ya, cv::COLOR_BGR2GRAY);
  cv::cvtColor(b, yb, cv::COLOR_BGR2GRAY);
  cv::Mat diff;
  cv::absdiff(ya, yb, diff);
  diff.convertTo(diff, CV_64F);
  const double mse = cv::mean(diff.mul(diff))[0];
  return mse <= 1e-10 ? 99.0 : 10.0 * std::log10(255.0 * 255.0 / mse);
}

std::vector<int> nalTypesOf(const std::vector<std::uint8_t>& bytes) {
  std::vector<int> types;
  for (std::size_t i = 0; i + 3 < bytes.size(); ++i) {
    if (bytes[i] == 0 && bytes[i + 1] == 0 && bytes[i + 2] == 1) {
      const std::uint8_t header = bytes[i + 3];
      types.push_back((header & 0x80) != 0 ? -1 : header & 0x1f);
      i += 2;
    }
  }
  return types;
}

std::vector<std::uint8_t> spsPayload(const std::vector<std::uint8_t>& bytes) {
  for (std::size_t i = 0; i + 3 < bytes.size(); ++i) {
    if (bytes[i] == 0 && bytes[i + 1] == 0 && bytes[i + 2] == 1 && (bytes[i + 3] & 0x1f) == 7) {
      std::size_t end = i + 4;
      while (end + 2 < bytes.size() &&
             !(bytes[end] == 0 && bytes[end + 1] == 0 && bytes[end + 2] <= 1)) {
        ++end;
      }
      return {bytes.begin() + static_cast<std::ptrdiff_t>(i + 4),
              bytes.begin() + static_cast<std::ptrdiff_t>(end)};
    }
  }
  return {};
}

std::vector<EncodedPicture> encodeAll(Encoder& encoder, const std::vector<Frame>& frames) {
  std::vector<EncodedPicture> out;
  out.reserve(frames.size());
  for (const Frame& f : frames) {
    out.push_back(encoder.encode(f.bgr, f.stamp_s));
  }
  return out;
}

double bitrate_kbps(const std::vector<EncodedPicture>& pictures, double rate_hz) {
  double bits = 0.0;
  for (const EncodedPicture& p : pictures) {
    bits += 8.0 * static_cast<double>(p.bytes.size());
  }
  return pictures.empty() ? 0.0 : bits / (static_cast<double>(pictures.size()) / rate_hz) / 1000.0;
}

void withQuietStderr(const std::function<void()>& fn) {
  std::fflush(stderr);
  const int saved = ::dup(2);
  const int null = ::open("/dev/null", O_WRONLY);
  if (saved < 0 || null < 0) {
    fn();
    return;
  }
  ::dup2(null, 2);
  ::close(null);
  try {
    fn();
  } catch (...) {
    std::fflush(stderr);
    ::dup2(saved, 2);
    ::close(saved);
    throw;
  }
  std::fflush(stderr);
  ::dup2(saved, 2);
  ::close(saved);
}

std::string tempPath(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "clickgo_video_tests";
  std::filesystem::create_directories(dir);
  return (dir / (std::to_string(::getpid()) + "_" + name)).string();
}

}  // namespace clickgo::video::test
