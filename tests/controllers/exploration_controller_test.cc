#include "systems/controllers/exploration_controller.h"

#include <cmath>
#include <cstdio>
#include <memory>

#include <gtest/gtest.h>

#include "systems/analysis/simulator.h"
#include "systems/framework/diagram_builder.h"
#include "systems/robot/dh_robot_model.h"
#include "systems/robot/wam_parameters.h"
#include "tests/controllers/rigid_arm_contact_plant.h"
#include "tests/controllers/test_robot.h"
#include "tests/support/alloc_counter.h"

namespace palpate {
namespace {

std::shared_ptr<DhRobotModel> WamModel() {
  DhRobotModel::Options options;
  options.include_reflected_inertia = true;  // the rotors move with the links (dh_robot_model.h)
  return std::make_shared<DhRobotModel>(DefaultWamConfig(), options);
}

ExplorationControllerConfig WamControllerConfig() {
  ExplorationControllerConfig c;
  c.supervisor.approach_pose = WamPressingFacetPose();  // 2 cm above the table below
  c.supervisor.reach_duration_s = 0.5;
  c.supervisor.approach_speed = 0.02;
  c.supervisor.force_rate_N_per_s = 5.0;
  c.supervisor.hold_duration_s = 3.0;
  c.servo.deadband_counts = 3.0;
  c.servo.roll_balance = 1.0;  // the rigid test plant's electrode pairs are symmetric (rigid_arm_contact_plant.h)
  // The test plant's electrodes are a linear stand-in whose pair ratios do not settle as the BioTac model's do, so
  // the alignment wait (measured on the real plant: tests/integration/servo_null_test.cc, palpate press) is off here.
  c.supervisor.align_imbalance = 0.0;
  c.osc.q_post = WamPressingPose();
  return c;
}

BioTacFrame RestFrame() {
  BioTacFrame f;
  f.electrodes.fill(3000);
  f.pdc = 2000;
  return f;
}

TEST(ExplorationController, PortsAndWiring) {
  auto ctrl = MakeExplorationController(WamControllerConfig(), WamModel());
  EXPECT_EQ(ctrl->input("encoders").description().size, 14);
  EXPECT_EQ(ctrl->input("force").description().size, 3);
  EXPECT_EQ(ctrl->input("frame").description().kind, PortKind::kAbstract);
  EXPECT_EQ(ctrl->output("torque").description().size, 7);
  EXPECT_EQ(ctrl->output("saturated").description().size, 7);
  EXPECT_EQ(ctrl->output("phase").description().size, 1);
  EXPECT_EQ(ctrl->output("stop_reason").description().size, 1);
  EXPECT_EQ(ctrl->compiled_model().periodic_events.size(), 4u);  // supervisor, servo, OSC, force controller
  EXPECT_THROW(MakeExplorationController(WamControllerConfig(), nullptr), std::invalid_argument);
}

// The whole chain (supervisor, servo, OSC, force controller, limiter) on the WAM model: no heap allocation per tick.
TEST(ExplorationController, TickAllocatesNothing) {
  auto ctrl = MakeExplorationController(WamControllerConfig(), WamModel());
  auto ctx = ctrl->CreateDefaultContext();
  Eigen::VectorXd enc = Eigen::VectorXd::Zero(14);
  enc.head<7>() = WamPressingPose();
  ctx->FixInputPort(ctrl->input("encoders").index, enc);
  ctx->FixInputPort(ctrl->input("frame").index, RestFrame());
  ctx->FixInputPort(ctrl->input("force").index, Eigen::VectorXd(Eigen::Vector3d(0, 0, 1.0)));
  double t = 0;
  for (int i = 0; i < 5; ++i, t += 0.002) test::TickAll(*ctx, t);
  test::AllocationCounter counter;
  for (int i = 0; i < 500; ++i, t += 0.002) {
    test::TickAll(*ctx, t);
    (void)ctx->EvalVectorOutput(ctrl->output("torque").index);
    (void)ctx->EvalVectorOutput(ctrl->output("saturated").index);
  }
  EXPECT_EQ(counter.count(), 0);
  // It is pressing by now (force 1 N >= contact threshold): the torque is finite and within the limits.
  EXPECT_EQ(std::string(PhaseName(ctx->EvalVectorOutput(ctrl->output("phase").index)[0])), "press");
  const Eigen::VectorXd tau = ctx->EvalVectorOutput(ctrl->output("torque").index);
  EXPECT_TRUE(tau.allFinite());
  EXPECT_TRUE((tau.cwiseAbs().array() <= WamContinuousTorques().array() + 1e-12).all());
}

// Closed loop: the WAM (rigid, DhRobotModel dynamics) presses its facet onto a frictionless plane tilted 15 degrees
// about a horizontal axis (so, in general, pitch and roll both must turn). The controller is told the plane is
// level (the approach pose faces straight down). At the end of the hold the facet normal must be within 1 degree of
// the plane's, and the normal force at 10 N within 2 %. Cases: the tilt axis's direction in the horizontal plane;
// whether the controller's model differs from the plant's (no reflected drive inertias: up to 0.2 kg m^2 missing
// at J1); electrode noise (+-n counts); frames at 100 Hz (sample and hold) or following the state.
struct ClosedLoopCase {
  double tilt_axis_deg;
  bool model_mismatch;
  int noise_counts;
  double frame_period;  // 0: frames follow the state continuously; 0.01: the BioTac's 100 Hz frames
};

class ExplorationClosedLoop : public ::testing::TestWithParam<ClosedLoopCase> {};

TEST_P(ExplorationClosedLoop, AlignsToTiltedSurfaceAndSettlesForce) {
  const ClosedLoopCase k = GetParam();
  const double tilt = 15.0 * M_PI / 180.0;
  test::ContactPlaneConfig plane;
  const double a = k.tilt_axis_deg * M_PI / 180.0;
  const Eigen::Vector3d axis(std::cos(a), std::sin(a), 0);
  plane.normal = Eigen::AngleAxisd(tilt, axis) * Eigen::Vector3d::UnitZ();
  plane.point = Eigen::Vector3d(0.5, 0.0, -0.22);
  plane.electrode_noise_counts = k.noise_counts;
  plane.frame_period = k.frame_period;
  std::shared_ptr<DhRobotModel> controller_model = WamModel();
  if (k.model_mismatch) controller_model = std::make_shared<DhRobotModel>(DefaultWamConfig());

  DiagramBuilder builder;
  auto& plant = builder.AddSystem<test::RigidArmContactPlant>("plant", WamModel(), plane, WamPressingPose());
  auto& ctrl = builder.AddSystem(MakeExplorationController(WamControllerConfig(), controller_model), "controller");
  builder.Connect(plant.output("encoders"), ctrl.input("encoders"));
  builder.Connect(plant.output("frame"), ctrl.input("frame"));
  builder.Connect(plant.output("force"), ctrl.input("force"));
  builder.Connect(ctrl.output("torque"), plant.input("torque"));
  builder.ExportOutput(ctrl.output("phase"), "phase");
  builder.ExportOutput(ctrl.output("stop_reason"), "stop_reason");
  builder.ExportOutput(plant.output("force"), "force");
  builder.ExportOutput(ctrl.output("angles"), "angles");
  builder.ExportOutput(ctrl.output("saturated"), "saturated");
  auto diagram = builder.Build("closed_loop");

  SimulatorOptions options;
  options.integrator = "rk4";
  options.fixed_step = 5e-4;
  Simulator sim(*diagram, options);
  auto model = WamModel();
  const int facet = model->FrameIndex("facet");
  auto misalignment = [&]() {
    const Eigen::VectorXd x = sim.context().continuous_state();
    model->SetState(x.head<7>(), x.tail<7>());
    const Eigen::Vector3d z_P = model->CalcFramePose(facet).rotation().col(2);
    return std::acos(std::clamp(z_P.dot(-plane.normal), -1.0, 1.0)) * 180.0 / M_PI;
  };
  auto out = [&](const char* name) { return sim.context().EvalVectorOutput(diagram->output(name).index); };

  const double initial_misalignment = misalignment();
  std::printf("t 0.0 misalignment %.3f deg\n", initial_misalignment);
  // Start-up: at t = 0 every block reads the others' initial outputs; the "no pose yet" convention must keep the
  // arm still (a garbage first target once kicked it by 1.2 degrees).
  double startup_excursion = 0;
  for (double t = 0.01; t < 0.5 + 1e-9; t += 0.01) {
    sim.AdvanceTo(t);
    startup_excursion = std::max(startup_excursion, std::abs(misalignment() - initial_misalignment));
  }
  EXPECT_LT(startup_excursion, 0.05);
  double f_min = 1e9, f_max = -1e9;
  for (double t = 0.6; t < 6.2 + 1e-9; t += 0.1) {
    sim.AdvanceTo(t);
    const double fz = out("force")[2];
    if (t > 5.7 - 1e-9) {
      f_min = std::min(f_min, fz);
      f_max = std::max(f_max, fz);
    }
    if (std::fmod(t + 1e-9, 0.25) < 0.05)
      std::printf("t %.1f phase %-8s F_P (%6.2f %6.2f %6.2f) angles (%6.2f %6.2f) deg misalignment %.2f deg\n", t,
                  PhaseName(out("phase")[0]), out("force")[0], out("force")[1], fz, out("angles")[0] * 180 / M_PI,
                  out("angles")[1] * 180 / M_PI, misalignment());
  }
  EXPECT_NEAR(initial_misalignment, 15.0, 0.5);
  EXPECT_EQ(std::string(PhaseName(out("phase")[0])), "hold");
  EXPECT_EQ(out("stop_reason")[0], 0.0);
  EXPECT_LT(misalignment(), 1.0);
  EXPECT_NEAR(f_min, 10.0, 0.2);  // over the last 0.5 s of the hold
  EXPECT_NEAR(f_max, 10.0, 0.2);
  std::printf("start-up excursion %.4f deg; final misalignment %.3f deg, F_z over [5.7, 6.2] s in [%.3f, %.3f] N\n",
              startup_excursion, misalignment(), f_min, f_max);

  // And it finishes: unload, retract, done.
  sim.AdvanceTo(11.0);
  EXPECT_EQ(std::string(PhaseName(out("phase")[0])), "done");
  EXPECT_LT(out("force").norm(), 1e-9);
}

// Closed loop, fault: the object is not where the approach expects it (the plane 10 cm below instead of 2 cm). The
// supervisor stops with "no_contact" after approach_max_distance, and the arm then holds still where it stopped.
TEST(ExplorationController, SafeStopHoldsTheArmInClosedLoop) {
  test::ContactPlaneConfig plane;
  plane.point = Eigen::Vector3d(0.5, 0.0, -0.30);
  ExplorationControllerConfig config = WamControllerConfig();
  config.supervisor.approach_max_distance = 0.03;
  DiagramBuilder builder;
  auto& plant = builder.AddSystem<test::RigidArmContactPlant>("plant", WamModel(), plane, WamPressingPose());
  auto& ctrl = builder.AddSystem(MakeExplorationController(config, WamModel()), "controller");
  builder.Connect(plant.output("encoders"), ctrl.input("encoders"));
  builder.Connect(plant.output("frame"), ctrl.input("frame"));
  builder.Connect(plant.output("force"), ctrl.input("force"));
  builder.Connect(ctrl.output("torque"), plant.input("torque"));
  builder.ExportOutput(ctrl.output("phase"), "phase");
  builder.ExportOutput(ctrl.output("stop_reason"), "stop_reason");
  auto diagram = builder.Build("closed_loop_fault");
  SimulatorOptions options;
  options.integrator = "rk4";
  options.fixed_step = 5e-4;
  Simulator sim(*diagram, options);
  sim.AdvanceTo(2.5);  // reach 0.5 s + 1.5 s of approach at 20 mm/s = 30 mm
  EXPECT_EQ(std::string(PhaseName(sim.context().EvalVectorOutput(diagram->output("phase").index)[0])), "stopped");
  EXPECT_EQ(std::string(StopReasonName(sim.context().EvalVectorOutput(diagram->output("stop_reason").index)[0])),
            "no_contact");
  auto model = WamModel();
  const int facet = model->FrameIndex("facet");
  auto facet_position = [&]() {
    const Eigen::VectorXd x = sim.context().continuous_state();
    model->SetState(x.head<7>(), x.tail<7>());
    return Eigen::Vector3d(model->CalcFramePose(facet).translation());
  };
  const Eigen::Vector3d p_stop = facet_position();
  EXPECT_NEAR(p_stop.z(), -0.20 - 0.03, 0.003);  // about 30 mm down
  sim.AdvanceTo(4.0);
  EXPECT_LT((facet_position() - p_stop).norm(), 1e-3);
  EXPECT_LT(sim.context().continuous_state().tail<7>().norm(), 1e-3);  // at rest
}

INSTANTIATE_TEST_SUITE_P(Cases, ExplorationClosedLoop,
                         ::testing::Values(ClosedLoopCase{30.0, false, 0, 0.0}, ClosedLoopCase{-120.0, true, 2, 0.01},
                                           ClosedLoopCase{75.0, true, 2, 0.01}, ClosedLoopCase{0.0, false, 0, 0.01}));

}  // namespace
}  // namespace palpate
