#pragma once
// The compliance index of one press: a single number that grows with the object's softness. It is the one number
// palpate calls compliance_index: summary.json's, `palpate features`' and the compliance_index and
// feat_compliance_index columns of a sweep's results.csv (which `palpate classify` plots) are all this function of
// the press's features.

#include "systems/perception/press_features.h"

namespace palpate {

/// The compliance index of a press, higher = softer: -ln(electrode change per PDC) + 0.1 ln(indentation per newton
/// at mid-force, mm/N) (the .cc says why, and what it gives on the simulated materials). It needs the force
/// estimate and the encoders: NaN for a press without them (a recording) or without a measurable contact.
double ComplianceIndex(const PressFeatures& f);

/// Another quantity, for recordings without force or encoders (PDC and electrodes only): ln(E17 ratio) +
/// ln(max(PDC relaxation, 0.003)) - ln(electrode change per PDC). Its scale is not the index's (a simulated
/// aluminium press: about -1.6 by the index, -10 by this), so it has its own name, recording_compliance_index
/// (`palpate features`). NaN if a needed feature is NaN.
double RecordingComplianceIndex(const PressFeatures& f);

}  // namespace palpate
