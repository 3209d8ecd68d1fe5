// The README's "Composing a diagram": the code between the [readme] markers is the README's code block, character
// for character (the test docs.readme_snippet checks it), so what the README shows compiles and runs. It builds the
// exploration diagram of the paper from its blocks, presses the default scenario's object (Shore 30A at its
// default pose), and checks that the press reached its hold at the target force.
//
//   build/examples/readme_snippet
#include <cmath>
#include <cstdio>
#include <memory>

#include <fmt/format.h>

#include "diagrams/exploration_diagram.h"
#include "plant/plant_biotac_sensor.h"
#include "plant/wam_biotac_plant.h"
#include "systems/analysis/simulator.h"
#include "systems/controllers/exploration_controller.h"
#include "systems/controllers/exploration_supervisor.h"
#include "systems/framework/diagram_builder.h"
#include "systems/robot/dh_robot_model.h"
#include "systems/sensors/force_estimator_system.h"

int main() {
  using namespace palpate;  // NOLINT: an example's main
  // [readme]
  Scenario scenario;  // the paper's press (diagrams/scenario.h): material, object pose, gains, target force
  const ExplorationGeometry geometry = MakeExplorationGeometry(scenario);
  WamBioTacPlantConfig plant_config;
  plant_config.object = MakeObject(scenario, geometry.X_WO);  // the controller is never told its pose
  plant_config.q0 = WamPressingPose();
  plant_config.q0[1] -= 0.04;  // start above the object
  plant_config.q0[3] -= 0.06;
  auto robot_model = std::make_shared<DhRobotModel>(DefaultWamConfig());  // the arm as the controller sees it
  ForceEstimatorConfig estimator_config;
  estimator_config.calibration = SensorCalibration(scenario);  // S of F = S N (E - E_rest), fitted on a force plate

  DiagramBuilder builder;
  auto& plant = builder.AddSystem<WamBioTacPlant>("plant", plant_config);  // continuous: the WAM, skin, object
  auto& biotac = AddPlantBioTacSensor(builder, plant, BioTacSensorModelConfig{},
                                      BioTacSensor::kDefaultKnotRateHz);  // discrete, 100 Hz frames
  auto& estimator = builder.AddSystem<ForceEstimatorSystem>("force_estimator", estimator_config);
  auto& ctrl =
      builder.AddSystem(MakeExplorationController(MakeControllerConfig(scenario, geometry), robot_model), "controller");
  // A block's ports are typed handles; a subdiagram's are named, looked up once.
  const ExplorationControllerPorts ctrl_ports(ctrl);
  builder.Connect(biotac.frame_port(), estimator.frame_port());
  builder.Connect(biotac.frame_port(), ctrl_ports.frame);
  builder.Connect(estimator.force_P_port(), ctrl_ports.force);
  builder.Connect(plant.encoders_port(), ctrl_ports.encoders);
  builder.Connect(ctrl_ports.torque, plant.torque_port());
  const int force = builder.ExportOutput(estimator.force_P_port(), "force_P");  // read after the run
  const int phase = builder.ExportOutput(ctrl_ports.phase, "phase");
  auto diagram = builder.Build("exploration");  // validated and compiled; throws naming systems and ports on error

  SimulatorOptions options;
  options.integrator = "arkode-erk";  // or cvode-bdf, cvode-adams, arkode-dirk, rk4, euler (IntegratorNames())
  Simulator sim(*diagram, options);
  double hold_start = -1;
  sim.set_monitor([&](const Context& c) {  // ends the run 1 s into the hold of the target force
    if (PhaseOf(c.EvalVectorOutput(phase)[0]) != ExplorationPhase::kHold) return EventStatus::Succeeded();
    if (hold_start < 0) hold_start = c.time();
    return c.time() < hold_start + 1.0 ? EventStatus::Succeeded() : EventStatus::ReachedTermination(nullptr, "held");
  });
  const SimulatorStatus status = sim.AdvanceTo(20.0);  // returns at the monitor's termination, or at t = 20 s
  fmt::print("t = {:.2f} s ({}): {}, estimated normal force {:.2f} N\n", sim.time(),
             status.reached_termination() ? status.message : "no termination",
             PhaseName(sim.context().EvalVectorOutput(phase)[0]), sim.context().EvalVectorOutput(force)[2]);
  // [readme end]

  // The press reached its hold and holds the target (the estimate within 2% of it; README, "Status").
  const double normal = sim.context().EvalVectorOutput(force)[2];
  const auto reached = PhaseOf(sim.context().EvalVectorOutput(phase)[0]);
  if (!status.reached_termination() || !reached || *reached != ExplorationPhase::kHold) {
    std::fprintf(stderr,
                 "readme_snippet: expected the run to end 1 s into the hold, it ended at t = %.2f s in phase '%s'\n",
                 sim.time(), PhaseName(sim.context().EvalVectorOutput(phase)[0]));
    return 1;
  }
  if (!std::isfinite(normal) || std::abs(normal - scenario.target_force_N) > 0.02 * scenario.target_force_N) {
    std::fprintf(stderr, "readme_snippet: estimated normal force %.3f N, expected %.1f N within 2%%\n", normal,
                 scenario.target_force_N);
    return 1;
  }
  return 0;
}
