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

  const int enc = b.ExportInput(sup.encoders_port(), "encoders");
  b.ConnectToExportedInput(enc, servo.encoders_port());
  b.ConnectToExportedInput(enc, osc.encoders_port());
  b.ConnectToExportedInput(enc, force.encoders_port());
  const int frame = b.ExportInput(sup.frame_port(), "frame");
  b.ConnectToExportedInput(frame, servo.frame_port());
  const int f = b.ExportInput(sup.force_port(), "force");
  b.ConnectToExportedInput(f, force.force_port());

  b.Connect(sup.orientation_d_port(), servo.orientation_ref_port());
  b.Connect(sup.omega_d_port(), servo.omega_d_port());
  b.Connect(sup.servo_enable_port(), servo.enable_port());
  b.Connect(sup.position_d_port(), osc.position_d_port());
  b.Connect(sup.velocity_d_port(), osc.velocity_d_port());
  b.Connect(servo.orientation_d_port(), osc.orientation_d_port());
  b.Connect(sup.omega_d_port(), osc.omega_d_port());
  b.Connect(sup.compliant_axis_port(), osc.compliant_axis_port());
  b.Connect(sup.force_d_port(), force.force_d_port());
  b.Connect(sup.force_enable_port(), force.enable_port());
  b.Connect(osc.tau_port(), limiter.tau_p_port());
  b.Connect(force.tau_port(), limiter.tau_f_port());

  b.ExportOutput(limiter.torque_port(), "torque");
  b.ExportOutput(sup.phase_port(), "phase");
  b.ExportOutput(sup.stop_reason_port(), "stop_reason");
  b.ExportOutput(limiter.saturated_port(), "saturated");
  b.ExportOutput(sup.position_d_port(), "position_d");
  b.ExportOutput(servo.orientation_d_port(), "orientation_d");
  b.ExportOutput(sup.force_d_port(), "force_d");
  b.ExportOutput(servo.angles_port(), "angles");
  return b.Build("exploration_controller");
}

ExplorationControllerPorts::ExplorationControllerPorts(const System& controller)
    : encoders(controller.input("encoders")),
      frame(controller.input("frame")),
      force(controller.input("force")),
      torque(controller.output("torque")),
      phase(controller.output("phase")),
      stop_reason(controller.output("stop_reason")),
      saturated(controller.output("saturated")),
      position_d(controller.output("position_d")),
      orientation_d(controller.output("orientation_d")),
      force_d(controller.output("force_d")),
      angles(controller.output("angles")) {}

}  // namespace palpate
