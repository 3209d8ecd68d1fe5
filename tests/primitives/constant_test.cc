#include "systems/primitives/constant.h"

#include <string>

#include <gtest/gtest.h>

#include "systems/framework/context.h"

namespace palpate {
namespace {

TEST(ConstantTest, TopologyAndValue) {
  Constant source(Eigen::Vector3d(1, -2, 3));
  EXPECT_EQ(source.num_input_ports(), 0);
  ASSERT_EQ(source.num_output_ports(), 1);
  EXPECT_EQ(source.y_port().size(), 3);
  auto context = source.CreateDefaultContext();
  EXPECT_EQ(Eigen::Vector3d(context->EvalVectorOutput(source.y_port())), Eigen::Vector3d(1, -2, 3));
}

// The value is a numeric parameter: a context changes it without rebuilding, another context keeps its own.
TEST(ConstantTest, ValueIsAParameterOfTheContext) {
  Constant source(Eigen::Vector2d(1, 2));
  EXPECT_EQ(source.numeric_parameter_name(0), "value");
  auto a = source.CreateDefaultContext();
  auto b = source.CreateDefaultContext();
  a->SetNumericParameter(source, 0, Eigen::Vector2d(5, 6));
  EXPECT_EQ(a->EvalVectorOutput(source.y_port())[0], 5);
  EXPECT_EQ(b->EvalVectorOutput(source.y_port())[0], 1);
  EXPECT_THROW(a->SetNumericParameter(source, 0, Eigen::Vector3d(1, 2, 3)), std::invalid_argument);
}

TEST(ConstantTest, NoFeedthroughNoState) {
  Constant source(Eigen::Vector2d(1, 2));
  EXPECT_FALSE(source.output_dependencies(source.y_port()).all_inputs);
  EXPECT_FALSE(source.output_dependencies(source.y_port()).discrete_state);
  EXPECT_EQ(source.num_discrete_states() + source.num_continuous_states(), 0);
}

TEST(AbstractConstantTest, CarriesItsValueAndType) {
  AbstractConstant<std::string> source("hello");
  EXPECT_EQ(source.y_port().description().kind, PortKind::kAbstract);
  auto context = source.CreateDefaultContext();
  EXPECT_EQ(context->EvalOutput<std::string>(source.y_port()), "hello");
}

}  // namespace
}  // namespace palpate
