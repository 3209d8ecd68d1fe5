#include "systems/primitives/integrator_block.h"

#include <gtest/gtest.h>

#include "systems/framework/context.h"

namespace palpate {
namespace {

TEST(IntegratorBlockTest, TopologyStateAndDerivatives) {
  IntegratorBlock integrator(2, Eigen::Vector2d(1, -1));
  ASSERT_EQ(integrator.num_input_ports(), 1);
  ASSERT_EQ(integrator.num_output_ports(), 1);
  EXPECT_EQ(integrator.num_continuous_states(), 2);
  auto context = integrator.CreateDefaultContext();
  // y = x (the initial value), xdot = u.
  EXPECT_EQ(Eigen::Vector2d(context->EvalVectorOutput(integrator.y_port())), Eigen::Vector2d(1, -1));
  context->FixInputPort(integrator.u_port(), Eigen::Vector2d(3, 4));
  Eigen::VectorXd xdot(2);
  context->CalcTimeDerivatives(xdot);
  EXPECT_EQ(Eigen::Vector2d(xdot), Eigen::Vector2d(3, 4));
  context->get_mutable_continuous_state() << 7, 8;
  EXPECT_EQ(context->EvalVectorOutput(integrator.y_port())[1], 8);
}

// y comes from the state: no direct feedthrough (it breaks algebraic loops); the derivatives read u.
TEST(IntegratorBlockTest, NoFeedthroughDerivativesReadTheInput) {
  IntegratorBlock integrator(1);
  EXPECT_FALSE(integrator.output_dependencies(integrator.y_port()).DependsOnInput(integrator.u_port()));
  EXPECT_TRUE(integrator.derivative_dependencies().DependsOnInput(integrator.u_port()));
  EXPECT_THROW(IntegratorBlock(2, Eigen::Vector3d::Zero()), std::invalid_argument);
}

}  // namespace
}  // namespace palpate
