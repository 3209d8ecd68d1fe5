// A Simbody pendulum integrated in one binary by palpate's CVODE and ARKODE (through an OdeSystem over a
// SimTK::State) and by Simbody's own RungeKuttaMersonIntegrator and CPodesIntegrator. CPodes uses the private
// 2007 copy of SUNDIALS inside libSimTKmath, whose symbol names clash with SUNDIALS 6 (docs/debian-build.md, trap 3):
// it runs correctly here only because palpate_integrators links SUNDIALS 6 statically and hidden.
// Compiled with -UNDEBUG (palpate::simbody, trap 1); no `using namespace SimTK` (trap 2).

#include <Simbody.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "systems/analysis/integrator.h"

namespace palpate {
namespace {

constexpr double kFinal = 10.0;
constexpr int kOutputs = 100;  // every 0.1 s

struct Pendulum {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  SimTK::Force::Gravity gravity{forces, matter, -SimTK::YAxis, 9.81};
  SimTK::MobilizedBody::Pin link;
  SimTK::State state;

  Pendulum() {
    // 1 kg, 1 m below a pin about z; a small rotational inertia about its centre.
    SimTK::Body::Rigid body(SimTK::MassProperties(1.0, SimTK::Vec3(0), SimTK::Inertia(0.01)));
    link =
        SimTK::MobilizedBody::Pin(matter.Ground(), SimTK::Transform(), body, SimTK::Transform(SimTK::Vec3(0, 1.0, 0)));
    system.realizeTopology();
    state = system.getDefaultState();
    link.setOneQ(state, 0, 1.2);  // rad, well into the nonlinear range
    link.setOneU(state, 0, 0.0);
  }
};

/// xdot = f(t, x) of the Simbody system: x copied into the State's Y, realized to Acceleration, YDot read back.
class SimbodyOde : public OdeSystem {
 public:
  explicit SimbodyOde(Pendulum* p) : p_(p) {}
  int num_states() const override { return p_->state.getNY(); }
  bool CalcDerivatives(double t, const double* x, double* xdot) override {
    SimTK::State& s = p_->state;
    s.setTime(t);
    SimTK::Vector& y = s.updY();
    for (int i = 0; i < y.size(); ++i) y[i] = x[i];
    p_->system.realize(s, SimTK::Stage::Acceleration);
    const SimTK::Vector& ydot = s.getYDot();
    for (int i = 0; i < ydot.size(); ++i) xdot[i] = ydot[i];
    return true;
  }

 private:
  Pendulum* p_;
};

std::vector<double> RunPalpate(const std::string& name) {
  Pendulum p;
  SimbodyOde ode(&p);
  std::vector<double> x(p.state.getNY());
  for (int i = 0; i < p.state.getNY(); ++i) x[i] = p.state.getY()[i];
  auto integrator = MakeIntegrator(name);
  IntegratorSettings s;
  s.rtol = 1e-11;
  s.atol = 1e-13;
  integrator->Initialize(&ode, 0.0, x.data(), s, {});
  std::vector<double> q;
  for (int k = 1; k <= kOutputs; ++k) {
    const AdvanceResult r = integrator->Advance(kFinal * k / kOutputs, kFinal);
    EXPECT_EQ(r.status, AdvanceStatus::kReachedTime) << integrator->error_message();
    q.push_back(x[0]);  // Y = [q u]: the pin angle first
  }
  std::printf("%-28s steps %ld, rhs %ld\n", name.c_str(), (long)integrator->stats().steps,
              (long)integrator->stats().rhs_evals);
  return q;
}

std::vector<double> RunSimbody(SimTK::Integrator* integ, Pendulum* p, const char* label) {
  integ->setAccuracy(1e-11);
  SimTK::TimeStepper stepper(p->system, *integ);
  stepper.initialize(p->state);
  std::vector<double> q;
  for (int k = 1; k <= kOutputs; ++k) {
    stepper.stepTo(kFinal * k / kOutputs);
    q.push_back(p->link.getOneQ(integ->getState(), 0));
  }
  std::printf("%-28s steps %d, rhs %d\n", label, integ->getNumStepsTaken(), integ->getNumRealizations());
  return q;
}

TEST(SimbodyPendulumTest, PalpateIntegratorsAgreeWithSimbodysOwnIncludingCPodes) {
  const std::vector<double> bdf = RunPalpate("cvode-bdf");
  const std::vector<double> erk = RunPalpate("arkode-erk");
  Pendulum p1;
  SimTK::RungeKuttaMersonIntegrator rkm(p1.system);
  const std::vector<double> merson = RunSimbody(&rkm, &p1, "SimTK::RungeKuttaMerson");
  Pendulum p2;
  SimTK::CPodesIntegrator cpodes(p2.system, SimTK::CPodes::BDF, SimTK::CPodes::Newton);
  const std::vector<double> cp = RunSimbody(&cpodes, &p2, "SimTK::CPodes (BDF, Newton)");
  ASSERT_EQ(cp.size(), static_cast<size_t>(kOutputs));
  double worst[3] = {0, 0, 0};
  for (int k = 0; k < kOutputs; ++k) {
    worst[0] = std::max(worst[0], std::abs(bdf[k] - merson[k]));
    worst[1] = std::max(worst[1], std::abs(erk[k] - merson[k]));
    worst[2] = std::max(worst[2], std::abs(cp[k] - merson[k]));
  }
  std::printf("max |q - q_RKMerson| over 10 s: cvode-bdf %.3e, arkode-erk %.3e, CPodes %.3e rad\n", worst[0], worst[1],
              worst[2]);
  EXPECT_LT(worst[0], 1e-7);
  EXPECT_LT(worst[1], 1e-7);
  EXPECT_LT(worst[2], 1e-7);
  // The pendulum really swings (not a trivially constant answer).
  EXPECT_LT(*std::min_element(merson.begin(), merson.end()), -1.0);
}

}  // namespace
}  // namespace palpate
