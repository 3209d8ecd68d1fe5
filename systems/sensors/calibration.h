#pragma once
// Fitting the force estimator's scales S on a recording with reference forces (the paper's force-plate
// calibration, FORCE EXTRACTION and Figure 4).

#include <Eigen/Core>

#include "systems/sensors/biotac_recording.h"
#include "systems/sensors/force_estimator.h"
#include "systems/sensors/recording_features.h"

namespace palpate {

/// Per-axis error of a calibration on one recording (frame B).
struct CalibrationErrors {
  Eigen::Vector3d rms_N = Eigen::Vector3d::Zero();    ///< RMS of F_est - F_ref (N)
  Eigen::Vector3d range_N = Eigen::Vector3d::Zero();  ///< max - min of F_ref over the frames used (N)
  Eigen::Vector3d percent = Eigen::Vector3d::Zero();  ///< 100 rms / range (NaN for an axis with no range)
  int frames = 0;
};

/// Least-squares fit of S in F = diag(S) N (E_rest - E): each axis separately, S_a = sum(r_a F_a) / sum(r_a^2) with
/// r = N (E_rest - E), over the frames after the tare (E_rest from the recording's own pre-contact frames,
/// RecordingRest). In the facet frame (the default; ForceCalibration explains why) r and F_ref are first expressed
/// in P. Rows whose reference force is not finite are skipped.
class ForceCalibrationFit {
 public:
  /// Throws std::invalid_argument naming the recording if it has no Fx_ref/Fy_ref/Fz_ref columns, too few frames,
  /// no electrode signal or no reference force along an axis (all reference forces 0), or a fitted S that is 0 or
  /// not finite.
  static ForceCalibration Fit(const BioTacRecording& rec, const ContactDetectionConfig& tare = {},
                              ForceCalibration::Frame frame = ForceCalibration::Frame::kFacet);
  /// Errors of calibration on rec (tared from its own pre-contact frames), per axis of the sensor frame B. Throws
  /// std::invalid_argument naming the recording if its reference force never changes (no load to evaluate).
  static CalibrationErrors Evaluate(const BioTacRecording& rec, const ForceCalibration& calibration,
                                    const ContactDetectionConfig& tare = {});
  /// Adds the PDC fusion (ForceCalibration::pdc_knee, pdc_scale) to a calibration whose S is fitted: the knee is the
  /// largest PDC rise above rest in `rigid` (presses on the rigid plate), the scale the least-squares fit of the
  /// normal force (z_P) the electrodes miss in `pad` (presses into a soft pad on the plate) against the PDC rise
  /// beyond the knee. Throws std::invalid_argument naming the recording if either has no reference forces, or the
  /// pad's PDC never rises beyond the knee.
  static ForceCalibration FitPdcFusion(ForceCalibration calibration, const BioTacRecording& rigid,
                                       const BioTacRecording& pad, const ContactDetectionConfig& tare = {});
};

}  // namespace palpate
