#include "systems/controllers/exploration_controller.h"

#include "systems/framework/diagram_builder.h"

namespace palpate {

std::unique_ptr<Diagram> MakeExplorationController(const ExplorationControllerConfig& config,
                                                   std::shared_ptr<const RobotModel> model) {
  ExplorationControllerConfig c = config;
  if (c.rate_hz > 0) c.supervisor.rate_hz = c.servo.rate_hz = c.osc.rate_hz = c.force.rate_hz = c.rate_hz;

  DiagramBuilder b;
  auto& sup = b.AddSystem<ExplorationSupervisor>("supervisor", c.supervisor, model);
  auto& servo = b.AddSystem<OrientationServo>("orientation_servo", c.servo, model);
  auto& osc = b.AddSystem<OperationalSpaceController>("osc", c.osc, model);
  auto& force = b.AddSystem<ForceController>("force_controller", c.force, model);
  auto& limiter = b.AddSystem<TorqueLimiter>("torque_limiter", c.torque_limits);

  const int enc = b.ExportInput(sup.input("encoders"), "encoders");
  b.ConnectToExportedInput(enc, servo.input("encoders"));
  b.ConnectToExportedInput(enc, osc.input("encoders"));
  b.ConnectToExportedInput(enc, force.input("encoders"));
  const int frame = b.ExportInput(sup.input("frame"), "frame");
  b.ConnectToExportedInput(frame, servo.input("frame"));
  const int f = b.ExportInput(sup.input("force"), "force");
  b.ConnectToExportedInput(f, force.input("force"));

  b.Connect(sup.output("orientation_d"), servo.input("orientation_ref"));
  b.Connect(sup.output("omega_d"), servo.input("omega_d"));
  b.Connect(sup.output("servo_enable"), servo.input("enable"));
  b.Connect(sup.output("position_d"), osc.input("position_d"));
  b.Connect(sup.output("velocity_d"), osc.input("velocity_d"));
  b.Connect(servo.output("orientation_d"), osc.input("orientation_d"));
  b.Connect(sup.output("omega_d"), osc.input("omega_d"));
  b.Connect(sup.output("compliant_axis"), osc.input("compliant_axis"));
  b.Connect(sup.output("force_d"), force.input("force_d"));
  b.Connect(sup.output("force_enable"), force.input("enable"));
  b.Connect(osc.output("tau"), limiter.input("tau_p"));
  b.Connect(force.output("tau"), limiter.input("tau_f"));

  b.ExportOutput(limiter.output("torque"), "torque");
  b.ExportOutput(sup.output("phase"), "phase");
  b.ExportOutput(sup.output("stop_reason"), "stop_reason");
  b.ExportOutput(limiter.output("saturated"), "saturated");
  b.ExportOutput(sup.output("position_d"), "position_d");
  b.ExportOutput(servo.output("orientation_d"), "orientation_d");
  b.ExportOutput(sup.output("force_d"), "force_d");
  b.ExportOutput(servo.output("angles"), "angles");
  return b.Build("exploration_controller");
}

}  // namespace palpate
