// The evaluation guards (context.h): an output that reads what its Dependencies leave out, and an output needed
// again while it is being computed, throw naming the output (and the input, or the cycle) instead of recursing
// until the stack overflows.
#include <gtest/gtest.h>

#include "systems/framework/diagram_builder.h"
#include "systems/framework/leaf_system.h"
#include "systems/primitives/constant.h"
#include "systems/primitives/gain.h"

namespace palpate {
namespace {

// Declares its output StateOnly (no direct feedthrough) but reads its input: the mistake the guard catches.
class MisDeclared final : public LeafSystem {
 public:
  MisDeclared() {
    u_ = DeclareVectorInputPort("u", 1);
    y_ = DeclareVectorOutputPort(
        "y", 1, [this](const LeafContext& c, VectorRef y) { y = EvalVectorInput(c, u_) + Eigen::VectorXd::Ones(1); },
        Dependencies::StateOnly());
  }
  const VectorInputPort& u_port() const { return u_; }
  const VectorOutputPort& y_port() const { return y_; }

 private:
  VectorInputPort u_;
  VectorOutputPort y_;
};

// Its output, declared Inputs({}) with no state, reads the block's discrete state.
class ReadsUndeclaredState final : public LeafSystem {
 public:
  ReadsUndeclaredState() {
    x_ = DeclareDiscreteState("x", 2.0);
    DeclareVectorOutputPort(
        "y", 1, [this](const LeafContext& c, VectorRef y) { y[0] = x_(c.discrete_state()); }, Dependencies::None());
  }

 private:
  DiscreteStateSlot<1> x_;
};

// Its output evaluates the root diagram's output "y", which is computed from this very output: a cycle that no
// input declaration shows (the root is read directly).
class ReadsTheRoot final : public LeafSystem {
 public:
  ReadsTheRoot() {
    y_ = DeclareVectorOutputPort(
        "y", 1, [](const LeafContext& c, VectorRef y) { y = c.root().EvalVectorOutput(0); }, Dependencies::None());
  }
  const VectorOutputPort& y_port() const { return y_; }

 private:
  VectorOutputPort y_;
};

std::string EvalError(const Context& context, int output) {
  try {
    context.EvalVectorOutput(output);
  } catch (const std::logic_error& e) { return e.what(); }
  return "";
}

// The must-show case: StateOnly mis-declared, loop closed through a Gain. Build() sees no loop (the output claims
// no feedthrough); the first evaluation throws naming the output and the input it read.
TEST(DependencyGuardTest, UndeclaredReadInALoopThroughAGainThrowsNamingOutputAndInput) {
  DiagramBuilder b;
  auto& block = b.AddSystem<MisDeclared>("block");
  auto& gain = b.AddSystem<Gain>("gain", 1, 2.0);
  b.Connect(block.y_port(), gain.u_port());
  b.Connect(gain.y_port(), block.u_port());
  b.ExportOutput(gain.y_port(), "y");
  std::unique_ptr<Diagram> d;
  ASSERT_NO_THROW(d = b.Build("loop"));
  auto context = d->CreateDefaultContext();
  const std::string msg = EvalError(*context, 0);
  EXPECT_NE(msg.find("output loop/block.y reads input loop/block.u"), std::string::npos) << msg;
  EXPECT_NE(msg.find("Dependencies leave out"), std::string::npos) << msg;
  // The context stays usable: the same error again, not a corrupted evaluation stack.
  EXPECT_EQ(EvalError(*context, 0), msg);
}

// Without the loop the same block still throws: the read is wrong whatever it is wired to.
TEST(DependencyGuardTest, UndeclaredReadThrowsWithoutALoopToo) {
  DiagramBuilder b;
  auto& source = b.AddSystem<Constant>("source", Eigen::VectorXd::Constant(1, 3.0));
  auto& block = b.AddSystem<MisDeclared>("block");
  b.Connect(source.y_port(), block.u_port());
  b.ExportOutput(block.y_port(), "y");
  auto d = b.Build("open");
  auto context = d->CreateDefaultContext();
  const std::string msg = EvalError(*context, 0);
  EXPECT_NE(msg.find("output open/block.y reads input open/block.u"), std::string::npos) << msg;
}

TEST(DependencyGuardTest, UndeclaredStateReadThrowsNamingTheOutput) {
  ReadsUndeclaredState block;
  block.set_name("block");
  auto context = block.CreateDefaultContext();
  const std::string msg = EvalError(*context, 0);
  EXPECT_NE(msg.find("output block.y reads its discrete state"), std::string::npos) << msg;
}

// Re-entry: an output needed again while it is computed throws naming the output and the cycle through the Gain.
TEST(DependencyGuardTest, ReentryThrowsNamingTheOutputAndTheCycle) {
  DiagramBuilder b;
  auto& block = b.AddSystem<ReadsTheRoot>("block");
  auto& gain = b.AddSystem<Gain>("gain", 1, 2.0);
  b.Connect(block.y_port(), gain.u_port());
  b.ExportOutput(gain.y_port(), "y");
  auto d = b.Build("cycle");
  auto context = d->CreateDefaultContext();
  const std::string msg = EvalError(*context, 0);
  EXPECT_NE(msg.find("output cycle/block.y is needed again while it is being computed"), std::string::npos) << msg;
  EXPECT_NE(msg.find("cycle/block.y -> cycle/gain.y -> cycle/block.y"), std::string::npos) << msg;
  EXPECT_EQ(EvalError(*context, 0), msg);
}

// Declared correctly, the same loop is an algebraic loop that Build() refuses: the guards only catch what the
// declarations hide.
TEST(DependencyGuardTest, ADeclaredLoopIsRefusedAtBuild) {
  DiagramBuilder b;
  auto& g1 = b.AddSystem<Gain>("g1", 1, 2.0);
  auto& g2 = b.AddSystem<Gain>("g2", 1, 2.0);
  b.Connect(g1.y_port(), g2.u_port());
  b.Connect(g2.y_port(), g1.u_port());
  EXPECT_THROW(b.Build("loop"), std::logic_error);
}

// A derivative function that reads an input its derivative Dependencies leave out throws naming both.
class UndeclaredDerivative final : public LeafSystem {
 public:
  UndeclaredDerivative() {
    u_ = DeclareVectorInputPort("u", 1);
    DeclareContinuousState(Eigen::VectorXd::Zero(1), Dependencies::None());
  }
  const VectorInputPort& u_port() const { return u_; }

 private:
  void DoCalcTimeDerivatives(const LeafContext& c, VectorRef xdot) const override { xdot = EvalVectorInput(c, u_); }
  VectorInputPort u_;
};

TEST(DependencyGuardTest, UndeclaredReadInTheDerivativesThrows) {
  DiagramBuilder b;
  auto& source = b.AddSystem<Constant>("source", Eigen::VectorXd::Constant(1, 3.0));
  auto& block = b.AddSystem<UndeclaredDerivative>("block");
  b.Connect(source.y_port(), block.u_port());
  auto d = b.Build("d");
  auto context = d->CreateDefaultContext();
  Eigen::VectorXd xdot(1);
  try {
    context->CalcTimeDerivatives(xdot);
    FAIL() << "no exception";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("the derivatives of 'd/block' read input d/block.u"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace palpate
