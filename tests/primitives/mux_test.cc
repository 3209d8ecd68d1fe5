#include "systems/primitives/mux.h"

#include <gtest/gtest.h>

#include "systems/framework/context.h"

namespace palpate {
namespace {

TEST(MuxTest, ConcatenatesInOrder) {
  Mux mux({1, 2});
  ASSERT_EQ(mux.num_input_ports(), 2);
  EXPECT_EQ(mux.u_port(1).size(), 2);
  EXPECT_EQ(mux.y_port().size(), 3);
  auto context = mux.CreateDefaultContext();
  context->FixInputPort(mux.u_port(0), Eigen::VectorXd::Constant(1, 7));
  context->FixInputPort(mux.u_port(1), Eigen::Vector2d(8, 9));
  EXPECT_EQ(Eigen::Vector3d(context->EvalVectorOutput(mux.y_port())), Eigen::Vector3d(7, 8, 9));
  EXPECT_TRUE(mux.output_dependencies(mux.y_port()).DependsOnInput(mux.u_port(0)));
  EXPECT_TRUE(mux.output_dependencies(mux.y_port()).DependsOnInput(mux.u_port(1)));
}

TEST(DemuxTest, SplitsInOrder) {
  Demux demux({2, 1});
  ASSERT_EQ(demux.num_output_ports(), 2);
  EXPECT_EQ(demux.u_port().size(), 3);
  EXPECT_EQ(demux.y_port(0).size(), 2);
  auto context = demux.CreateDefaultContext();
  context->FixInputPort(demux.u_port(), Eigen::Vector3d(4, 5, 6));
  EXPECT_EQ(Eigen::Vector2d(context->EvalVectorOutput(demux.y_port(0))), Eigen::Vector2d(4, 5));
  EXPECT_EQ(context->EvalVectorOutput(demux.y_port(1))[0], 6);
  EXPECT_TRUE(demux.output_dependencies(demux.y_port(1)).DependsOnInput(demux.u_port()));
  EXPECT_EQ(demux.num_discrete_states() + demux.num_continuous_states(), 0);
}

}  // namespace
}  // namespace palpate
