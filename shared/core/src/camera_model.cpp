#include "clickgo/core/camera_model.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace clickgo::core {
namespace {

thread_local int g_last_iterations = 0;

/// Derivative of the radial map g(r) = r (1 + k1 r^2 + k2 r^4 + k3 r^6) in terms of s = r^2.
double radialSlope(const std::array<double, 5>& d, double s) {
  return 1.0 + 3.0 * d[0] * s + 5.0 * d[1] * s * s + 7.0 * d[4] * s * s * s;
}

}  // namespace

CameraModel::CameraModel(const CameraIntrinsics& intrinsics) : k_(intrinsics) {
  precompute();
}

void CameraModel::precompute() {
  // First s = r^2 > 0 where the radial map stops increasing (the lens model folds back).
  const double s_limit = 1.0e4;
  double s_prev = 0.0;
  double s_found = std::numeric_limits<double>::infinity();
  for (double s = 1e-3; s <= s_limit; s *= 1.01) {
    if (radialSlope(k_.distortion, s) <= 0.0) {
      double lo = s_prev;
      double hi = s;
      for (int i = 0; i < 100; ++i) {
        const double mid = 0.5 * (lo + hi);
        (radialSlope(k_.distortion, mid) > 0.0 ? lo : hi) = mid;
      }
      s_found = lo;
      break;
    }
    s_prev = s;
  }
  r2_valid_ = s_found;
  r_valid_ = std::sqrt(s_found);
  if (std::isfinite(s_found)) {
    const auto& d = k_.distortion;
    rd_max_ = r_valid_ * (1.0 + d[0] * s_found + d[1] * s_found * s_found +
                          d[4] * s_found * s_found * s_found);
  } else {
    rd_max_ = std::numeric_limits<double>::infinity();
  }
  setUndistortTolerancePx(tol_px_);
  buildGuessTable();
}

void CameraModel::buildGuessTable() {
  // Distorted radii worth tabulating: the image corners with a margin, within the fold.
  double rd_lim = 2.0;
  if (k_.width_px > 0 && k_.height_px > 0 && k_.fx > 0.0 && k_.fy > 0.0) {
    const double du = std::max(std::abs(k_.cx), std::abs(k_.width_px - k_.cx)) / k_.fx;
    const double dv = std::max(std::abs(k_.cy), std::abs(k_.height_px - k_.cy)) / k_.fy;
    rd_lim = 1.25 * std::hypot(du, dv);
  }
  rd_lim = std::min(rd_lim, rd_max_);
  guess_table_.reset();
  guess_s_max_ = 0.0;
  guess_inv_step_ = 0.0;
  if (!(rd_lim > 0.0) || !std::isfinite(rd_lim)) {
    return;
  }
  const auto& d = k_.distortion;
  auto g = [&d](double r) {
    const double s = r * r;
    return r * (1.0 + s * (d[0] + s * (d[1] + s * d[4])));
  };
  constexpr int kEntries = 512;
  auto table = std::make_shared<std::vector<double>>(kEntries + 1);
  const double s_max = rd_lim * rd_lim;
  const double r_hi_limit = std::isfinite(r_valid_) ? r_valid_ : 1e3;
  (*table)[0] = 1.0;
  double r_prev = 0.0;
  for (int i = 1; i <= kEntries; ++i) {
    const double rd = std::sqrt(s_max * i / kEntries);
    // g is increasing on [0, r_valid]: bisection from the previous root.
    double lo = r_prev;
    double hi = r_hi_limit;
    for (int it = 0; it < 200 && hi - lo > 1e-15 * (1.0 + hi); ++it) {
      const double mid = 0.5 * (lo + hi);
      (g(mid) < rd ? lo : hi) = mid;
    }
    r_prev = lo;
    (*table)[static_cast<size_t>(i)] = lo / rd;
  }
  guess_table_ = std::move(table);
  guess_s_max_ = s_max;
  guess_inv_step_ = kEntries / s_max;
}

void CameraModel::setUndistortTolerancePx(double tol_px) {
  if (!(tol_px > 0.0) || !std::isfinite(tol_px)) {
    throw std::invalid_argument("undistort tolerance must be a positive number of pixels");
  }
  tol_px_ = tol_px;
  tol2_px_ = tol_px * tol_px;
}

int CameraModel::lastIterations() {
  return g_last_iterations;
}

bool CameraModel::contains(const Pixel& p) const {
  return p.u >= 0.0 && p.v >= 0.0 && p.u < static_cast<double>(k_.width_px) &&
         p.v < static_cast<double>(k_.height_px);
}

bool CameraModel::inValidRegion(const Eigen::Vector2d& n) const {
  const double r2 = n.squaredNorm();
  return std::isfinite(r2) && r2 < r2_valid_;
}

Eigen::Vector2d CameraModel::distort(const Eigen::Vector2d& n) const {
  const auto& d = k_.distortion;
  const double x = n.x();
  const double y = n.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
  return Eigen::Vector2d(x * radial + 2.0 * d[2] * x * y + d[3] * (r2 + 2.0 * x * x),
                         y * radial + d[2] * (r2 + 2.0 * y * y) + 2.0 * d[3] * x * y);
}

std::optional<Eigen::Vector2d> CameraModel::undistort(const Eigen::Vector2d& dn) const {
  g_last_iterations = 0;
  const double xd = dn.x();
  const double yd = dn.y();
  if (!std::isfinite(xd) || !std::isfinite(yd)) {
    return std::nullopt;
  }
  const double k1 = k_.distortion[0];
  const double k2 = k_.distortion[1];
  const double p1 = k_.distortion[2];
  const double p2 = k_.distortion[3];
  const double k3 = k_.distortion[4];
  const double fx = k_.fx;
  const double fy = k_.fy;

  // Residual of eq. 2 at (x, y), in pixels, and its Jacobian (in normalized units).
  auto residual = [&](double x, double y, double& ex, double& ey) {
    const double r2 = x * x + y * y;
    const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
    ex = x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x) - xd;
    ey = y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y - yd;
    return (ex * fx) * (ex * fx) + (ey * fy) * (ey * fy);
  };

  // Initial guess: remove the tangential part at the distorted point and divide by the
  // radial factor there (one fixed-point step), then Newton with the analytic Jacobian.
  const double rd2 = xd * xd + yd * yd;
  if (rd2 > rd_max_ * rd_max_ * 1.05) {
    // No preimage on the monotonic branch: the lens model cannot produce this point (the
    // 5 % slack leaves the close calls, shifted by tangential terms, to Newton).
    return std::nullopt;
  }
  double x = xd;
  double y = yd;
  if (guess_table_ && rd2 < guess_s_max_) {
    // Radial inverse from the table (linear interpolation in rd^2), minus the tangential
    // shift at the distorted point: usually within 0.01 px, so one Newton step suffices.
    const double f = rd2 * guess_inv_step_;
    const size_t i = static_cast<size_t>(f);
    const double w = f - static_cast<double>(i);
    const std::vector<double>& t = *guess_table_;
    const double scale = t[i] + w * (t[i + 1] - t[i]);
    const double dx0 = 2.0 * p1 * xd * yd + p2 * (rd2 + 2.0 * xd * xd);
    const double dy0 = p1 * (rd2 + 2.0 * yd * yd) + 2.0 * p2 * xd * yd;
    x = (xd - dx0) * scale;
    y = (yd - dy0) * scale;
  } else {
    const double radial0 = 1.0 + rd2 * (k1 + rd2 * (k2 + rd2 * k3));
    const double dx0 = 2.0 * p1 * xd * yd + p2 * (rd2 + 2.0 * xd * xd);
    const double dy0 = p1 * (rd2 + 2.0 * yd * yd) + 2.0 * p2 * xd * yd;
    if (radial0 > 0.2) {
      x = (xd - dx0) / radial0;
      y = (yd - dy0) / radial0;
    }
    if (x * x + y * y >= r2_valid_) {  // keep the guess on the monotonic branch
      const double scale = std::sqrt(0.98 * r2_valid_ / (x * x + y * y));
      x *= scale;
      y *= scale;
    }
  }
  double ex = 0.0;
  double ey = 0.0;
  double err2 = residual(x, y, ex, ey);
  constexpr int kMaxIterations = 40;
  int it = 0;
  while (err2 > tol2_px_ && it < kMaxIterations) {
    ++it;
    const double r2 = x * x + y * y;
    const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
    const double dradial_dr2 = k1 + r2 * (2.0 * k2 + r2 * 3.0 * k3);
    const double j11 = radial + 2.0 * x * x * dradial_dr2 + 2.0 * p1 * y + 6.0 * p2 * x;
    const double j12 = 2.0 * x * y * dradial_dr2 + 2.0 * p1 * x + 2.0 * p2 * y;
    const double j21 = 2.0 * x * y * dradial_dr2 + 2.0 * p1 * x + 2.0 * p2 * y;
    const double j22 = radial + 2.0 * y * y * dradial_dr2 + 6.0 * p1 * y + 2.0 * p2 * x;
    const double det = j11 * j22 - j12 * j21;
    if (!(std::abs(det) > 1e-12)) {
      break;
    }
    const double sx = (j22 * ex - j12 * ey) / det;
    const double sy = (-j21 * ex + j11 * ey) / det;
    // Damped step: halve while the residual grows (robust near the fold).
    double t = 1.0;
    double nx = x - sx;
    double ny = y - sy;
    double nex = 0.0;
    double ney = 0.0;
    double nerr2 = residual(nx, ny, nex, ney);
    for (int h = 0; h < 8 && !(nerr2 < err2); ++h) {
      t *= 0.5;
      nx = x - t * sx;
      ny = y - t * sy;
      nerr2 = residual(nx, ny, nex, ney);
    }
    if (!(nerr2 < err2)) {
      break;
    }
    x = nx;
    y = ny;
    ex = nex;
    ey = ney;
    err2 = nerr2;
  }
  g_last_iterations = it;
  if (!(err2 <= tol2_px_) || !(x * x + y * y < r2_valid_)) {
    return std::nullopt;
  }
  return Eigen::Vector2d(x, y);
}

std::optional<Eigen::Vector2d> CameraModel::pixelToNormalized(const Pixel& p) const {
  return undistort(Eigen::Vector2d((p.u - k_.cx) / k_.fx, (p.v - k_.cy) / k_.fy));
}

Pixel CameraModel::normalizedToPixel(const Eigen::Vector2d& normalized) const {
  const Eigen::Vector2d d = distort(normalized);
  return Pixel{k_.fx * d.x() + k_.cx, k_.fy * d.y() + k_.cy};
}

std::optional<Pixel> CameraModel::project(const Eigen::Vector3d& point_optical) const {
  if (!(point_optical.z() > 0.0)) {
    return std::nullopt;
  }
  return normalizedToPixel(Eigen::Vector2d(point_optical.x() / point_optical.z(),
                                           point_optical.y() / point_optical.z()));
}

}  // namespace clickgo::core
