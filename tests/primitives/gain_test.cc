#include "systems/primitives/gain.h"

#include <gtest/gtest.h>

#include "systems/framework/context.h"

namespace palpate {
namespace {

TEST(GainTest, TopologyValueFeedthrough) {
  Gain gain(Eigen::Vector3d(2, -1, 0.5));
  ASSERT_EQ(gain.num_input_ports(), 1);
  ASSERT_EQ(gain.num_output_ports(), 1);
  EXPECT_EQ(gain.u_port().size(), 3);
  EXPECT_EQ(gain.y_port().size(), 3);
  auto context = gain.CreateDefaultContext();
  context->FixInputPort(gain.u_port(), Eigen::Vector3d(1, 2, 4));
  EXPECT_EQ(Eigen::Vector3d(context->EvalVectorOutput(gain.y_port())), Eigen::Vector3d(2, -2, 2));
  EXPECT_TRUE(gain.output_dependencies(gain.y_port()).DependsOnInput(gain.u_port()));
  EXPECT_FALSE(gain.output_dependencies(gain.y_port()).discrete_state);
  EXPECT_EQ(gain.num_discrete_states() + gain.num_continuous_states(), 0);
}

// k is a numeric parameter; a new input value or k invalidates the output.
TEST(GainTest, ScalarGainAndParameterChange) {
  Gain gain(2, 3.0);
  auto context = gain.CreateDefaultContext();
  context->FixInputPort(gain.u_port(), Eigen::Vector2d(1, -1));
  EXPECT_EQ(context->EvalVectorOutput(gain.y_port())[1], -3.0);
  context->SetNumericParameter(gain, 0, Eigen::Vector2d(10, 10));
  EXPECT_EQ(context->EvalVectorOutput(gain.y_port())[1], -10.0);
  context->FixInputPort(gain.u_port(), Eigen::Vector2d(1, 2));
  EXPECT_EQ(context->EvalVectorOutput(gain.y_port())[1], 20.0);
}

TEST(GainTest, AnInputOfTheWrongSizeIsRefused) {
  Gain gain(2, 3.0);
  auto context = gain.CreateDefaultContext();
  EXPECT_THROW(context->FixInputPort(gain.u_port(), Eigen::Vector3d(1, 2, 3)), std::invalid_argument);
}

}  // namespace
}  // namespace palpate
