#pragma once
// A BioTac recording (CSV) -> the samples of one press, for the features and the compliance index.

#include <vector>

#include "systems/perception/press_features.h"
#include "systems/sensors/biotac_recording.h"

namespace palpate {

/// Samples of a recording: time, PDC and electrodes; no force estimate (NaN), no encoders (NaN), phase unknown
/// (-1), so ComputePressFeatures gives only the PDC/E17 features: no compliance index, the recording compliance
/// index instead (compliance_index.h).
///
/// use_trace_columns: a trace.csv of `palpate press` is also a recording with extra columns; with this flag its
/// measured (not ground-truth) extras are read when present: F_est_Pz (N), indentation_encoder_mm and phase. The
/// reference force columns (Fx_ref..: truth) are never used. Throws std::runtime_error naming the file, line and
/// column if an extra value is not a number.
std::vector<PressSample> PressSamplesFromRecording(const BioTacRecording& rec, bool use_trace_columns = false);

/// The force a press's trace held, for its features' bands: the largest desired force of its F_des_Pz column
/// (the press ramps F_des to its target and holds it there; the column keeps five decimals, so a target given
/// with five or fewer reads back exactly). NaN if the recording has no F_des_Pz column or no finite value > 0 in
/// it. Throws std::runtime_error naming the file, line and column if a value is not a number.
double TargetForceFromTrace(const BioTacRecording& rec);

}  // namespace palpate
