#include "diagrams/exploration_diagram.h"

#include <cmath>
#include <future>
#include <map>
#include <mutex>
#include <stdexcept>
#include <tuple>

#include <fmt/format.h>

#include "diagrams/force_plate_calibration.h"
#include "diagrams/object_spec.h"
#include "plant/materials.h"
#include "plant/plant_biotac_sensor.h"
#include "plant/wam_multibody.h"
#include "systems/framework/diagram_builder.h"
#include "systems/robot/dh_robot_model.h"
#include "systems/robot/urdf_robot_description.h"
#include "systems/robot/wam_parameters.h"

namespace palpate {
namespace {
constexpr double kDeg = M_PI / 180.0;
// The undeformed skin lies this far outside the core's facet (the 1.6 mm skin-and-fluid layer).
constexpr double kSkinLayer = 1.6e-3;
}  // namespace

ExplorationGeometry MakeExplorationGeometry(const Scenario& s) {
  ExplorationGeometry g;
  g.X_WP_nominal = WamPressingFacetPose();
  const Eigen::Vector3d p = g.X_WP_nominal.translation();
  // The object's surface: surface_gap below the undeformed skin, turned by A about x_W then B about y_W (about the
  // point under the facet), then moved by the offset in the horizontal plane.
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(s.tilt_deg[1] * kDeg, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(s.tilt_deg[0] * kDeg, Eigen::Vector3d::UnitX()))
                                .matrix();
  g.X_WO = Eigen::Isometry3d::Identity();
  g.X_WO.linear() = R;
  g.X_WO.translation() = Eigen::Vector3d(p.x() + s.offset_mm[0] * 1e-3, p.y() + s.offset_mm[1] * 1e-3,
                                         p.z() - kSkinLayer - s.surface_gap_mm * 1e-3);
  // The approach pose: 10 mm above the nominal pose, facet facing straight down. The arm sags under gravity by
  // about 8 mm there (the cable springs; the encoders cannot see it), so the true gap at the end of the reach is
  // about 10 + surface_gap - 8 mm, plus or minus what tilts and offsets change under the facet.
  g.X_WP_approach = g.X_WP_nominal;
  g.X_WP_approach.translation().z() += 10e-3;
  return g;
}

Material ScenarioMaterial(const Scenario& s) {
  if (s.modulus_MPa > 0) return MaterialFromModulus(s.modulus_MPa, fmt::format("E={}MPa", s.modulus_MPa));
  return MaterialByName(s.material);
}

std::shared_ptr<CompliantObject> MakeObject(const Scenario& s, const Eigen::Isometry3d& X_WO) {
  ValidateScenario(s);
  const Material m = ScenarioMaterial(s);
  const std::string& o = s.object;
  const double thickness = s.thickness_mm * 1e-3;
  if (o == "slab") {
    if (m.name == "aluminum") return std::make_shared<AluminumPlate>(X_WO, thickness);
    return std::make_shared<CompliantSlab>(m, X_WO, thickness);
  }
  // The whole text is parsed (a radius followed by anything else is refused, never read as the radius alone).
  const ObjectSpec spec = ParseObjectSpec(o, "field 'object'");
  const double r = spec.radius_mm * 1e-3;
  if (spec.shape == ObjectSpec::Shape::kSphere || spec.shape == ObjectSpec::Shape::kCylinder) {
    Eigen::Isometry3d X = X_WO;  // the centre (or axis) lies one radius below the surface point
    X.translation() -= X_WO.linear().col(2) * r;
    if (spec.shape == ObjectSpec::Shape::kSphere) return std::make_shared<CompliantSphere>(m, r, X);
    return std::make_shared<CompliantCylinder>(m, r, X);
  }
  return std::make_shared<SlabWithBuriedLump>(m, r, spec.depth_mm * 1e-3, Eigen::Vector2d::Zero(), X_WO);
}

ExplorationControllerConfig MakeControllerConfig(const Scenario& s, const ExplorationGeometry& g) {
  ExplorationControllerConfig c;
  c.rate_hz = s.control_rate_hz;
  c.supervisor.approach_pose = g.X_WP_approach;
  c.supervisor.target_force_N = s.target_force_N;
  c.supervisor.force_rate_N_per_s = s.force_rate_N_per_s;
  c.supervisor.hold_duration_s = s.hold_s;
  c.supervisor.reach_duration_s = s.reach_duration_s;
  c.supervisor.approach_speed = s.approach_speed_mm_per_s / 1000.0;
  c.servo.pitch_step = s.servo_step_deg * kDeg;
  c.servo.roll_step = s.servo_step_deg * kDeg;
  c.servo.deadband_counts = s.servo_deadband_counts;
  c.servo.adapt_step = s.servo_adapt_step;
  c.supervisor.align_imbalance = s.align_imbalance;
  c.supervisor.align_max_wait_s = s.align_max_wait_s;
  c.force.K_I = Eigen::Vector3d::Constant(s.force_ki);
  c.force.window_s = s.force_window_s;
  return c;
}

ForceCalibration SensorCalibration(const Scenario& s) {
  // Thread-safe (presses run in parallel, diagrams/sweep.cc): the map is guarded by the mutex, but each calibration
  // runs outside it, so sensors of different seeds calibrate concurrently and a seed is calibrated once (later
  // callers wait on its future).
  static std::mutex mutex;
  static std::map<std::tuple<std::uint64_t, int, std::string, bool>, std::shared_future<ForceCalibration>> cache;
  const auto key = std::make_tuple(s.seed, s.patches, s.estimator_frame, s.estimator_pdc_fusion);
  std::promise<ForceCalibration> promise;
  std::shared_future<ForceCalibration> future;
  {
    std::lock_guard<std::mutex> lock(mutex);
    auto it = cache.find(key);
    if (it != cache.end()) {
      future = it->second;
    } else {
      cache.emplace(key, promise.get_future().share());
    }
  }
  if (future.valid()) return future.get();
  try {
    ForcePlateSetup setup;
    setup.sensor.seed = s.seed;
    setup.mesh.num_patches = s.patches;
    // The rigid plate's recording is simulated once: the scales and the fusion's knee both come from it.
    const BioTacRecording rigid = SimulateCalibrationRecording(setup);
    ForceCalibration cal = CalibrateOnSimulatedForcePlate(
        setup, rigid, s.estimator_frame == "P" ? ForceCalibration::Frame::kFacet : ForceCalibration::Frame::kSensor);
    if (s.estimator_pdc_fusion) cal = AddPdcFusion(setup, cal, rigid);
    promise.set_value(cal);
    return cal;
  } catch (...) {
    // Waiting callers see the error; the next caller tries again.
    promise.set_exception(std::current_exception());
    std::lock_guard<std::mutex> lock(mutex);
    cache.erase(key);
    throw;
  }
}

WamConfig ScenarioRobot(const Scenario& s) { return s.robot.empty() ? DefaultWamConfig() : LoadUrdfRobot(s.robot); }

std::unique_ptr<Diagram> BuildControllerForDeployment(const Scenario& s, std::shared_ptr<const RobotModel>* model) {
  auto robot = std::make_shared<DhRobotModel>(ScenarioRobot(s));
  if (model) *model = robot;
  return MakeExplorationController(MakeControllerConfig(s, MakeExplorationGeometry(s)), robot);
}

ExplorationDiagram BuildExplorationDiagram(const Scenario& s, const std::string& trace_csv) {
  ValidateScenario(s);
  ExplorationDiagram e;
  e.geometry = MakeExplorationGeometry(s);
  e.calibration = SensorCalibration(s);

  WamBioTacPlantConfig plant_config;
  plant_config.arm = ScenarioRobot(s);
  plant_config.object = MakeObject(s, e.geometry.X_WO);
  plant_config.mesh.num_patches = s.patches;
  plant_config.dynamics_patches = s.dynamics_patches;
  plant_config.multibody.dynamics = ParseWamDynamics(s.plant, "field 'plant'");
  // Start about 4 cm above the nominal pose: the reach brings the facet to the approach pose.
  plant_config.q0 = WamPressingPose();
  plant_config.q0[1] -= 0.04;
  plant_config.q0[3] -= 0.06;

  DiagramBuilder b;
  auto& plant = b.AddSystem<WamBioTacPlant>("plant", plant_config);
  BioTacSensorModelConfig sensor_config;
  sensor_config.seed = s.seed;
  // The sensor samples PAC from the plant's fluid pressure (interpolated between knots at the controller's ticks,
  // Scenario::pac_knot_rate_hz) and reads the fine skin state only at its frames.
  auto& sensor = AddPlantBioTacSensor(b, plant, sensor_config, s.pac_knot_rate_hz);
  ForceEstimatorConfig estimator_config;
  estimator_config.calibration = e.calibration;
  auto& estimator = b.AddSystem<ForceEstimatorSystem>("force_estimator", estimator_config);
  std::shared_ptr<const RobotModel> robot;
  auto& controller = b.AddSystem(BuildControllerForDeployment(s, &robot), "controller");
  e.robot_model = robot;
  ExplorationTraceOptions trace_options;
  trace_options.rate_hz = s.trace_rate_hz;
  trace_options.csv_path = trace_csv;
  auto& trace = b.AddSystem<ExplorationTrace>("trace", trace_options, robot);

  const ExplorationControllerPorts ctrl(controller);
  b.Connect(sensor.frame_port(), estimator.frame_port());
  b.Connect(sensor.frame_port(), ctrl.frame);
  b.Connect(estimator.force_P_port(), ctrl.force);
  b.Connect(plant.encoders_port(), ctrl.encoders);
  b.Connect(ctrl.torque, plant.torque_port());

  // The contact normal (truth) for the trace's tilt error, from the plant's contact summary.
  class ContactNormal final : public LeafSystem {
   public:
    ContactNormal() {
      contact_ = DeclareAbstractInputPort<SkinContactResult>("contact");
      normal_ = DeclareVectorOutputPort(
          "normal_W", 3, [this](const LeafContext& c, VectorRef y) { y = EvalInput(c, contact_).contact_normal_W; },
          Dependencies::AllInputs());
    }
    AbstractInputPort<SkinContactResult> contact_;
    VectorOutputPort normal_;
  };
  auto& normal = b.AddSystem<ContactNormal>("contact_normal");
  b.Connect(plant.contact_port(), normal.contact_);
  // The trace's inputs, by name.
  b.Connect(sensor.frame_port(), trace.input("frame"));
  b.Connect(plant.encoders_port(), trace.input("encoders"));
  b.Connect(estimator.force_P_port(), trace.input("force_P_est"));
  b.Connect(estimator.force_B_port(), trace.input("force_B_est"));
  b.Connect(ctrl.phase, trace.input("phase"));
  b.Connect(ctrl.stop_reason, trace.input("stop_reason"));
  b.Connect(ctrl.force_d, trace.input("force_d"));
  b.Connect(ctrl.angles, trace.input("servo_angles"));
  b.Connect(plant.contact_wrench_B_port(), trace.input("contact_wrench_B"));
  b.Connect(plant.object_indentation_port(), trace.input("object_indentation"));
  b.Connect(normal.normal_, trace.input("contact_normal_W"));
  b.Connect(plant.biotac_pose_port(), trace.input("biotac_pose"));

  e.plant = &plant;
  e.supervisor = &static_cast<const ExplorationSupervisor&>(controller.GetSubsystemByName("supervisor"));
  e.sensor = &sensor;
  e.estimator = &estimator;
  e.controller = &controller;
  e.trace = &trace;
  e.diagram = b.Build("exploration");
  // Automatic (duration_s = 0): RunPress stops at the end of the hold; this is only the limit, and it allows the
  // whole press the scenario asks for: reach + approach (gap + the approach pose's 10 mm, at the approach speed;
  // the arm's sag is the margin for tilts and offsets) + ramp + the supervisor's whole align-wait budget + 2 s +
  // hold. Without the wait budget a press that paused to align would lose the end of its hold.
  const double approach = (s.surface_gap_mm + 10.0) * 1e-3 / (s.approach_speed_mm_per_s / 1000.0);
  e.duration_s = s.duration_s > 0 ? s.duration_s
                                  : s.reach_duration_s + approach + s.target_force_N / s.force_rate_N_per_s +
                                        s.align_max_wait_s + 2.0 + s.hold_s;
  return e;
}

}  // namespace palpate
