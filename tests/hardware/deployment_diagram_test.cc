#include "hardware/deployment_diagram.h"

#include <gtest/gtest.h>

#include "hardware/hardware_clock_executor.h"
#include "systems/controllers/exploration_controller.h"
#include "systems/robot/dh_robot_model.h"
#include "tests/hardware/mock_devices.h"
#include "tests/support/alloc_counter.h"

namespace palpate {
namespace {

ForceEstimatorConfig TestEstimator() {
  ForceEstimatorConfig fe;
  fe.calibration.S = Eigen::Vector3d(0.01, 0.01, 0.01);  // any finite scales: the frames here are resting frames
  fe.tare_frames = 5;
  return fe;
}

TEST(DeploymentDiagram, ExplorationControllerBetweenTheDeviceBlocks) {
  auto model = std::make_shared<DhRobotModel>(DefaultWamConfig(), DhRobotModelOptions{true});
  auto d = BuildDeploymentDiagram(MakeExplorationController(ExplorationControllerConfig{}, model), DeploymentPorts{},
                                  TestEstimator());
  // The controller's other outputs are exported under their names, and the estimator's force.
  bool has_phase = false, has_force = false;
  for (int i = 0; i < d->num_output_ports(); ++i) {
    has_phase = has_phase || d->output_description(i).name == "phase";
    has_force = has_force || d->output_description(i).name == "force_P";
  }
  EXPECT_TRUE(has_phase);
  EXPECT_TRUE(has_force);
  EXPECT_EQ(d->num_input_ports(), 0);

  // Ticked by hand between mock devices at the pressing pose: the whole controller chain allocates nothing.
  test::MockArm arm(7);
  arm.q_ = WamPressingPose();
  test::MockTactile biotac(0.01);
  biotac.new_each_read = true;
  ExecutorOptions o;
  o.quiet = true;
  o.force_output = "force_P";
  // The mock arm never moves, so the operational-space controller keeps asking J2 for more than its limit (the
  // limiter's "saturated" flag): that would stop the run after 50 ms. Here only the allocations matter.
  o.safety = SafetyLimits::ForWam(DefaultWamConfig());
  o.safety->torque_over_limit_s = 60.0;
  DhRobotModel hold_model(DefaultWamConfig());
  HardwareClockExecutor exec(*d, {&arm, &biotac, &hold_model}, o);
  exec.Start(0.0);
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(exec.Tick()) << exec.stop_latch().detail();
  {
    test::AllocationCounter counter;
    for (int i = 0; i < 500; ++i) ASSERT_TRUE(exec.Tick()) << exec.stop_latch().detail();
    EXPECT_EQ(counter.count(), 0);
  }
  EXPECT_TRUE(arm.tau_.allFinite());
  EXPECT_GT(arm.tau_.norm(), 0.0);  // it commands something (gravity at least)
  exec.RequestStop();
  while (exec.Tick()) {}
  const ExecutorStats s = exec.Finish();
  EXPECT_EQ(s.stop_reason, StopReason::kRequested);
}

TEST(DeploymentDiagram, AForceInputNeedsAnEstimator) {
  auto model = std::make_shared<DhRobotModel>(DefaultWamConfig(), DhRobotModelOptions{true});
  try {
    BuildDeploymentDiagram(MakeExplorationController(ExplorationControllerConfig{}, model));
    FAIL() << "built without an estimator";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ForceEstimatorConfig"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace palpate
