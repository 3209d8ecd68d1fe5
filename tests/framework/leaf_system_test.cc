// LeafSystem's declarations: ports, named state slots, parameters, caches, events and their status, and the
// errors for bad declarations.
#include "systems/framework/leaf_system.h"

#include <string>

#include <gtest/gtest.h>

#include "systems/framework/compiled_model.h"
#include "systems/framework/context.h"

namespace palpate {
namespace {

// A counter with named discrete state (a scalar, a fixed-size slice) and a struct-backed abstract state. Its
// update returns ReachedTermination at a count and Failed past another.
class Counter final : public LeafSystem {
 public:
  struct Memo {
    int updates = 0;
    std::string last = "none";
  };
  using LeafSystem::DiscreteStateName;
  Counter() {
    set_name("counter");
    step_ = DeclareVectorInputPort("step", 1);
    count_ = DeclareDiscreteState("count", 0.0);
    history_ = DeclareDiscreteState<2>("history", Eigen::Vector2d(-1, -1));
    memo_ = DeclareAbstractState(Memo{});
    DeclarePeriodicDiscreteUpdate(1.0, 0.0, [this](const LeafContext& c, State& next) {
      auto x = next.discrete();
      history_(x) << count_(c.discrete_state()), history_(c.discrete_state())[0];
      count_(x) += EvalVectorInput(c, step_)[0];
      Memo& m = next.abstract(memo_);
      ++m.updates;
      m.last = "updated";
      if (count_(x) >= 10) return EventStatus::Failed(this, "past 10");
      if (count_(x) >= 3) return EventStatus::ReachedTermination(this, "reached 3");
      return EventStatus::Succeeded();
    });
    y_ = DeclareVectorOutputPort(
        "count", 1, [this](const LeafContext& c, VectorRef y) { y[0] = count_(c.discrete_state()); },
        Dependencies::StateOnly());
  }
  VectorInputPort step_;
  VectorOutputPort y_;
  DiscreteStateSlot<1> count_;
  DiscreteStateSlot<2> history_;
  AbstractStateSlot<Memo> memo_;
};

TEST(LeafSystemTest, NamedDiscreteSlotsAppendInOrder) {
  Counter c;
  EXPECT_EQ(c.num_discrete_states(), 3);
  EXPECT_EQ(c.count_.offset(), 0);
  EXPECT_EQ(c.history_.offset(), 1);
  EXPECT_EQ(c.history_.size(), 2);
  EXPECT_EQ(c.DiscreteStateName(0), "count");
  EXPECT_EQ(c.DiscreteStateName(2), "history[1]");
  EXPECT_EQ(c.num_abstract_states(), 1);
}

TEST(LeafSystemTest, UpdatesWriteSlotsAndReportTheirStatus) {
  Counter c;
  auto context = c.CreateDefaultContext();
  context->FixInputPort(c.step_, Eigen::VectorXd::Constant(1, 2.0));
  const auto& events = context->model().periodic_events;
  ASSERT_EQ(events.size(), 1u);
  EventStatus s;
  context->RunUpdates(events.data(), 1, &s);
  EXPECT_TRUE(s.succeeded());
  EXPECT_EQ(context->EvalVectorOutput(c.y_)[0], 2.0);
  EXPECT_EQ(Eigen::Vector2d(c.history_(context->discrete_state())), Eigen::Vector2d(0, -1));
  context->RunUpdates(events.data(), 1, &s);  // count 4: termination
  EXPECT_TRUE(s.reached_termination());
  EXPECT_EQ(s.message(), "reached 3");
  EXPECT_EQ(s.system(), &c);
  EXPECT_EQ(Eigen::Vector2d(c.history_(context->discrete_state())), Eigen::Vector2d(2, 0));
  const Counter::Memo& memo = context->leaf_context(c).abstract_state(c.memo_);
  EXPECT_EQ(memo.updates, 2);
  EXPECT_EQ(memo.last, "updated");
  // Without a status to fill, a termination is ignored and a failure throws naming the system.
  context->RunUpdates(events.data(), 1);  // 6
  context->RunUpdates(events.data(), 1);  // 8
  try {
    context->RunUpdates(events.data(), 1);  // 10: failed
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("system 'counter': an event failed: past 10"), std::string::npos) << e.what();
  }
}

class BadDeclarations : public LeafSystem {
 public:
  BadDeclarations() { set_name("bad"); }
  using LeafSystem::DeclareContinuousState;
  using LeafSystem::DeclareDiscreteState;
  using LeafSystem::DeclarePeriodicDiscreteUpdate;
  using LeafSystem::DeclareVectorInputPort;
  using LeafSystem::DeclareVectorOutputPort;
};

TEST(LeafSystemTest, BadDeclarationsThrowNamingTheSystem) {
  BadDeclarations s;
  s.DeclareVectorInputPort("u", 1);
  EXPECT_THROW(s.DeclareVectorInputPort("u", 2), std::logic_error);  // the name twice
  EXPECT_THROW(s.DeclareVectorInputPort("v", -1), std::logic_error);
  EXPECT_THROW(s.DeclareVectorInputPort("w", 2, {"only_one"}), std::logic_error);
  EXPECT_THROW(s.DeclareVectorOutputPort("y", 1, nullptr), std::logic_error);
  EXPECT_THROW(s.DeclareVectorOutputPort(
                   "z", 1, [](const LeafContext&, VectorRef) {}, Dependencies::Inputs({4})),
               std::logic_error);
  s.DeclareDiscreteState("x", 1.0);
  EXPECT_THROW(s.DeclareDiscreteState("x", 2.0), std::logic_error);
  s.DeclareContinuousState(Eigen::VectorXd::Zero(1));
  EXPECT_THROW(s.DeclareContinuousState(Eigen::VectorXd::Zero(1)), std::logic_error);
  try {
    s.DeclarePeriodicDiscreteUpdate(0.0, 0.0, [](const LeafContext&, State&) {});
    FAIL() << "no exception";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("system 'bad'"), std::string::npos) << e.what();
  }
}

// A block with continuous state that does not override DoCalcTimeDerivatives is an error at evaluation.
TEST(LeafSystemTest, MissingDerivativesThrow) {
  BadDeclarations s;
  s.DeclareContinuousState(Eigen::VectorXd::Zero(2));
  auto context = s.CreateDefaultContext();
  Eigen::VectorXd xdot(2);
  EXPECT_THROW(context->CalcTimeDerivatives(xdot), std::logic_error);
}

}  // namespace
}  // namespace palpate
