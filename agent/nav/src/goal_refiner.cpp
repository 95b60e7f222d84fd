#include "clickgo/nav/goal_refiner.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <utility>

#include "clickgo/core/projection.hpp"

namespace clickgo::nav {

namespace {

constexpr int kBins = 720;  // polar occlusion bins around the camera (0.5 deg)
constexpr double kPi = 3.14159265358979323846;

int binOf(double angle_rad) {
  const double a = (angle_rad + kPi) / (2.0 * kPi);
  const int b = static_cast<int>(std::floor(a * kBins));
  return ((b % kBins) + kBins) % kBins;
}

}  // namespace

Orthophoto buildOrthophoto(const RefinerView& view, const core::CameraRig& rig,
                           const Eigen::Vector2d& center_odom, int cells, double resolution_m,
                           double obstacle_clearance_m) {
  Orthophoto o;
  o.image = cv::Mat::zeros(cells, cells, CV_32FC1);
  o.mask = cv::Mat::zeros(cells, cells, CV_8UC1);
  if (view.grey.empty() || view.grey.type() != CV_8UC1 || cells <= 0)
    return o;
  const Eigen::Isometry3d base_T_optical = rig.baseToOptical(view.joints_deg);
  const core::Projector projector(rig.camera(), base_T_optical, 1e9);
  const core::Pose2D base_T_odom = core::inverse(view.pose_odom);
  const Eigen::Vector2d cam_odom = core::transformPoint(
      view.pose_odom, {base_T_optical.translation().x(), base_T_optical.translation().y()});

  // Occlusion: nearest obstacle per bearing from the camera.
  std::array<double, kBins> nearest;
  nearest.fill(1e9);
  for (const auto& p : view.obstacles_odom) {
    const Eigen::Vector2d d = p - cam_odom;
    const int b = binOf(std::atan2(d.y(), d.x()));
    nearest[static_cast<std::size_t>(b)] = std::min(nearest[static_cast<std::size_t>(b)], d.norm());
  }
  // Obstacles near the square, for the clearance mask.
  const double half = 0.5 * cells * resolution_m + obstacle_clearance_m;
  std::vector<Eigen::Vector2d> near_pts;
  for (const auto& p : view.obstacles_odom) {
    if (std::abs(p.x() - center_odom.x()) <= half && std::abs(p.y() - center_odom.y()) <= half)
      near_pts.push_back(p);
  }

  cv::Mat map_x(cells, cells, CV_32FC1, cv::Scalar(-1.f));
  cv::Mat map_y(cells, cells, CV_32FC1, cv::Scalar(-1.f));
  const double w = view.grey.cols, h = view.grey.rows;
  const double c0 = 0.5 * (cells - 1);
  for (int i = 0; i < cells; ++i) {
    for (int j = 0; j < cells; ++j) {
      const Eigen::Vector2d p_odom = center_odom + resolution_m * Eigen::Vector2d(j - c0, i - c0);
      const core::PixelHit hit = projector.floorToPixel(core::transformPoint(base_T_odom, p_odom));
      if (!hit.ok() || hit.pixel.u < 2.0 || hit.pixel.v < 2.0 || hit.pixel.u > w - 3.0 ||
          hit.pixel.v > h - 3.0) {
        continue;
      }
      const Eigen::Vector2d d = p_odom - cam_odom;
      const int b = binOf(std::atan2(d.y(), d.x()));
      const double r = d.norm();
      bool hidden = false;
      for (int k = -2; k <= 2 && !hidden; ++k) {
        hidden = nearest[static_cast<std::size_t>((b + k + kBins) % kBins)] < r;
      }
      for (std::size_t k = 0; k < near_pts.size() && !hidden; ++k) {
        hidden = (near_pts[k] - p_odom).norm() < obstacle_clearance_m;
      }
      if (hidden)
        continue;
      map_x.at<float>(i, j) = static_cast<float>(hit.pixel.u);
      map_y.at<float>(i, j) = static_cast<float>(hit.pixel.v);
      o.mask.at<std::uint8_t>(i, j) = 255;
    }
  }
  cv::Mat blurred;
  cv::GaussianBlur(view.grey, blurred, cv::Size(5, 5), 1.0);
  cv::Mat sampled;
  cv::remap(blurred, sampled, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
  sampled.convertTo(o.image, CV_32FC1);
  cv::GaussianBlur(o.image, o.image, cv::Size(3, 3), 0.8);
  // Cells next to an invalid one carry blurred borders: erode the mask by one cell.
  cv::erode(o.mask, o.mask, cv::Mat());
  return o;
}

namespace {

/// NCC of the template placed at (ox, oy) over pixels valid in both, every `step`-th row
/// and column; -1 with too little overlap or no texture.
float nccAt(const Orthophoto& search, const Orthophoto& templ, int ox, int oy, int step,
            double min_n) {
  double n = 0, st = 0, ss = 0, stt = 0, sss = 0, sts = 0;
  for (int i = 0; i < templ.image.rows; i += step) {
    const float* t = templ.image.ptr<float>(i);
    const std::uint8_t* tm = templ.mask.ptr<std::uint8_t>(i);
    const float* s = search.image.ptr<float>(oy + i) + ox;
    const std::uint8_t* sm = search.mask.ptr<std::uint8_t>(oy + i) + ox;
    float fn = 0, fst = 0, fss = 0, fstt = 0, fsss = 0, fsts = 0;
    for (int j = 0; j < templ.image.cols; j += step) {
      const float m = static_cast<float>(tm[j] & sm[j]) * (1.f / 255.f);
      const float a = t[j] * m, b = s[j] * m;
      fn += m;
      fst += a;
      fss += b;
      fstt += a * t[j];
      fsss += b * s[j];
      fsts += a * s[j];
    }
    n += fn;
    st += fst;
    ss += fss;
    stt += fstt;
    sss += fsss;
    sts += fsts;
  }
  if (n * step * step < min_n)
    return -1.f;
  const double vt = stt - st * st / n, vs = sss - ss * ss / n;
  if (vt <= 1e-6 * n || vs <= 1e-6 * n)
    return -1.f;
  return static_cast<float>((sts - st * ss / n) / std::sqrt(vt * vs));
}

}  // namespace

cv::Mat maskedNcc(const Orthophoto& search, const Orthophoto& templ, double min_overlap) {
  const int nt_r = templ.image.rows, nt_c = templ.image.cols;
  const int out_r = search.image.rows - nt_r + 1, out_c = search.image.cols - nt_c + 1;
  if (out_r <= 0 || out_c <= 0)
    return {};
  cv::Mat out(out_r, out_c, CV_32FC1, cv::Scalar(-1.f));
  const int t_valid = cv::countNonZero(templ.mask);
  if (t_valid == 0)
    return out;
  const double min_n = std::max(50.0, min_overlap * t_valid);
  // Coarse: every other position on every other pixel (the orthophotos are smooth), then
  // every position at full resolution around the best coarse ones.
  cv::Mat coarse(out_r, out_c, CV_32FC1, cv::Scalar(-1.f));
  for (int oy = 0; oy < out_r; oy += 2) {
    for (int ox = 0; ox < out_c; ox += 2)
      coarse.at<float>(oy, ox) = nccAt(search, templ, ox, oy, 2, min_n);
  }
  cv::Mat done(out_r, out_c, CV_8UC1, cv::Scalar(0));
  auto fine = [&](int cy, int cx) {
    for (int oy = std::max(0, cy - 2); oy <= std::min(out_r - 1, cy + 2); ++oy) {
      for (int ox = std::max(0, cx - 2); ox <= std::min(out_c - 1, cx + 2); ++ox) {
        if (!done.at<std::uint8_t>(oy, ox)) {
          out.at<float>(oy, ox) = nccAt(search, templ, ox, oy, 1, min_n);
          done.at<std::uint8_t>(oy, ox) = 1;
        }
      }
    }
  };
  // Full resolution around every coarse local maximum (so that rival peaks are scored too).
  for (int oy = 0; oy < out_r; oy += 2) {
    for (int ox = 0; ox < out_c; ox += 2) {
      const float v = coarse.at<float>(oy, ox);
      if (v <= -1.f)
        continue;
      bool is_max = true;
      for (int dy = -2; dy <= 2 && is_max; dy += 2) {
        for (int dx = -2; dx <= 2 && is_max; dx += 2) {
          const int yy = oy + dy, xx = ox + dx;
          if ((dx != 0 || dy != 0) && yy >= 0 && xx >= 0 && yy < out_r && xx < out_c)
            is_max = coarse.at<float>(yy, xx) <= v;
        }
      }
      if (is_max)
        fine(oy, ox);
    }
  }
  // Elsewhere the score stays -1: peaks are only taken from full-resolution scores.
  return out;
}

GoalRefiner::GoalRefiner(core::CameraRig rig, RefinerConfig config)
    : rig_(std::move(rig)), config_(config) {}

bool GoalRefiner::start(const RefinerView& clicked, const Eigen::Vector2d& goal_odom) {
  stop();
  const double d =
      std::hypot(goal_odom.x() - clicked.pose_odom.x_m, goal_odom.y() - clicked.pose_odom.y_m);
  if (!(d >= config_.min_click_distance_m) || clicked.grey.empty())
    return false;
  const int cells = static_cast<int>(std::lround(config_.template_size_m / config_.resolution_m));
  template_ = buildOrthophoto(clicked, rig_, goal_odom, cells, config_.resolution_m,
                              config_.obstacle_clearance_m);
  if (cv::countNonZero(template_.mask) < 0.5 * cells * cells)
    return false;
  clicked_goal_ = goal_odom;
  next_distance_m_ = std::min(config_.start_distance_m, d - config_.step_m);
  engaged_ = true;
  return true;
}

void GoalRefiner::stop() {
  engaged_ = false;
  refinements_ = 0;
  template_ = {};
}

bool GoalRefiner::due(double distance_m) const {
  return engaged_ && distance_m <= next_distance_m_ && distance_m >= config_.stop_distance_m;
}

std::optional<Refinement> GoalRefiner::refine(const RefinerView& view,
                                              const Eigen::Vector2d& current_goal_odom,
                                              double distance_m) {
  if (!engaged_)
    return std::nullopt;
  next_distance_m_ = distance_m - config_.step_m;
  const double res = config_.resolution_m;
  const int margin = static_cast<int>(std::lround(config_.search_margin_m / res));
  const int nt = template_.image.rows;
  // Search centred on the current goal snapped to the template's grid (so that cells align).
  const Eigen::Vector2d cell_off = (current_goal_odom - clicked_goal_) / res;
  const Eigen::Vector2d center =
      clicked_goal_ + res * Eigen::Vector2d(std::round(cell_off.x()), std::round(cell_off.y()));
  const Orthophoto search =
      buildOrthophoto(view, rig_, center, nt + 2 * margin, res, config_.obstacle_clearance_m);
  const cv::Mat score = maskedNcc(search, template_, config_.min_overlap);
  if (score.empty())
    return std::nullopt;
  double best = -2.0;
  cv::Point at;
  cv::minMaxLoc(score, nullptr, &best, nullptr, &at);
  const int excl = static_cast<int>(std::ceil(config_.exclusion_m / res));
  // The best other local maximum (ambiguity: periodic tiles, repeated patterns); the main
  // peak's own slopes do not count.
  double second = -1.0;
  for (int y = 0; y < score.rows; ++y) {
    for (int x = 0; x < score.cols; ++x) {
      if (std::abs(x - at.x) <= excl && std::abs(y - at.y) <= excl)
        continue;
      const float v = score.at<float>(y, x);
      bool is_max = true;
      for (int dy = -1; dy <= 1 && is_max; ++dy) {
        for (int dx = -1; dx <= 1 && is_max; ++dx) {
          const int yy = y + dy, xx = x + dx;
          if ((dx != 0 || dy != 0) && yy >= 0 && xx >= 0 && yy < score.rows && xx < score.cols)
            is_max = score.at<float>(yy, xx) <= v;
        }
      }
      if (is_max)
        second = std::max(second, static_cast<double>(v));
    }
  }
  const bool on_border = at.x == 0 || at.y == 0 || at.x == score.cols - 1 || at.y == score.rows - 1;
  if (best < config_.min_score || best - second < config_.min_peak_gap || on_border) {
    spdlog::debug("goal refiner: no match at {:.2f} m (score {:.2f}, second {:.2f}{})", distance_m,
                  best, second, on_border ? ", on the border" : "");
    return std::nullopt;
  }
  // Sub-cell peak: a parabola through the neighbours on each axis.
  auto parabola = [](double l, double c, double r) {
    const double den = l - 2.0 * c + r;
    return std::abs(den) > 1e-9 ? std::clamp(0.5 * (l - r) / den, -0.5, 0.5) : 0.0;
  };
  const double fx =
      parabola(score.at<float>(at.y, at.x - 1), best, score.at<float>(at.y, at.x + 1));
  const double fy =
      parabola(score.at<float>(at.y - 1, at.x), best, score.at<float>(at.y + 1, at.x));
  Eigen::Vector2d goal = center + res * Eigen::Vector2d(at.x + fx - margin, at.y + fy - margin);
  Eigen::Vector2d from_click = goal - clicked_goal_;
  if (from_click.norm() > config_.max_shift_m)
    goal = clicked_goal_ + from_click * (config_.max_shift_m / from_click.norm());
  Refinement r;
  r.goal_odom = goal;
  r.shift_m = goal - current_goal_odom;
  r.score = best;
  r.second_score = second;
  ++refinements_;
  spdlog::debug(
      "goal refiner: at {:.2f} m shifted the goal by ({:+.3f}, {:+.3f}) m, score {:.2f}"
      " (second {:.2f})",
      distance_m, r.shift_m.x(), r.shift_m.y(), best, second);
  return r;
}

}  // namespace clickgo::nav
