#include "diagrams/force_plate_calibration.h"

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include "plant/compliant_object.h"
#include "plant/materials.h"
#include "systems/sensors/calibration.h"

namespace palpate {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Facet normal z_P = (0.5, 0, -0.866) in B turned onto -z_W: R_WB = Ry(30 deg).
Eigen::Matrix3d FacetDownRotation() { return Eigen::AngleAxisd(kPi / 6.0, Eigen::Vector3d::UnitY()).matrix(); }

// The pose of B that puts the facet's outer skin `depth` below the plate's surface z = 0, shifted tangentially.
Eigen::Isometry3d PoseAtDepth(double depth, double layer) {
  const Eigen::Vector3d p_BP(3.031e-3, 0.0, -3.330e-3);
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.linear() = FacetDownRotation();
  const Eigen::Vector3d p_P = X_WB.linear() * p_BP;
  X_WB.translation() = Eigen::Vector3d(-p_P.x(), -p_P.y(), -depth + layer - p_P.z());
  return X_WB;
}

}  // namespace

BioTacRecording SimulateForcePlate(const ForcePlateProtocol& protocol, const ForcePlateSetup& setup) {
  BioTacCoreGeometry core;
  auto mesh = core.MakeSkinMesh(setup.mesh);
  SkinContact contact(mesh, setup.contact);
  std::unique_ptr<CompliantObject> plate_ptr;
  if (protocol.pad_modulus_MPa > 0) {
    plate_ptr = std::make_unique<CompliantSlab>(MaterialFromModulus(protocol.pad_modulus_MPa, "calibration pad"));
  } else {
    plate_ptr = std::make_unique<AluminumPlate>();
  }
  const CompliantObject& plate = *plate_ptr;
  const double max_depth = protocol.pad_modulus_MPa > 0 ? 25.0e-3 : 3.0e-3;
  SkinState skin;
  skin.Resize(mesh);
  SkinContactResult result;
  auto ws = contact.MakeWorkspace();
  BioTacSensorModel sensor(setup.sensor, mesh);
  const double layer = core.layer_thickness();
  const double mu = plate.material().friction_dynamic;

  // Depth for a given normal force. The quasi-static contact force is monotone and smooth in depth, so a
  // bracketed secant search (Illinois' regula falsi, Dowell & Jarratt 1971) started at the previous frame's depth
  // lands within 1e-7 N in 3-6 evaluations; 45 bisections of [0, max_depth] took 45. The bracket [lo, hi] only
  // shrinks, so the search cannot leave it, and it ends by bisection's bound if the secant stalls.
  auto force_at = [&](double depth) {
    contact.Evaluate(PoseAtDepth(depth, layer), Vector6d::Zero(), plate, Eigen::Vector3d::Zero(), &ws, &skin, &result);
    return result.normal_force;
  };
  double depth_prev = 0.0;
  const double force_max = force_at(max_depth);  // evaluated once: the search's upper end
  auto depth_for = [&](double force) {
    constexpr double kForceTol = 1e-7;   // N
    constexpr double kDepthTol = 1e-13;  // m
    double lo = 0.0, f_lo = -force;      // no contact at depth 0
    double hi = max_depth, f_hi = force_max - force;
    if (!(f_hi > 0.0)) return max_depth;  // beyond the protocol's range: pressed to its limit
    // First trial: the previous depth (frames are 10 ms apart), else the middle.
    double x = depth_prev > lo && depth_prev < hi ? depth_prev : 0.5 * (lo + hi);
    int side = 0;
    for (int i = 0; i < 100; ++i) {
      const double f = force_at(x) - force;
      if (std::abs(f) <= kForceTol) return x;
      if (f < 0.0) {
        lo = x, f_lo = f;
        if (side == -1) f_hi *= 0.5;  // Illinois: the same end twice, halve the other's weight
        side = -1;
      } else {
        hi = x, f_hi = f;
        if (side == 1) f_lo *= 0.5;
        side = 1;
      }
      if (hi - lo <= kDepthTol) break;
      x = lo - f_lo * (hi - lo) / (f_hi - f_lo);
      if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
    }
    return 0.5 * (lo + hi);
  };
  const Eigen::Matrix3d R_WB = FacetDownRotation();
  const Eigen::Vector3d x_P_W = R_WB * Eigen::Vector3d(0, 1, 0);        // x_P = y_B
  const Eigen::Vector3d y_P_W = R_WB * Eigen::Vector3d(0.866, 0, 0.5);  // y_P
  Eigen::Vector2d dir = protocol.slide_direction_P.normalized();
  const Eigen::Vector3d slide_W = dir.x() * x_P_W + dir.y() * y_P_W;

  BioTacRecording rec;
  rec.has_force_ref = true;
  rec.source = "simulated force plate: " + protocol.name;
  const double dt = 0.01;
  const int frames = static_cast<int>(std::round((protocol.rest_s + protocol.cycles * protocol.cycle_s) / dt));
  for (int f = 0; f < frames; ++f) {
    const double t = f * dt;
    double force = 0.0, slide = 0.0;
    if (t >= protocol.rest_s) {
      const double phase = std::fmod(t - protocol.rest_s, protocol.cycle_s) / protocol.cycle_s;  // 0..1
      double shape = 0.5 - 0.5 * std::cos(2 * kPi * phase);
      if (protocol.staircase) shape = std::floor(shape * 5.0 + 0.5) / 5.0;
      const int cycle = static_cast<int>((t - protocol.rest_s) / protocol.cycle_s);
      force = protocol.max_force_N * shape * (0.6 + 0.4 * ((cycle % 3) / 2.0));
      slide = std::sin(4 * kPi * phase) * protocol.slide_fraction;  // back and forth within each press
    }
    const double depth = force > 0.02 ? depth_for(force) : -1e-3;
    if (force > 0.02) depth_prev = depth;
    const Eigen::Isometry3d X_WB = PoseAtDepth(depth, layer);
    // Prescribed skin shear: the tangential force is k_t |xi| (below friction by slide_fraction).
    const double N = force > 0.02 ? force_at(depth) : 0.0;
    const Eigen::Vector3d xi_W = slide_W * (slide * mu * N / setup.contact.shear_stiffness);
    const Eigen::Vector3d xi_B = X_WB.linear().transpose() * xi_W;
    contact.Evaluate(X_WB, Vector6d::Zero(), plate, xi_B, &ws, &skin, &result);
    for (int k = 0; k < 22; ++k) sensor.SamplePressure(t + k * dt / 22.0, skin);
    BioTacFrame frame;
    sensor.MakeFrame(t, skin, &frame);
    BioTacRecordingRow row = BioTacRecordingRow::FromFrame(frame);
    row.t = t;
    // The plate reads the force the fingertip applies to it: minus the force on the BioTac, in B.
    row.F_ref = -(X_WB.linear().transpose() * result.F_B_W.tail<3>());
    rec.rows.push_back(row);
  }
  return rec;
}

BioTacRecording SimulateCalibrationRecording(const ForcePlateSetup& setup) {
  // Slides along x_P load y_B, slides along y_P load x_B: one recording of both motions, fitted at once.
  ForcePlateProtocol protocol;
  BioTacRecording rec = SimulateForcePlate(protocol, setup);
  protocol.slide_direction_P = Eigen::Vector2d(0.0, 1.0);
  protocol.rest_s = 0.0;
  const BioTacRecording second = SimulateForcePlate(protocol, setup);
  const double t0 = rec.rows.back().t + 0.01;
  for (BioTacRecordingRow row : second.rows) {
    row.t += t0;
    rec.rows.push_back(row);
  }
  return rec;
}

// Why the scales are fitted in the facet frame P (ForceCalibration): along the long axis x_B the plate force is
// 0.5 F_n + 0.866 F_t,axial. The normal share is seen by the facet electrodes (normal n_x = 0.5); the axial drag of
// the skin by E17-E19, E2-E6, E12-E16, whose normals have no x component, so N (E_rest - E) puts it along z_B, never
// x_B. With the paper's sensor-frame scales the x_B error was 12.7% of the range on the evaluation motion of
// force_plate_calibration_test.cc, about what an ideal normal sensor blind to axial drag gives (12.3%). In P the
// normal force (z_P) and the two tangential ones (x_P, y_P) each get a scale; together with a stronger shear
// response of the sensor model (BioTacSensorModelConfig::shear_gap_gain, shear_spread) and an asperity load share
// linear in the gap closure (the facet drops grew as F^1.5 below 3 N), x_B went to 7.6%.
// What it costs: the envelopment drops of E17/E2/E12 under a pure normal press (their normals lean 30 degrees or
// more from z_P) read through the larger axial scale S_y as a tangential force along -y_P: F_P.y = -0.57 N at 8 N on
// aluminium, -1.28 N on polyurethane 30 00 (with sensor-frame scales -0.01 and -0.19 N). A controller that servoes
// F_P.y to zero pushes the fingertip that much toward the tip. The paper's linear estimator cannot both see the
// axial drag and ignore the envelopment: they load the same electrodes.
ForceCalibration CalibrateOnSimulatedForcePlate(const ForcePlateSetup& setup, ForceCalibration::Frame frame) {
  return CalibrateOnSimulatedForcePlate(setup, SimulateCalibrationRecording(setup), frame);
}

ForceCalibration CalibrateOnSimulatedForcePlate(const ForcePlateSetup& setup, const BioTacRecording& recording,
                                                ForceCalibration::Frame frame) {
  ForceCalibration cal = ForceCalibrationFit::Fit(recording, {}, frame);
  cal.fitted_from =
      "simulated force plate (diagrams/force_plate_calibration.cc), sensor seed " + std::to_string(setup.sensor.seed);
  cal.notes = "press-slide along x_P and along y_P, 3 cycles each to 7.2-12 N, slides to 0.6 mu N";
  return cal;
}

ForceCalibration AddPdcFusion(const ForcePlateSetup& setup, ForceCalibration calibration, double pad_modulus_MPa) {
  return AddPdcFusion(setup, std::move(calibration), SimulateCalibrationRecording(setup), pad_modulus_MPa);
}

ForceCalibration AddPdcFusion(const ForcePlateSetup& setup, ForceCalibration calibration,
                              const BioTacRecording& rigid_recording, double pad_modulus_MPa) {
  if (!(pad_modulus_MPa > 0)) {
    throw std::invalid_argument("AddPdcFusion: pad_modulus_MPa = " + std::to_string(pad_modulus_MPa) + " must be > 0");
  }
  ForcePlateProtocol pad;
  pad.pad_modulus_MPa = pad_modulus_MPa;
  pad.slide_fraction = 0.0;  // presses only
  pad.max_force_N = 16.0;
  pad.name = "soft pad";
  calibration = ForceCalibrationFit::FitPdcFusion(calibration, rigid_recording, SimulateForcePlate(pad, setup));
  calibration.notes += (calibration.notes.empty() ? "" : "; ") +
                       std::string("PDC fusion: knee from the rigid plate, scale from presses into a ") +
                       std::to_string(pad_modulus_MPa) + " MPa pad";
  return calibration;
}

}  // namespace palpate
