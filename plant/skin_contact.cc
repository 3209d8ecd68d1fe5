#include "plant/skin_contact.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>

namespace palpate {

void SkinContactWorkspace::Reset() {
  tau_prev.setZero();
  delta_prev.setZero();
  ds_prev.setZero();
  std::fill(active_prev.begin(), active_prev.end(), 0);
  P_prev = 0.0;
}

SkinContactWorkspace::SkinContactWorkspace(int num_points, int num_patches)
    : tau_prev(Eigen::VectorXd::Zero(num_points)),
      delta_prev(Eigen::VectorXd::Zero(num_points)),
      ds_prev(Eigen::VectorXd::Zero(num_points)),
      active_prev(num_points, 0),
      patch(num_points, 0),
      point(num_points, 0),
      delta(num_points),
      cosine(num_points),
      k(num_points),
      a_force(num_points),
      a_vol(num_points),
      tau(num_points),
      tau_start(num_points),
      s(num_points),
      ds(num_points),
      rres(num_points),
      ck(num_points),
      g(num_points),
      q_W(3, num_points),
      nu_W(3, num_points),
      patch_area(Eigen::VectorXd::Zero(num_patches)),
      point_depth(Eigen::VectorXd::Zero(num_points / std::max(num_patches, 1))),
      point_cosine(Eigen::VectorXd::Zero(num_points / std::max(num_patches, 1))) {}

namespace {

void Require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("SkinContact: " + what);
}

}  // namespace

SkinContact::SkinContact(std::shared_ptr<const SkinMesh> mesh, const SkinContactOptions& options)
    : mesh_(std::move(mesh)), options_(options) {
  Require(mesh_ != nullptr && mesh_->num_patches() > 0, "the skin mesh is null or has no patches");
  const int n = mesh_->num_patches();
  Require(
      mesh_->position.cols() == n && mesh_->normal.cols() == n,
      "mesh.position and mesh.normal must have one column per patch (mesh.area.size() = " + std::to_string(n) + ")");
  Require(mesh_->outer_area.size() == 0 || mesh_->outer_area.size() == n,
          "mesh.outer_area must be empty or have one entry per patch");
  Require(mesh_->fluid_gap > 0.0 && mesh_->skin_thickness >= 0.0,
          "mesh.fluid_gap must be > 0 and mesh.skin_thickness >= 0 (m)");
  Require(options.stress_scale > 0.0, "options.stress_scale (tau0, Pa) must be > 0");
  Require(options.knee_exponent >= 1.0, "options.knee_exponent (m) must be >= 1");
  Require(options.bottomed_stiffness > 0.0, "options.bottomed_stiffness (k_a, Pa/m) must be > 0");
  Require(options.onset > 0.0, "options.onset (eps, in units of tau0) must be > 0");
  Require(!options.fluid_coupling || options.fluid_compliance > 0.0,
          "options.fluid_compliance (C, m^3/Pa) must be > 0 when fluid_coupling is on");
  Require(options.damping_reference_frequency >= 0.0, "options.damping_reference_frequency must be >= 0");
  Require(options.damping_onset_pressure >= 0.0, "options.damping_onset_pressure must be >= 0 (Pa)");
  Require(options.shear_stiffness > 0.0 && options.shear_damping >= 0.0,
          "options.shear_stiffness must be > 0 and options.shear_damping >= 0");
  Require(options.breakaway_fraction >= 0.0 && options.breakaway_fraction < 1.0,
          "options.breakaway_fraction must lie in [0, 1)");
  Require(options.slip_relaxation_time > 0.0 && options.contact_force_scale > 0.0,
          "options.slip_relaxation_time and options.contact_force_scale must be > 0");
  Require(options.min_cosine > 0.0 && options.min_cosine < 1.0, "options.min_cosine must lie in (0, 1)");
  Require(options.max_outer_iterations > 0 && options.max_inner_iterations > 0, "iteration limits must be > 0");

  const double H = mesh_->fluid_gap + mesh_->skin_thickness;
  outer_B_ = mesh_->position + H * mesh_->normal;
  outer_area_ = mesh_->outer_area.size() == n ? mesh_->outer_area : mesh_->area;
  const int nq_mesh = mesh_->quadrature_points;
  Require(nq_mesh == 0 ||
              (mesh_->quadrature_offset.cols() == n * nq_mesh && mesh_->quadrature_normal.cols() == n * nq_mesh &&
               mesh_->quadrature_weight.size() == n * nq_mesh),
          "mesh.quadrature_offset / quadrature_normal / quadrature_weight must have num_patches * "
          "quadrature_points entries");
  if (nq_mesh > 0) {
    nq_ = nq_mesh;
    q_offset_ = mesh_->quadrature_offset;
    q_normal_ = mesh_->quadrature_normal;
    q_weight_ = mesh_->quadrature_weight;
  } else {  // one point per patch, at its centre
    nq_ = 1;
    q_offset_.setZero(3, n);
    q_normal_ = mesh_->normal;
    q_weight_.setOnes(n);
  }
  reach_.setZero(n);
  centre_.assign(n, 0);
  for (int i = 0; i < n; ++i) {
    centre_[i] = i * nq_;
    for (int j = 0; j < nq_; ++j) {
      const double r = q_offset_.col(i * nq_ + j).norm();
      reach_[i] = std::max(reach_[i], r);
      if (r < q_offset_.col(centre_[i]).norm()) centre_[i] = i * nq_ + j;
    }
  }
  // Clusters: the patches binned on a grid in B whose cells are about eight patches' area across. A cluster's
  // radius counts each patch's reach, so that a cluster ruled out holds no patch the per-patch test would keep.
  const Eigen::Vector3d lo = outer_B_.rowwise().minCoeff();
  const double mean_area = outer_area_.sum() / n;
  const double cell = mean_area > 0.0 ? std::sqrt(8.0 * mean_area) : (outer_B_.rowwise().maxCoeff() - lo).norm();
  std::map<std::array<long, 3>, std::vector<int>> bins;  // ordered: the same clusters on every build
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d u = (outer_B_.col(i) - lo) / cell;
    bins[{std::lround(std::floor(u.x())), std::lround(std::floor(u.y())), std::lround(std::floor(u.z()))}].push_back(i);
  }
  auto bound = [&](const int* begin, const int* end) {
    Cluster c{Eigen::Vector3d::Zero(), 0.0, 0, 0};
    for (const int* i = begin; i != end; ++i) c.centre_B += outer_B_.col(*i);
    c.centre_B /= static_cast<double>(end - begin);
    for (const int* i = begin; i != end; ++i)
      c.radius = std::max(c.radius, (outer_B_.col(*i) - c.centre_B).norm() + reach_[*i]);
    // A margin for the rounding of the bound's own arithmetic (1e-12 m against patches of millimetres).
    c.radius += 1e-12;
    return c;
  };
  order_.clear();
  clusters_.clear();
  for (const auto& bin : bins) {
    Cluster c = bound(bin.second.data(), bin.second.data() + bin.second.size());
    c.begin = static_cast<int>(order_.size());
    order_.insert(order_.end(), bin.second.begin(), bin.second.end());
    c.end = static_cast<int>(order_.size());
    clusters_.push_back(c);
  }
  all_ = bound(order_.data(), order_.data() + order_.size());
  all_.begin = 0;
  all_.end = n;
  own_workspace_ = MakeWorkspace();
}

double SkinContact::SkinCompression(double tau, double* ds_dtau) const {
  if (options_.rigid_skin || !(tau > 0.0)) {
    *ds_dtau = 0.0;
    return 0.0;
  }
  const double tau0 = options_.stress_scale, eps = options_.onset, g0 = mesh_->fluid_gap;
  const double x = tau / tau0;
  const double psi = x * x / (x + eps);
  const double dpsi = x * (x + 2.0 * eps) / ((x + eps) * (x + eps));
  double t, q;
  if (options_.knee_exponent == 8.0) {
    const double y2 = psi * psi, y4 = y2 * y2;
    t = 1.0 + y4 * y4;
    q = 1.0 / std::sqrt(std::sqrt(std::sqrt(t)));
  } else {
    t = 1.0 + std::pow(psi, options_.knee_exponent);
    q = std::pow(t, -1.0 / options_.knee_exponent);
  }
  const double ka = options_.bottomed_stiffness;
  *ds_dtau = (g0 * q / t + tau0 / ka) * dpsi / tau0;
  return g0 * psi * q + tau0 * psi / ka;
}

int SkinContact::SolvePatch(double P, double delta, double c, double k, double guess, double* tau_out, double* s_out,
                            double* ds_out) const {
  // Residual r(tau) = c (tau + P) / k + s(tau) - c delta, increasing; the root lies in [0, k delta - P] when that
  // is positive, else the patch presses less than P: the skin stays put (s = 0) and tau = k delta - P.
  const double hi0 = k * delta - P;
  if (hi0 <= 0.0 || options_.rigid_skin) {
    *tau_out = hi0;
    *s_out = 0.0;
    *ds_out = 0.0;
    return 1;
  }
  double lo = 0.0, hi = hi0;
  double tau = std::clamp(guess, lo, hi);
  const double tol_r = 1e-10 * mesh_->fluid_gap;  // ~1e-13 m
  double s = 0.0, ds = 0.0;
  int it = 0;
  for (; it < options_.max_inner_iterations; ++it) {
    s = SkinCompression(tau, &ds);
    const double r = c * (tau + P) / k + s - c * delta;
    if (std::abs(r) <= tol_r) break;
    if (r > 0.0)
      hi = tau;
    else
      lo = tau;
    double next = tau - r / (c / k + ds);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - tau) <= 1e-12 * (std::abs(tau) + 1.0)) {
      tau = next;
      s = SkinCompression(tau, &ds);
      break;
    }
    tau = next;
  }
  *tau_out = tau;
  *s_out = s;
  *ds_out = ds;
  return it + 1;
}

void SkinContact::Evaluate(const Eigen::Isometry3d& X_WB, const Vector6d& V_WB, const CompliantObject& object,
                           const Eigen::Vector3d& shear_B, SkinState* skin, SkinContactResult* result) const {
  Evaluate(X_WB, V_WB, object, shear_B, &own_workspace_, skin, result);
}

// Inlined into the loop that calls it (also into that loop's x86-64-v3 clone below).
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
inline void
SkinContact::AddColumn(int patch, int col, double delta, double cosine, double k, double area,
                       const Eigen::Vector3d& nu_W, const Eigen::Vector3d& q_W, SkinContactWorkspace* ws,
                       int* m) const {
  const int j = (*m)++;
  ws->patch[j] = patch;
  ws->point[j] = col;
  ws->delta[j] = delta;
  ws->cosine[j] = cosine;
  ws->k[j] = k;
  ws->a_vol[j] = area;
  ws->a_force[j] = area * cosine;
  ws->nu_W.col(j) = nu_W;
  ws->q_W.col(j) = q_W;
  // Its warm start is set once all columns are known (Evaluate, after the geometry pass).
}

// Two builds of this function, picked once at load time by the CPU (GCC's target_clones, an ifunc): one for
// x86-64-v3 (AVX2 and FMA: the skin law and the bordered sweeps over four columns per instruction) and the baseline
// one. tests/benchmarks/skin_contact_benchmark, 200 patches pressed into 30 00 at 10 N (702 columns): 55 us with the
// baseline build alone, 43 us with the clone, the fastest of six runs each, side by side. Other compilers and other
// CPUs (an ARM robot computer) build the one baseline function. So does a ThreadSanitizer build: the ifunc's
// resolver runs while the program is relocated, before TSan's runtime is up, and TSan's instrumented resolver crashes.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__) && \
    !defined(__SANITIZE_THREAD__)
#define PALPATE_SKIN_SOLVE_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define PALPATE_SKIN_SOLVE_CLONES
#endif
PALPATE_SKIN_SOLVE_CLONES void SkinContact::Evaluate(const Eigen::Isometry3d& X_WB, const Vector6d& V_WB,
                                                     const CompliantObject& object, const Eigen::Vector3d& shear_B,
                                                     SkinContactWorkspace* ws, SkinState* skin,
                                                     SkinContactResult* result) const {
  const int n = mesh_->num_patches();
  if (ws->tau_prev.size() != n * nq_ || ws->patch_area.size() != n || skin->compression.size() != n ||
      skin->contact_pressure.size() != n) {
    throw std::invalid_argument(
        "SkinContact::Evaluate: workspace or SkinState not sized for this mesh (use MakeWorkspace() and "
        "SkinState::Resize(contact.shared_mesh()) once, before the first step)");
  }
  const Eigen::Isometry3d& X_WO = object.X_WO();
  const Eigen::Matrix3d R_OW = X_WO.linear().transpose();
  const Eigen::Matrix3d R_OB = R_OW * X_WB.linear();
  const Eigen::Vector3d p_OB = R_OW * (X_WB.translation() - X_WO.translation());
  const Eigen::Matrix3d& R_WO = X_WO.linear();
  const Eigen::Vector3d p_WB = X_WB.translation();
  const Eigen::Vector3d w_WB = V_WB.head<3>(), v_WB = V_WB.tail<3>();
  const Material& material = object.material();

  // 1. Geometry. Each patch is integrated over its quadrature points (partial contact, curvature): every point
  // that penetrates the object (plane-approximated over the patch, along the object's normal) is one column of
  // the series model with its own projected area and obliquity.
  const Eigen::Matrix3d& R_WB = X_WB.linear();
  int m = 0;
  double* const point_depth = ws->point_depth.data();
  double* const point_cosine = ws->point_cosine.data();
  // A cluster (or the whole skin) whose bounding sphere lies outside the object holds no patch within reach of it.
  auto out_of_reach = [&](const Cluster& c) {
    return !(object.CalcContactPoint(R_OB * c.centre_B + p_OB).depth + c.radius > 0.0);
  };
  const int num_clusters = out_of_reach(all_) ? 0 : static_cast<int>(clusters_.size());
  for (int b = 0; b < num_clusters; ++b) {
    if (out_of_reach(clusters_[b])) continue;
    for (int k = clusters_[b].begin; k < clusters_[b].end; ++k) {
      const int i = order_[k];
      const Eigen::Vector3d q_O = R_OB * outer_B_.col(i) + p_OB;
      const ObjectContactPoint cp = object.CalcContactPoint(q_O);
      if (!(cp.depth > -reach_[i])) continue;
      const Eigen::Vector3d nu_B = R_OB.transpose() * cp.normal_O;
      const Eigen::Vector3d nu_W = R_WO * cp.normal_O, q_W = X_WO * q_O;
      // Each quadrature point's penetration and obliquity, computed once for the merge test and the columns.
      for (int j = 0; j < nq_; ++j) {
        const int col = i * nq_ + j;
        point_depth[j] = cp.depth - q_offset_.col(col).dot(nu_B);
        point_cosine[j] = -q_normal_.col(col).dot(nu_B);
      }
      // Where the whole patch is loaded almost uniformly (a flat facet on a flat object) its points are one column:
      // the same answer for a ninth of the work. The threshold keeps the merge error below ~1e-5 N per patch.
      if (nq_ > 1) {
        double d_min = std::numeric_limits<double>::infinity(), d_max = -d_min, c_min = d_min, c_max = -d_min;
        double sw = 0.0, swd = 0.0, swc = 0.0;
        for (int j = 0; j < nq_; ++j) {
          const int col = i * nq_ + j;
          const double d = point_depth[j], c = point_cosine[j];
          d_min = std::min(d_min, d);
          d_max = std::max(d_max, d);
          c_min = std::min(c_min, c);
          c_max = std::max(c_max, c);
          sw += q_weight_[col];
          swd += q_weight_[col] * d;
          swc += q_weight_[col] * c;
        }
        if (d_min > 0.0 && c_min > options_.min_cosine && d_max - d_min <= options_.merge_tolerance &&
            c_max - c_min <= 1e-3) {
          AddColumn(i, centre_[i], swd / sw, swc / sw, cp.stiffness, outer_area_[i] * sw, nu_W, q_W, ws, &m);
          continue;
        }
      }
      for (int j = 0; j < nq_; ++j) {
        const int col = i * nq_ + j;
        const double d = point_depth[j];
        if (!(d > 0.0)) continue;
        const double c = point_cosine[j];
        if (c <= options_.min_cosine) continue;
        AddColumn(i, col, d, c, cp.stiffness, outer_area_[i] * q_weight_[col], nu_W, q_W + R_WB * q_offset_.col(col),
                  ws, &m);
      }
    }
  }

  // Warm start of every column in one pass over the columns, branch-free so that its divisions vectorize: where
  // the column was loaded at the last evaluation, the first-order predictor from that solution, dtau/ddelta =
  // c / (c/k + ds/dtau) at fixed P; elsewhere the series combination of the object-only and skin-only (linearized at
  // the knee) stresses. The last solution is gathered first (into scratch the solve overwrites).
  for (int j = 0; j < m; ++j) {
    const int col = ws->point[j];
    ws->tau_start[j] = ws->tau_prev[col];
    ws->rres[j] = ws->delta_prev[col];
    ws->g[j] = ws->ds_prev[col];
    ws->s[j] = ws->active_prev[col] ? 1.0 : 0.0;
  }
  const double skin_scale = options_.stress_scale / mesh_->fluid_gap;
  for (int j = 0; j < m; ++j) {
    const double c = ws->cosine[j], k = ws->k[j], d = ws->delta[j];
    const double warm = ws->tau_start[j] + (d - ws->rres[j]) * c / (c / k + ws->g[j]);
    const double cold = 1.0 / (1.0 / (k * d) + 1.0 / (skin_scale * c * d));
    ws->tau[j] = ws->s[j] != 0.0 ? warm : cold;
    ws->tau_start[j] = ws->tau[j];
  }

  // 2. The bordered solve. First a joint Newton iteration on all column stresses tau_j and P at once: one
  // evaluation of the skin law per column per sweep, the fluid equation eliminated by its Schur complement. From the
  // warm start it converges in two or three sweeps. Only if it does not (a cold start far from the solution, a
  // column that leaves its branch) the safeguarded nested solve below runs: Newton on F(P) = C P - V(P) with each
  // column solved exactly for the current P, which always converges.
  int inner = 0, outer = 0;
  bool converged = true;
  double P = options_.fluid_coupling ? std::max(ws->P_prev, 0.0) : 0.0;
  double V = 0.0;
  const double C = options_.fluid_compliance;
  const double tol_r = 1e-10 * mesh_->fluid_gap;
  bool joint_ok = false;
  if (m > 0 && !options_.rigid_skin && options_.joint_newton) {
    const bool fast = options_.knee_exponent == 8.0;
    const double inv_tau0 = 1.0 / options_.stress_scale, eps = options_.onset, g0 = mesh_->fluid_gap;
    const double tau0_ka = options_.stress_scale / options_.bottomed_stiffness;
    for (int j = 0; j < m; ++j) ws->ck[j] = ws->cosine[j] / ws->k[j];
    for (int sweep = 1; sweep <= kJointSweeps; ++sweep) {
      // The skin law of every column, branch-free so that the loop vectorizes (SkinCompression() for m = 8).
      if (fast) {
        for (int j = 0; j < m; ++j) {
          const double x = std::max(ws->tau[j], 0.0) * inv_tau0;
          const double inv = 1.0 / (x + eps);
          const double psi = x * x * inv;
          const double dpsi = x * (x + 2.0 * eps) * inv * inv;
          const double y2 = psi * psi, y4 = y2 * y2;
          const double q = 1.0 / std::sqrt(std::sqrt(std::sqrt(1.0 + y4 * y4)));  // (1 + psi^8)^(-1/8)
          const double q2 = q * q, q4 = q2 * q2, q9 = q4 * q4 * q;                // = q / (1 + psi^8)
          ws->s[j] = g0 * psi * q + tau0_ka * psi;
          ws->ds[j] = (g0 * q9 + tau0_ka) * dpsi * inv_tau0;
        }
      } else {
        for (int j = 0; j < m; ++j) ws->s[j] = SkinCompression(ws->tau[j], &ws->ds[j]);
      }
      V = 0.0;
      double schur = options_.fluid_coupling ? C : 0.0, rhs_sum = 0.0, r_max = 0.0;
      for (int j = 0; j < m; ++j) {
        const double ck = ws->ck[j], ds = ws->ds[j];
        const double r = ck * (ws->tau[j] + P) + ws->s[j] - ws->cosine[j] * ws->delta[j];
        ws->rres[j] = r;
        V += ws->a_vol[j] * ws->s[j];
        r_max = std::max(r_max, std::abs(r));
        // Eliminating dtau_j = -(r_j + ck dP) / (ck + ds_j) from C dP - sum a_j ds_j dtau_j = V - C P.
        const double g = 1.0 / (ck + ds);
        ws->g[j] = g;
        schur += ws->a_vol[j] * ds * ck * g;
        rhs_sum += ws->a_vol[j] * ds * r * g;
      }
      inner += m;
      const double F = options_.fluid_coupling ? C * P - V : 0.0;
      if (r_max <= tol_r && std::abs(F) <= 1e-9 * (V + C * P) + 1e-24) {
        joint_ok = true;
        outer = sweep;
        break;
      }
      // Close enough that one more Newton step lands within the tolerance (its error is quadratic in r): take it
      // and update s to first order instead of evaluating the law once more only to confirm.
      const bool last = r_max <= 1e3 * tol_r && std::abs(F) <= 1e-6 * (V + C * P) + 1e-21;
      const double dP = options_.fluid_coupling ? -(F + rhs_sum) / schur : 0.0;
      if (!std::isfinite(dP)) break;
      const double P_new = P + dP;
      for (int j = 0; j < m; ++j) {
        const double ck = ws->ck[j];
        // A column pressed less than P (tau < 0) sits on the law's linear branch (s = 0), where this step is exact.
        const double dtau = -(ws->rres[j] + ck * dP) * ws->g[j];
        ws->tau[j] += dtau;
        if (last) ws->s[j] += ws->ds[j] * dtau;
      }
      if (!(P_new >= 0.0)) break;
      P = P_new;
      if (last) {
        V = 0.0;
        for (int j = 0; j < m; ++j) V += ws->a_vol[j] * ws->s[j];
        joint_ok = true;
        outer = sweep;
        break;
      }
    }
  }
  if (!joint_ok) {
    P = options_.fluid_coupling ? std::max(ws->P_prev, 0.0) : 0.0;
    for (int j = 0; j < m; ++j) ws->tau[j] = ws->tau_start[j];
  }
  double P_lo = 0.0, P_hi = std::numeric_limits<double>::infinity();
  for (outer = joint_ok ? outer : 1; !joint_ok && outer <= options_.max_outer_iterations; ++outer) {
    V = 0.0;
    double dF = options_.fluid_coupling ? C : 1.0;
    for (int j = 0; j < m; ++j) {
      inner += SolvePatch(P, ws->delta[j], ws->cosine[j], ws->k[j], ws->tau[j], &ws->tau[j], &ws->s[j], &ws->ds[j]);
      V += ws->a_vol[j] * ws->s[j];
      const double ck = ws->cosine[j] / ws->k[j];
      if (ws->ds[j] > 0.0) dF += ws->a_vol[j] * ws->ds[j] * ck / (ck + ws->ds[j]);
    }
    if (!options_.fluid_coupling || m == 0) {
      P = 0.0;
      break;
    }
    const double F = C * P - V;
    if (std::abs(F) <= 1e-9 * (V + C * P) + 1e-24) break;
    if (F < 0.0)
      P_lo = P;
    else
      P_hi = P;
    double next = P - F / dF;
    if (!(next > P_lo && next < P_hi)) next = std::isfinite(P_hi) ? 0.5 * (P_lo + P_hi) : std::max(V / C, 2.0 * P);
    if (std::abs(next - P) <= 1e-8 * P + 1e-6) {
      P = next;  // the columns were solved at the previous P, within 1e-8 of this one (~1e-8 N)
      break;
    }
    // Predict each column's stress at the new P (dtau/dP = -(c/k) / (c/k + ds/dtau)) so the next sweep starts close.
    for (int j = 0; j < m; ++j) {
      const double ck = ws->cosine[j] / ws->k[j];
      ws->tau[j] -= (next - P) * ck / (ck + ws->ds[j]);
    }
    P = next;
    if (outer == options_.max_outer_iterations) converged = false;
  }

  // 3. Forces, damping, summaries. Per patch: compression = that of its centre point (where the sensor model
  // places electrodes; a patch straddling the facet's rim would otherwise mix rim and flat); pressure = its force
  // over its loaded projected area.
  skin->compression.setZero();
  skin->contact_pressure.setZero();
  for (int j = 0; j < m; ++j) ws->patch_area[ws->patch[j]] = 0.0;
  std::fill(ws->active_prev.begin(), ws->active_prev.end(), 0);
  const double eta_over_w =
      options_.damping_reference_frequency > 0.0 ? material.loss_factor / options_.damping_reference_frequency : 0.0;
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), torque = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_c = Eigen::Vector3d::Zero();
  double N = 0.0, area = 0.0, w_max = 0.0, w_area = 0.0;
  // dP/dt: differentiating the columns' residuals and the fluid equation at the solution, with the penetrations
  // moving at delta_rate, gives dP (C + sum a ds ck / (ck + ds)) = sum a ds c / (ck + ds) d(delta).
  double dP_num = 0.0, dP_den = options_.fluid_coupling ? C : 0.0;
  for (int j = 0; j < m; ++j) {
    const int i = ws->patch[j];
    const double k = ws->k[j], c = ws->cosine[j];
    const double p_el = ws->tau[j] + P;  // = k w
    const double w = p_el / k;
    const Eigen::Vector3d nu = ws->nu_W.col(j);
    const Eigen::Vector3d q = ws->q_W.col(j);
    // Penetration rate (object static) and the share of it the object takes (P fixed): dw/ddelta = c/(c + k s').
    const Eigen::Vector3d v_q = v_WB + w_WB.cross(q - p_WB);
    const double delta_rate = -nu.dot(v_q);
    // The joint solve left 1 / (ck + ds) of each column's final ds in g (the nested solve does not).
    const double ck = joint_ok ? ws->ck[j] : c / k, g = joint_ok ? ws->g[j] : 1.0 / (ck + ws->ds[j]);
    const double dw_ddelta = ck * g;  // = c / (c + k s')
    dP_num += ws->a_vol[j] * ws->ds[j] * c * g * delta_rate;
    dP_den += ws->a_vol[j] * ws->ds[j] * dw_ddelta;
    // The damping fades in with the column's elastic pressure (Hunt & Crossley 1975: damping that vanishes at first
    // touch). At full strength a column would carry eta/omega k delta_rate the instant it touches: at the contact
    // onset of polyurethane 30A that step took an explicit integrator 169 right-hand sides in one 2 ms tick (57 with
    // the fade), too slow for the real-time emulation.
    const double p_on = std::max(p_el, 0.0);
    const double fade = options_.damping_onset_pressure > 0.0 ? p_on / (p_on + options_.damping_onset_pressure) : 1.0;
    const double p = std::max(0.0, p_el + fade * eta_over_w * k * dw_ddelta * delta_rate);
    const double f = p * ws->a_force[j];
    force += f * nu;
    torque += (q - p_WB).cross(f * nu);
    p_c += f * q;
    N += f;
    if (p > 0.0) {
      area += ws->a_force[j];
      w_area += ws->a_force[j] * w;
      w_max = std::max(w_max, w);
      ws->patch_area[i] += ws->a_force[j];
    }
    if (ws->point[j] == centre_[i]) skin->compression[i] = ws->s[j];
    skin->contact_pressure[i] += f;
    ws->tau_prev[ws->point[j]] = ws->tau[j];
    ws->delta_prev[ws->point[j]] = ws->delta[j];
    ws->ds_prev[ws->point[j]] = ws->ds[j];
    ws->active_prev[ws->point[j]] = 1;
  }
  for (int j = 0; j < m; ++j) {
    const int i = ws->patch[j];
    if (ws->patch_area[i] > 0.0) {
      skin->contact_pressure[i] /= ws->patch_area[i];
      ws->patch_area[i] = 0.0;  // divide once per patch
    }
  }
  ws->P_prev = P;

  // 4. Friction from the shear state.
  const Eigen::Vector3d xi_W = R_WB * shear_B;
  Eigen::Vector3d nu = Eigen::Vector3d::UnitZ();
  if (N > 0.0) {
    p_c /= N;
    nu = force.normalized();  // the normal forces' sum so far (friction is added below)
  } else {
    p_c = p_WB;
  }
  bool sticking = true;
  const Eigen::Vector3d rate_W = ShearRateW(xi_W, N, nu, p_c, p_WB, V_WB, material.friction_dynamic, &sticking);
  Eigen::Vector3d F_t = Eigen::Vector3d::Zero();
  if (N > 0.0) {
    const Eigen::Vector3d xi_t = xi_W - nu.dot(xi_W) * nu;
    const Eigen::Vector3d rate_t = rate_W - nu.dot(rate_W) * nu;
    F_t = options_.shear_stiffness * xi_t + options_.shear_damping * rate_t;
  }
  force += F_t;
  torque += (p_c - p_WB).cross(F_t);

  result->F_B_W << torque, force;
  const Eigen::Vector3d r_OB_W = p_WB - X_WO.translation();
  result->F_O_W << -torque - r_OB_W.cross(force), -force;
  result->normal_force = N;
  result->tangential_force_W = F_t;
  result->contact_point_W = p_c;
  result->contact_normal_W = nu;
  result->friction_coefficient = material.friction_dynamic;
  result->shear_rate_B = R_WB.transpose() * rate_W;
  result->max_indentation = w_max;
  result->mean_indentation = area > 0.0 ? w_area / area : 0.0;
  result->contact_area = area;
  result->fluid_pressure = P;
  result->fluid_pressure_rate = options_.fluid_coupling && !options_.rigid_skin && dP_den > 0.0 ? dP_num / dP_den : 0.0;
  result->displaced_volume = V;
  result->num_contact_patches = m;
  result->outer_iterations = outer;
  result->inner_iterations = inner;
  result->converged = converged;

  skin->fluid_pressure = P;
  skin->displaced_volume = V;
  skin->shear_displacement = shear_B;
  skin->shear_velocity = result->shear_rate_B;
  skin->sticking = sticking;
  skin->contact_area = area;
  skin->object_effusivity = material.effusivity();
}

Eigen::Vector3d SkinContact::ShearRateW(const Eigen::Vector3d& xi_W, double N, const Eigen::Vector3d& nu,
                                        const Eigen::Vector3d& p_c, const Eigen::Vector3d& p_WB, const Vector6d& V_WB,
                                        double mu, bool* sticking) const {
  const double tr = options_.slip_relaxation_time;
  if (!(N > 0.0)) {
    *sticking = false;
    return -xi_W / tr;  // no contact: the skin springs back over the core
  }
  const double chi = N / (N + options_.contact_force_scale);
  const Eigen::Vector3d v_c = V_WB.tail<3>() + V_WB.head<3>().cross(p_c - p_WB);
  const Eigen::Vector3d v_t = v_c - nu.dot(v_c) * nu;
  const Eigen::Vector3d xi_n = nu.dot(xi_W) * nu;
  const Eigen::Vector3d xi_t = xi_W - xi_n;
  // While stuck the skin stays with the object, so relative to the core it moves by -v_t.
  Eigen::Vector3d rate = -chi * v_t - xi_n / tr;
  const double xi_max = mu * N / options_.shear_stiffness;
  const double e = xi_t.norm();
  double alpha = 0.0;
  if (e > 1e-300) {
    const Eigen::Vector3d e_hat = xi_t / e;
    const double r = xi_max > 0.0 ? e / xi_max : std::numeric_limits<double>::infinity();
    const double rb = options_.breakaway_fraction;
    if (r >= 1.0) {
      alpha = 1.0;
    } else if (r > rb) {
      const double z = (r - rb) / (1.0 - rb);
      alpha = z * z;
    }
    // The slipping part of loading: only motion that stretches the shear further slips (Dupont's alpha).
    const double loading = std::max(0.0, -v_t.dot(e_hat));
    rate -= chi * alpha * loading * e_hat;
    if (r > 1.0) rate -= (e - xi_max) / tr * e_hat;  // the limit fell (N dropped): slip back to it
  }
  *sticking = alpha < 0.9;
  return rate;
}

Eigen::Vector3d SkinContact::CalcShearRate(const Eigen::Isometry3d& X_WB, const Vector6d& V_WB,
                                           const Eigen::Vector3d& shear_B, const SkinContactResult& contact) const {
  bool sticking;
  const Eigen::Vector3d rate_W =
      ShearRateW(X_WB.linear() * shear_B, contact.normal_force, contact.contact_normal_W, contact.contact_point_W,
                 X_WB.translation(), V_WB, contact.friction_coefficient, &sticking);
  return X_WB.linear().transpose() * rate_W;
}

}  // namespace palpate
