#include "systems/primitives/first_order_low_pass.h"

#include <gtest/gtest.h>

#include "systems/framework/context.h"

namespace palpate {
namespace {

TEST(FirstOrderLowPassTest, TopologyAndDerivatives) {
  FirstOrderLowPass filter(0.5, 2, Eigen::Vector2d(1, 0));
  ASSERT_EQ(filter.num_input_ports(), 1);
  ASSERT_EQ(filter.num_output_ports(), 1);
  EXPECT_EQ(filter.num_continuous_states(), 2);
  auto context = filter.CreateDefaultContext();
  context->FixInputPort(filter.u_port(), Eigen::Vector2d(3, -2));
  // tau xdot = u - x.
  Eigen::VectorXd xdot(2);
  context->CalcTimeDerivatives(xdot);
  EXPECT_DOUBLE_EQ(xdot[0], (3 - 1) / 0.5);
  EXPECT_DOUBLE_EQ(xdot[1], (-2 - 0) / 0.5);
  EXPECT_EQ(Eigen::Vector2d(context->EvalVectorOutput(filter.y_port())), Eigen::Vector2d(1, 0));
}

TEST(FirstOrderLowPassTest, NoFeedthroughAndBadSettingsRefused) {
  FirstOrderLowPass filter(0.1, 1);
  EXPECT_FALSE(filter.output_dependencies(filter.y_port()).DependsOnInput(filter.u_port()));
  EXPECT_TRUE(filter.derivative_dependencies().DependsOnInput(filter.u_port()));
  EXPECT_THROW(FirstOrderLowPass(0.0, 1), std::invalid_argument);
  EXPECT_THROW(FirstOrderLowPass(-1.0, 1), std::invalid_argument);
  EXPECT_THROW(FirstOrderLowPass(0.1, 2, Eigen::Vector3d::Zero()), std::invalid_argument);
}

}  // namespace
}  // namespace palpate
