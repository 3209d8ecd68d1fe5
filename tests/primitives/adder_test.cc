// Adder on the pattern of Drake's adder_test: ports, value, feedthrough, state.
#include "systems/primitives/adder.h"

#include <gtest/gtest.h>

#include "systems/framework/context.h"

namespace palpate {
namespace {

TEST(AdderTest, Topology) {
  Adder adder(3, 2);
  ASSERT_EQ(adder.num_input_ports(), 3);
  ASSERT_EQ(adder.num_output_ports(), 1);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(adder.u_port(i).size(), 2);
    EXPECT_EQ(adder.u_port(i).description().name, "u" + std::to_string(i));
    EXPECT_EQ(adder.u_port(i).system, &adder);
  }
  EXPECT_EQ(adder.y_port().size(), 2);
  EXPECT_EQ(adder.y_port().description().name, "y");
  EXPECT_THROW(adder.u_port(3), std::out_of_range);
}

TEST(AdderTest, SumsWithSigns) {
  Adder adder(std::vector<double>{1.0, -1.0, 2.0}, 2);
  auto context = adder.CreateDefaultContext();
  context->FixInputPort(adder.u_port(0), Eigen::Vector2d(1, 2));
  context->FixInputPort(adder.u_port(1), Eigen::Vector2d(10, 20));
  context->FixInputPort(adder.u_port(2), Eigen::Vector2d(0.5, -0.25));
  const auto y = context->EvalVectorOutput(adder.y_port());
  EXPECT_DOUBLE_EQ(y[0], 1 - 10 + 1.0);
  EXPECT_DOUBLE_EQ(y[1], 2 - 20 - 0.5);
}

TEST(AdderTest, DirectFeedthroughFromEveryInputNoState) {
  Adder adder(2, 1);
  for (int i = 0; i < 2; ++i) EXPECT_TRUE(adder.output_dependencies(adder.y_port()).DependsOnInput(i));
  EXPECT_FALSE(adder.output_dependencies(adder.y_port()).discrete_state);
  EXPECT_EQ(adder.num_continuous_states(), 0);
  EXPECT_EQ(adder.num_discrete_states(), 0);
}

TEST(AdderTest, NoInputsIsRefused) { EXPECT_THROW(Adder(std::vector<double>{}, 2), std::invalid_argument); }

}  // namespace
}  // namespace palpate
