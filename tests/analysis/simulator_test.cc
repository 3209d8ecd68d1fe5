// The Simulator's event semantics: sampled-data loops, read-only events without restarts, witnesses, failures.
#include "systems/analysis/simulator.h"

#include <cmath>

#include <gtest/gtest.h>

#include "systems/framework/diagram_builder.h"
#include "systems/framework/leaf_system.h"
#include "systems/primitives/constant.h"
#include "systems/primitives/log_sink.h"

namespace palpate {
namespace {

// A double integrator: x = (position, velocity), xdot = (v, u).
class DoubleIntegrator : public LeafSystem {
 public:
  DoubleIntegrator() {
    DeclareVectorInputPort("u", 1);
    DeclareContinuousState(Eigen::Vector2d(1.0, 0.0), Dependencies::AllInputs());
    DeclareVectorOutputPort(
        "x", 2, [](const LeafContext& c, VectorRef y) { y = c.continuous_state(); }, Dependencies::None());
  }
  void DoCalcTimeDerivatives(const LeafContext& c, VectorRef xdot) const override {
    xdot << c.continuous_state()[1], EvalVectorInput(c, 0)[0];
  }
};

// u_k = -K x(t_k), held until the next sample: a 500 Hz discrete state-feedback controller.
class StateFeedback : public LeafSystem {
 public:
  StateFeedback(double period, Eigen::Vector2d K) {
    DeclareVectorInputPort("x", 2);
    DeclareDiscreteState(Eigen::VectorXd::Zero(1));
    DeclarePeriodicDiscreteUpdate(period, 0.0, [this, K](const LeafContext& c, State& next) {
      next.discrete()[0] = -K.dot(EvalVectorInput(c, 0));
    });
    DeclareVectorOutputPort(
        "u", 1, [](const LeafContext& c, VectorRef y) { y = c.discrete_state(); }, Dependencies::StateOnly());
  }
};

// Reads its input at 2200 Hz into its state, as the BioTac's PAC sampler does; feeds nothing continuous.
class Sampler : public LeafSystem {
 public:
  Sampler() {
    DeclareVectorInputPort("x", 2);
    DeclareDiscreteState(Eigen::Vector3d::Zero());  // last sample and a count
    DeclarePeriodicDiscreteUpdate(1.0 / 2200.0, 0.0, [this](const LeafContext& c, State& next) {
      next.discrete().head<2>() = EvalVectorInput(c, 0);
      next.discrete()[2] = c.discrete_state()[2] + 1;
    });
  }
};

struct LoopRun {
  Eigen::Vector2d final_state;
  std::vector<Eigen::Vector2d> samples;  // x at every controller sample
  SimulatorStats stats;
  double sampler_count = 0;
};

LoopRun RunLoop(const std::string& integrator, bool with_sampler, double t_final) {
  const double h = 0.002;
  DiagramBuilder b;
  auto& plant = b.AddSystem<DoubleIntegrator>("plant");
  auto& ctrl = b.AddSystem<StateFeedback>("controller", h, Eigen::Vector2d(40.0, 9.0));
  b.Connect(plant.output("x"), ctrl.input("x"));
  b.Connect(ctrl.output("u"), plant.input("u"));
  LogSinkOptions log;
  log.period = h;
  auto& sink = LogOutput(b, plant.output("x"), "log", log);
  Sampler* sampler = nullptr;
  if (with_sampler) {
    sampler = &b.AddSystem<Sampler>("sampler");
    b.Connect(plant.output("x"), sampler->input("x"));
  }
  auto d = b.Build("loop");
  SimulatorOptions options;
  options.integrator = integrator;
  options.rtol = 1e-12;
  options.atol = 1e-14;
  Simulator sim(*d, options);
  sim.AdvanceTo(t_final);
  LoopRun r;
  r.final_state = sim.context().continuous_state();
  const LogData& data = sink.GetLog(sim.context());
  for (int i = 0; i < data.num_rows(); ++i) r.samples.push_back(data.row(i));
  r.stats = sim.stats();
  if (sampler) r.sampler_count = sim.context().discrete_state(*sampler)[2];
  return r;
}

// The exact discretization of the double integrator under a zero-order hold of period h.
std::vector<Eigen::Vector2d> ExactLoop(int steps, double h, const Eigen::Vector2d& K) {
  Eigen::Matrix2d Ad;
  Ad << 1, h, 0, 1;
  const Eigen::Vector2d Bd(h * h / 2, h);
  std::vector<Eigen::Vector2d> x{Eigen::Vector2d(1.0, 0.0)};
  for (int k = 0; k < steps; ++k) x.push_back(Ad * x.back() + Bd * (-K.dot(x.back())));
  return x;
}

TEST(SimulatorTest, SampledDataLoopMatchesExactDiscretization) {
  const auto exact = ExactLoop(500, 0.002, Eigen::Vector2d(40.0, 9.0));
  for (const std::string name : {"arkode-erk", "cvode-bdf", "cvode-adams", "rk4"}) {
    const LoopRun run = RunLoop(name, false, 1.0);
    ASSERT_GE(run.samples.size(), 500u) << name;
    double worst = 0;
    for (int k = 0; k <= 500 && k < static_cast<int>(run.samples.size()); ++k)
      worst = std::max(worst, (run.samples[k] - exact[k]).cwiseAbs().maxCoeff());
    EXPECT_LT(worst, 1e-9) << name;
    // One restart per controller sample (the held torque changed), none more.
    EXPECT_NEAR(static_cast<double>(run.stats.integrator_restarts), 500.0, 1.0) << name;
  }
}

TEST(SimulatorTest, ReadOnlyEventsChangeNothingAndCauseNoRestarts) {
  for (const std::string name : {"arkode-erk", "cvode-bdf"}) {
    const LoopRun plain = RunLoop(name, false, 1.0);
    const LoopRun sampled = RunLoop(name, true, 1.0);
    EXPECT_LT((plain.final_state - sampled.final_state).cwiseAbs().maxCoeff(), 1e-10) << name;
    EXPECT_EQ(plain.stats.integrator_restarts, sampled.stats.integrator_restarts) << name;
    EXPECT_EQ(sampled.sampler_count, 2200.0) << name;  // t = 0 .. 1 s exclusive of the event at t = 1
  }
}

TEST(SimulatorTest, PeriodicEventsDoNotDriftOverAMillionPeriods) {
  class Ticker : public LeafSystem {
   public:
    Ticker() {
      DeclareDiscreteState(Eigen::Vector2d::Zero());  // count, time of the last tick
      DeclarePeriodicDiscreteUpdate(1e-3, 0.0, [](const LeafContext& c, State& next) {
        next.discrete()[0] = c.discrete_state()[0] + 1;
        next.discrete()[1] = c.time();
      });
    }
  };
  Ticker t;
  t.set_name("ticker");
  Simulator sim(t);
  sim.AdvanceTo(1000.0 + 0.5e-3);
  EXPECT_EQ(sim.context().discrete_state()[0], 1000001.0);
  EXPECT_EQ(sim.context().discrete_state()[1], 1000.0);  // offset + k period from integer k: exact
}

class BouncingBall : public LeafSystem {
 public:
  static constexpr double kG = 9.81;
  static constexpr double kRestitution = 0.8;
  BouncingBall() {
    DeclareContinuousState(Eigen::Vector2d(1.0, 0.0));
    DeclareDiscreteState(Eigen::VectorXd::Zero(9));  // [number of bounces, their times]
    DeclareWitness(
        "height", CrossingDirection::kFalling, [](const LeafContext& c) { return c.continuous_state()[0]; },
        [](const LeafContext& c, State& next) {
          next.continuous()[0] = 0.0;
          next.continuous()[1] = -kRestitution * c.continuous_state()[1];
          const int n = static_cast<int>(c.discrete_state()[0]);
          if (n < 8) next.discrete()[1 + n] = c.time();
          next.discrete()[0] = n + 1;
        });
  }
  void DoCalcTimeDerivatives(const LeafContext& c, VectorRef xdot) const override {
    xdot << c.continuous_state()[1], -kG;
  }
};

TEST(SimulatorTest, BouncingBallBounceTimesMatchAnalytic) {
  // Analytic: first impact at sqrt(2 h0 / g); each flight after it lasts 2 e v / g, v the previous impact speed.
  std::vector<double> expected;
  double t = std::sqrt(2.0 / BouncingBall::kG);
  double v = BouncingBall::kG * t;
  for (int i = 0; i < 6; ++i) {
    expected.push_back(t);
    v *= BouncingBall::kRestitution;
    t += 2 * v / BouncingBall::kG;
  }
  for (const std::string name : {"arkode-erk", "cvode-bdf", "rk4"}) {
    BouncingBall ball;
    ball.set_name("ball");
    SimulatorOptions options;
    options.integrator = name;
    options.rtol = 1e-12;
    options.atol = 1e-12;
    options.fixed_step = 1e-3;
    Simulator sim(ball, options);
    sim.AdvanceTo(expected.back() + 0.01);
    const auto xd = sim.context().discrete_state();
    ASSERT_EQ(xd[0], 6.0) << name;
    EXPECT_EQ(sim.stats().witness_events, 6) << name;
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(xd[1 + i], expected[i], 1e-8) << name << " bounce " << i;
  }
}

TEST(SimulatorTest, NaNInDerivativesNamesTimeSystemAndComponent) {
  class Exploding : public LeafSystem {
   public:
    Exploding() { DeclareContinuousState(Eigen::Vector3d(1, 1, 1)); }
    void DoCalcTimeDerivatives(const LeafContext& c, VectorRef xdot) const override {
      xdot.setZero();
      if (c.time() > 0.25) xdot[2] = std::nan("");
    }
  };
  DiagramBuilder b;
  b.AddSystem<Exploding>("reactor");
  auto d = b.Build("plant");
  SimulatorOptions options;
  options.integrator = "arkode-erk";
  options.max_step = 0.01;
  Simulator sim(*d, options);
  try {
    sim.AdvanceTo(1.0);
    FAIL() << "expected a failure";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("system 'plant/reactor'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("continuous state component 2"), std::string::npos) << msg;
    EXPECT_NE(msg.find("at t = 0.2"), std::string::npos) << msg;
  }
}

TEST(SimulatorTest, UnknownIntegratorIsRefusedWithTheKnownNames) {
  BouncingBall ball;
  ball.set_name("ball");
  try {
    SimulatorOptions options;
    options.integrator = "leapfrog";
    Simulator sim(ball, options);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("leapfrog"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cvode-bdf"), std::string::npos) << e.what();
  }
}

TEST(SimulatorTest, RealTimePacingSlowsDownToTheRate) {
  DoubleIntegrator plant;
  plant.set_name("plant");
  auto ctx = plant.CreateDefaultContext();
  ctx->FixInputPort(0, Eigen::VectorXd::Zero(1));
  SimulatorOptions options;
  options.realtime_rate = 2.0;
  Simulator sim(plant, std::move(ctx), options);
  sim.AdvanceTo(0.2);  // 0.1 s of wall time at 2x
  EXPECT_GE(sim.stats().wall_s, 0.09);
}

// The monitor sees the context after every step; ReachedTermination ends AdvanceTo there, saying why, and a later
// AdvanceTo goes on from that time.
TEST(SimulatorTest, MonitorTerminationEndsAdvanceToAndAdvanceGoesOn) {
  BouncingBall ball;
  ball.set_name("ball");
  SimulatorOptions options;
  options.integrator = "cvode-bdf";
  Simulator sim(ball, options);
  sim.set_monitor([&](const Context& c) {
    return c.discrete_state()[0] >= 1 ? EventStatus::ReachedTermination(nullptr, "first bounce")
                                      : EventStatus::Succeeded();
  });
  const SimulatorStatus status = sim.AdvanceTo(10.0);
  EXPECT_TRUE(status.reached_termination());
  EXPECT_EQ(status.message, "first bounce");
  EXPECT_EQ(status.system, nullptr);
  EXPECT_NEAR(status.time, std::sqrt(2.0 / BouncingBall::kG), 1e-4);  // stopped at the bounce's step
  EXPECT_EQ(sim.time(), status.time);
  sim.clear_monitor();
  const SimulatorStatus rest = sim.AdvanceTo(1.0);
  EXPECT_FALSE(rest.reached_termination());
  EXPECT_EQ(rest.time, 1.0);
}

// An update that returns ReachedTermination ends AdvanceTo at its time, before integrating on; one that returns
// Failed throws naming the system, the time and its message.
class CountTo : public LeafSystem {
 public:
  CountTo(int stop_at, int fail_at) {
    count_ = DeclareDiscreteState("count", 0.0);
    DeclarePeriodicDiscreteUpdate(0.01, 0.0, [this, stop_at, fail_at](const LeafContext& c, State& next) {
      const double n = count_(c.discrete_state()) + 1;
      count_(next.discrete()) = n;
      if (n == fail_at) return EventStatus::Failed(nullptr, "count reached the failure");
      if (n == stop_at) return EventStatus::ReachedTermination(this, "count reached the stop");
      return EventStatus::Succeeded();
    });
  }
  DiscreteStateSlot<1> count_;
};

TEST(SimulatorTest, AnUpdateThatTerminatesEndsAdvanceToAtItsTime) {
  CountTo counter(5, 100);
  counter.set_name("counter");
  Simulator sim(counter);
  const SimulatorStatus status = sim.AdvanceTo(1.0);
  ASSERT_TRUE(status.reached_termination());
  EXPECT_EQ(status.system, &counter);
  EXPECT_EQ(status.message, "count reached the stop");
  EXPECT_DOUBLE_EQ(status.time, 0.04);  // the fifth tick (t = 0, 0.01, ..., 0.04)
  EXPECT_EQ(counter.count_(sim.context().discrete_state()), 5);
}

TEST(SimulatorTest, AFailedEventThrowsNamingSystemTimeAndMessage) {
  CountTo counter(1000, 3);
  counter.set_name("counter");
  Simulator sim(counter);
  try {
    sim.AdvanceTo(1.0);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("system 'counter' failed: count reached the failure"), std::string::npos) << msg;
    EXPECT_NE(msg.find("t = 0.02"), std::string::npos) << msg;
  }
}

}  // namespace
}  // namespace palpate
