#include "systems/primitives/zero_order_hold.h"

#include <gtest/gtest.h>

#include "systems/framework/compiled_model.h"
#include "systems/framework/context.h"

namespace palpate {
namespace {

TEST(ZeroOrderHoldTest, TopologyAndInitialValue) {
  ZeroOrderHold zoh(0.1, 2, 0.0, Eigen::Vector2d(5, 6));
  ASSERT_EQ(zoh.num_input_ports(), 1);
  ASSERT_EQ(zoh.num_output_ports(), 1);
  EXPECT_EQ(zoh.num_discrete_states(), 2);
  EXPECT_DOUBLE_EQ(zoh.period(), 0.1);
  auto context = zoh.CreateDefaultContext();
  EXPECT_EQ(Eigen::Vector2d(context->EvalVectorOutput(zoh.y_port())), Eigen::Vector2d(5, 6));
}

// The update samples u into the state; the output holds it and reads no input (it breaks loops).
TEST(ZeroOrderHoldTest, SamplesAtTheUpdateAndHolds) {
  ZeroOrderHold zoh(0.1, 1);
  auto context = zoh.CreateDefaultContext();
  context->FixInputPort(zoh.u_port(), Eigen::VectorXd::Constant(1, 3.0));
  EXPECT_EQ(context->EvalVectorOutput(zoh.y_port())[0], 0.0);
  const auto& events = context->model().periodic_events;
  ASSERT_EQ(events.size(), 1u);
  context->RunUpdates(events.data(), 1);
  EXPECT_EQ(context->EvalVectorOutput(zoh.y_port())[0], 3.0);
  context->FixInputPort(zoh.u_port(), Eigen::VectorXd::Constant(1, 9.0));
  EXPECT_EQ(context->EvalVectorOutput(zoh.y_port())[0], 3.0);  // held until the next sample
  EXPECT_FALSE(zoh.output_dependencies(zoh.y_port()).DependsOnInput(zoh.u_port()));
  EXPECT_TRUE(zoh.output_dependencies(zoh.y_port()).discrete_state);
}

}  // namespace
}  // namespace palpate
