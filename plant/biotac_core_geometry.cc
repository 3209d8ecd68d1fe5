#include "plant/biotac_core_geometry.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

namespace palpate {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kGradStep = 1e-8;  // m; g is C1 with features >= 0.15 mm

void RequirePositive(const char* name, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    throw std::invalid_argument(std::string("BioTacCoreGeometry::Params: '") + name +
                                "' must be positive and finite (metres), got " + std::to_string(v));
  }
}

}  // namespace

BioTacCoreGeometry::BioTacCoreGeometry() : BioTacCoreGeometry(Params()) {}

BioTacCoreGeometry::BioTacCoreGeometry(const Params& params) : params_(params) {
  RequirePositive("core_radius", params.core_radius);
  RequirePositive("shaft_length", params.shaft_length);
  RequirePositive("facet_offset", params.facet_offset);
  RequirePositive("pad_radius", params.pad_radius);
  RequirePositive("pad_rim_radius", params.pad_rim_radius);
  RequirePositive("blend_radius", params.blend_radius);
  RequirePositive("fluid_gap", params.fluid_gap);
  RequirePositive("skin_thickness", params.skin_thickness);
  if (!(params.pad_extension >= 0.0 && params.pad_rim_radius < params.pad_radius)) {
    throw std::invalid_argument(
        "BioTacCoreGeometry::Params: need 'pad_extension' >= 0 and "
        "'pad_rim_radius' < 'pad_radius'");
  }
  if (!(params.facet_offset < params.core_radius)) {
    throw std::invalid_argument(
        "BioTacCoreGeometry::Params: 'facet_offset' must be less than 'core_radius' so the "
        "facet plane cuts the tip");
  }
  if (!(params.facet_normal.norm() > 0.5)) {
    throw std::invalid_argument("BioTacCoreGeometry::Params: 'facet_normal' must be a (near) unit vector");
  }
  n_ = params.facet_normal.normalized();
  // Distal in-plane direction y_P = n x (0,1,0) rotated: the component of +x orthogonal to n (docs/conventions.md).
  y_P_ = (Eigen::Vector3d::UnitX() - n_.x() * n_).normalized();
}

namespace {

double SmoothMax(double a, double b, double k) {
  const double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::max(a, b) + h * h * k * 0.25;
}

double SmoothMin(double a, double b, double k) { return -SmoothMax(-a, -b, k); }

}  // namespace

double BioTacCoreGeometry::ImplicitValue(const Eigen::Vector3d& p) const {
  const Params& P = params_;
  const double k = P.blend_radius;
  const double t = std::clamp(p.x(), -P.shaft_length, 0.0);
  const double capsule = std::sqrt((p.x() - t) * (p.x() - t) + p.y() * p.y() + p.z() * p.z()) - P.core_radius;
  const double height = n_.dot(p) - P.facet_offset;  // > 0 above the facet plane
  // The pad: a rounded slab (2D rounded-box distance in (in-plane distance to the stadium segment, height)) whose
  // top lies 2k above the facet plane, so that the plane, not the pad, is the surface wherever the pad reaches.
  const Eigen::Vector3d u = p - n_.dot(p) * n_;  // in-plane, from the sphere cut's centre d n
  const double along = std::clamp(u.dot(y_P_), P.pad_start, P.pad_start + P.pad_extension);
  const double rho = (u - along * y_P_).norm();
  const double half = 1.5e-3;  // half thickness of the slab: its bottom stays inside the capsule
  const double qx = rho - (P.pad_radius - P.pad_rim_radius);
  const double qy = std::abs(height - 2.0 * k + half) - (half - P.pad_rim_radius);
  const double pad =
      std::hypot(std::max(qx, 0.0), std::max(qy, 0.0)) + std::min(std::max(qx, qy), 0.0) - P.pad_rim_radius;
  return SmoothMax(height, SmoothMin(capsule, pad, k), k);
}

Eigen::Vector3d BioTacCoreGeometry::Normal(const Eigen::Vector3d& p) const {
  Eigen::Vector3d grad;
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    e[i] = kGradStep;
    grad[i] = (ImplicitValue(p + e) - ImplicitValue(p - e)) / (2.0 * kGradStep);
  }
  return grad.normalized();
}

Eigen::Vector3d BioTacCoreGeometry::Project(const Eigen::Vector3d& p) const {
  Eigen::Vector3d s = p;
  for (int it = 0; it < 60; ++it) {
    const double g = ImplicitValue(s);
    if (std::abs(g) < 1e-14) break;
    Eigen::Vector3d grad;
    for (int i = 0; i < 3; ++i) {
      Eigen::Vector3d e = Eigen::Vector3d::Zero();
      e[i] = kGradStep;
      grad[i] = (ImplicitValue(s + e) - ImplicitValue(s - e)) / (2.0 * kGradStep);
    }
    s -= g * grad / grad.squaredNorm();
  }
  return s;
}

Eigen::Vector3d BioTacCoreGeometry::ClosestPoint(const Eigen::Vector3d& p, Eigen::Vector3d* normal) const {
  Eigen::Vector3d s = Project(p);
  Eigen::Vector3d n = Normal(s);
  for (int it = 0; it < 200; ++it) {
    const Eigen::Vector3d d = p - s;
    const Eigen::Vector3d tangential = d - d.dot(n) * n;
    if (tangential.norm() < 1e-13) break;
    s = Project(s + tangential);
    n = Normal(s);
  }
  if (normal != nullptr) *normal = n;
  return s;
}

double BioTacCoreGeometry::SignedDistance(const Eigen::Vector3d& p) const {
  Eigen::Vector3d n;
  const Eigen::Vector3d s = ClosestPoint(p, &n);
  return (p - s).dot(n);
}

Eigen::Vector3d BioTacCoreGeometry::RayHit(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) const {
  // g is increasing along rays from the capsule's spine (the pad is convex), so bisection is safe; a few Newton
  // steps (difference quotient) then polish the root.
  double lo = params_.core_radius - 1.5e-3, hi = params_.core_radius + 2.0e-3;
  for (int it = 0; it < 14; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (ImplicitValue(origin + mid * dir) > 0.0)
      hi = mid;
    else
      lo = mid;
  }
  double r = 0.5 * (lo + hi);
  for (int it = 0; it < 4; ++it) {
    const double g = ImplicitValue(origin + r * dir);
    const double dg = (ImplicitValue(origin + (r + 1e-8) * dir) - ImplicitValue(origin + (r - 1e-8) * dir)) / 2e-8;
    const double next = r - g / dg;
    if (!(next > lo && next < hi)) break;
    r = next;
  }
  return origin + r * dir;
}

std::shared_ptr<const SkinMesh> BioTacCoreGeometry::MakeSkinMesh(const SkinMeshOptions& opt) const {
  if (opt.num_patches < 10 || opt.num_patches > 200000) {
    throw std::invalid_argument("SkinMeshOptions: 'num_patches' must lie in [10, 200000], got " +
                                std::to_string(opt.num_patches));
  }
  if (!(opt.shaft_coverage >= 0.0 && opt.shaft_coverage <= params_.shaft_length)) {
    throw std::invalid_argument(
        "SkinMeshOptions: 'shaft_coverage' must lie in [0, shaft_length = " + std::to_string(params_.shaft_length) +
        " m], got " + std::to_string(opt.shaft_coverage));
  }
  // A mesh depends only on the parameters and the options, and it is immutable once built, so one process builds each
  // once (about 50 ms for 800 patches) and shares it: every press of a sweep or an experiment builds the same two
  // meshes, and the force-plate calibration a third. Concurrent callers wait for the one that builds it.
  const std::vector<double> key = {params_.core_radius,      params_.shaft_length,
                                   params_.facet_normal.x(), params_.facet_normal.y(),
                                   params_.facet_normal.z(), params_.facet_offset,
                                   params_.pad_start,        params_.pad_extension,
                                   params_.pad_radius,       params_.pad_rim_radius,
                                   params_.blend_radius,     params_.fluid_gap,
                                   params_.skin_thickness,   static_cast<double>(opt.num_patches),
                                   opt.shaft_coverage,       opt.max_normal_z};
  // A field added to Params or SkinMeshOptions must join the key: these fail to compile until the sizes are updated.
  static_assert(sizeof(Params) == 13 * sizeof(double), "BioTacCoreGeometry::Params changed: update the mesh cache key");
  static_assert(sizeof(SkinMeshOptions) == 3 * sizeof(double), "SkinMeshOptions changed: update the mesh cache key");
  static std::mutex cache_mutex;
  static std::map<std::vector<double>, std::shared_ptr<const SkinMesh>> cache;
  std::lock_guard<std::mutex> lock(cache_mutex);
  if (const auto it = cache.find(key); it != cache.end()) return it->second;
  const double R = params_.core_radius;
  const double L = opt.shaft_coverage;
  // One cell of the capsule parametrization: tip cells are (polar angle phi from +x, azimuth theta), shaft cells
  // (x, theta).
  struct Cell {
    bool tip;
    double u, v, du, dv;
  };
  auto layout = [&](double h, std::vector<Cell>* cells) {
    cells->clear();
    const int n_phi = std::max(2, static_cast<int>(std::lround(0.5 * kPi * R / h)));
    const double dphi = 0.5 * kPi / n_phi;
    for (int j = 0; j < n_phi; ++j) {
      const double phi = (j + 0.5) * dphi;
      const int n_th = std::max(3, static_cast<int>(std::lround(2.0 * kPi * R * std::sin(phi) / h)));
      const double dth = 2.0 * kPi / n_th;
      for (int k = 0; k < n_th; ++k) {
        const double th = (k + 0.5 * (1 + (j % 2))) * dth;
        if (std::sin(phi) * std::sin(th) > opt.max_normal_z) continue;
        cells->push_back({true, phi, th, dphi, dth});
      }
    }
    const int n_x = L > 0.0 ? std::max(1, static_cast<int>(std::lround(L / h))) : 0;
    const int n_th = std::max(3, static_cast<int>(std::lround(2.0 * kPi * R / h)));
    const double dth = 2.0 * kPi / n_th;
    for (int j = 0; j < n_x; ++j) {
      const double dx = L / n_x;
      const double x = -(j + 0.5) * dx;
      for (int k = 0; k < n_th; ++k) {
        const double th = (k + 0.5 * (1 + ((j + n_phi) % 2))) * dth;
        if (std::sin(th) > opt.max_normal_z) continue;
        cells->push_back({false, x, th, dx, dth});
      }
    }
  };
  std::vector<Cell> cells;
  double h = std::sqrt((2.0 * kPi * R * R + 2.0 * kPi * R * L) / opt.num_patches);
  for (int it = 0; it < 8; ++it) {
    layout(h, &cells);
    const double ratio = static_cast<double>(cells.size()) / opt.num_patches;
    if (std::abs(ratio - 1.0) < 0.01) break;
    h *= std::sqrt(ratio);
  }

  const double H = layer_thickness();
  auto surface = [&](bool tip, double u, double v) {
    if (tip) {
      const Eigen::Vector3d dir(std::cos(u), std::sin(u) * std::cos(v), std::sin(u) * std::sin(v));
      return RayHit(Eigen::Vector3d::Zero(), dir);
    }
    return RayHit(Eigen::Vector3d(u, 0.0, 0.0), Eigen::Vector3d(0.0, std::cos(v), std::sin(v)));
  };
  auto outer = [&](const Eigen::Vector3d& s) -> Eigen::Vector3d { return s + H * Normal(s); };

  auto mesh = std::make_shared<SkinMesh>();
  const int n = static_cast<int>(cells.size());
  mesh->position.resize(3, n);
  mesh->normal.resize(3, n);
  mesh->area.resize(n);
  mesh->outer_area.resize(n);
  constexpr int kSub = 3;
  mesh->quadrature_points = kSub * kSub;
  mesh->quadrature_offset.resize(3, n * kSub * kSub);
  mesh->quadrature_weight.resize(n * kSub * kSub);
  mesh->quadrature_normal.resize(3, n * kSub * kSub);
  mesh->fluid_gap = params_.fluid_gap;
  mesh->skin_thickness = params_.skin_thickness;
  // Areas: the Jacobian of the radial projection integrated over each cell on a 3 x 3 grid (the projection's
  // stretch changes fast across the facet's rim, so one midpoint sample per cell would misplace ~15% of the area
  // near the facet at 800 patches).
  for (int i = 0; i < n; ++i) {
    const Cell& c = cells[i];
    const Eigen::Vector3d s = surface(c.tip, c.u, c.v);
    mesh->position.col(i) = s;
    mesh->normal.col(i) = Normal(s);
    double area = 0.0, outer_area = 0.0;
    for (int a = 0; a < kSub; ++a) {
      for (int b = 0; b < kSub; ++b) {
        const double u = c.u + ((a + 0.5) / kSub - 0.5) * c.du, v = c.v + ((b + 0.5) / kSub - 0.5) * c.dv;
        const double eu = c.tip ? 1e-4 : 1e-6, ev = 1e-4;
        const Eigen::Vector3d su_p = surface(c.tip, u + eu, v), su_m = surface(c.tip, u - eu, v);
        const Eigen::Vector3d sv_p = surface(c.tip, u, v + ev), sv_m = surface(c.tip, u, v - ev);
        const Eigen::Vector3d Js = ((su_p - su_m) / (2 * eu)).cross((sv_p - sv_m) / (2 * ev));
        const Eigen::Vector3d Jo =
            ((outer(su_p) - outer(su_m)) / (2 * eu)).cross((outer(sv_p) - outer(sv_m)) / (2 * ev));
        area += Js.norm();
        // Where the offset folds (a concave blend tighter than the layer) the Jacobian turns over: that part of
        // the outer skin is hidden under its neighbours and gets no area.
        const double w = Jo.dot(Js) > 0.0 ? Jo.norm() : 0.0;
        outer_area += w;
        const int col = i * kSub * kSub + a * kSub + b;
        const Eigen::Vector3d s_ab = surface(c.tip, u, v);
        mesh->quadrature_offset.col(col) = outer(s_ab) - outer(s);
        mesh->quadrature_normal.col(col) = Normal(s_ab);
        mesh->quadrature_weight[col] = w;
      }
    }
    mesh->area[i] = area * c.du * c.dv / (kSub * kSub);
    mesh->outer_area[i] = outer_area * c.du * c.dv / (kSub * kSub);
    auto wq = mesh->quadrature_weight.segment(i * kSub * kSub, kSub * kSub);
    if (outer_area > 0.0)
      wq /= outer_area;
    else
      wq.setConstant(1.0 / (kSub * kSub));
  }
  cache.emplace(key, mesh);
  return mesh;
}

}  // namespace palpate
