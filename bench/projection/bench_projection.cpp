// Pixel -> floor per pixel on a strongly distorted 1280x720 camera (resources/robots/
// rover.yaml, k1 = -0.35): ClickGo's Newton undistortion against cv::undistortPoints with
// criteria tight enough for the same 1e-3 px accuracy, both followed by the same ray-plane
// step. Counters: max_err_px = worst re-projection error of the undistorted points (checked
// with cv::projectPoints), items_per_second = pixels per second.
#include <benchmark/benchmark.h>

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <random>
#include <vector>

#include "clickgo/core/projection.hpp"
#include "clickgo/core/robot_config.hpp"

namespace {

using clickgo::core::CameraModel;
using clickgo::core::Pixel;

struct Setup {
  clickgo::core::RobotConfig cfg;
  Eigen::Isometry3d base_T_optical;
  cv::Matx33d k;
  std::vector<double> dist;
  std::vector<cv::Point2d> pixels;
};

const Setup& setup() {
  static const Setup s = [] {
    Setup r;
    r.cfg = clickgo::core::loadRobotConfig(std::string(CLICKGO_ROBOTS_DIR) + "/rover.yaml");
    r.base_T_optical = r.cfg.rig().baseToOptical(r.cfg.joints_deg);
    const auto& c = r.cfg.camera;
    r.k = cv::Matx33d(c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
    r.dist.assign(c.distortion.begin(), c.distortion.end());
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> u(0.0, c.width_px);
    std::uniform_real_distribution<double> v(0.0, c.height_px);
    for (int i = 0; i < 4096; ++i) {
      r.pixels.emplace_back(u(rng), v(rng));
    }
    // Include the four corners, where undistortion is hardest.
    r.pixels[0] = {0.0, 0.0};
    r.pixels[1] = {c.width_px - 1e-6, 0.0};
    r.pixels[2] = {0.0, c.height_px - 1e-6};
    r.pixels[3] = {c.width_px - 1e-6, c.height_px - 1e-6};
    return r;
  }();
  return s;
}

/// The ray-plane step shared by both paths (paper eq. 3-5).
inline bool rayPlane(const Eigen::Isometry3d& t, double xn, double yn, double max_range_m,
                     Eigen::Vector2d& out) {
  const Eigen::Vector3d ray = t.linear() * Eigen::Vector3d(xn, yn, 1.0);
  if (!(ray.z() < -1e-9 * ray.norm())) {
    return false;
  }
  const double s = -t.translation().z() / ray.z();
  if (!(s > 0.0)) {
    return false;
  }
  out = t.translation().head<2>() + s * ray.head<2>();
  return out.norm() <= max_range_m;
}

double maxReprojectionErrorPx(const std::vector<cv::Point2d>& normalized) {
  const Setup& s = setup();
  std::vector<cv::Point3d> obj;
  for (const auto& n : normalized) {
    obj.emplace_back(n.x, n.y, 1.0);
  }
  std::vector<cv::Point2d> back;
  cv::projectPoints(obj, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), s.k, s.dist, back);
  double worst = 0.0;
  for (size_t i = 0; i < back.size(); ++i) {
    worst = std::max(worst, std::hypot(back[i].x - s.pixels[i].x, back[i].y - s.pixels[i].y));
  }
  return worst;
}

void clickGo(benchmark::State& state, double tol_px) {
  const Setup& s = setup();
  CameraModel cam(s.cfg.camera);
  cam.setUndistortTolerancePx(tol_px);
  const clickgo::core::Projector pr(cam, s.base_T_optical, s.cfg.max_range_m);
  size_t ok = 0;
  for (auto _ : state) {
    for (const auto& p : s.pixels) {
      const auto hit = pr.pixelToFloor(Pixel{p.x, p.y});
      ok += hit.ok() ? 1 : 0;
      benchmark::DoNotOptimize(hit);
    }
  }
  std::vector<cv::Point2d> normalized;
  for (const auto& p : s.pixels) {
    const auto n = cam.pixelToNormalized(Pixel{p.x, p.y});
    normalized.emplace_back(n ? n->x() : NAN, n ? n->y() : NAN);
  }
  state.counters["max_err_px"] = maxReprojectionErrorPx(normalized);
  state.counters["floor_hits"] = static_cast<double>(ok) / static_cast<double>(state.iterations());
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * s.pixels.size()));
}

void openCv(benchmark::State& state, cv::TermCriteria criteria) {
  const Setup& s = setup();
  std::vector<cv::Point2d> normalized;
  size_t ok = 0;
  for (auto _ : state) {
    cv::undistortPoints(s.pixels, normalized, s.k, s.dist, cv::noArray(), cv::noArray(), criteria);
    for (const auto& n : normalized) {
      Eigen::Vector2d f;
      ok += rayPlane(s.base_T_optical, n.x, n.y, s.cfg.max_range_m, f) ? 1 : 0;
      benchmark::DoNotOptimize(f);
    }
  }
  state.counters["max_err_px"] = maxReprojectionErrorPx(normalized);
  state.counters["floor_hits"] = static_cast<double>(ok) / static_cast<double>(state.iterations());
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * s.pixels.size()));
}

void BM_ClickGo_PixelToFloor(benchmark::State& state) {
  clickGo(state, 1e-4);
}
void BM_ClickGo_PixelToFloor_Tol1e3(benchmark::State& state) {
  clickGo(state, 1e-3);
}
void BM_OpenCv_UndistortTight_RayPlane(benchmark::State& state) {
  // EPS in OpenCV 4.x is the re-projection error in pixels: stop at 1e-3 px like ClickGo.
  openCv(state, cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 1000, 1e-3));
}
void BM_OpenCv_UndistortVeryTight_RayPlane(benchmark::State& state) {
  openCv(state, cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 1000, 1e-4));
}
void BM_OpenCv_UndistortDefault5Iter_RayPlane(benchmark::State& state) {
  // OpenCV's default (5 fixed-point iterations): fast but far from 1e-3 px at the corners.
  openCv(state, cv::TermCriteria(cv::TermCriteria::COUNT, 5, 0.01));
}

BENCHMARK(BM_ClickGo_PixelToFloor);
BENCHMARK(BM_ClickGo_PixelToFloor_Tol1e3);
BENCHMARK(BM_OpenCv_UndistortTight_RayPlane);
BENCHMARK(BM_OpenCv_UndistortVeryTight_RayPlane);
BENCHMARK(BM_OpenCv_UndistortDefault5Iter_RayPlane);

}  // namespace

BENCHMARK_MAIN();
