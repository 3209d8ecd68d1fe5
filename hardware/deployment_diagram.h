#pragma once
// BuildDeploymentDiagram: puts a controller subdiagram (MakeExplorationController's, or any diagram with the same
// ports) between the device blocks, unchanged, as the hardware-clock executor runs it:
//
//   ArmDeviceSource "arm" --encoders-------------------> +------------+ --torque--> ArmTorqueSink "arm_command"
//   TactileDeviceSource "biotac" --frame---------------->| controller |
//                          +--> ForceEstimatorSystem --->|  (force)   | --(every other output)--> exported as is
//                          |    "force_estimator" force_P +------------+
//                          +--(force_P exported as "force_P": the executor's force-limit check reads it)
//
// The force estimator is added only if the controller has a force input (MakeExplorationController's "force":
// F_P, the ForceEstimator's estimate in the facet frame), exactly as the simulation diagram feeds it from the
// sensor's frames. The executor finds the device blocks in the diagram by type, so tests may build their own
// diagrams with them.

#include <memory>
#include <optional>
#include <string>

#include "systems/framework/diagram.h"
#include "systems/sensors/force_estimator.h"

namespace palpate {

struct DeploymentPorts {
  int num_joints = 7;
  std::string encoders = "encoders";  ///< controller input: [q; qdot], 2 num_joints
  std::string frame = "frame";        ///< controller input: BioTacFrame; empty if the controller takes none
  std::string torque = "torque";      ///< controller output: num_joints torques
  std::string force = "force";        ///< controller input fed by a ForceEstimatorSystem, if the controller has it
  double frame_period = 0.01;         ///< the tactile device's frame period (the estimator's tare rate)
};

/// Throws std::out_of_range / std::logic_error (from the builder) naming the port if the controller lacks one or
/// its size or type differs.
/// estimator: required when the controller has the force input (throws std::invalid_argument otherwise).
std::unique_ptr<Diagram> BuildDeploymentDiagram(std::unique_ptr<Diagram> controller,
                                                const DeploymentPorts& ports = DeploymentPorts{},
                                                const std::optional<ForceEstimatorConfig>& estimator = std::nullopt);

}  // namespace palpate
