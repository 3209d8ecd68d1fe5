#pragma once
// The BioTac's distributed skin-and-fluid contact (docs/skin-model.md).
//
// Per patch i of the skin mesh, the undeformed outer skin point q_i (core point + 1.6 mm along the normal)
// penetrates the object by delta_i along the object's normal nu_i. That penetration is shared, as springs in
// series, between the object (Winkler: p = k w) and the skin-and-fluid layer, whose normal compression s obeys
//   s(tau) = g0 sat(psi(x)) + tau0 psi(x) / k_a,   x = tau / tau0,   sat(y) = y / (1 + y^m)^(1/m)
// (docs/skin-model.md, "The skin law"; g0 = 1 mm, tau0 = 0.04 MPa, m = 8, k_a = 10 N/mm^3). tau = p - P is the
// contact pressure minus the fluid back-pressure P. psi(x) = x^2 / (x + eps) (x > 0, else 0) switches the law on
// with a continuous slope, so s is C1 and exactly zero for tau <= 0: a patch pressed less than P stays put and no
// false volume leaks (docs/skin-model.md). Geometry of a tilted patch (angle theta between its normal and
// -nu): the patch is a column along nu of cross-section a = A_outer cos(theta); the skin gives u = s / cos(theta)
// of the penetration, so w + s / cos(theta) = delta, and the column displaces a s / cos(theta) = A_outer s of
// fluid, 1/cos(theta) more per unit force (projected area, penetration along the object normal).
// One area per patch (the outer skin's) serves force and volume, V = sum(projected area x inward displacement)
// (docs/skin-model.md, "The fluid"); the thin-layer difference between outer and fluid-side areas is neglected.
// Integration over a patch: the mesh's quadrature points (3 x 3 per patch from BioTacCoreGeometry) are the columns
// above, each with its own penetration, obliquity and share of the patch's outer area, so force and volume stay
// continuous (C1 up to solver tolerance) as the contact edge sweeps over a coarse patch and across the facet's
// tightly curved rim; a patch loaded uniformly within merge_tolerance (a flat facet on a flat object) is one column.
// The sealed fluid: P = V / C with V = sum A_outer s (one lumped bulge compliance C = 3000 mm^3/MPa). The columns'
// stresses and P are solved together by Newton's method on the bordered system (the fluid row eliminated by its
// Schur complement), warm-started by two law-free Newton steps from the previous solution kept in a
// SkinContactWorkspace and stopped by Newton's own error estimate, so that a warm evaluation usually costs one sweep
// of the skin law (docs/skin-model.md, "How the equilibrium is solved"); should that not converge, a safeguarded
// nested solve (Newton on C P - V(P), each patch solved to convergence inside) takes over. The skin is massless: its
// equilibrium is solved in every evaluation, never integrated as a stiff state.
// Object damping (loss factor eta): a pressure (eta / omega_ref) dp/dt added in parallel, with dp/dt = k dw/dt
// from the series stiffness (P held fixed) and the patch's penetration rate: cheap, approximate, and zero at rest.
// It fades in with the column's elastic pressure p as p / (p + damping_onset_pressure), so that a column does not
// jump from no force to a damping force the instant it touches.
// Friction (elasto-plastic, Dupont et al. 2002 style): a lumped tangential skin displacement xi (the shear state,
// 3 numbers in B, kept tangent) carries F_t = k_t xi_t + c_t dxi_t/dt on the fingertip while it sticks; it slips
// when k_t |xi_t| reaches mu N (mu = the object's dynamic friction; no static peak). Its rate is CalcShearRate(),
// which the plant integrates as continuous state.
//
// SkinState written: compression = s at each patch's centre point (0 off contact); contact_pressure = the patch's
// force over its loaded projected area (elastic + damping); fluid_pressure P; displaced_volume V; the shear state
// and its rate (frame B); sticking (false once the elastic shear force passes ~97% of mu N, or off contact);
// contact_area (loaded projected area); object_effusivity. Shear state layout: xi_B, 3 numbers, the displacement of
// the skin's contact surface relative to the core in B; its normal component relaxes to 0 (slip_relaxation_time).
//
// Thread safety: SkinContact is immutable after construction. All mutable data (warm start, scratch) lives in a
// SkinContactWorkspace: give each thread its own. The overloads without a workspace use one owned by the
// SkinContact and must not be called from two threads at once.

#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "plant/compliant_object.h"
#include "systems/sensors/skin_state.h"

namespace palpate {

using Vector6d = Eigen::Matrix<double, 6, 1>;

/// Parameters of the skin contact. Defaults are the values of docs/skin-model.md.
struct SkinContactOptions {
  // Skin law (the fluid gap g0 comes from the mesh).
  double stress_scale = 0.04e6;        ///< tau0 (Pa)
  double knee_exponent = 8.0;          ///< m (8 uses a fast path of three square roots)
  double bottomed_stiffness = 10.0e9;  ///< k_a (Pa/m) = 10 N/mm^3: the skin pressed on the core
  double onset = 0.05;                 ///< eps of psi, in units of tau0 (a 2 kPa soft start)
  bool rigid_skin = false;             ///< skin and fluid incompressible: all penetration goes into the object
  // Fluid.
  bool fluid_coupling = true;
  double fluid_compliance = 3000e-9 / 1e6;  ///< C (m^3/Pa) = 3000 mm^3/MPa
  // Object damping.
  double damping_reference_frequency = 2.0 * 3.14159265358979 * 2.0;  ///< omega_ref (rad/s); 0 turns damping off
  /// Pa: the damping of a column fades in as p / (p + this) with its elastic pressure p (the skin law's 2 kPa soft
  /// start); 0: full damping from the first touch. In the bulk of a 10 N contact (30-100 kPa) it is 2-6% below full.
  double damping_onset_pressure = 2e3;
  // Friction.
  double shear_stiffness = 4000.0;     ///< k_t (N/m): 0.25 mm of lumped skin shear per newton
  double shear_damping = 4.0;          ///< c_t (N s/m): a 1 ms time constant
  double breakaway_fraction = 0.5;     ///< no slip below this fraction of mu N (true stick)
  double slip_relaxation_time = 5e-3;  ///< s: how fast an over-stretched shear relaxes when N drops or contact ends
  double contact_force_scale = 0.01;   ///< N: the stick velocity term fades in as N / (N + this)
  // Geometry and solver.
  double min_cosine = 0.02;       ///< patches facing the object more obliquely than this carry no load
  double merge_tolerance = 2e-6;  ///< m: a patch loaded this uniformly is solved as one column, not per point
  bool joint_newton = true;       ///< solve columns and P together first (false: the nested solve only, for testing)
  int max_outer_iterations = 60;
  int max_inner_iterations = 80;
};

/// What one evaluation found, besides the SkinState.
struct SkinContactResult {
  Vector6d F_B_W = Vector6d::Zero();  ///< wrench [torque; force] on the BioTac about B's origin, in W (N m, N)
  Vector6d F_O_W = Vector6d::Zero();  ///< the opposite wrench on the object, about O's origin, in W
  double normal_force = 0.0;          ///< sum of the patch forces (N)
  Eigen::Vector3d tangential_force_W = Eigen::Vector3d::Zero();  ///< friction force on the BioTac (N), W
  Eigen::Vector3d contact_point_W = Eigen::Vector3d::Zero();     ///< force-weighted centre of the patches (m)
  Eigen::Vector3d contact_normal_W = Eigen::Vector3d::UnitZ();   ///< force-weighted object normal
  double friction_coefficient = 0.0;                             ///< mu used (the object's dynamic friction)
  Eigen::Vector3d shear_rate_B = Eigen::Vector3d::Zero();        ///< d(shear state)/dt, frame B (m/s)
  double max_indentation = 0.0;                                  ///< largest object indentation w (m)
  double mean_indentation = 0.0;  ///< projected-area-weighted mean w over the contact (m)
  double contact_area = 0.0;      ///< projected area of loaded patches (m^2)
  double fluid_pressure = 0.0;    ///< P (Pa)
  /// dP/dt (Pa/s) at the twist V_WB, from the solved equilibrium's sensitivity to the columns' penetrations (exact for
  /// motion along the contact normal; the rate of the columns' obliquity under rotation is neglected). A sensor can
  /// interpolate P between evaluations with it (BioTacSensor's pressure knots).
  double fluid_pressure_rate = 0.0;
  double displaced_volume = 0.0;  ///< V (m^3)
  int num_contact_patches = 0;
  int outer_iterations = 0;  ///< Newton iterations on P
  int inner_iterations = 0;  ///< total patch iterations
  bool converged = true;
};

/// Scratch and warm start of one SkinContact, one per thread (see SkinContact).
class SkinContactWorkspace {
 public:
  SkinContactWorkspace() = default;
  /// Forgets the warm start (e.g. after a jump of the pose).
  void Reset();

 private:
  friend class SkinContact;
  SkinContactWorkspace(int num_points, int num_patches);
  // Warm start, per quadrature point of the mesh: the last solution's stress, compression, ds/dtau,
  // g = 1 / (c/k + ds/dtau) and d2s/dtau2 (P_prev: its fluid pressure).
  Eigen::VectorXd tau_prev, s_prev, ds_prev, g_prev, s2_prev;
  std::vector<char> active_prev;
  double P_prev = 0.0;
  // Per loaded quadrature point (compacted, the columns of one patch contiguous): its patch, its column in the
  // mesh's quadrature, and the column data, one array per quantity so that the sweeps over the columns vectorize.
  // off_B: the point's offset from its patch's outer point (B; 0 for a merged patch); delta_rate: the rate of its
  // penetration; s2 = d2s/dtau2; g = 1 / (ck + ds).
  std::vector<int> patch, point;
  Eigen::VectorXd delta, cosine, k, inv_k, a_force, a_vol, delta_rate, tau, tau_start, s, ds, s2, rres, ck, g, f;
  Eigen::Matrix3Xd off_B;
  // Per loaded patch (compacted): its index, its first column, its outer point and the object's normal there (W).
  std::vector<int> loaded_patch, patch_begin;
  Eigen::Matrix3Xd patch_q_W, patch_nu_W;
  Eigen::VectorXd patch_area;                 // scratch per patch
  Eigen::VectorXd point_depth, point_cosine;  // scratch per quadrature point of one patch
};

/// The skin-and-fluid contact between the BioTac and one CompliantObject (see the file comment).
class SkinContact {
 public:
  static constexpr int kShearStateSize = 3;
  /// Sweeps of the joint Newton iteration before the nested solve takes over (skin_contact.cc, step 2).
  static constexpr int kJointSweeps = 6;

  /// Preallocates everything; throws std::invalid_argument on an empty mesh or bad options.
  explicit SkinContact(std::shared_ptr<const SkinMesh> mesh, const SkinContactOptions& options = {});

  const SkinMesh& mesh() const { return *mesh_; }
  const std::shared_ptr<const SkinMesh>& shared_mesh() const { return mesh_; }
  const SkinContactOptions& options() const { return options_; }
  /// A workspace sized for this contact (allocates).
  SkinContactWorkspace MakeWorkspace() const {
    return SkinContactWorkspace(mesh_->num_patches() * nq_, mesh_->num_patches());
  }

  /// Solves the skin equilibrium for the BioTac at X_WB moving with V_WB ([angular; linear] in W) against
  /// `object`, with shear state shear_B; fills `skin` (sized with SkinState::Resize(mesh)) and `result`.
  /// Allocation-free; the warm start in `ws` is read and updated.
  void Evaluate(const Eigen::Isometry3d& X_WB, const Vector6d& V_WB, const CompliantObject& object,
                const Eigen::Vector3d& shear_B, SkinContactWorkspace* ws, SkinState* skin,
                SkinContactResult* result) const;
  /// The same with the SkinContact's own workspace (not for concurrent use).
  void Evaluate(const Eigen::Isometry3d& X_WB, const Vector6d& V_WB, const CompliantObject& object,
                const Eigen::Vector3d& shear_B, SkinState* skin, SkinContactResult* result) const;

  /// Rate of the shear state (frame B) given the contact summary of an Evaluate at the same state.
  Eigen::Vector3d CalcShearRate(const Eigen::Isometry3d& X_WB, const Vector6d& V_WB, const Eigen::Vector3d& shear_B,
                                const SkinContactResult& contact) const;

  /// The skin law: normal compression s (m) under effective stress tau = p - P (Pa), ds/dtau and, if asked,
  /// d2s/dtau2 (0 for tau <= 0).
  double SkinCompression(double tau, double* ds_dtau, double* d2s_dtau2 = nullptr) const;

 private:
  // Solves one patch for tau given P (returns iterations).
  int SolvePatch(double P, double delta, double cosine, double k, double guess, double* tau, double* s,
                 double* ds) const;
  // Appends one column (a quadrature point, or a uniformly loaded patch) to the workspace.
  void AddColumn(int patch, int col, double delta, double cosine, double k, double inv_k, double area,
                 double delta_rate, const Eigen::Vector3d& off_B, SkinContactWorkspace* ws, int* m) const;
  // Shear rate in W relative to the core, and the stick flag.
  Eigen::Vector3d ShearRateW(const Eigen::Vector3d& xi_W, double N, const Eigen::Vector3d& nu,
                             const Eigen::Vector3d& p_c, const Eigen::Vector3d& p_WB, const Vector6d& V_WB, double mu,
                             bool* sticking) const;

  std::shared_ptr<const SkinMesh> mesh_;
  SkinContactOptions options_;
  Eigen::Matrix3Xd outer_B_;  // undeformed outer skin points
  Eigen::VectorXd outer_area_;
  int nq_ = 1;                            // quadrature points per patch (1: the patch centre)
  Eigen::Matrix3Xd q_offset_, q_normal_;  // the mesh's quadrature, or the patch centres
  Eigen::VectorXd q_weight_;
  Eigen::VectorXd reach_;    // farthest quadrature point of each patch from its centre
  std::vector<int> centre_;  // the quadrature column at each patch's centre
  // Patches grouped by where they sit on the skin, for a bounding test before the per-patch work: cluster c holds
  // the patches order_[begin, end), all within radius (counting each patch's reach) of centre_B. One query at the
  // centre rules out the whole cluster (CompliantObject's depth changes no faster than the query point moves), and
  // one at the mesh's centre rules out the whole skin in free motion.
  struct Cluster {
    Eigen::Vector3d centre_B;
    double radius;
    int begin, end;
  };
  std::vector<Cluster> clusters_;
  std::vector<int> order_;
  Cluster all_{};
  mutable SkinContactWorkspace own_workspace_;
};

}  // namespace palpate
