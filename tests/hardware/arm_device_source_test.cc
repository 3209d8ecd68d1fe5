// ArmDeviceSource (hardware/arm_device_source.h), on the pattern of Drake's adder_test: no inputs, one encoders
// output (q then qdot) read from the block's named discrete state, which SetReading writes without allocating.
#include "hardware/arm_device_source.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "systems/framework/context.h"
#include "tests/support/alloc_counter.h"

namespace palpate {
namespace {

TEST(ArmDeviceSourceTest, PortsAndState) {
  ArmDeviceSource src(3);
  EXPECT_EQ(src.num_joints(), 3);
  EXPECT_EQ(src.num_input_ports(), 0);
  ASSERT_EQ(src.num_output_ports(), 1);
  EXPECT_EQ(src.output("encoders").description().size, 6);
  // The output is the state: no feedthrough (there are no inputs), a dependency on the state.
  const Dependencies& deps = src.output_dependencies(0);
  EXPECT_TRUE(deps.discrete_state);
  EXPECT_FALSE(deps.all_inputs);
  EXPECT_EQ(src.num_discrete_states(), 6);
  EXPECT_EQ(src.num_continuous_states(), 0);
}

TEST(ArmDeviceSourceTest, SetReadingIsWhatTheEncodersOutputCarries) {
  ArmDeviceSource src(3);
  auto context = src.CreateDefaultContext();
  EXPECT_EQ(Eigen::VectorXd(context->EvalVectorOutput(0)), Eigen::VectorXd::Zero(6));
  ArmReading r;
  r.t = 12.5;
  r.q = Eigen::Vector3d(0.1, -0.2, 0.3);
  r.qdot = Eigen::Vector3d(1.5, 0.0, -2.5);
  {
    test::AllocationCounter c;
    src.SetReading(*context, r);
    EXPECT_EQ(c.count(), 0);
  }
  Eigen::VectorXd expected(6);
  expected << 0.1, -0.2, 0.3, 1.5, 0.0, -2.5;
  EXPECT_EQ(Eigen::VectorXd(context->EvalVectorOutput(0)), expected);
  // A new reading replaces the old one (the output is recomputed, not a stale cache).
  r.q.setConstant(7.0);
  src.SetReading(*context, r);
  EXPECT_EQ(context->EvalVectorOutput(0)[2], 7.0);
  EXPECT_EQ(context->EvalVectorOutput(0)[3], 1.5);
}

TEST(ArmDeviceSourceTest, NoJointsIsRefused) {
  EXPECT_THROW(ArmDeviceSource(0), std::invalid_argument);
  EXPECT_THROW(ArmDeviceSource(-7), std::invalid_argument);
}

}  // namespace
}  // namespace palpate
