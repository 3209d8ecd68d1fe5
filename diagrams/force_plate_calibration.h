#pragma once
// The seed paper's force-plate calibration (FORCE EXTRACTION, Figure 4), simulated: the fingertip, with no arm, is
// pressed and slid by a prescribed motion over a rigid plate with its facet parallel to the plate; the BioTac model
// reports frames and the plate reports the true force. The result is a recording with reference forces, from which
// ForceCalibrationFit fits the estimator's scales S, as the paper did on its ATMI force plate.

#include <memory>
#include <string>

#include "plant/biotac_core_geometry.h"
#include "plant/skin_contact.h"
#include "systems/sensors/biotac_recording.h"
#include "systems/sensors/biotac_sensor_model.h"
#include "systems/sensors/force_estimator.h"

namespace palpate {

/// A press-and-slide motion: `cycles` presses to max_force_N (through the plate's depth), each with a tangential
/// slide of the skin along `slide_direction_P` (x_P, y_P components) up to slide_fraction of friction.
struct ForcePlateProtocol {
  double max_force_N = 12.0;
  int cycles = 3;
  double cycle_s = 4.0;
  double slide_fraction = 0.6;  ///< tangential force reached, as a fraction of mu N
  Eigen::Vector2d slide_direction_P{1.0, 0.0};
  double rest_s = 0.6;     ///< out of contact at the start (the tare)
  bool staircase = false;  ///< hold the depth in steps instead of a smooth press
  /// > 0: the plate is covered by a 25.4 mm pad of this Young's modulus (MPa), pressed in up to 25 mm; 0: the rigid
  /// aluminium plate. The soft pad's recording fits the estimator's PDC fusion (ForceCalibration::pdc_scale).
  double pad_modulus_MPa = 0.0;
  std::string name = "press-slide";
};

struct ForcePlateSetup {
  SkinMeshOptions mesh;
  SkinContactOptions contact;
  BioTacSensorModelConfig sensor;
};

/// Simulates the protocol and returns the recording (100 Hz frames, F_ref = force the fingertip applies to the plate
/// in the sensor frame B).
BioTacRecording SimulateForcePlate(const ForcePlateProtocol& protocol, const ForcePlateSetup& setup);

/// The recording CalibrateOnSimulatedForcePlate fits: the default protocol sliding along x_P, then along y_P.
BioTacRecording SimulateCalibrationRecording(const ForcePlateSetup& setup);

/// Fits S on the default protocol for this sensor (its seed fixes its resting values); what a user would do once
/// per sensor. Deterministic. By default the scales act in the facet frame P (ForceCalibration;
/// force_plate_calibration.cc says why and what it costs); Frame::kSensor gives the paper's sensor-frame scales.
ForceCalibration CalibrateOnSimulatedForcePlate(const ForcePlateSetup& setup,
                                                ForceCalibration::Frame frame = ForceCalibration::Frame::kFacet);
/// The same fitted on `recording`, which must be SimulateCalibrationRecording(setup) (simulated once, it also feeds
/// AddPdcFusion below).
ForceCalibration CalibrateOnSimulatedForcePlate(const ForcePlateSetup& setup, const BioTacRecording& recording,
                                                ForceCalibration::Frame frame);

/// Adds the PDC fusion to a calibration fitted on the rigid plate (ForceCalibration::pdc_knee, pdc_scale): the knee
/// is the largest PDC rise of the rigid plate's recording (SimulateCalibrationRecording), the scale the least-squares
/// fit of the normal force the electrodes miss, against the PDC rise beyond the knee, on presses (no slide) into a
/// pad of pad_modulus_MPa. The default, 0.1 MPa (about 40 Shore 00, none of the paper's five), is a pad about as soft
/// as the softest object expected: the electrodes' shortfall grows faster than linearly with the PDC rise, so a
/// stiffer pad's line under-corrects the softest samples. Measured on tests/integration/pose_grid_test.cc's grid
/// (true / estimated normal force at hold): with a 0.2 MPa pad 1.17-1.19 on neoprene and 30A, 1.13-1.15 on 50 00
/// and 1.26-1.27 on 30 00; with 0.1 MPa 1.14-1.17, 1.12-1.15, 1.06-1.07 and 1.17-1.18; aluminium 1.02-1.08 either
/// way (its PDC stays below the knee).
ForceCalibration AddPdcFusion(const ForcePlateSetup& setup, ForceCalibration calibration, double pad_modulus_MPa = 0.1);
/// The same with the rigid plate's recording already simulated (SimulateCalibrationRecording(setup)).
ForceCalibration AddPdcFusion(const ForcePlateSetup& setup, ForceCalibration calibration,
                              const BioTacRecording& rigid_recording, double pad_modulus_MPa = 0.1);

}  // namespace palpate
