/// @file camera_render.cpp
/// @brief The simulated camera: tiled floor, floor marks, shaded solids, bounds walls, sky.

#include "camera_render.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <tuple>

namespace clickgo::sim::detail {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr int kTile = 16;
constexpr float kTileSize_m = 0.5f;
constexpr float kGroutHalf = 0.006f / kTileSize_m;  // 12 mm grout lines
constexpr float kLight[3] = {-0.497f, 0.348f,
                             0.795f};  // unit, toward the light: above, behind-left
constexpr float kAmbient = 0.5f;
constexpr float kDiffuse = 0.5f;

std::vector<cv::Point2f> undistortAll(const core::CameraIntrinsics& k,
                                      const std::vector<cv::Point2f>& pixels) {
  std::vector<cv::Point2f> out;
  if (pixels.empty()) {
    return out;
  }
  cv::undistortPoints(
      pixels, out, cameraMatrix(k), distortionVector(k), cv::noArray(), cv::noArray(),
      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-12));
  return out;
}

float lambert(float nx, float ny, float nz) {
  const float d = nx * kLight[0] + ny * kLight[1] + nz * kLight[2];
  return kAmbient + kDiffuse * std::max(0.f, d);
}

std::uint32_t tileHash(int i, int j) {
  std::uint32_t h =
      static_cast<std::uint32_t>(i) * 73856093u ^ static_cast<std::uint32_t>(j) * 19349663u;
  h ^= h >> 13;
  h *= 0x5bd1e995u;
  return h ^ (h >> 15);
}

/// Per-frame data of one solid, in world coordinates.
struct FrameSolid {
  const Solid* solid;
  std::vector<float> num;                 ///< prism: n_i . o - n_i . v_i for each edge
  float ocx = 0.f, ocy = 0.f, occ = 0.f;  ///< cylinder: o - c and |o - c|^2 - r^2
  float sphere_cam[3];                    ///< bounding sphere centre in the optical frame
  float sphere_r;
};

inline void put(cv::Vec3b& px, float b, float g, float r) {
  px = cv::Vec3b(cv::saturate_cast<uchar>(b), cv::saturate_cast<uchar>(g),
                 cv::saturate_cast<uchar>(r));
}

}  // namespace

cv::Matx33d cameraMatrix(const core::CameraIntrinsics& k) {
  return {k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0};
}

cv::Mat distortionVector(const core::CameraIntrinsics& k) {
  cv::Mat d(1, 5, CV_64F);
  for (int i = 0; i < 5; ++i) {
    d.at<double>(0, i) = k.distortion[static_cast<std::size_t>(i)];
  }
  return d;
}

double fieldRadius(const core::CameraIntrinsics& k) {
  std::vector<cv::Point2f> border;
  const int w = k.width_px;
  const int h = k.height_px;
  for (int u = 0; u < w; u += 4) {
    border.emplace_back(static_cast<float>(u), 0.f);
    border.emplace_back(static_cast<float>(u), static_cast<float>(h - 1));
  }
  for (int v = 0; v < h; v += 4) {
    border.emplace_back(0.f, static_cast<float>(v));
    border.emplace_back(static_cast<float>(w - 1), static_cast<float>(v));
  }
  border.emplace_back(static_cast<float>(w - 1), static_cast<float>(h - 1));
  double r = 0.0;
  for (const auto& p : undistortAll(k, border)) {
    r = std::max(r, std::hypot(static_cast<double>(p.x), static_cast<double>(p.y)));
  }
  return r;
}

std::optional<core::Pixel> projectWithOpenCv(const core::CameraIntrinsics& k, double field_radius,
                                             const Eigen::Isometry3d& world_T_optical,
                                             const Eigen::Vector3d& point_world) {
  const Eigen::Isometry3d optical_T_world = world_T_optical.inverse();
  const Eigen::Vector3d pc = optical_T_world * point_world;
  if (pc.z() <= 1e-6) {
    return std::nullopt;
  }
  if (std::hypot(pc.x() / pc.z(), pc.y() / pc.z()) > field_radius * 1.02) {
    return std::nullopt;
  }
  cv::Matx33d r;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      r(i, j) = optical_T_world.linear()(i, j);
    }
  }
  cv::Vec3d rvec;
  cv::Rodrigues(r, rvec);
  const cv::Vec3d tvec(optical_T_world.translation().x(), optical_T_world.translation().y(),
                       optical_T_world.translation().z());
  std::vector<cv::Point3d> obj{{point_world.x(), point_world.y(), point_world.z()}};
  std::vector<cv::Point2d> img;
  cv::projectPoints(obj, rvec, tvec, cameraMatrix(k), distortionVector(k), img);
  const core::Pixel p{img[0].x, img[0].y};
  if (!(p.u >= 0.0 && p.v >= 0.0 && p.u <= k.width_px - 1 && p.v <= k.height_px - 1)) {
    return std::nullopt;
  }
  return p;
}

CameraRenderer::CameraRenderer(const core::CameraIntrinsics& k)
    : width_(k.width_px), height_(k.height_px), focal_px_(static_cast<float>(0.5 * (k.fx + k.fy))) {
  std::vector<cv::Point2f> pixels;
  pixels.reserve(static_cast<std::size_t>(width_) * height_);
  for (int v = 0; v < height_; ++v) {
    for (int u = 0; u < width_; ++u) {
      pixels.emplace_back(static_cast<float>(u), static_cast<float>(v));
    }
  }
  const auto rays = undistortAll(k, pixels);
  ray_x_.resize(rays.size());
  ray_y_.resize(rays.size());
  for (std::size_t i = 0; i < rays.size(); ++i) {
    ray_x_[i] = rays[i].x;
    ray_y_[i] = rays[i].y;
  }
  auto unit = [&](int u, int v, float out[3]) {
    const std::size_t i = static_cast<std::size_t>(v) * width_ + u;
    const float n = std::sqrt(ray_x_[i] * ray_x_[i] + ray_y_[i] * ray_y_[i] + 1.f);
    out[0] = ray_x_[i] / n;
    out[1] = ray_y_[i] / n;
    out[2] = 1.f / n;
  };
  for (int v0 = 0; v0 < height_; v0 += kTile) {
    for (int u0 = 0; u0 < width_; u0 += kTile) {
      Tile t{u0, v0, std::min(u0 + kTile, width_), std::min(v0 + kTile, height_), {}, 0.f};
      unit((t.u0 + t.u1 - 1) / 2, (t.v0 + t.v1 - 1) / 2, t.axis);
      float half = 0.f;
      const int us[2] = {t.u0, t.u1 - 1};
      const int vs[2] = {t.v0, t.v1 - 1};
      for (int a : us) {
        for (int b : vs) {
          float c[3];
          unit(a, b, c);
          const float dot =
              std::clamp(c[0] * t.axis[0] + c[1] * t.axis[1] + c[2] * t.axis[2], -1.f, 1.f);
          half = std::max(half, std::acos(dot));
        }
      }
      t.half_angle = half * 1.05f + 2e-3f;
      tiles_.push_back(t);
    }
  }
}

std::shared_ptr<const CameraRenderer> CameraRenderer::shared(const core::CameraIntrinsics& k) {
  using Key = std::tuple<int, int, double, double, double, double, std::array<double, 5>>;
  static std::mutex mutex;
  static std::map<Key, std::weak_ptr<const CameraRenderer>> cache;
  const Key key{k.width_px, k.height_px, k.fx, k.fy, k.cx, k.cy, k.distortion};
  std::lock_guard<std::mutex> lock(mutex);
  if (auto hit = cache[key].lock()) {
    return hit;
  }
  for (auto it = cache.begin(); it != cache.end();) {  // forget the expired ones
    it = it->second.expired() ? cache.erase(it) : std::next(it);
  }
  auto made = std::make_shared<const CameraRenderer>(k);
  cache[key] = made;
  return made;
}

void CameraRenderer::render(const Scene& scene, const std::vector<FloorMark>& marks,
                            const Eigen::Isometry3d& world_T_optical, cv::Mat& bgr) const {
  bgr.create(height_, width_, CV_8UC3);
  const Eigen::Matrix3f rot = world_T_optical.linear().cast<float>();
  const Eigen::Vector3f org = world_T_optical.translation().cast<float>();
  const float ox = org.x(), oy = org.y(), oz = org.z();
  const float r00 = rot(0, 0), r01 = rot(0, 1), r02 = rot(0, 2);
  const float r10 = rot(1, 0), r11 = rot(1, 1), r12 = rot(1, 2);
  const float r20 = rot(2, 0), r21 = rot(2, 1), r22 = rot(2, 2);
  const float bx0 = static_cast<float>(scene.bounds_m[0]);
  const float bx1 = static_cast<float>(scene.bounds_m[1]);
  const float by0 = static_cast<float>(scene.bounds_m[2]);
  const float by1 = static_cast<float>(scene.bounds_m[3]);
  const float wall_h = static_cast<float>(kWallHeight_m);

  // Per-frame solid data.
  std::vector<FrameSolid> fs;
  fs.reserve(scene.solids.size());
  for (const Solid& s : scene.solids) {
    FrameSolid f{&s, {}, 0.f, 0.f, 0.f, {0.f, 0.f, 0.f}, 0.f};
    if (s.kind == Solid::Kind::prism) {
      for (std::size_t i = 0; i < s.polygon.size(); ++i) {
        const auto& n = s.normals[i];
        f.num.push_back(
            static_cast<float>(n.x() * (ox - s.polygon[i].x()) + n.y() * (oy - s.polygon[i].y())));
      }
    } else {
      f.ocx = ox - static_cast<float>(s.center_m.x());
      f.ocy = oy - static_cast<float>(s.center_m.y());
      f.occ = f.ocx * f.ocx + f.ocy * f.ocy - static_cast<float>(s.radius_m * s.radius_m);
    }
    const Eigen::Vector3f sw(static_cast<float>(s.center_m.x()), static_cast<float>(s.center_m.y()),
                             static_cast<float>(0.5 * s.height_m));
    const Eigen::Vector3f sc = rot.transpose() * (sw - org);
    f.sphere_cam[0] = sc.x();
    f.sphere_cam[1] = sc.y();
    f.sphere_cam[2] = sc.z();
    f.sphere_r = static_cast<float>(std::hypot(s.radius_m, 0.5 * s.height_m)) + 1e-3f;
    fs.push_back(std::move(f));
  }
  struct MarkData {
    float cx, cy, c, s, hx, hy, b, g, r;
  };
  std::vector<MarkData> md;
  for (const FloorMark& m : marks) {
    const float yaw = static_cast<float>(core::degToRad(m.yaw_deg));
    md.push_back({static_cast<float>(m.center_m.x()), static_cast<float>(m.center_m.y()),
                  std::cos(yaw), std::sin(yaw), static_cast<float>(0.5 * m.size_m.x()),
                  static_cast<float>(0.5 * m.size_m.y()), static_cast<float>(m.color_rgb[2]),
                  static_cast<float>(m.color_rgb[1]), static_cast<float>(m.color_rgb[0])});
  }

  std::vector<const FrameSolid*> candidates;
  for (const Tile& tile : tiles_) {
    candidates.clear();
    for (const FrameSolid& f : fs) {
      const float* sc = f.sphere_cam;
      const float dist = std::sqrt(sc[0] * sc[0] + sc[1] * sc[1] + sc[2] * sc[2]);
      if (dist <= f.sphere_r) {
        candidates.push_back(&f);
        continue;
      }
      const float cosang = std::clamp(
          (sc[0] * tile.axis[0] + sc[1] * tile.axis[1] + sc[2] * tile.axis[2]) / dist, -1.f, 1.f);
      if (std::acos(cosang) <= tile.half_angle + std::asin(f.sphere_r / dist)) {
        candidates.push_back(&f);
      }
    }
    for (int v = tile.v0; v < tile.v1; ++v) {
      cv::Vec3b* row = bgr.ptr<cv::Vec3b>(v);
      const std::size_t base = static_cast<std::size_t>(v) * width_;
      for (int u = tile.u0; u < tile.u1; ++u) {
        const float x = ray_x_[base + u];
        const float y = ray_y_[base + u];
        const float dx = r00 * x + r01 * y + r02;
        const float dy = r10 * x + r11 * y + r12;
        const float dz = r20 * x + r21 * y + r22;
        // 0 sky, 1 floor, 2 bounds wall, 3 solid
        int kind = 0;
        float t_best = kInf;
        if (dz < 0.f) {
          t_best = -oz / dz;
          kind = 1;
        }
        // Exit through the bounds.
        float tb = kInf;
        float wnx = 0.f, wny = 0.f;
        if (dx > 0.f && (bx1 - ox) / dx < tb) {
          tb = (bx1 - ox) / dx;
          wnx = -1.f;
          wny = 0.f;
        } else if (dx < 0.f && (bx0 - ox) / dx < tb) {
          tb = (bx0 - ox) / dx;
          wnx = 1.f;
          wny = 0.f;
        }
        if (dy > 0.f && (by1 - oy) / dy < tb) {
          tb = (by1 - oy) / dy;
          wnx = 0.f;
          wny = -1.f;
        } else if (dy < 0.f && (by0 - oy) / dy < tb) {
          tb = (by0 - oy) / dy;
          wnx = 0.f;
          wny = 1.f;
        }
        if (tb < t_best) {
          t_best = tb;
          kind = (oz + tb * dz <= wall_h) ? 2 : 0;
        }
        // Solids.
        const Solid* hit = nullptr;
        int face = -1;  // -2 top, >= 0 prism edge, -3 cylinder side
        for (const FrameSolid* f : candidates) {
          const Solid& s = *f->solid;
          const float h = static_cast<float>(s.height_m);
          float t_in = -kInf;
          float t_out = t_best;
          int fc = -1;
          if (dz < 0.f) {
            const float tt = (h - oz) / dz;
            if (tt > t_in) {
              t_in = tt;
              fc = -2;
            }
          } else if (dz > 0.f) {
            t_out = std::min(t_out, (h - oz) / dz);
          } else if (oz > h) {
            continue;
          }
          if (s.kind == Solid::Kind::prism) {
            bool miss = false;
            const std::size_t n = s.normals.size();
            for (std::size_t i = 0; i < n; ++i) {
              const float den = static_cast<float>(s.normals[i].x()) * dx +
                                static_cast<float>(s.normals[i].y()) * dy;
              const float num = f->num[i];
              if (den < 0.f) {
                const float tt = -num / den;
                if (tt > t_in) {
                  t_in = tt;
                  fc = static_cast<int>(i);
                }
              } else if (den > 0.f) {
                t_out = std::min(t_out, -num / den);
              } else if (num > 0.f) {
                miss = true;
                break;
              }
            }
            if (miss) {
              continue;
            }
          } else {
            const float a = dx * dx + dy * dy;
            const float b = dx * f->ocx + dy * f->ocy;
            const float disc = b * b - a * f->occ;
            if (a <= 0.f) {
              if (f->occ > 0.f) {
                continue;
              }
            } else {
              if (disc < 0.f) {
                continue;
              }
              const float sq = std::sqrt(disc);
              const float t0 = (-b - sq) / a;
              t_out = std::min(t_out, (-b + sq) / a);
              if (t0 > t_in) {
                t_in = t0;
                fc = -3;
              }
            }
          }
          if (t_in < t_out && t_in > 1e-4f) {
            t_best = t_in;
            hit = &s;
            face = fc;
          }
        }
        cv::Vec3b& px = row[u];
        if (hit != nullptr) {
          float nx = 0.f, ny = 0.f, nz = 0.f;
          const float pz = oz + t_best * dz;
          if (face == -2) {
            nz = 1.f;
          } else if (face == -3) {
            const float rr = static_cast<float>(hit->radius_m);
            nx = (ox + t_best * dx - static_cast<float>(hit->center_m.x())) / rr;
            ny = (oy + t_best * dy - static_cast<float>(hit->center_m.y())) / rr;
          } else if (face >= 0) {
            nx = static_cast<float>(hit->normals[static_cast<std::size_t>(face)].x());
            ny = static_cast<float>(hit->normals[static_cast<std::size_t>(face)].y());
          }
          float k = lambert(nx, ny, nz);
          if (nz == 0.f) {
            k *= 0.8f + 0.2f * std::min(1.f, pz / 0.3f);  // contact shadow near the floor
          }
          put(px, hit->color_bgr[0] * k, hit->color_bgr[1] * k, hit->color_bgr[2] * k);
        } else if (kind == 1) {
          const float fx = ox + t_best * dx;
          const float fy = oy + t_best * dy;
          bool marked = false;
          for (const MarkData& m : md) {
            const float lx = m.c * (fx - m.cx) + m.s * (fy - m.cy);
            const float ly = -m.s * (fx - m.cx) + m.c * (fy - m.cy);
            if (std::abs(lx) <= m.hx && std::abs(ly) <= m.hy) {
              put(px, m.b, m.g, m.r);
              marked = true;
            }
          }
          if (marked) {
            continue;
          }
          const float gx = fx / kTileSize_m;
          const float gy = fy / kTileSize_m;
          const float ix = std::floor(gx);
          const float iy = std::floor(gy);
          const float ex = gx - ix;
          const float ey = gy - iy;
          const int ti = static_cast<int>(ix);
          const int tj = static_cast<int>(iy);
          float tone = ((ti + tj) & 1) ? 178.f : 150.f;
          tone += static_cast<float>(tileHash(ti, tj) % 11u) - 5.f;
          const float norm = std::sqrt(dx * dx + dy * dy + dz * dz);
          const float dist = t_best * norm;
          const float far = std::clamp((dist - 5.f) / 10.f, 0.f, 1.f);
          tone = tone + (164.f - tone) * far;  // distant tiles blur into their mean
          // Grout lines narrower than a pixel are drawn one pixel wide with their coverage as
          // contrast (a cheap anti-aliasing: no moire on distant tiles).
          const float px_m = dist / (focal_px_ * std::sqrt(std::max(-dz / norm, 1e-3f)));
          const float half = std::min(std::max(kGroutHalf, 0.5f * px_m / kTileSize_m), 0.25f);
          const float alpha = std::min(1.f, 2.f * kGroutHalf * kTileSize_m / px_m);
          if (ex < half || ex > 1.f - half || ey < half || ey > 1.f - half) {
            tone = tone + (95.f - tone) * alpha;
          }
          put(px, tone * 0.97f, tone, tone * 1.03f);
        } else if (kind == 2) {
          const float pz = oz + t_best * dz;
          const float k = lambert(wnx, wny, 0.f);
          if (pz < 0.1f) {
            put(px, 90.f * k, 95.f * k, 100.f * k);  // skirting board
          } else {
            put(px, 205.f * k, 222.f * k, 232.f * k);
          }
        } else {
          const float n = std::sqrt(dx * dx + dy * dy + dz * dz);
          const float up = std::clamp(dz / n, 0.f, 1.f);
          put(px, 235.f - 40.f * up, 215.f - 50.f * up, 190.f - 60.f * up);
        }
      }
    }
  }
}

}  // namespace clickgo::sim::detail
