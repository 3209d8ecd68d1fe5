#include "plant/compliant_object.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace palpate {

double WinklerStiffness(double E, double nu, double h) { return E / ((1.0 - nu * nu) * h); }

namespace {

void RequirePositive(const char* what, const char* param, double value) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw std::invalid_argument(std::string(what) + ": parameter '" + param +
                                "' must be a positive finite length in metres, got " + std::to_string(value));
  }
}

}  // namespace

CompliantObject::CompliantObject(const char* what, Material material, const Eigen::Isometry3d& X_WO, double h_eff)
    : material_(std::move(material)), X_WO_(X_WO), h_eff_(h_eff), k_(0.0) {
  if (!(material_.youngs_modulus > 0.0)) {
    throw std::invalid_argument(std::string(what) + ": material '" + material_.name +
                                "' needs youngs_modulus > 0 (Pa), got " + std::to_string(material_.youngs_modulus));
  }
  if (!(material_.poisson_ratio > -1.0 && material_.poisson_ratio < 0.5)) {
    throw std::invalid_argument(std::string(what) + ": material '" + material_.name +
                                "' needs -1 < poisson_ratio < 0.5, got " + std::to_string(material_.poisson_ratio));
  }
  if (!(material_.friction_dynamic >= 0.0)) {
    throw std::invalid_argument(std::string(what) + ": material '" + material_.name + "' needs friction_dynamic >= 0");
  }
  RequirePositive(what, "contact_thickness", h_eff);
  k_ = WinklerStiffness(material_.youngs_modulus, material_.poisson_ratio, h_eff_);
}

CompliantSlab::CompliantSlab(Material material, const Eigen::Isometry3d& X_WO, double thickness,
                             double contact_thickness)
    : CompliantObject("CompliantSlab", std::move(material), X_WO,
                      std::min(contact_thickness, thickness > 0.0 ? thickness : contact_thickness)),
      thickness_(thickness) {
  RequirePositive("CompliantSlab", "thickness", thickness);
}

ObjectContactPoint CompliantSlab::CalcContactPoint(const Eigen::Vector3d& p_OQ) const {
  ObjectContactPoint c;
  c.depth = -p_OQ.z();
  c.normal_O = Eigen::Vector3d::UnitZ();
  c.stiffness = foundation_stiffness();
  return c;
}

AluminumPlate::AluminumPlate(const Eigen::Isometry3d& X_WO, double thickness)
    : CompliantSlab(MaterialByName("aluminum"), X_WO, thickness) {}

CompliantSphere::CompliantSphere(Material material, double radius, const Eigen::Isometry3d& X_WO,
                                 double contact_thickness)
    : CompliantObject("CompliantSphere", std::move(material), X_WO,
                      std::min(contact_thickness, radius > 0.0 ? radius : contact_thickness)),
      radius_(radius) {
  RequirePositive("CompliantSphere", "radius", radius);
}

ObjectContactPoint CompliantSphere::CalcContactPoint(const Eigen::Vector3d& p_OQ) const {
  ObjectContactPoint c;
  const double r = p_OQ.norm();
  c.depth = radius_ - r;
  c.normal_O = r > 1e-12 ? Eigen::Vector3d(p_OQ / r) : Eigen::Vector3d::UnitZ();
  c.stiffness = foundation_stiffness();
  return c;
}

CompliantCylinder::CompliantCylinder(Material material, double radius, const Eigen::Isometry3d& X_WO,
                                     double contact_thickness)
    : CompliantObject("CompliantCylinder", std::move(material), X_WO,
                      std::min(contact_thickness, radius > 0.0 ? radius : contact_thickness)),
      radius_(radius) {
  RequirePositive("CompliantCylinder", "radius", radius);
}

ObjectContactPoint CompliantCylinder::CalcContactPoint(const Eigen::Vector3d& p_OQ) const {
  ObjectContactPoint c;
  const double r = std::hypot(p_OQ.y(), p_OQ.z());
  c.depth = radius_ - r;
  c.normal_O = r > 1e-12 ? Eigen::Vector3d(0.0, p_OQ.y() / r, p_OQ.z() / r) : Eigen::Vector3d::UnitZ();
  c.stiffness = foundation_stiffness();
  return c;
}

SlabWithBuriedLump::SlabWithBuriedLump(Material material, double lump_radius, double lump_depth,
                                       const Eigen::Vector2d& lump_xy, const Eigen::Isometry3d& X_WO, double thickness,
                                       double contact_thickness)
    : CompliantSlab(std::move(material), X_WO, thickness, contact_thickness),
      lump_radius_(lump_radius),
      lump_depth_(lump_depth),
      lump_xy_(lump_xy) {
  RequirePositive("SlabWithBuriedLump", "lump_radius", lump_radius);
  if (!(lump_depth > lump_radius && lump_depth + lump_radius <= thickness)) {
    throw std::invalid_argument(
        "SlabWithBuriedLump: the lump (centre depth 'lump_depth' = " + std::to_string(lump_depth) +
        " m, 'lump_radius' = " + std::to_string(lump_radius) +
        " m) must lie fully inside the slab: lump_radius < lump_depth <= thickness - lump_radius (thickness " +
        std::to_string(thickness) + " m)");
  }
}

double SlabWithBuriedLump::LocalThickness(double x, double y) const {
  const double rho2 = (x - lump_xy_.x()) * (x - lump_xy_.x()) + (y - lump_xy_.y()) * (y - lump_xy_.y());
  const double D = std::sqrt(rho2 + lump_depth_ * lump_depth_) - lump_radius_;
  const double h = effective_thickness();
  // p-norm smooth minimum (p = 4): equals min(h, D) within 16% where they are equal, exact far from it.
  const double a = 1.0 / (h * h), b = 1.0 / (D * D);
  return 1.0 / std::sqrt(std::sqrt(a * a + b * b));
}

ObjectContactPoint SlabWithBuriedLump::CalcContactPoint(const Eigen::Vector3d& p_OQ) const {
  ObjectContactPoint c = CompliantSlab::CalcContactPoint(p_OQ);
  // k scales as 1 / h, so the local stiffness is the bulk one times h_eff / h_local.
  c.stiffness = foundation_stiffness() * effective_thickness() / LocalThickness(p_OQ.x(), p_OQ.y());
  return c;
}

}  // namespace palpate
