// A downstream program: blocks of its own in diagrams of its own, built against the installed palpate package
// (find_package(palpate), examples/downstream/CMakeLists.txt), each diagram simulated with two integrators and
// checked. Exits 0 when every check holds, 1 otherwise.
//
// 1. A mass on a spring and damper (MassSpringDamper, a continuous block of this program) under a proportional
//    position loop of palpate's primitives:
//
//      Constant (x_ref) --> Adder (+, -) --> Gain (kp) --> MassSpringDamper --> position --+
//                             ^                                                            |
//                             +------------------------------------------------------------+
//
//    The closed loop is m x'' + c x' + (k + kp) x = kp x_ref from rest at 0; its exact solution is compared with
//    CVODE (BDF) and ARKODE (explicit Runge-Kutta).
// 2. palpate's simulated WAM (Simbody's multibody realization in every right-hand side) at its pressing pose, its
//    elbow stepped by 0.05 rad by a joint PD block of this program at 500 Hz, under the same two integrators: the
//    elbow must follow the step, the other joints stay, and both integrators must agree. This runs palpate's SUNDIALS
//    integrators next to Simbody's libraries in one program, which the package's link rules make safe
//    (docs/debian-build.md).
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

#include <fmt/format.h>

#include "plant/materials.h"
#include "plant/wam_biotac_plant.h"
#include "systems/analysis/simulator.h"
#include "systems/common/version.h"
#include "systems/framework/diagram_builder.h"
#include "systems/framework/leaf_system.h"
#include "systems/primitives/adder.h"
#include "systems/primitives/constant.h"
#include "systems/primitives/gain.h"

namespace downstream {

using palpate::Dependencies;
using palpate::LeafContext;
using palpate::VectorInputPort;
using palpate::VectorOutputPort;
using palpate::VectorRef;

// m x'' = f - k x - c x', state (x, x').
//
//   [ force (1, N) ] -> MassSpringDamper -> [ position (1, m) ]
class MassSpringDamper final : public palpate::LeafSystem {
 public:
  MassSpringDamper(double mass, double stiffness, double damping) : m_(mass), k_(stiffness), c_(damping) {
    force_ = DeclareVectorInputPort("force", 1);
    DeclareContinuousState(Eigen::Vector2d::Zero(), Dependencies::AllInputs());
    position_ = DeclareVectorOutputPort(
        "position", 1, [](const LeafContext& c, VectorRef y) { y[0] = c.continuous_state()[0]; }, Dependencies::None());
  }
  const VectorInputPort& force_port() const { return force_; }
  const VectorOutputPort& position_port() const { return position_; }

 private:
  void DoCalcTimeDerivatives(const LeafContext& c, VectorRef xdot) const override {
    const double x = c.continuous_state()[0], v = c.continuous_state()[1];
    xdot << v, (EvalVectorInput(c, force_)[0] - k_ * x - c_ * v) / m_;
  }

  double m_, k_, c_;
  VectorInputPort force_;
  VectorOutputPort position_;
};

// tau = tau_hold + kp (q_ref - q) - kd qdot on the drive-side encoders, a new command every 2 ms; q_ref is the
// encoders' reading when the simulation starts (an initialization update) plus a step.
//
//   [ encoders (14: q, qdot) ] -> JointHold (discrete, 500 Hz) -> [ torque (7, N m) ]
class JointHold final : public palpate::LeafSystem {
 public:
  JointHold(const Eigen::VectorXd& tau_hold, const Eigen::VectorXd& step) {
    encoders_ = DeclareVectorInputPort("encoders", 14);
    tau_ = DeclareDiscreteState<7>("tau", tau_hold);
    q_ref_ = DeclareDiscreteState<7>("q_ref", Eigen::Matrix<double, 7, 1>::Zero());
    DeclareInitializationUpdate([this, step](const LeafContext& c, palpate::State& next) {
      q_ref_(next.discrete()) = EvalVectorInput(c, encoders_).head(7) + step;
    });
    const Eigen::VectorXd kp = (Eigen::VectorXd(7) << 900, 2500, 600, 500, 50, 50, 8).finished();
    const Eigen::VectorXd kd = (Eigen::VectorXd(7) << 10, 20, 5, 2, 0.5, 0.5, 0.05).finished();
    DeclarePeriodicDiscreteUpdate(0.002, 0.0, [this, tau_hold, kp, kd](const LeafContext& c, palpate::State& next) {
      const auto enc = EvalVectorInput(c, encoders_);
      tau_(next.discrete()) =
          tau_hold + kp.cwiseProduct(q_ref_(c.discrete_state()) - enc.head(7)) - kd.cwiseProduct(enc.tail(7));
    });
    torque_ = DeclareVectorOutputPort(
        "torque", 7, [this](const LeafContext& c, VectorRef y) { y = tau_(c.discrete_state()); },
        Dependencies::StateOnly(), {}, "joint_torque");
  }
  const VectorInputPort& encoders_port() const { return encoders_; }
  const VectorOutputPort& torque_port() const { return torque_; }

 private:
  VectorInputPort encoders_;
  VectorOutputPort torque_;
  palpate::DiscreteStateSlot<7> tau_, q_ref_;
};

int failures = 0;

void Check(bool ok, const std::string& what) {
  fmt::print("  {} {}\n", ok ? "ok  " : "FAIL", what);
  if (!ok) ++failures;
}

// Diagram 1: the spring-damper's position at t_final under `integrator`.
double SpringDamperPosition(const std::string& integrator, double t_final) {
  constexpr double kMass = 1.0, kStiffness = 4.0, kDamping = 0.8, kGain = 12.0, kRef = 0.05;
  palpate::DiagramBuilder builder;
  auto& ref = builder.AddSystem<palpate::Constant>("x_ref", Eigen::VectorXd::Constant(1, kRef));
  auto& error = builder.AddSystem<palpate::Adder>("error", std::vector<double>{1.0, -1.0}, 1);
  auto& gain = builder.AddSystem<palpate::Gain>("kp", 1, kGain);
  auto& mass = builder.AddSystem<MassSpringDamper>("mass", kMass, kStiffness, kDamping);
  builder.Connect(ref.y_port(), error.u_port(0));
  builder.Connect(mass.position_port(), error.u_port(1));
  builder.Connect(error.y_port(), gain.u_port());
  builder.Connect(gain.y_port(), mass.force_port());
  const int position = builder.ExportOutput(mass.position_port(), "position");
  auto diagram = builder.Build("spring_damper_loop");

  palpate::SimulatorOptions options;
  options.integrator = integrator;
  options.rtol = 1e-9;
  options.atol = 1e-12;
  palpate::Simulator sim(*diagram, options);
  sim.AdvanceTo(t_final);
  return sim.context().EvalVectorOutput(position)[0];
}

// The exact x(t) of the same loop: x_eq (1 - e^(-zeta wn t) (cos wd t + zeta wn / wd sin wd t)).
double SpringDamperExact(double t) {
  constexpr double kMass = 1.0, kStiffness = 4.0, kDamping = 0.8, kGain = 12.0, kRef = 0.05;
  const double wn = std::sqrt((kStiffness + kGain) / kMass);
  const double zeta = kDamping / (2.0 * kMass * wn);
  const double wd = wn * std::sqrt(1.0 - zeta * zeta);
  const double x_eq = kGain * kRef / (kStiffness + kGain);
  return x_eq * (1.0 - std::exp(-zeta * wn * t) * (std::cos(wd * t) + zeta * wn / wd * std::sin(wd * t)));
}

// Diagram 2: the WAM's link angles at t_final, its drives' reference stepped by `step`, under `integrator`.
Eigen::VectorXd SteppedArm(const std::string& integrator, double t_final, const Eigen::VectorXd& step) {
  palpate::WamBioTacPlantConfig config;
  config.multibody.dynamics = palpate::WamDynamics::kSimbody;
  // A slab 5 cm under the fingertip's facet: out of reach, the arm only holds itself against gravity.
  Eigen::Isometry3d X_WO = palpate::WamPressingFacetPose();
  X_WO.linear().setIdentity();
  X_WO.translation().z() -= 0.05;
  config.object = std::make_shared<palpate::CompliantSlab>(palpate::MaterialByName("aluminum"), X_WO);

  palpate::DiagramBuilder builder;
  auto& plant = builder.AddSystem<palpate::WamBioTacPlant>("plant", config);
  auto& hold = builder.AddSystem<JointHold>("joint_hold", plant.initial_hold_torque(), step);
  builder.Connect(plant.encoders_port(), hold.encoders_port());
  builder.Connect(hold.torque_port(), plant.torque_port());
  const int angles = builder.ExportOutput(plant.link_angles_port(), "link_angles");
  auto diagram = builder.Build("stepped_arm");

  palpate::SimulatorOptions options;
  options.integrator = integrator;
  options.rtol = 1e-8;
  options.atol = 1e-10;
  palpate::Simulator sim(*diagram, options);
  sim.AdvanceTo(t_final);
  fmt::print("  {}: {:.2f} s of the arm in {:.2f} s wall, {} steps\n", integrator, sim.time(), sim.stats().wall_s,
             sim.stats().steps);
  return sim.context().EvalVectorOutput(angles);
}

}  // namespace downstream

int Run() {
  using downstream::Check;
  fmt::print("downstream_demo against palpate {} (commit {})\n", palpate::PalpateVersion(),
             palpate::PalpateGitCommit());
  Check(
      std::string(palpate::PalpateVersion()) == PALPATE_PACKAGE_VERSION,
      fmt::format("the libraries' version {} is the package's {}", palpate::PalpateVersion(), PALPATE_PACKAGE_VERSION));

  fmt::print("1. spring-damper loop (blocks: MassSpringDamper of this program, palpate's Constant, Adder, Gain)\n");
  constexpr double kT = 3.0;
  const double exact = downstream::SpringDamperExact(kT);
  const double bdf = downstream::SpringDamperPosition("cvode-bdf", kT);
  const double erk = downstream::SpringDamperPosition("arkode-erk", kT);
  Check(std::abs(bdf - exact) < 1e-7, fmt::format("cvode-bdf x({}) = {:.9f} m, exact {:.9f} m", kT, bdf, exact));
  Check(std::abs(erk - exact) < 1e-7, fmt::format("arkode-erk x({}) = {:.9f} m, exact {:.9f} m", kT, erk, exact));

  fmt::print("2. the WAM's elbow stepped (blocks: palpate's WamBioTacPlant, JointHold of this program)\n");
  constexpr double kStepTime = 0.3, kStep = 0.05;
  Eigen::VectorXd step = Eigen::VectorXd::Zero(7);
  step[3] = kStep;
  const Eigen::VectorXd q0 = palpate::WamPressingPose();  // where the plant starts (config.q0 empty)
  const Eigen::VectorXd q_bdf = downstream::SteppedArm("cvode-bdf", kStepTime, step) - q0;
  const Eigen::VectorXd q_erk = downstream::SteppedArm("arkode-erk", kStepTime, step) - q0;
  fmt::print("  link angles moved by (rad): cvode-bdf [{:.5f}], arkode-erk [{:.5f}]\n", fmt::join(q_bdf, ", "),
             fmt::join(q_erk, ", "));
  Eigen::VectorXd others = q_bdf;
  others[3] = 0;
  // The PD's gains leave the elbow short of the step after 0.3 s (about 80%), and the wrist's low gains let the
  // elbow's motion turn it by about a third of the step.
  Check(q_bdf[3] > 0.6 * kStep && q_bdf[3] < 1.2 * kStep,
        fmt::format("the elbow followed the {} rad step: {:.4f} rad (60-120% of it)", kStep, q_bdf[3]));
  Check(others.cwiseAbs().maxCoeff() < 0.4 * kStep,
        fmt::format("the other joints moved less than {:.3f} rad: at most {:.4f} rad", 0.4 * kStep,
                    others.cwiseAbs().maxCoeff()));
  const double disagreement = (q_bdf - q_erk).cwiseAbs().maxCoeff();
  Check(std::isfinite(disagreement) && disagreement < 1e-5,
        fmt::format("cvode-bdf and arkode-erk agree: largest joint difference {:.2e} rad (< 1e-5)", disagreement));

  if (downstream::failures > 0) {
    fmt::print(stderr, "downstream_demo: {} check(s) failed\n", downstream::failures);
    return 1;
  }
  fmt::print("downstream_demo: every check holds\n");
  return 0;
}

int main() {
  try {
    return Run();
  } catch (const std::exception& e) {
    fmt::print(stderr, "downstream_demo: {}\n", e.what());
    return 1;
  }
}
