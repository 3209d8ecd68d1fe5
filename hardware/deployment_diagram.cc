#include "hardware/deployment_diagram.h"

#include <stdexcept>
#include "hardware/arm_device_source.h"
#include "hardware/arm_torque_sink.h"
#include "hardware/tactile_device_source.h"

#include "systems/framework/diagram_builder.h"
#include "systems/sensors/force_estimator_system.h"

namespace palpate {

std::unique_ptr<Diagram> BuildDeploymentDiagram(std::unique_ptr<Diagram> controller, const DeploymentPorts& ports,
                                                const std::optional<ForceEstimatorConfig>& estimator) {
  DiagramBuilder b;
  auto& arm = b.AddSystem<ArmDeviceSource>("arm", ports.num_joints);
  auto& sink = b.AddSystem<ArmTorqueSink>("arm_command", ports.num_joints);
  Diagram& ctrl = b.AddSystem(std::move(controller), "controller");
  b.Connect(arm.output("encoders"), ctrl.input(ports.encoders));
  bool has_force_input = false;
  for (int i = 0; i < ctrl.num_input_ports(); ++i)
    has_force_input = has_force_input || (!ports.force.empty() && ctrl.input_description(i).name == ports.force);
  if (!ports.frame.empty()) {
    auto& biotac = b.AddSystem<TactileDeviceSource>("biotac");
    b.Connect(biotac.output("frame"), ctrl.input(ports.frame));
    if (has_force_input) {
      if (!estimator)
        throw std::invalid_argument("BuildDeploymentDiagram: the controller has a '" + ports.force +
                                    "' input; pass a ForceEstimatorConfig (with the sensor's calibration) to feed it");
      auto& est = b.AddSystem<ForceEstimatorSystem>("force_estimator", *estimator, ports.frame_period);
      b.Connect(biotac.output("frame"), est.frame());
      b.Connect(est.force_P(), ctrl.input(ports.force));
      b.ExportOutput(est.force_P(), "force_P");
    }
  } else if (has_force_input) {
    throw std::invalid_argument("BuildDeploymentDiagram: the controller has a force input but no frame input");
  }
  b.Connect(ctrl.output(ports.torque), sink.input("torque"));
  for (int i = 0; i < ctrl.num_output_ports(); ++i) {
    const std::string& name = ctrl.output_description(i).name;
    if (name != ports.torque) b.ExportOutput(ctrl.output(i), name);
  }
  return b.Build("deployment");
}

}  // namespace palpate
