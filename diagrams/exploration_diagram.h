#pragma once
// The exploration diagram of the seed paper's experiment (docs/architecture.md, "Data flow"), built from a Scenario:
//
//   WamBioTacPlant --skin_state--> BioTacSensor --frame--> ForceEstimatorSystem --force_P--+
//        ^   |                          |                                                  v
//        |   +--encoders----------------+-------------------------> controller (MakeExplorationController)
//        +------------------------------------------ torque -----------------------------------+
//   plus an ExplorationTrace recording everything at 100 Hz.
//
// The controller subdiagram ("controller") is exactly what hardware/ deploys: it sees the robot only through a
// DhRobotModel built from the same WamConfig (drive-side angles taken as link angles), never the plant. The object's
// pose comes from the scenario's tilt and offset and is not given to the controller: the supervisor reaches an
// approach pose above the nominal table height and then finds the surface by touch.

#include <memory>
#include <string>

#include <Eigen/Geometry>

#include "diagrams/exploration_trace.h"
#include "diagrams/scenario.h"
#include "plant/compliant_object.h"
#include "plant/wam_biotac_plant.h"
#include "systems/framework/diagram.h"
#include "systems/sensors/biotac_sensor.h"
#include "systems/sensors/force_estimator.h"
#include "systems/sensors/force_estimator_system.h"

namespace palpate {

class ExplorationSupervisor;

/// The nominal pressing pose of the facet (WamPressingFacetPose) and the object's surface under it.
struct ExplorationGeometry {
  Eigen::Isometry3d X_WP_nominal;   ///< the facet where the paper's pose puts it
  Eigen::Isometry3d X_WO;           ///< the object's frame: origin on its surface, z_O its outward normal
  Eigen::Isometry3d X_WP_approach;  ///< the a priori approach pose given to the supervisor
};
ExplorationGeometry MakeExplorationGeometry(const Scenario& s);
/// The robot of the scenario: the built-in WAM (DefaultWamConfig) when field robot is empty, else that URDF and its
/// drive file (LoadUrdfRobot; a bad file throws std::invalid_argument naming the file and element). The plant and
/// the controller's model are both built from it.
WamConfig ScenarioRobot(const Scenario& s);

/// The object of the scenario at pose X_WO. Throws std::invalid_argument naming the field on a bad value.
std::shared_ptr<CompliantObject> MakeObject(const Scenario& s, const Eigen::Isometry3d& X_WO);
/// The material of the scenario (a named one, or a rubber of modulus_MPa).
Material ScenarioMaterial(const Scenario& s);

/// The controller configuration of the scenario (the gains tuned for the simulated WAM, documented in the .cc).
ExplorationControllerConfig MakeControllerConfig(const Scenario& s, const ExplorationGeometry& g);

/// The sensor's calibration (fitted once per sensor seed on the simulated force plate, cached per process).
ForceCalibration SensorCalibration(const Scenario& s);

struct ExplorationDiagram {
  std::unique_ptr<Diagram> diagram;
  const WamBioTacPlant* plant = nullptr;
  const BioTacSensor* sensor = nullptr;
  const ForceEstimatorSystem* estimator = nullptr;
  const Diagram* controller = nullptr;
  /// The controller's supervisor (its phase and events, for a simulator monitor).
  const ExplorationSupervisor* supervisor = nullptr;
  const ExplorationTrace* trace = nullptr;
  std::shared_ptr<const RobotModel> robot_model;
  ExplorationGeometry geometry;
  ForceCalibration calibration;
  /// How long to simulate at most: the scenario's duration_s, or (automatic, duration_s 0) a limit from the
  /// supervisor's phases; the automatic run ends at the end of the hold (AdvancePress).
  double duration_s = 0;
};

/// Builds the diagram; trace_csv empty: the trace stays in memory.
ExplorationDiagram BuildExplorationDiagram(const Scenario& s, const std::string& trace_csv = "");

/// The controller subdiagram alone, for the hardware executor: the same function the exploration diagram uses.
std::unique_ptr<Diagram> BuildControllerForDeployment(const Scenario& s, std::shared_ptr<const RobotModel>* model);

}  // namespace palpate
