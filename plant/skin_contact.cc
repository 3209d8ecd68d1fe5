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
  s_prev.setZero();
  ds_prev.setZero();
  g_prev.setZero();
  s2_prev.setZero();
  std::fill(active_prev.begin(), active_prev.end(), 0);
  P_prev = 0.0;
}

SkinContactWorkspace::SkinContactWorkspace(int num_points, int num_patches)
    : tau_prev(Eigen::VectorXd::Zero(num_points)),
      s_prev(Eigen::VectorXd::Zero(num_points)),
      ds_prev(Eigen::VectorXd::Zero(num_points)),
      g_prev(Eigen::VectorXd::Zero(num_points)),
      s2_prev(Eigen::VectorXd::Zero(num_points)),
      active_prev(num_points, 0),
      patch(num_points, 0),
      point(num_points, 0),
      delta(num_points),
      cosine(num_points),
      k(num_points),
      inv_k(num_points),
      a_force(num_points),
      a_vol(num_points),
      delta_rate(num_points),
      tau(num_points),
      tau_start(num_points),
      s(num_points),
      ds(num_points),
      s2(num_points),
      rres(num_points),
      ck(num_points),
      g(num_points),
      f(num_points),
      off_B(3, num_points),
      loaded_patch(num_patches, 0),
      patch_begin(num_patches + 1, 0),
      patch_q_W(3, num_patches),
      patch_nu_W(3, num_patches),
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

double SkinContact::SkinCompression(double tau, double* ds_dtau, double* d2s_dtau2) const {
  if (options_.rigid_skin || !(tau > 0.0)) {
    *ds_dtau = 0.0;
    if (d2s_dtau2 != nullptr) *d2s_dtau2 = 0.0;
    return 0.0;
  }
  const double tau0 = options_.stress_scale, eps = options_.onset, g0 = mesh_->fluid_gap;
  const double x = tau / tau0;
  const double psi = x * x / (x + eps);
  const double dpsi = x * (x + 2.0 * eps) / ((x + eps) * (x + eps));
  const double m = options_.knee_exponent;
  double t, q;
  if (m == 8.0) {
    const double y2 = psi * psi, y4 = y2 * y2;
    t = 1.0 + y4 * y4;
    q = 1.0 / std::sqrt(std::sqrt(std::sqrt(t)));
  } else {
    t = 1.0 + std::pow(psi, m);
    q = std::pow(t, -1.0 / m);
  }
  const double ka = options_.bottomed_stiffness;
  *ds_dtau = (g0 * q / t + tau0 / ka) * dpsi / tau0;
  if (d2s_dtau2 != nullptr) {
    // sat(psi) = psi q: sat' = q / t, sat'' = -(m + 1) psi^(m - 1) q / t^2; psi'' = 2 eps^2 / (x + eps)^3.
    const double d2psi = 2.0 * eps * eps / ((x + eps) * (x + eps) * (x + eps));
    const double sat2 = -(m + 1.0) * std::pow(psi, m - 1.0) * q / (t * t);
    *d2s_dtau2 = (g0 * (sat2 * dpsi * dpsi + q / t * d2psi) + tau0 / ka * d2psi) / (tau0 * tau0);
  }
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
SkinContact::AddColumn(int patch, int col, double delta, double cosine, double k, double inv_k, double area,
                       double delta_rate, const Eigen::Vector3d& off_B, SkinContactWorkspace* ws, int* m) const {
  const int j = (*m)++;
  ws->patch[j] = patch;
  ws->point[j] = col;
  ws->delta[j] = delta;
  ws->cosine[j] = cosine;
  ws->k[j] = k;
  ws->inv_k[j] = inv_k;
  ws->ck[j] = cosine * inv_k;
  ws->a_vol[j] = area;
  ws->a_force[j] = area * cosine;
  ws->delta_rate[j] = delta_rate;
  ws->off_B.col(j) = off_B;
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
  int m = 0, num_loaded = 0;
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
      // The penetration rate of a point q_W + R_WB o of the patch (object static), -nu.(v + w x (q - p_WB)), is
      // rate0 - o.rate_B: one dot product per column.
      const Eigen::Vector3d nu_x_w = nu_W.cross(w_WB);
      const double rate0 = -nu_W.dot(v_WB) - (q_W - p_WB).dot(nu_x_w);
      const Eigen::Vector3d rate_B = R_WB.transpose() * nu_x_w;
      const double inv_k = 1.0 / cp.stiffness;
      const int first = m;
      // Each quadrature point's penetration and obliquity, computed once for the merge test and the columns.
      for (int j = 0; j < nq_; ++j) {
        const int col = i * nq_ + j;
        point_depth[j] = cp.depth - q_offset_.col(col).dot(nu_B);
        point_cosine[j] = -q_normal_.col(col).dot(nu_B);
      }
      // Where the whole patch is loaded almost uniformly (a flat facet on a flat object) its points are one column:
      // the same answer for a ninth of the work. The threshold keeps the merge error below ~1e-5 N per patch.
      bool merged = false;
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
          AddColumn(i, centre_[i], swd / sw, swc / sw, cp.stiffness, inv_k, outer_area_[i] * sw, rate0,
                    Eigen::Vector3d::Zero(), ws, &m);
          merged = true;
        }
      }
      for (int j = 0; j < nq_ && !merged; ++j) {
        const int col = i * nq_ + j;
        const double d = point_depth[j];
        if (!(d > 0.0)) continue;
        const double c = point_cosine[j];
        if (c <= options_.min_cosine) continue;
        const Eigen::Vector3d off = q_offset_.col(col);
        AddColumn(i, col, d, c, cp.stiffness, inv_k, outer_area_[i] * q_weight_[col], rate0 - off.dot(rate_B), off, ws,
                  &m);
      }
      if (m > first) {
        ws->loaded_patch[num_loaded] = i;
        ws->patch_begin[num_loaded] = first;
        ws->patch_q_W.col(num_loaded) = q_W;
        ws->patch_nu_W.col(num_loaded) = nu_W;
        ++num_loaded;
      }
    }
  }
  ws->patch_begin[num_loaded] = m;
  // The columns' arrays, unaliased, for the vectorizer (the "#pragma omp simd" loops: reductions in any order).
  double* __restrict const x_delta = ws->delta.data();
  double* __restrict const x_cosine = ws->cosine.data();
  double* __restrict const x_k = ws->k.data();
  double* __restrict const x_inv_k = ws->inv_k.data();
  double* __restrict const x_a_force = ws->a_force.data();
  double* __restrict const x_a_vol = ws->a_vol.data();
  double* __restrict const x_delta_rate = ws->delta_rate.data();
  double* __restrict const x_tau = ws->tau.data();
  double* __restrict const x_tau_start = ws->tau_start.data();
  double* __restrict const x_s = ws->s.data();
  double* __restrict const x_ds = ws->ds.data();
  double* __restrict const x_s2 = ws->s2.data();
  double* __restrict const x_rres = ws->rres.data();
  double* __restrict const x_ck = ws->ck.data();
  double* __restrict const x_g = ws->g.data();
  double* __restrict const x_f = ws->f.data();

  // Warm start: two steps of Newton's method on the whole bordered system (below) from the last solution, with that
  // solution's derivatives and without evaluating the skin law. A column loaded at the last evaluation starts from
  // its stress there. The residual of that stress at the new geometry, r0 = ck (tau + P) + s - c delta, and the
  // fluid's, C P - V, give the first step of P (the Schur complement of step 2 with the last slopes) and of each
  // stress, dtau1. Its residual is the law's curvature, r1 = s''/2 dtau1^2 per column and -sum a s''/2 dtau1^2 for
  // the fluid; a second step with the same slopes removes that. What is left is third order in the change of the
  // penetrations (and of the slopes), so that one sweep of step 2 finishes: the benchmark's 2 um steps leave
  // ~1e-9 m after the first step alone, and its Newton step then ~1e-13 m, at the tolerance, where this leaves
  // far less. A column not loaded last time (it just touched) starts from the series combination of the
  // object-only and skin-only (linearized at the knee) stresses and joins the balance in step 2.
  // The last solution is gathered first, into scratch the solve overwrites.
  for (int j = 0; j < m; ++j) {
    const int col = ws->point[j];
    x_tau_start[j] = ws->tau_prev[col];
    x_s[j] = ws->s_prev[col];
    x_ds[j] = ws->ds_prev[col];
    x_s2[j] = ws->s2_prev[col];
    x_g[j] = ws->g_prev[col];
    x_f[j] = ws->active_prev[col] ? 1.0 : 0.0;
  }
  const double C = options_.fluid_compliance;
  double P = options_.fluid_coupling ? std::max(ws->P_prev, 0.0) : 0.0;
  double dP1 = 0.0, dP2 = 0.0;
  {
    double V0 = 0.0, num = 0.0, den = options_.fluid_coupling ? C : 0.0;
#pragma omp simd reduction(+ : V0, num, den)
    for (int j = 0; j < m; ++j) {
      const double c = x_cosine[j], ck = x_ck[j];
      const bool warm = x_f[j] != 0.0;
      const double r0 = warm ? ck * (x_tau_start[j] + P) + x_s[j] - c * x_delta[j] : 0.0;
      const double w = warm ? x_a_vol[j] * x_ds[j] * x_g[j] : 0.0;
      x_rres[j] = r0;
      V0 += warm ? x_a_vol[j] * x_s[j] : 0.0;
      num += w * r0;
      den += w * ck;
    }
    if (options_.fluid_coupling && den > 0.0) {
      dP1 = -(C * P - V0 + num) / den;
      if (!std::isfinite(dP1) || !(P + dP1 >= 0.0)) dP1 = 0.0;
    }
    double curvature_volume = 0.0, num2 = 0.0;
#pragma omp simd reduction(+ : curvature_volume, num2)
    for (int j = 0; j < m; ++j) {
      const bool warm = x_f[j] != 0.0;
      const double dtau1 = -(x_rres[j] + x_ck[j] * dP1) * x_g[j];
      const double r1 = warm ? 0.5 * x_s2[j] * dtau1 * dtau1 : 0.0;
      x_s2[j] = r1;  // scratch: the law sweep overwrites it
      curvature_volume += x_a_vol[j] * r1;
      num2 += (warm ? x_a_vol[j] * x_ds[j] * x_g[j] : 0.0) * r1;
    }
    if (options_.fluid_coupling && den > 0.0) {
      dP2 = -(-curvature_volume + num2) / den;
      if (!std::isfinite(dP2) || !(P + dP1 + dP2 >= 0.0)) dP2 = 0.0;
    }
  }
  const double skin_scale = options_.stress_scale / mesh_->fluid_gap;
#pragma omp simd
  for (int j = 0; j < m; ++j) {
    const double c = x_cosine[j], k = x_k[j], d = x_delta[j];
    const double warm = x_tau_start[j] - (x_rres[j] + x_ck[j] * dP1) * x_g[j] - (x_s2[j] + x_ck[j] * dP2) * x_g[j];
    const double cold = d * (k * skin_scale * c) / (k + skin_scale * c);  // 1 / (1 / (k d) + 1 / (skin_scale c d))
    x_tau[j] = x_f[j] != 0.0 ? warm : cold;
    x_tau_start[j] = x_tau[j];
  }
  const double P_start = P + dP1 + dP2;

  // 2. The bordered solve. First a joint Newton iteration on all column stresses tau_j and P at once: one
  // evaluation of the skin law per column per sweep, the fluid equation eliminated by its Schur complement. Each
  // sweep ends once Newton's own error estimate says its step lands within the tolerance: the residual left after
  // a step is s''/2 dtau^2 per column (the law's second derivative comes with the first at the cost of a few
  // products), so the step is taken, s updated to second order, and no sweep is spent only to confirm. From the
  // warm start that is one sweep. Only if the iteration does not converge (a cold start far from the solution, a
  // column that leaves its branch) the safeguarded nested solve below runs: Newton on F(P) = C P - V(P) with each
  // column solved exactly for the current P, which always converges.
  int inner = 0, outer = 0;
  bool converged = true;
  double V = 0.0;
  P = options_.fluid_coupling ? P_start : 0.0;
  const double tol_r = 1e-10 * mesh_->fluid_gap;
  bool joint_ok = false;
  if (m > 0 && !options_.rigid_skin && options_.joint_newton) {
    const bool fast = options_.knee_exponent == 8.0;
    const double tau0 = options_.stress_scale, inv_tau0 = 1.0 / tau0, eps = options_.onset, g0 = mesh_->fluid_gap;
    const double tau0_ka = options_.stress_scale / options_.bottomed_stiffness;
    // s'' just above tau = 0 (the largest it gets), and the step below which its Taylor estimate holds: s''
    // changes on the scale eps tau0 of the soft start, by ~1% over a hundredth of it.
    const double s2_zero = (g0 + tau0_ka) * 2.0 / (eps * tau0 * tau0);
    const double taylor_step = 0.01 * eps * tau0;
    for (int sweep = 1; sweep <= kJointSweeps; ++sweep) {
      // The skin law of every column with its first and second derivatives, branch-free so that the loop
      // vectorizes (SkinCompression() for m = 8).
      if (fast) {
#pragma omp simd
        for (int j = 0; j < m; ++j) {
          const double tau = x_tau[j];
          const double x = (tau > 0.0 ? tau : 0.0) * inv_tau0;  // not std::max: its reference defeats omp simd
          const double inv = 1.0 / (x + eps);
          const double psi = x * x * inv;
          const double dpsi = x * (x + 2.0 * eps) * inv * inv;
          const double d2psi = (x > 0.0 ? 2.0 * eps * eps : 0.0) * inv * inv * inv;
          const double y2 = psi * psi, y4 = y2 * y2;
          const double q = 1.0 / std::sqrt(std::sqrt(std::sqrt(1.0 + y4 * y4)));  // (1 + psi^8)^(-1/8)
          const double q2 = q * q, q4 = q2 * q2, q8 = q4 * q4, q9 = q8 * q;       // q9 = q / (1 + psi^8)
          // sat(psi) = psi q: sat' = q^9, sat'' = -9 psi^7 q^17.
          const double sat2 = -9.0 * y4 * y2 * psi * q9 * q8;
          x_s[j] = g0 * psi * q + tau0_ka * psi;
          x_ds[j] = (g0 * q9 + tau0_ka) * dpsi * inv_tau0;
          x_s2[j] = (g0 * (sat2 * dpsi * dpsi + q9 * d2psi) + tau0_ka * d2psi) * (inv_tau0 * inv_tau0);
        }
      } else {
        for (int j = 0; j < m; ++j) x_s[j] = SkinCompression(x_tau[j], &x_ds[j], &x_s2[j]);
      }
      V = 0.0;
      double schur = options_.fluid_coupling ? C : 0.0, rhs_sum = 0.0, r_max = 0.0;
#pragma omp simd reduction(+ : V, schur, rhs_sum) reduction(max : r_max)
      for (int j = 0; j < m; ++j) {
        const double ck = x_ck[j], ds = x_ds[j];
        const double r = ck * (x_tau[j] + P) + x_s[j] - x_cosine[j] * x_delta[j];
        x_rres[j] = r;
        V += x_a_vol[j] * x_s[j];
        r_max = std::max(r_max, std::abs(r));
        // Eliminating dtau_j = -(r_j + ck dP) / (ck + ds_j) from C dP - sum a_j ds_j dtau_j = V - C P.
        const double g = 1.0 / (ck + ds);
        x_g[j] = g;
        schur += x_a_vol[j] * ds * ck * g;
        rhs_sum += x_a_vol[j] * ds * r * g;
      }
      inner += m;
      const double F = options_.fluid_coupling ? C * P - V : 0.0;
      const double tol_F = 1e-9 * (V + C * P) + 1e-24;
      if (r_max <= tol_r && std::abs(F) <= tol_F) {
        joint_ok = true;
        outer = sweep;
        break;
      }
      const double dP = options_.fluid_coupling ? -(F + rhs_sum) / schur : 0.0;
      if (!std::isfinite(dP)) break;
      const double P_new = P + dP;
      // The step, s to second order, and the residual it leaves: s''/2 dtau^2 while tau stays on one side of 0
      // (within the Taylor step); a column that crosses 0 (where s'' jumps from 0 to s2_zero) leaves at most
      // 2 s2_zero dtau^2. The fluid's residual after the step is the sum of the columns' volume errors.
      double e_max = 0.0, e_vol = 0.0;
#pragma omp simd reduction(max : e_max) reduction(+ : e_vol)
      for (int j = 0; j < m; ++j) {
        const double tau = x_tau[j];
        const double dtau = -(x_rres[j] + x_ck[j] * dP) * x_g[j];
        const double tau_new = tau + dtau;
        const bool up = tau > 0.0, up_new = tau_new > 0.0;
        const double s2_bound = up != up_new ? 2.0 * s2_zero : 0.6 * std::abs(x_s2[j]);
        const double e_taylor = s2_bound * dtau * dtau;
        const bool outside = (up | up_new) & (std::abs(dtau) > taylor_step);
        const double e = outside ? std::numeric_limits<double>::infinity() : e_taylor;
        e_max = std::max(e_max, e);
        e_vol += x_a_vol[j] * e;
        x_s[j] += (x_ds[j] + 0.5 * x_s2[j] * dtau) * dtau;
        x_tau[j] = tau_new;
      }
      if (!(P_new >= 0.0)) break;
      P = P_new;
      if (e_max <= 0.1 * tol_r && e_vol <= 0.1 * tol_F) {
        V = 0.0;
#pragma omp simd reduction(+ : V)
        for (int j = 0; j < m; ++j) V += x_a_vol[j] * x_s[j];
        joint_ok = true;
        outer = sweep;
        break;
      }
    }
  }
  if (!joint_ok) {
    P = options_.fluid_coupling ? std::max(ws->P_prev, 0.0) : 0.0;
    for (int j = 0; j < m; ++j) x_tau[j] = x_tau_start[j];
  }
  double P_lo = 0.0, P_hi = std::numeric_limits<double>::infinity();
  for (outer = joint_ok ? outer : 1; !joint_ok && outer <= options_.max_outer_iterations; ++outer) {
    V = 0.0;
    double dF = options_.fluid_coupling ? C : 1.0;
    for (int j = 0; j < m; ++j) {
      inner += SolvePatch(P, x_delta[j], x_cosine[j], x_k[j], x_tau[j], &x_tau[j], &x_s[j], &x_ds[j]);
      V += x_a_vol[j] * x_s[j];
      const double ck = x_cosine[j] / x_k[j];
      if (x_ds[j] > 0.0) dF += x_a_vol[j] * x_ds[j] * ck / (ck + x_ds[j]);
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
      const double ck = x_cosine[j] / x_k[j];
      x_tau[j] -= (next - P) * ck / (ck + x_ds[j]);
    }
    P = next;
    if (outer == options_.max_outer_iterations) converged = false;
  }
  if (!joint_ok) {
    // The joint sweeps leave ck and 1 / (ck + ds) of each column's final ds; the nested solve does not.
    // (nor s'': the next warm start takes one step only).
    for (int j = 0; j < m; ++j) {
      x_ck[j] = x_cosine[j] / x_k[j];
      x_g[j] = 1.0 / (x_ck[j] + x_ds[j]);
      x_s2[j] = 0.0;
    }
  }

  // 3. Forces, damping, summaries. Per column (one branch-free pass): the elastic pressure p = tau + P = k w, the
  // damping, the force. Per loaded patch: the sums its columns' forces and moments reduce to, the compression of its
  // centre point (where the sensor model places electrodes; a patch straddling the facet's rim would otherwise mix
  // rim and flat) and its pressure, the patch's force over its loaded projected area.
  const double eta_over_w =
      options_.damping_reference_frequency > 0.0 ? material.loss_factor / options_.damping_reference_frequency : 0.0;
  const double p_onset = options_.damping_onset_pressure;
  double area = 0.0, w_max = 0.0, w_area = 0.0;
  // dP/dt: differentiating the columns' residuals and the fluid equation at the solution, with the penetrations
  // moving at delta_rate, gives dP (C + sum a ds ck / (ck + ds)) = sum a ds c / (ck + ds) d(delta).
  double dP_num = 0.0, dP_den = options_.fluid_coupling ? C : 0.0;
#pragma omp simd reduction(+ : area, w_area, dP_num, dP_den) reduction(max : w_max)
  for (int j = 0; j < m; ++j) {
    const double c = x_cosine[j], ck = x_ck[j], g = x_g[j];
    const double p_el = x_tau[j] + P;  // = k w
    const double w = p_el * x_inv_k[j];
    const double delta_rate = x_delta_rate[j];
    const double a_ds = x_a_vol[j] * x_ds[j];
    dP_num += a_ds * c * g * delta_rate;
    dP_den += a_ds * ck * g;
    // The object's share of the penetration rate (P fixed) is dw/ddelta = c / (c + k s') = ck g, so its damping
    // pressure is eta/omega k dw/dt = eta/omega c g delta_rate. The damping fades in with the column's elastic
    // pressure (Hunt & Crossley 1975: damping that vanishes at first touch). At full strength a column would carry
    // eta/omega k delta_rate the instant it touches: at the contact onset of polyurethane 30A that step took an
    // explicit integrator 169 right-hand sides in one 2 ms tick (57 with the fade), too slow for the real-time
    // emulation.
    const double p_on = p_el > 0.0 ? p_el : 0.0;
    const double fade = p_onset > 0.0 ? p_on / (p_on + p_onset) : 1.0;
    const double p_damped = p_el + fade * eta_over_w * c * g * delta_rate;
    const double p = p_damped > 0.0 ? p_damped : 0.0;
    const double a_f = x_a_force[j];
    x_f[j] = p * a_f;
    const bool loaded = p > 0.0;
    area += loaded ? a_f : 0.0;
    w_area += loaded ? a_f * w : 0.0;
    const double w_loaded = loaded ? w : 0.0;
    w_max = w_max > w_loaded ? w_max : w_loaded;
  }
  skin->compression.setZero();
  skin->contact_pressure.setZero();
  std::fill(ws->active_prev.begin(), ws->active_prev.end(), 0);
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), torque = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_c = Eigen::Vector3d::Zero();
  double N = 0.0;
  for (int l = 0; l < num_loaded; ++l) {
    const int i = ws->loaded_patch[l];
    double F_i = 0.0, a_i = 0.0;
    Eigen::Vector3d O_i = Eigen::Vector3d::Zero();  // sum f o (B)
    for (int j = ws->patch_begin[l]; j < ws->patch_begin[l + 1]; ++j) {
      const double f = x_f[j];
      F_i += f;
      O_i += f * ws->off_B.col(j);
      a_i += f > 0.0 ? x_a_force[j] : 0.0;
      const int col = ws->point[j];
      if (col == centre_[i]) skin->compression[i] = x_s[j];
      ws->tau_prev[col] = x_tau[j];
      ws->s_prev[col] = x_s[j];
      ws->ds_prev[col] = x_ds[j];
      ws->g_prev[col] = x_g[j];
      ws->s2_prev[col] = x_s2[j];
      ws->active_prev[col] = 1;
    }
    // Sum over the columns at q_W + R_WB o: force f nu, moment (q - p_WB) x f nu, first moment f q.
    const Eigen::Vector3d nu = ws->patch_nu_W.col(l), q = ws->patch_q_W.col(l);
    const Eigen::Vector3d fq = F_i * q + R_WB * O_i;
    force += F_i * nu;
    torque += (fq - F_i * p_WB).cross(nu);
    p_c += fq;
    N += F_i;
    skin->contact_pressure[i] = a_i > 0.0 ? F_i / a_i : F_i;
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
