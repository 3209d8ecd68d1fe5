// Diagram evaluation: values, evaluate-once, nesting, independent contexts, zero allocation.
#include "systems/framework/diagram.h"

#include <cstdio>
#include <fstream>

#include <gtest/gtest.h>

#include "systems/framework/compiled_model.h"
#include "systems/framework/diagram_builder.h"
#include "systems/framework/leaf_system.h"
#include "systems/primitives/constant.h"
#include "systems/primitives/gain.h"
#include "tests/support/alloc_counter.h"
#include "tests/support/test_diagrams.h"

namespace palpate {
namespace {

// y = u + 1, counting its evaluations (the count lives outside the system: a test probe).
class CountingIncrement : public LeafSystem {
 public:
  explicit CountingIncrement(int* counter) {
    DeclareVectorInputPort("u", 1);
    DeclareVectorOutputPort(
        "y", 1,
        [this, counter](const LeafContext& c, VectorRef y) {
          ++*counter;
          y[0] = EvalVectorInput(c, 0)[0] + 1.0;
        },
        Dependencies::AllInputs());
  }
};

TEST(DiagramTest, GainChainValue) {
  auto d = test::MakeGainChain(10);
  auto ctx = d->CreateDefaultContext();
  EXPECT_NEAR(ctx->EvalVectorOutput(0)[0], std::pow(1.0001, 10), 1e-14);
}

TEST(DiagramTest, EachUpstreamOutputIsEvaluatedOncePerContextChange) {
  int count_a = 0, count_b = 0, count_c = 0;
  DiagramBuilder b;
  auto& src = b.AddSystem<Constant>("src", Eigen::VectorXd::Constant(1, 1.0));
  auto& a = b.AddSystem<CountingIncrement>("a", &count_a);
  auto& bb = b.AddSystem<CountingIncrement>("b", &count_b);
  auto& c = b.AddSystem<CountingIncrement>("c", &count_c);
  b.Connect(src.output("y"), a.input("u"));
  b.Connect(a.output("y"), bb.input("u"));  // a feeds both b and c: a diamond
  b.Connect(a.output("y"), c.input("u"));
  b.ExportOutput(bb.output("y"), "b");
  b.ExportOutput(c.output("y"), "c");
  auto d = b.Build("diamond");
  auto ctx = d->CreateDefaultContext();
  EXPECT_DOUBLE_EQ(ctx->EvalVectorOutput(0)[0], 3.0);
  EXPECT_DOUBLE_EQ(ctx->EvalVectorOutput(1)[0], 3.0);
  EXPECT_EQ(count_a, 1);  // shared upstream computed once for both outputs
  EXPECT_EQ(count_b, 1);
  EXPECT_EQ(count_c, 1);
  ctx->EvalVectorOutput(0);
  EXPECT_EQ(count_a, 1);  // unchanged context: cached
  ctx->SetNumericParameter(src, 0, Eigen::VectorXd::Constant(1, 5.0));
  EXPECT_DOUBLE_EQ(ctx->EvalVectorOutput(1)[0], 7.0);
  EXPECT_EQ(count_a, 2);
  EXPECT_EQ(count_b, 1);  // b not needed for output c
  EXPECT_EQ(count_c, 2);
}

TEST(DiagramTest, ScheduleIsTopologicalAndFlat) {
  auto d = test::MakeGainChain(5);
  const CompiledModel& m = d->compiled_model();
  ASSERT_EQ(m.output_prereqs.size(), 6u);
  const auto& last = m.output_prereqs[m.root_output_source[0]];
  ASSERT_EQ(last.size(), 6u);  // the source and five gains, in order
  for (int i = 0; i < 6; ++i) EXPECT_EQ(last[i], i);
}

TEST(DiagramTest, NestedDiagramWithExportedInputs) {
  DiagramBuilder inner;
  auto& g = inner.AddSystem<Gain>("double", 2, 2.0);
  auto& h = inner.AddSystem<Gain>("triple", 2, 3.0);
  const int u = inner.ExportInput(g.input("u"), "u");
  inner.ConnectToExportedInput(u, h.input("u"));
  inner.ExportOutput(g.output("y"), "twice");
  inner.ExportOutput(h.output("y"), "thrice");
  auto sub = inner.Build("scaler");

  DiagramBuilder outer;
  auto& src = outer.AddSystem<Constant>("src", Eigen::Vector2d(1, -2));
  auto& s = outer.AddSystem(std::move(sub), "scaler");
  auto& after = outer.AddSystem<Gain>("after", 2, 10.0);
  outer.Connect(src.output("y"), s.input("u"));
  outer.Connect(s.output("thrice"), after.input("u"));
  outer.ExportOutput(s.output("twice"), "twice");
  outer.ExportOutput(after.output("y"), "thirty");
  auto d = outer.Build("outer");
  auto ctx = d->CreateDefaultContext();
  EXPECT_TRUE(ctx->EvalVectorOutput(0).isApprox(Eigen::Vector2d(2, -4)));
  EXPECT_TRUE(ctx->EvalVectorOutput(1).isApprox(Eigen::Vector2d(30, -60)));
  EXPECT_EQ(g.PathName(), "outer/scaler/double");
}

TEST(DiagramTest, RootInputMustBeFixed) {
  DiagramBuilder b;
  auto& g = b.AddSystem<Gain>("g", 2, 2.0);
  b.ExportInput(g.input("u"), "u");
  b.ExportOutput(g.output("y"), "y");
  auto d = b.Build("open");
  auto ctx = d->CreateDefaultContext();
  try {
    ctx->EvalVectorOutput(0);
    FAIL();
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("input port 'u' of 'open' has no value"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ctx->FixInputPort(0, Eigen::Vector3d(1, 2, 3)), std::invalid_argument);
  ctx->FixInputPort(0, Eigen::Vector2d(1, 2));
  EXPECT_TRUE(ctx->EvalVectorOutput(0).isApprox(Eigen::Vector2d(2, 4)));
}

TEST(DiagramTest, TwoContextsAreIndependent) {
  auto d = test::MakeMixedDiagram();
  auto c1 = d->CreateDefaultContext();
  auto c2 = d->CreateDefaultContext();
  c1->get_mutable_continuous_state().setConstant(1.0);
  c2->get_mutable_continuous_state().setConstant(-1.0);
  EXPECT_NE(c1->EvalVectorOutput(1)[0], c2->EvalVectorOutput(1)[0]);
  EXPECT_EQ(c1->continuous_state()[0], 1.0);
  EXPECT_EQ(c2->continuous_state()[0], -1.0);
}

TEST(DiagramTest, ContinuousStateIsOneContiguousVector) {
  auto d = test::MakeMixedDiagram();
  auto ctx = d->CreateDefaultContext();
  EXPECT_EQ(d->num_continuous_states(), 6);  // low-pass (3) + integrator (3)
  EXPECT_EQ(ctx->continuous_state().size(), 6);
  const System& integ = d->GetSubsystemByName("integrator");
  ctx->get_mutable_continuous_state(integ) << 7, 8, 9;
  EXPECT_EQ(ctx->continuous_state()[3], 7);  // declared after the low-pass
  EXPECT_EQ(ctx->continuous_state()[5], 9);
}

// The must-show: repeated output evaluation and discrete updates of a 20-block diagram allocate nothing after
// the first evaluation.
TEST(DiagramTest, MixedDiagramEvaluationAndUpdatesAllocateNothing) {
  auto d = test::MakeMixedDiagram();
  int blocks = 0;
  for (const auto& s : d->compiled_model().leaves) (void)s, ++blocks;
  EXPECT_EQ(blocks, 20);
  auto ctx = d->CreateDefaultContext();
  const CompiledModel& m = d->compiled_model();
  Eigen::VectorXd xdot(d->num_continuous_states());
  ctx->EvalVectorOutput(0);
  ctx->EvalVectorOutput(1);
  ctx->CalcTimeDerivatives(xdot);
  ctx->RunUpdates(m.periodic_events.data(), static_cast<int>(m.periodic_events.size()));
  test::AllocationCounter counter;
  double sum = 0;
  for (int i = 0; i < 1000; ++i) {
    ctx->SetTime(i * 0.002);
    ctx->get_mutable_continuous_state()[0] = 0.001 * i;
    sum += ctx->EvalVectorOutput(0)[0] + ctx->EvalVectorOutput(1)[3];
    ctx->CalcTimeDerivatives(xdot);
    ctx->RunUpdates(m.periodic_events.data(), static_cast<int>(m.periodic_events.size()));
  }
  EXPECT_EQ(counter.count(), 0);
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
}  // namespace palpate
