// TactileDeviceSource (hardware/tactile_device_source.h), on the pattern of Drake's adder_test: no inputs, a frame
// output read from the block's abstract state, which SetFrame writes without allocating.
#include "hardware/tactile_device_source.h"

#include <gtest/gtest.h>

#include "systems/framework/context.h"
#include "tests/support/alloc_counter.h"

namespace palpate {
namespace {

TEST(TactileDeviceSourceTest, PortsAndState) {
  TactileDeviceSource src;
  EXPECT_EQ(src.num_input_ports(), 0);
  ASSERT_EQ(src.num_output_ports(), 1);
  EXPECT_EQ(src.output(0).description().name, "frame");
  EXPECT_TRUE(src.output_dependencies(0).discrete_state);
  EXPECT_FALSE(src.output_dependencies(0).all_inputs);
  EXPECT_EQ(src.num_abstract_states(), 1);
  EXPECT_EQ(src.num_discrete_states(), 0);
}

TEST(TactileDeviceSourceTest, SetFrameIsWhatTheOutputCarries) {
  TactileDeviceSource src;
  auto context = src.CreateDefaultContext();
  EXPECT_EQ(context->EvalOutput<BioTacFrame>(0).sequence, 0u);
  BioTacFrame f;
  f.t = 3.25;
  f.sequence = 325;
  f.pdc = 2100;
  f.electrodes[16] = 2900;  // E17
  f.pac[21] = 2048;
  {
    test::AllocationCounter c;
    src.SetFrame(*context, f);
    EXPECT_EQ(c.count(), 0);
  }
  const BioTacFrame& out = context->EvalOutput<BioTacFrame>(0);
  EXPECT_EQ(out.t, 3.25);
  EXPECT_EQ(out.sequence, 325u);
  EXPECT_EQ(out.pdc, 2100);
  EXPECT_EQ(out.E(17), 2900);
  EXPECT_EQ(out.pac[21], 2048);
  f.sequence = 326;
  src.SetFrame(*context, f);
  EXPECT_EQ(context->EvalOutput<BioTacFrame>(0).sequence, 326u);
}

}  // namespace
}  // namespace palpate
