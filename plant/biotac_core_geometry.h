#pragma once
// The rigid core of the BioTac (the seed paper's Figure 1) and the skin patch mesh over it, in the BioTac frame B of
// docs/conventions.md (SI metres: origin at the centre of the tip hemisphere, +x toward the tip, -z toward the pad).

#include <memory>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "systems/sensors/skin_state.h"

namespace palpate {

/// How the skin is divided into patches (see BioTacCoreGeometry::MakeSkinMesh).
struct SkinMeshOptions {
  /// Target number of patches; the generator lands within about 3%. 800 (0.75 mm core spacing, 3 x 3 quadrature
  /// points each) is the default: against 2000 patches the press signals move by less than 3% (bottoming force
  /// 2.98 vs 3.05 N, volume at 10 N 1.4%, indentation 2%, E17 compression 1.5%; skin_contact_press_test) at
  /// about half the cost per Evaluate.
  int num_patches = 800;
  /// Patches cover the tip hemisphere and the shaft down to x = -shaft_coverage (m); E19 sits at x = -13.6 mm.
  double shaft_coverage = 16.0e-3;
  /// Patches whose outward normal has z above this are left out (the dorsal side, under the nail, never touches
  /// in the seed paper's presses). 1 keeps the whole surface.
  double max_normal_z = 0.5;
};

/// The BioTac's rigid core: a cylinder of radius 5.08 mm around x (the shaft, x from -shaft_length to 0) closed by
/// a hemisphere of the same radius centred at the origin, with the flat 30-degree facet n.p = 4.399 mm,
/// n = (0.5, 0, -0.866), that carries E7-E10. A plain hemisphere cut by that plane leaves a flat disc of only
/// 2.54 mm radius, which misses E7 (5.30 mm from the origin, docs/skin-model.md). So the core is the implicit body
///   g(p) = smax_k( n.p - d,  smin_k(capsule(p), pad(p)) ) <= 0
/// capsule(): signed distance to the cylinder + hemisphere. pad(): a rounded slab (rim radius 0.5 mm) whose top
/// lies 2k above the facet plane and whose outline is a stadium of radius 2.9 mm around the in-plane segment from
/// 0.3 to 0.8 mm distal of the sphere cut's centre d n (E7-E10 centroid at 0.96 mm). The plane cuts the pad, so
/// the facet is exactly flat wherever the pad reaches (the stadium holds E7-E10 with >= 0.5 mm to spare); where it
/// does not (proximally, toward E10 and the shaft) the facet ends at its natural convex edge with the capsule.
/// The pad overhangs the sphere by at most ~0.5 mm distally of E7.
/// smin_k / smax_k: polynomial smooth min / max (C1, blend radius k = 0.15 mm), so the facet blends into tip and
/// cylinder with no crease. E1/E11 and E17-E19 stay on their sphere and cylinder (tested). A concave blend of
/// radius k is tighter than the 1.6 mm skin layer: the few patches there whose offset folds get outer area ~0
/// (the outer skin bridges such a groove, so they are hidden under their neighbours).
class BioTacCoreGeometry {
 public:
  struct Params {
    double core_radius = 5.08e-3;
    double shaft_length = 20.0e-3;
    Eigen::Vector3d facet_normal = Eigen::Vector3d(0.5, 0.0, -0.866);  ///< normalized in the constructor
    double facet_offset = 4.399e-3;                                    ///< d of the plane n.p = d
    double pad_start = 0.3e-3;       ///< start of the pad's stadium segment, distal (+y_P) of d n
    double pad_extension = 0.5e-3;   ///< its length
    double pad_radius = 2.9e-3;      ///< stadium radius of the pad, rim included
    double pad_rim_radius = 0.5e-3;  ///< rounding of the pad's rim
    double blend_radius = 0.15e-3;   ///< k of the smooth union / cut
    double fluid_gap = 1.0e-3;       ///< g0 (docs/skin-model.md)
    double skin_thickness = 0.6e-3;  ///< with g0 the 1.6 mm skin+fluid layer of the FE model
  };

  BioTacCoreGeometry();
  explicit BioTacCoreGeometry(const Params& params);  ///< throws std::invalid_argument on bad params

  const Params& params() const { return params_; }
  /// Skin + fluid layer thickness (m): the undeformed outer skin is the core offset by this along the normal.
  double layer_thickness() const { return params_.fluid_gap + params_.skin_thickness; }

  /// The implicit function g (m): < 0 inside the core, 0 on its surface; near the surface it approximates the
  /// signed distance (exactly so on the flat facet, sphere and cylinder).
  double ImplicitValue(const Eigen::Vector3d& p_BQ) const;
  /// Outward unit normal grad(g) / |grad(g)| at p_BQ (central differences; exact to ~1e-9).
  Eigen::Vector3d Normal(const Eigen::Vector3d& p_BQ) const;
  /// Closest point of the core surface to p_BQ (where p_BQ - s is along the normal at s) and the normal there.
  /// Iterative (projection along the gradient, then normal alignment); for any point within a few mm of the core.
  Eigen::Vector3d ClosestPoint(const Eigen::Vector3d& p_BQ, Eigen::Vector3d* normal = nullptr) const;
  /// Signed distance of p_BQ from the core surface (m), > 0 outside.
  double SignedDistance(const Eigen::Vector3d& p_BQ) const;

  /// A patch mesh over the core (allocates; build once). Patches are laid out in rings along the capsule and
  /// projected radially onto the core; areas come from the Jacobian of that projection integrated on a 3 x 3 grid
  /// per cell, on the core and on the outer skin surface, and the 3 x 3 points become the patch's quadrature
  /// (SkinMesh::quadrature_*). Outer areas vary: the 1.6 mm offset magnifies the facet's rounded rim.
  std::shared_ptr<const SkinMesh> MakeSkinMesh(const SkinMeshOptions& options = SkinMeshOptions()) const;

 private:
  Eigen::Vector3d Project(const Eigen::Vector3d& p) const;
  Eigen::Vector3d RayHit(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) const;

  Params params_;
  Eigen::Vector3d n_;    // unit facet normal
  Eigen::Vector3d y_P_;  // in-plane distal direction of the facet
};

}  // namespace palpate
