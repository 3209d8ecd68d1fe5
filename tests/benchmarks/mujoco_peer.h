#pragma once
// The MuJoCo peer of the press (header only; benchmark programs that link MuJoCo, Debian's libmujoco-dev): palpate's
// WAM pressing a slab with one soft contact, simulated by MuJoCo.
//
// The MJCF is generated at run time from palpate's WamConfig (DefaultWamConfig(): DH rows, link inertias, the welded
// hand, finger and BioTac bodies, reflected drive inertias as armature, viscous friction as joint damping), and the
// model is checked against palpate's own (ArticulatedBodyDynamics compiled from the Simbody model) before anything
// is timed: gravity torques and the mass matrix (without the armature) at random configurations, and the facet
// frame's position. RunMujocoPeer throws if a difference is above 1e-6 relative.
//
// The peer press: a sphere of the BioTac's outer radius centred so that it touches the slab at the facet point in
// the pressing pose, the slab's top at that point. A 500 Hz controller (held between ticks) commands
//   tau = g(q) + J^T F_des(t) + Kp (q_d - q) - Kd qdot
// with the libbarrett joint gains, F_des ramping to 10 N down over 5 s, and q_d moving the facet down by an
// integral of the force error (so the hold force is 10 N whatever the contact's stiffness). Semi-implicit Euler at
// 1 ms, 10 simulated s, timed on the calling thread's CPU time.

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <stdexcept>
#include <string>

#include <fmt/format.h>
#include <Eigen/Dense>

#include "plant/articulated_body_dynamics.h"
#include "plant/wam_multibody.h"
#include "plant/wam_simbody_model.h"
#include "tests/benchmarks/press_timing.h"

namespace palpate::bench {

// "x y z" and MuJoCo's "w x y z" of a transform.
inline std::string Pos(const Eigen::Vector3d& p) { return fmt::format("{:.17g} {:.17g} {:.17g}", p.x(), p.y(), p.z()); }
inline std::string Quat(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  return fmt::format("{:.17g} {:.17g} {:.17g} {:.17g}", q.w(), q.x(), q.y(), q.z());
}
inline std::string Placement(const Eigen::Isometry3d& X) {
  return fmt::format("pos=\"{}\" quat=\"{}\"", Pos(X.translation()), Quat(X.linear()));
}
// <inertial> of a body whose centre of mass is at X_BC's origin with the central inertia I_C (both in B after X).
inline std::string Inertial(double m, const Eigen::Vector3d& c_B, const Eigen::Matrix3d& I_B) {
  return fmt::format(
      "<inertial pos=\"{}\" mass=\"{:.17g}\" fullinertia=\"{:.17g} {:.17g} {:.17g} {:.17g} {:.17g} "
      "{:.17g}\"/>",
      Pos(c_B), m, I_B(0, 0), I_B(1, 1), I_B(2, 2), I_B(0, 1), I_B(0, 2), I_B(1, 2));
}

// Standard DH's fixed part of row i: Tz(d) Tx(a) Rx(alpha).
inline Eigen::Isometry3d DhFixed(const DhRow& r) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translate(Eigen::Vector3d(0, 0, r.d));
  X.translate(Eigen::Vector3d(r.a, 0, 0));
  X.rotate(Eigen::AngleAxisd(r.alpha, Eigen::Vector3d::UnitX()));
  return X;
}

struct PeerGeometry {
  double sphere_radius = 0.0;
  Eigen::Vector3d slab_top_W = Eigen::Vector3d::Zero();  // the facet point in the pressing pose
};

// The MJCF. MuJoCo body i is DH frame i-1 turned by q_i about its z (a hinge at the body origin), so body i sits in
// body i-1 at row i-1's fixed part, and link i's mass properties (in DH frame i) are moved into body i by row i's.
inline std::string MakeMjcf(const WamConfig& c, const PeerGeometry& g) {
  std::string xml = fmt::format(
      "<mujoco model=\"palpate_wam_peer\">\n"
      "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
      "  <option timestep=\"0.001\" integrator=\"Euler\" gravity=\"0 0 {:.17g}\"/>\n"
      "  <worldbody>\n"
      "    <geom name=\"slab\" type=\"box\" size=\"0.15 0.15 0.0127\" pos=\"{}\" friction=\"1 0.005 0.0001\"/>\n",
      -c.gravity, Pos(g.slab_top_W - Eigen::Vector3d(0, 0, 0.0127)));
  std::string indent = "    ";
  for (int i = 0; i < 7; ++i) {
    const Eigen::Isometry3d X_parent = i == 0 ? Eigen::Isometry3d::Identity() : DhFixed(c.dh[i - 1]);
    const Eigen::Isometry3d F = DhFixed(c.dh[i]);
    const RigidBodyParameters& link = c.links[i];
    xml += fmt::format("{}<body name=\"link{}\" {}>\n", indent, i + 1, Placement(X_parent));
    xml += fmt::format("{}  {}\n", indent,
                       Inertial(link.mass, F * link.p_com, F.linear() * link.I_com * F.linear().transpose()));
    xml += fmt::format(
        "{}  <joint name=\"j{}\" type=\"hinge\" axis=\"0 0 1\" armature=\"{:.17g}\" damping=\"{:.17g}\"/>\n", indent,
        i + 1, c.reflected_inertia[i], c.viscous_friction[i]);
    indent += "  ";
  }
  // The tool, welded to link 7 (whose MuJoCo frame is DH frame 6 turned by q7: row 7's fixed part to frame 7).
  const Eigen::Isometry3d F7 = DhFixed(c.dh[6]);
  for (const WeldedBody& b : WamToolBodies(c)) {
    if (!(b.inertia.mass > 0.0)) continue;
    xml += fmt::format("{}<body name=\"{}\" {}>{}</body>\n", indent, b.name, Placement(F7 * b.X_LB),
                       Inertial(b.inertia.mass, b.inertia.p_com, b.inertia.I_com));
  }
  for (const FixedFrame& f : WamToolFrames(c)) {
    if (f.name != "facet") continue;
    const Eigen::Isometry3d X = F7 * f.X_LF;
    xml += fmt::format("{}<site name=\"facet\" {}/>\n", indent, Placement(X));
    // The sphere touches the facet point from inside, along the facet's outward normal z_P.
    const Eigen::Vector3d centre = X.translation() - g.sphere_radius * X.linear().col(2);
    xml += fmt::format(
        "{}<geom name=\"tip\" type=\"sphere\" size=\"{:.17g}\" pos=\"{}\" "
        "solref=\"0.004 1\"/>\n",
        indent, g.sphere_radius, Pos(centre));
  }
  for (int i = 6; i >= 0; --i) {
    indent.resize(indent.size() - 2);
    xml += indent + "</body>\n";
  }
  xml += "  </worldbody>\n</mujoco>\n";
  return xml;
}

inline mjModel* LoadFromString(const std::string& xml) {
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  if (mj_makeEmptyFileVFS(&vfs, "palpate_wam_peer.xml", static_cast<int>(xml.size())) != 0)
    throw std::runtime_error("mj_makeEmptyFileVFS failed");
  const int i = mj_findFileVFS(&vfs, "palpate_wam_peer.xml");
  std::memcpy(vfs.filedata[i], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* m = mj_loadXML("palpate_wam_peer.xml", &vfs, error, sizeof(error));
  mj_deleteVFS(&vfs);
  if (!m) throw std::runtime_error(fmt::format("MuJoCo rejected the generated MJCF: {}", error));
  return m;
}

// g(q) of MuJoCo: the bias forces at qvel = 0 on a scratch mjData.
inline void GravityTorques(const mjModel* m, mjData* scratch, const double* q, double* g) {
  for (int j = 0; j < 7; ++j) {
    scratch->qpos[j] = q[j];
    scratch->qvel[j] = 0.0;
  }
  mj_kinematics(m, scratch);
  mj_comPos(m, scratch);
  mj_comVel(m, scratch);
  mj_rne(m, scratch, 0, g);
}

// Compares MuJoCo's model with palpate's at random configurations; returns the worst relative differences.
struct ModelCheck {
  double gravity = 0, mass_matrix = 0, facet_position = 0;
};

inline ModelCheck CheckModel(const WamConfig& c, const mjModel* m, mjData* d, ArticulatedBodyDynamics* abd) {
  ModelCheck check;
  const int facet_site = mj_name2id(m, mjOBJ_SITE, "facet");
  const int facet_frame = abd->FrameIndex("facet");
  std::mt19937 rng(2);
  for (int trial = 0; trial < 20; ++trial) {
    double q[7], u[7] = {0, 0, 0, 0, 0, 0, 0}, g[7], M[49];
    for (int j = 0; j < 7; ++j) q[j] = std::uniform_real_distribution<double>(c.q_min[j], c.q_max[j])(rng);
    if (trial == 0) {
      const Eigen::Matrix<double, 7, 1> q0 = WamPressingPose();
      for (int j = 0; j < 7; ++j) q[j] = q0[j];
    }
    GravityTorques(m, d, q, g);
    mj_crb(m, d);
    mj_fullM(m, M, d->qM);
    abd->SetState(q, u);
    ArticulatedBodyDynamics::VectorNd g_ref;
    ArticulatedBodyDynamics::MatrixNd M_ref;
    abd->CalcBiasForces(&g_ref);
    abd->CalcMassMatrix(&M_ref);
    Eigen::Map<const Eigen::Matrix<double, 7, 1>> g_mj(g);
    Eigen::Matrix<double, 7, 7> M_mj = Eigen::Map<const Eigen::Matrix<double, 7, 7, Eigen::RowMajor>>(M);
    for (int j = 0; j < 7; ++j) M_mj(j, j) -= c.reflected_inertia[j];
    check.gravity = std::max(check.gravity, (g_mj - g_ref).cwiseAbs().maxCoeff() / g_ref.cwiseAbs().maxCoeff());
    check.mass_matrix = std::max(check.mass_matrix, (M_mj - M_ref).cwiseAbs().maxCoeff() / M_ref.cwiseAbs().maxCoeff());
    const Eigen::Vector3d p_mj(d->site_xpos[3 * facet_site], d->site_xpos[3 * facet_site + 1],
                               d->site_xpos[3 * facet_site + 2]);
    const Eigen::Vector3d p_ref = abd->CalcFramePose(facet_frame).translation();
    check.facet_position = std::max(check.facet_position, (p_mj - p_ref).norm() / p_ref.norm());
  }
  return check;
}

struct PeerRun {
  double sim_s = 0, cpu_s = 0, hold_force_N = 0;
  long steps = 0;
  int warnings = 0;
};

inline double NormalContactForce(const mjModel* m, const mjData* d) {
  double f = 0.0;
  for (int i = 0; i < d->ncon; ++i) {
    double r[6];
    mj_contactForce(m, d, i, r);
    f += r[0];
  }
  return f;
}

inline PeerRun RunPeerPress(const WamConfig& c, const mjModel* m, mjData* d, mjData* scratch) {
  const Eigen::Matrix<double, 7, 1> q0 = WamPressingPose();
  mj_resetData(m, d);
  for (int j = 0; j < 7; ++j) d->qpos[j] = q0[j];
  mj_forward(m, d);
  const int site = mj_name2id(m, mjOBJ_SITE, "facet");
  // The joint motion that moves the facet point 1 m down (least squares over the 7 joints), at q0.
  double jacp[21];
  mj_jacSite(m, d, jacp, nullptr, site);
  const Eigen::Matrix<double, 3, 7> Jp = Eigen::Map<Eigen::Matrix<double, 3, 7, Eigen::RowMajor>>(jacp);
  const Eigen::Matrix<double, 7, 1> down =
      Jp.transpose() * (Jp * Jp.transpose()).ldlt().solve(Eigen::Vector3d(0, 0, -1));
  const double control_dt = 0.002, duration = 10.0, ramp = 5.0, target = 10.0, ki = 5e-4;  // ki: m of setpoint per N s
  const int steps_per_tick = static_cast<int>(std::lround(control_dt / m->opt.timestep));
  const int ticks = static_cast<int>(std::lround(duration / control_dt));
  double s = 0.0, force_sum = 0.0;
  int force_samples = 0;
  PeerRun run;
  double g[7];
  const double cpu0 = ThreadCpuSeconds();
  for (int k = 0; k < ticks; ++k) {
    const double t = k * control_dt;
    const double F_des = target * std::min(t / ramp, 1.0);
    const double F = NormalContactForce(m, d);
    s += ki * (F_des - F) * control_dt;
    GravityTorques(m, scratch, d->qpos, g);
    mj_jacSite(m, d, jacp, nullptr, site);
    const Eigen::Matrix<double, 3, 7> J = Eigen::Map<Eigen::Matrix<double, 3, 7, Eigen::RowMajor>>(jacp);
    const Eigen::Matrix<double, 7, 1> tau_ff = J.transpose() * Eigen::Vector3d(0, 0, -F_des);
    for (int j = 0; j < 7; ++j) {
      const double q_d = q0[j] + s * down[j];
      d->ctrl[j] = 0.0;
      d->qfrc_applied[j] = g[j] + tau_ff[j] + c.kp[j] * (q_d - d->qpos[j]) - c.kd[j] * d->qvel[j];
    }
    for (int i = 0; i < steps_per_tick; ++i) mj_step(m, d);
    run.steps += steps_per_tick;
    if (t >= duration - 1.0) {
      force_sum += NormalContactForce(m, d);
      ++force_samples;
    }
  }
  run.cpu_s = ThreadCpuSeconds() - cpu0;
  run.sim_s = d->time;
  run.hold_force_N = force_samples ? force_sum / force_samples : 0.0;
  for (int i = 0; i < mjNWARNING; ++i) run.warnings += d->warning[i].number;
  return run;
}

/// The peer's model, its check against palpate's, and one timed press.
struct PeerResult {
  std::string mujoco_version;
  int bodies = 0, dofs = 0;
  double timestep_s = 0.0;
  ModelCheck check;
  PeerRun run;

  double rt_cpu() const { return run.cpu_s > 0.0 ? run.sim_s / run.cpu_s : 0.0; }
  double us_per_step() const { return run.steps > 0 ? 1e6 * run.cpu_s / run.steps : 0.0; }
};

/// Generates the peer's model from DefaultWamConfig(), checks it (throws std::runtime_error naming the worst
/// differences if one is above 1e-6 relative) and times its press.
inline PeerResult RunMujocoPeer() {
  const WamConfig c = DefaultWamConfig();
  WamSimbodyModel simbody(c);
  ArticulatedBodyDynamics abd(simbody);
  PeerGeometry geometry;
  geometry.sphere_radius = c.biotac.core_radius + c.biotac.skin_thickness;
  {
    const Eigen::Matrix<double, 7, 1> q0 = WamPressingPose(), u0 = Eigen::Matrix<double, 7, 1>::Zero();
    abd.SetState(q0.data(), u0.data());
    geometry.slab_top_W = abd.CalcFramePose(abd.FrameIndex("facet")).translation();
  }
  mjModel* m = LoadFromString(MakeMjcf(c, geometry));
  mjData* d = mj_makeData(m);
  mjData* scratch = mj_makeData(m);
  PeerResult result;
  result.mujoco_version = mj_versionString();
  result.bodies = m->nbody;
  result.dofs = m->nv;
  result.timestep_s = m->opt.timestep;
  result.check = CheckModel(c, m, scratch, &abd);
  const ModelCheck& check = result.check;
  const bool agrees = check.gravity < 1e-6 && check.mass_matrix < 1e-6 && check.facet_position < 1e-6;
  if (agrees) result.run = RunPeerPress(c, m, d, scratch);
  mj_deleteData(scratch);
  mj_deleteData(d);
  mj_deleteModel(m);
  if (!agrees)
    throw std::runtime_error(
        fmt::format("the MuJoCo peer's model disagrees with palpate's above 1e-6 relative: gravity torques {:.1e}, "
                    "mass matrix {:.1e}, facet position {:.1e}",
                    check.gravity, check.mass_matrix, check.facet_position));
  return result;
}

}  // namespace palpate::bench
