#include "systems/primitives/saturation.h"

#include <gtest/gtest.h>

#include "systems/framework/context.h"

namespace palpate {
namespace {

TEST(SaturationTest, ClampsAndReportsWhichSaturated) {
  Saturation sat(Eigen::Vector3d(-1, -1, 0), Eigen::Vector3d(1, 1, 2));
  ASSERT_EQ(sat.num_input_ports(), 1);
  ASSERT_EQ(sat.num_output_ports(), 2);
  auto context = sat.CreateDefaultContext();
  context->FixInputPort(sat.u_port(), Eigen::Vector3d(-3, 0.5, 2.5));
  EXPECT_EQ(Eigen::Vector3d(context->EvalVectorOutput(sat.y_port())), Eigen::Vector3d(-1, 0.5, 2));
  EXPECT_EQ(Eigen::Vector3d(context->EvalVectorOutput(sat.saturated_port())), Eigen::Vector3d(1, 0, 1));
}

TEST(SaturationTest, FeedthroughNoStateBadLimitsRefused) {
  Saturation sat(Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1));
  EXPECT_TRUE(sat.output_dependencies(sat.y_port()).DependsOnInput(sat.u_port()));
  EXPECT_TRUE(sat.output_dependencies(sat.saturated_port()).DependsOnInput(sat.u_port()));
  EXPECT_EQ(sat.num_discrete_states() + sat.num_continuous_states(), 0);
  EXPECT_THROW(Saturation(Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 1)), std::invalid_argument);
  EXPECT_THROW(Saturation(Eigen::Vector2d(0, 0), Eigen::Vector3d(1, 1, 1)), std::invalid_argument);
}

}  // namespace
}  // namespace palpate
