#include "board_render.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>
#include <stdexcept>

#include "clickgo/core/robot_config.hpp"

namespace clickgo::test {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr float kBlack = 25.0f;
constexpr float kWhite = 230.0f;
constexpr float kBackground = 110.0f;
constexpr double kBlurPx = 0.7;  ///< sigma of the lens blur (Gaussian), px

cv::Matx33d rotX(double a) {
  return {1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a)};
}
cv::Matx33d rotY(double a) {
  return {std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a)};
}
cv::Matx33d rotZ(double a) {
  return {std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1};
}

}  // namespace

core::CameraIntrinsics presetCamera(const std::string& name) {
  return core::loadCameraInfo(std::string(CLICKGO_ROBOTS_DIR) + "/" + name);
}

BoardRenderer::BoardRenderer(const core::CameraIntrinsics& k, int supersample)
    : model_(k), n_(supersample) {
  const int w = k.width_px * n_;
  const int h = k.height_px * n_;
  rays_.assign(static_cast<size_t>(w) * static_cast<size_t>(h) * 2, 0.0f);
  cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& range) {
    for (int sy = range.start; sy < range.end; ++sy) {
      for (int sx = 0; sx < w; ++sx) {
        // Sample (i, j) of pixel (u, v) (OpenCV: pixel centres at integers) on an "n-rooks"
        // grid: the n*n samples have n*n distinct x and y offsets, so an edge along a pixel
        // row or column is resolved to 1/(n*n) px, not 1/n.
        const int pu = sx / n_, i = sx % n_, pv = sy / n_, j = sy % n_;
        const double fx = (i + (j + 0.5) / n_) / n_;
        const double fy = (j + (i + 0.5) / n_) / n_;
        const core::Pixel p{pu - 0.5 + fx, pv - 0.5 + fy};
        const auto ray = model_.pixelToNormalized(p);
        if (!ray) {
          throw std::runtime_error("test camera does not invert at a pixel");
        }
        const size_t at = (static_cast<size_t>(sy) * static_cast<size_t>(w) + sx) * 2;
        rays_[at] = static_cast<float>(ray->x());
        rays_[at + 1] = static_cast<float>(ray->y());
      }
    }
  });
}

cv::Mat BoardRenderer::render(const tools::BoardSpec& board, const BoardPose& pose,
                              double noise_gray, unsigned seed) const {
  const int width = camera().width_px;
  const int height = camera().height_px;
  const int w = width * n_;
  const double s = board.square_m;
  const cv::Vec3d n(pose.R(0, 2), pose.R(1, 2), pose.R(2, 2));  // board normal
  const cv::Vec3d ex(pose.R(0, 0), pose.R(1, 0), pose.R(2, 0));
  const cv::Vec3d ey(pose.R(0, 1), pose.R(1, 1), pose.R(2, 1));
  const double n_t = n.dot(pose.t);
  const double x_lo = -s, x_hi = board.cols * s, y_lo = -s, y_hi = board.rows * s;
  cv::Mat1f image(height, width, 0.0f);
  cv::parallel_for_(cv::Range(0, height), [&](const cv::Range& range) {
    for (int v = range.start; v < range.end; ++v) {
      for (int u = 0; u < width; ++u) {
        float sum = 0.0f;
        for (int j = 0; j < n_; ++j) {
          for (int i = 0; i < n_; ++i) {
            const size_t k = (static_cast<size_t>(v * n_ + j) * static_cast<size_t>(w) +
                              static_cast<size_t>(u * n_ + i)) *
                             2;
            const cv::Vec3d d(rays_[k], rays_[k + 1], 1.0);
            const double denom = n.dot(d);
            const double lambda = std::abs(denom) > 1e-12 ? n_t / denom : -1.0;
            float value = kBackground;
            if (lambda > 0.0) {
              const cv::Vec3d rel = lambda * d - pose.t;
              const double x = ex.dot(rel);
              const double y = ey.dot(rel);
              if (x >= x_lo && x < x_hi && y >= y_lo && y < y_hi) {
                const long ix = static_cast<long>(std::floor(x / s));
                const long iy = static_cast<long>(std::floor(y / s));
                value = ((ix + iy) % 2 == 0) ? kBlack : kWhite;
              } else if (x >= x_lo - s && x < x_hi + s && y >= y_lo - s && y < y_hi + s) {
                value = kWhite;  // the printed white border
              }
            }
            sum += value;
          }
        }
        image(v, u) = sum / static_cast<float>(n_ * n_);
      }
    }
  });
  // A real lens blurs: without it an edge's gradient lies in one pixel column and
  // cornerSubPix (which fits the gradients) is biased by up to ~0.1 px.
  cv::GaussianBlur(image, image, cv::Size(0, 0), kBlurPx);
  if (noise_gray > 0.0) {
    std::mt19937 rng(seed);
    std::normal_distribution<float> noise(0.0f, static_cast<float>(noise_gray));
    for (int v = 0; v < height; ++v) {
      for (int u = 0; u < width; ++u) {
        image(v, u) += noise(rng);
      }
    }
  }
  cv::Mat gray;
  image.convertTo(gray, CV_8U);  // rounds and saturates
  return gray;
}

std::vector<cv::Point2f> BoardRenderer::trueCorners(const tools::BoardSpec& board,
                                                    const BoardPose& pose) const {
  std::vector<cv::Point2f> out;
  for (const auto& p : tools::boardObjectPoints(board)) {
    const cv::Vec3d c = pose.R * cv::Vec3d(p.x, p.y, p.z) + pose.t;
    const auto px = model_.project(Eigen::Vector3d(c[0], c[1], c[2]));
    out.emplace_back(static_cast<float>(px->u), static_cast<float>(px->v));
  }
  return out;
}

bool BoardRenderer::insideImage(const tools::BoardSpec& board, const BoardPose& pose) const {
  // The outline of the white border, sampled densely (edges bend under distortion).
  const double s = board.square_m;
  const double x0 = -2 * s, x1 = (board.cols + 1) * s, y0 = -2 * s, y1 = (board.rows + 1) * s;
  constexpr int kSteps = 24;
  for (int e = 0; e < 4; ++e) {
    for (int i = 0; i <= kSteps; ++i) {
      const double f = static_cast<double>(i) / kSteps;
      const double x = e == 0 ? x0 + f * (x1 - x0) : e == 1 ? x1 : e == 2 ? x1 - f * (x1 - x0) : x0;
      const double y = e == 0 ? y0 : e == 1 ? y0 + f * (y1 - y0) : e == 2 ? y1 : y1 - f * (y1 - y0);
      const cv::Vec3d c = pose.R * cv::Vec3d(x, y, 0.0) + pose.t;
      const Eigen::Vector3d p(c[0], c[1], c[2]);
      if (!(c[2] > 0.0) || !model_.inValidRegion(Eigen::Vector2d(c[0] / c[2], c[1] / c[2]))) {
        return false;
      }
      const auto px = model_.project(p);
      if (!px || px->u < 3.0 || px->v < 3.0 || px->u > camera().width_px - 4.0 ||
          px->v > camera().height_px - 4.0) {
        return false;
      }
    }
  }
  return true;
}

BoardPose BoardRenderer::place(const tools::BoardSpec& board, const PoseSpec& spec) const {
  const double s = board.square_m;
  const double board_w_m = (board.cols + 3) * s;  // squares plus the white border
  double depth_m = camera().fx * board_w_m / (spec.width_frac * camera().width_px);
  BoardPose pose;
  pose.R = rotZ(spec.az_deg * kDeg) * rotY(spec.ay_deg * kDeg) * rotX(spec.ax_deg * kDeg);
  const cv::Vec3d centre_board((board.cols - 1) * s / 2, (board.rows - 1) * s / 2, 0.0);
  // Slide the board toward the image centre until it fits, then back it off if it still
  // does not: boards meant for an edge end up touching it at about the wanted size.
  double u = spec.u_frac;
  double v = spec.v_frac;
  for (int attempt = 0; attempt < 400; ++attempt) {
    const auto ray =
        model_.pixelToNormalized({u * (camera().width_px - 1), v * (camera().height_px - 1)});
    const cv::Vec3d centre(ray->x() * depth_m, ray->y() * depth_m, depth_m);
    pose.t = centre - pose.R * centre_board;
    if (insideImage(board, pose)) {
      return pose;
    }
    if (std::abs(u - 0.5) > 0.01 || std::abs(v - 0.5) > 0.01) {
      u = 0.5 + 0.97 * (u - 0.5);
      v = 0.5 + 0.97 * (v - 0.5);
    } else {
      depth_m *= 1.03;
    }
  }
  throw std::runtime_error("cannot place a test board inside the image");
}

std::vector<BoardPose> BoardRenderer::variedPoses(const tools::BoardSpec& board, int count) const {
  static const PoseSpec kSpecs[] = {
      {0.50, 0.50, 0, 0, 0, 0.55},      {0.50, 0.50, 35, 0, 5, 0.50},
      {0.50, 0.50, 0, -38, -5, 0.50},   {0.50, 0.50, -30, 25, 10, 0.45},
      {0.20, 0.20, 20, -20, 0, 0.45},   {0.80, 0.20, 20, 20, 5, 0.45},
      {0.20, 0.80, -20, -20, -5, 0.45}, {0.80, 0.80, -20, 20, 0, 0.45},
      {0.50, 0.15, 25, 0, 0, 0.45},     {0.50, 0.85, -25, 0, 3, 0.45},
      {0.12, 0.50, 0, -30, 0, 0.40},    {0.88, 0.50, 0, 30, -3, 0.40},
      {0.35, 0.60, 10, 40, 15, 0.35},   {0.65, 0.40, -40, -10, -10, 0.40},
      {0.50, 0.50, 15, 15, 30, 0.70},   {0.30, 0.35, -15, 30, -20, 0.40},
      {0.70, 0.65, 30, -15, 20, 0.40},  {0.45, 0.30, 40, 10, 0, 0.45},
  };
  std::vector<BoardPose> poses;
  for (int i = 0; i < count; ++i) {
    poses.push_back(place(board, kSpecs[static_cast<size_t>(i) % std::size(kSpecs)]));
  }
  return poses;
}

std::vector<BoardPose> BoardRenderer::centralPoses(const tools::BoardSpec& board, int count) const {
  std::vector<BoardPose> poses;
  for (int i = 0; i < count; ++i) {
    const double a = 2.0 * 3.14159265358979323846 * i / count;
    poses.push_back(place(board, {0.5 + 0.04 * std::cos(a), 0.5 + 0.04 * std::sin(a),
                                  8.0 * std::sin(a), 8.0 * std::cos(a), 3.0 * i, 0.28}));
  }
  return poses;
}

}  // namespace clickgo::test
