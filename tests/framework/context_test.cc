// Context: state slices, parameters, events (simultaneous updates read the same state), restart analysis, witnesses.
#include "systems/framework/context.h"

#include <gtest/gtest.h>

#include "systems/framework/compiled_model.h"
#include "systems/framework/diagram_builder.h"
#include "systems/framework/leaf_system.h"
#include "systems/primitives/constant.h"
#include "systems/primitives/gain.h"
#include "systems/primitives/integrator_block.h"
#include "systems/primitives/zero_order_hold.h"

namespace palpate {
namespace {

// Two counters updated at the same event: each must read the other's value from before the event.
class Swapper : public LeafSystem {
 public:
  Swapper() {
    DeclareDiscreteState(Eigen::Vector2d(1, 2));
    DeclarePeriodicDiscreteUpdate(
        1.0, 0.0, [](const LeafContext& c, State& next) { next.discrete()[0] = c.discrete_state()[1]; });
    DeclarePeriodicDiscreteUpdate(
        1.0, 0.0, [](const LeafContext& c, State& next) { next.discrete()[1] = c.discrete_state()[0]; });
    DeclareVectorOutputPort(
        "x", 2, [](const LeafContext& c, VectorRef y) { y = c.discrete_state(); }, Dependencies::StateOnly());
  }
};

class Sampler : public LeafSystem {  // reads its input into state; output not used by any derivative
 public:
  Sampler() {
    DeclareVectorInputPort("u", 1);
    DeclareDiscreteState(Eigen::VectorXd::Zero(1));
    DeclarePeriodicDiscreteUpdate(
        0.01, 0.0, [this](const LeafContext& c, State& next) { next.discrete() = EvalVectorInput(c, 0); });
    DeclareVectorOutputPort(
        "y", 1, [](const LeafContext& c, VectorRef y) { y = c.discrete_state(); }, Dependencies::StateOnly());
  }
};

TEST(ContextTest, SimultaneousUpdatesReadTheSameState) {
  Swapper s;
  s.set_name("swapper");
  auto ctx = s.CreateDefaultContext();
  const auto& m = ctx->model();
  ASSERT_EQ(m.periodic_events.size(), 2u);
  ctx->RunUpdates(m.periodic_events.data(), 2);
  EXPECT_EQ(ctx->discrete_state()[0], 2);
  EXPECT_EQ(ctx->discrete_state()[1], 1);
  EXPECT_TRUE(ctx->EvalVectorOutput(0).isApprox(Eigen::Vector2d(2, 1)));
}

TEST(ContextTest, ContinuousStateMayNotChangeInADiscreteUpdate) {
  class Bad : public LeafSystem {
   public:
    Bad() {
      DeclareContinuousState(Eigen::VectorXd::Zero(1));
      DeclarePeriodicDiscreteUpdate(1.0, 0.0, [](const LeafContext&, State& next) { next.continuous()[0] = 1; });
    }
    void DoCalcTimeDerivatives(const LeafContext&, VectorRef xdot) const override { xdot.setZero(); }
  };
  Bad b;
  b.set_name("bad");
  auto ctx = b.CreateDefaultContext();
  try {
    ctx->RunUpdates(ctx->model().periodic_events.data(), 1);
    FAIL();
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("system 'bad': a discrete update may not change the continuous state"),
              std::string::npos);
  }
}

TEST(ContextTest, RestartAnalysisSeparatesSamplersFromCommands) {
  DiagramBuilder b;
  auto& cmd = b.AddSystem<Constant>("cmd", Eigen::VectorXd::Constant(1, 1.0));
  auto& zoh = b.AddSystem<ZeroOrderHold>("zoh", 0.002, 1);
  auto& plant = b.AddSystem<IntegratorBlock>("plant", 1);
  auto& sampler = b.AddSystem<Sampler>("sampler");
  auto& after = b.AddSystem<Gain>("after", 1, 2.0);  // feedthrough of the sampler's held output, to nowhere continuous
  b.Connect(cmd.output("y"), zoh.input("u"));
  b.Connect(zoh.output("y"), plant.input("u"));
  b.Connect(plant.output("y"), sampler.input("u"));
  b.Connect(sampler.output("y"), after.input("u"));
  b.ExportOutput(after.output("y"), "y");
  auto d = b.Build("loop");
  const auto& m = d->compiled_model();
  EXPECT_TRUE(m.leaves[m.leaf_index.at(&zoh)].update_restarts_integrator);
  EXPECT_FALSE(m.leaves[m.leaf_index.at(&sampler)].update_restarts_integrator);
}

TEST(ContextTest, WitnessHandlerMayResetContinuousState) {
  class Ball : public LeafSystem {
   public:
    Ball() {
      DeclareContinuousState(Eigen::Vector2d(1.0, 0.0));
      DeclareWitness(
          "height", CrossingDirection::kFalling, [](const LeafContext& c) { return c.continuous_state()[0]; },
          [](const LeafContext& c, State& next) { next.continuous()[1] = -c.continuous_state()[1]; });
    }
    void DoCalcTimeDerivatives(const LeafContext& c, VectorRef xdot) const override {
      xdot << c.continuous_state()[1], -9.81;
    }
  };
  Ball ball;
  ball.set_name("ball");
  auto ctx = ball.CreateDefaultContext();
  ctx->get_mutable_continuous_state() << 0.0, -3.0;
  double g = 1;
  ctx->CalcWitnesses(&g);
  EXPECT_EQ(g, 0.0);
  const int which = 0;
  ctx->RunWitnessHandlers(&which, 1);
  EXPECT_EQ(ctx->continuous_state()[1], 3.0);
}

TEST(ContextTest, LeafNotInDiagramIsReported) {
  Gain stranger(1, 1.0);
  stranger.set_name("stranger");
  DiagramBuilder b;
  b.AddSystem<Constant>("c", Eigen::VectorXd::Constant(1, 1.0));
  auto d = b.Build("d");
  auto ctx = d->CreateDefaultContext();
  EXPECT_THROW(ctx->get_mutable_continuous_state(stranger), std::invalid_argument);
}

}  // namespace
}  // namespace palpate
