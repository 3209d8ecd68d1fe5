#pragma once
// MakeExplorationController: the controller subdiagram of the exploration (docs/architecture.md, "Data flow"), the one
// that runs unchanged under the simulator and on the hardware executor.
//
//   encoders (q; qdot, 14) --+--> ExplorationSupervisor --(pose, twist, force_d, enables, axis)--+
//   frame (BioTacFrame) -----+--> OrientationServo ----(orientation_d)-----------------------------+
//   force (3, F_P: fingertip on object, in the facet frame P) --> supervisor, ForceController       |
//                                   OperationalSpaceController (eqs 1-4) --tau_p--+                |
//                                   ForceController (eq 5)            --tau_f--+--> TorqueLimiter --> torque (7)
//   outputs: torque, phase, stop_reason, saturated (7), and for logs position_d, orientation_d, force_d, angles.
// Every block is discrete at its rate with outputs computed from state, so the subdiagram has no direct
// feedthrough from its inputs to "torque" (the limiter sums held torques); each block sees the others' outputs of
// the previous tick (2 ms at 500 Hz), as on the real loop. At t = 0 they read the others' initial outputs: the
// supervisor and the servo start with a zero quaternion, which the OSC reads as "no pose yet, hold the measured one".
// The force input is the ForceEstimator's F_P (systems/sensors/force_estimator.h, ForceEstimate::F_P), which is a
// plain class, not a block: the diagram that owns the sensor feeds it here.

#include <memory>

#include "systems/controllers/exploration_supervisor.h"
#include "systems/controllers/force_controller.h"
#include "systems/controllers/operational_space_controller.h"
#include "systems/controllers/orientation_servo.h"
#include "systems/controllers/torque_limiter.h"
#include "systems/framework/diagram.h"
#include "systems/robot/robot_model.h"

namespace palpate {

struct ExplorationControllerConfig {
  ExplorationSupervisorConfig supervisor;
  OrientationServoConfig servo;
  OperationalSpaceControllerConfig osc;
  ForceControllerConfig force;
  Vector7d torque_limits = WamContinuousTorques();
  /// Sets every block's rate_hz (default 500 Hz); 0 leaves each block's own.
  double rate_hz = 500.0;
};

/// Builds the subdiagram above. Throws std::invalid_argument from the blocks on a bad configuration or a model
/// that lacks the blocks' frames. The model is shared by the blocks (see RobotModelAccess).
std::unique_ptr<Diagram> MakeExplorationController(const ExplorationControllerConfig& config,
                                                   std::shared_ptr<const RobotModel> model);

/// The ports of a subdiagram made by MakeExplorationController, looked up by name once (a diagram's ports are
/// named, not typed: it is built from data). Throws std::out_of_range naming a missing port.
struct ExplorationControllerPorts {
  explicit ExplorationControllerPorts(const System& controller);
  InputPort encoders, frame, force;
  OutputPort torque, phase, stop_reason, saturated, position_d, orientation_d, force_d, angles;
};

}  // namespace palpate
