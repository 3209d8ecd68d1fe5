#include "systems/sensors/force_estimator_system.h"

#include <gtest/gtest.h>

#include "systems/framework/compiled_model.h"
#include "systems/sensors/biotac_geometry.h"

namespace palpate {
namespace {

ForceEstimatorConfig Config() {
  ForceEstimatorConfig c;
  c.calibration.S = Eigen::Vector3d::Constant(0.01);
  c.tare_frames = 5;
  return c;
}

BioTacFrame Frame(std::uint32_t sequence, int facet_drop) {
  BioTacFrame f;
  f.electrodes.fill(3300);
  for (int k = 7; k <= 10; ++k) f.electrodes[BioTacGeometry::Index(k)] -= facet_drop;
  f.pdc = 850;
  f.sequence = sequence;
  return f;
}

TEST(ForceEstimatorSystemTest, PortsAndErrors) {
  ForceEstimatorConfig c;
  EXPECT_THROW(ForceEstimatorSystem e(c), std::invalid_argument);  // no calibration
  ForceEstimatorSystem e(Config());
  EXPECT_EQ(e.frame().description().type_name, TypeName<BioTacFrame>());
  EXPECT_EQ(e.force_B().description().size, 3);
  EXPECT_EQ(e.force_P().description().quantity, "force");
  EXPECT_THROW(ForceEstimatorSystem bad(Config(), 0.0), std::invalid_argument);
}

// The update runs twice per frame: only new sequence numbers count toward the tare; the outputs feed through.
TEST(ForceEstimatorSystemTest, TaresOnDistinctFramesAndFeedsThrough) {
  ForceEstimatorSystem sys(Config(), 0.005);
  auto context = sys.CreateDefaultContext();
  const auto& events = context->model().periodic_events;
  std::uint32_t seq = 0;
  for (int k = 0; k < 10; ++k) {  // 10 updates, 5 distinct frames
    context->FixInputPort(0, Frame(seq, 0));
    context->SetTime(0.005 * k);
    context->RunUpdates(events.data(), static_cast<int>(events.size()));
    if (k % 2 == 1) ++seq;
    if (k < 9) { EXPECT_EQ(Eigen::Vector3d(context->EvalVectorOutput(1)), Eigen::Vector3d::Zero()); }
  }
  const auto& state = context->get_mutable_abstract_state<ForceEstimatorSystem::EstimatorState>(sys, 0);
  EXPECT_TRUE(state.estimator.tared());
  EXPECT_EQ(state.last_sequence, 4);
  // A new frame with 100 counts on each facet electrode: F_P = 0.01 * 400 along z_P, right away (no update).
  context->FixInputPort(0, Frame(seq, 100));
  const Eigen::Vector3d F_P = context->EvalVectorOutput(1);
  EXPECT_NEAR(F_P.z(), 4.0, 5e-3);
  EXPECT_NEAR(F_P.x(), 0.0, 1e-9);
  const Eigen::Vector3d F_B = context->EvalVectorOutput(0);
  EXPECT_TRUE(F_B.isApprox(4.0 * BioTacGeometry::N().col(6), 1e-12));
}

}  // namespace
}  // namespace palpate
