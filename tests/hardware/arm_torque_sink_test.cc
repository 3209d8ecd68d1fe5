// ArmTorqueSink (hardware/arm_torque_sink.h), on the pattern of Drake's adder_test: one torque input, no outputs,
// no state; EvalTorque reads the input (and what feeds it) without allocating.
#include "hardware/arm_torque_sink.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "systems/framework/context.h"
#include "systems/framework/diagram.h"
#include "systems/framework/diagram_builder.h"
#include "systems/primitives/constant.h"
#include "systems/primitives/gain.h"
#include "tests/support/alloc_counter.h"

namespace palpate {
namespace {

TEST(ArmTorqueSinkTest, PortsAndNoState) {
  ArmTorqueSink sink(7);
  EXPECT_EQ(sink.num_joints(), 7);
  ASSERT_EQ(sink.num_input_ports(), 1);
  EXPECT_EQ(sink.num_output_ports(), 0);
  EXPECT_EQ(sink.input("torque").description().size, 7);
  EXPECT_EQ(sink.num_discrete_states(), 0);
  EXPECT_EQ(sink.num_continuous_states(), 0);
  EXPECT_THROW(ArmTorqueSink(0), std::invalid_argument);
}

TEST(ArmTorqueSinkTest, EvalTorqueReadsTheFixedInput) {
  ArmTorqueSink sink(2);
  auto context = sink.CreateDefaultContext();
  context->FixInputPort(0, Eigen::Vector2d(1.25, -3.0));
  const Eigen::Map<const Eigen::VectorXd> tau = sink.EvalTorque(*context);
  ASSERT_EQ(tau.size(), 2);
  EXPECT_EQ(tau[0], 1.25);
  EXPECT_EQ(tau[1], -3.0);
}

TEST(ArmTorqueSinkTest, EvalTorqueEvaluatesWhatFeedsItInADiagram) {
  DiagramBuilder b;
  auto& c = b.AddSystem<Constant>("tau0", Eigen::Vector3d(1, 2, 3));
  auto& g = b.AddSystem<Gain>("scale", 3, -0.5);
  auto& sink = b.AddSystem<ArmTorqueSink>("arm_command", 3);
  b.Connect(c.y_port(), g.u_port());
  b.Connect(g.y_port(), sink.input("torque"));
  auto d = b.Build("command");
  auto context = d->CreateDefaultContext();
  Eigen::Vector3d tau;
  {
    test::AllocationCounter counter;
    tau = sink.EvalTorque(*context);
    EXPECT_EQ(counter.count(), 0);
  }
  EXPECT_EQ(tau, Eigen::Vector3d(-0.5, -1.0, -1.5));
}

}  // namespace
}  // namespace palpate
