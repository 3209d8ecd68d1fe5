// deps: palpate_diagrams mujoco
// The peer: MuJoCo (Debian libmujoco-dev) simulating palpate's WAM pressing a slab with one soft contact, timed in
// the same run as palpate's own press, and the ratio of their real-time factors.
//
// The MJCF is generated here at run time from palpate's WamConfig (DefaultWamConfig(): DH rows, link inertias, the
// welded hand, finger and BioTac bodies, reflected drive inertias as armature, viscous friction as joint damping),
// and the model is checked against palpate's own (ArticulatedBodyDynamics compiled from the Simbody model) before
// anything is timed: gravity torques and the mass matrix (without the armature) at random configurations, and the
// facet frame's position. A mismatch above 1e-6 relative stops the program (exit 1).
//
// The peer press: a sphere of the BioTac's outer radius centred so that it touches the slab at the facet point in
// the pressing pose, the slab's top at that point. A 500 Hz controller (held between ticks) commands
//   tau = g(q) + J^T F_des(t) + Kp (q_d - q) - Kd qdot
// with the libbarrett joint gains, F_des ramping to 10 N down over 5 s, and q_d moving the facet down by an
// integral of the force error (so the hold force is 10 N whatever the contact's stiffness). Semi-implicit Euler at
// 1 ms, 10 simulated s. The palpate side is the press of `palpate press` (the scenario's defaults) per material and
// plant, as in press_benchmark. Real-time factors are on thread CPU time.
//
// Run: build/tests/benchmarks/mujoco_peer_benchmark [--materials polyurethane_30a,aluminum] [--plants fast,simbody]
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <Eigen/Dense>

#include "diagrams/exploration_diagram.h"
#include "diagrams/press.h"
#include "diagrams/scenario.h"
#include "plant/articulated_body_dynamics.h"
#include "plant/wam_multibody.h"
#include "plant/wam_simbody_model.h"
#include "systems/analysis/simulator.h"

namespace palpate {
namespace {

double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

std::vector<std::string> Split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(item);
  return out;
}

// "x y z" and MuJoCo's "w x y z" of a transform.
std::string Pos(const Eigen::Vector3d& p) { return fmt::format("{:.17g} {:.17g} {:.17g}", p.x(), p.y(), p.z()); }
std::string Quat(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  return fmt::format("{:.17g} {:.17g} {:.17g} {:.17g}", q.w(), q.x(), q.y(), q.z());
}
std::string Placement(const Eigen::Isometry3d& X) {
  return fmt::format("pos=\"{}\" quat=\"{}\"", Pos(X.translation()), Quat(X.linear()));
}
// <inertial> of a body whose centre of mass is at X_BC's origin with the central inertia I_C (both in B after X).
std::string Inertial(double m, const Eigen::Vector3d& c_B, const Eigen::Matrix3d& I_B) {
  return fmt::format(
      "<inertial pos=\"{}\" mass=\"{:.17g}\" fullinertia=\"{:.17g} {:.17g} {:.17g} {:.17g} {:.17g} "
      "{:.17g}\"/>",
      Pos(c_B), m, I_B(0, 0), I_B(1, 1), I_B(2, 2), I_B(0, 1), I_B(0, 2), I_B(1, 2));
}

// Standard DH's fixed part of row i: Tz(d) Tx(a) Rx(alpha).
Eigen::Isometry3d DhFixed(const DhRow& r) {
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
std::string MakeMjcf(const WamConfig& c, const PeerGeometry& g) {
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

mjModel* LoadFromString(const std::string& xml) {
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
void GravityTorques(const mjModel* m, mjData* scratch, const double* q, double* g) {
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

ModelCheck CheckModel(const WamConfig& c, const mjModel* m, mjData* d, ArticulatedBodyDynamics* abd) {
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

double NormalContactForce(const mjModel* m, const mjData* d) {
  double f = 0.0;
  for (int i = 0; i < d->ncon; ++i) {
    double r[6];
    mj_contactForce(m, d, i, r);
    f += r[0];
  }
  return f;
}

PeerRun RunPeerPress(const WamConfig& c, const mjModel* m, mjData* d, mjData* scratch) {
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

struct PalpateRun {
  double sim_s = 0, cpu_s = 0, hold_true_N = 0;
  long rhs = 0;
};

PalpateRun RunPalpatePress(const std::string& material, const std::string& plant) {
  Scenario s;
  s.material = material;
  s.plant = plant;
  ValidateScenario(s);
  ExplorationDiagram e = BuildExplorationDiagram(s);
  Simulator sim(*e.diagram, PressSimulatorOptions(s));
  sim.Initialize();
  const double cpu0 = ThreadCpuSeconds();
  AdvancePress(s, e, sim, [](double, double, double) {});
  PalpateRun run;
  run.cpu_s = ThreadCpuSeconds() - cpu0;
  run.sim_s = sim.time();
  run.rhs = sim.stats().rhs_evals;
  run.hold_true_N = Summarize(s, e.trace->rows(sim.context())).hold.normal_force_true_N;
  return run;
}

int Main(int argc, char** argv) {
  std::vector<std::string> materials = {"polyurethane_30a"};
  std::vector<std::string> plants = {"fast", "simbody"};
  for (int i = 1; i < argc; i += 2) {
    const std::string flag = argv[i];
    if (i + 1 >= argc) {
      std::fprintf(stderr, "mujoco_peer_benchmark: %s needs a value\n", flag.c_str());
      return 2;
    }
    const std::string value = argv[i + 1];
    if (flag == "--materials") {
      materials = Split(value);
    } else if (flag == "--plants") {
      plants = Split(value);
      for (const std::string& p : plants) ParseWamDynamics(p, "--plants");
    } else {
      std::fprintf(stderr, "mujoco_peer_benchmark: unknown option %s (--materials, --plants)\n", flag.c_str());
      return 2;
    }
  }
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
  const std::string xml = MakeMjcf(c, geometry);
  mjModel* m = LoadFromString(xml);
  mjData* d = mj_makeData(m);
  mjData* scratch = mj_makeData(m);
  const ModelCheck check = CheckModel(c, m, scratch, &abd);
  std::printf(
      "MuJoCo %s model generated from palpate's WamConfig (%d bodies, %d dofs); against palpate's model at 20 "
      "configurations, max relative difference: gravity torques %.1e, mass matrix (less armature) %.1e, "
      "facet position %.1e\n",
      mj_versionString(), m->nbody, m->nv, check.gravity, check.mass_matrix, check.facet_position);
  if (!(check.gravity < 1e-6 && check.mass_matrix < 1e-6 && check.facet_position < 1e-6)) {
    std::fprintf(stderr, "mujoco_peer_benchmark: the MuJoCo model disagrees with palpate's (above 1e-6)\n");
    return 1;
  }
  const PeerRun peer = RunPeerPress(c, m, d, scratch);
  const double peer_rt = peer.sim_s / peer.cpu_s;
  std::printf(
      "MuJoCo peer press: %.1f s simulated in %.3f s CPU, %.2f us per %g ms step, %.1fx real time; hold force "
      "%.3f N (target 10), %d warnings\n",
      peer.sim_s, peer.cpu_s, 1e6 * peer.cpu_s / peer.steps, 1e3 * m->opt.timestep, peer_rt, peer.hold_force_N,
      peer.warnings);
  mj_deleteData(scratch);
  mj_deleteData(d);
  mj_deleteModel(m);
  std::fflush(stdout);

  std::printf("%-18s %-8s | %7s %7s %9s %8s %9s | %10s\n", "palpate press", "plant", "sim s", "cpu s", "us/rhs",
              "rt(cpu)", "F_hold N", "peer/this");
  for (const std::string& material : materials) {
    for (const std::string& plant : plants) {
      const PalpateRun run = RunPalpatePress(material, plant);
      const double rt = run.sim_s / run.cpu_s;
      std::printf("%-18s %-8s | %7.2f %7.2f %9.2f %7.1fx %9.3f | %9.2fx\n", material.c_str(), plant.c_str(), run.sim_s,
                  run.cpu_s, 1e6 * run.cpu_s / std::max<long>(run.rhs, 1), rt, run.hold_true_N, peer_rt / rt);
      std::fflush(stdout);
    }
  }
  std::printf("peer/this: MuJoCo's real-time factor over palpate's (thread CPU time, same run; > 1: MuJoCo faster)\n");
  return 0;
}

}  // namespace
}  // namespace palpate

int main(int argc, char** argv) {
  try {
    return palpate::Main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mujoco_peer_benchmark: %s\n", e.what());
    return 1;
  }
}
