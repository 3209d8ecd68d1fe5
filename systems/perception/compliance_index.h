#pragma once
// The compliance index of one press: a single number that grows with the object's softness.

#include "systems/perception/press_features.h"

namespace palpate {

/// Which features the index could be made of.
enum class ComplianceIndexForm {
  kNone = 0,       ///< not enough features (no contact): NaN
  kFull = 1,       ///< simulated or deployed press with force estimate and encoders
  kRecording = 2,  ///< a recording: no encoders, no force (the PDC/E17 subset)
};

/// The compliance index of a press, higher = softer, from the best form its features allow (see the .cc for the
/// two formulas and the data they were checked on). form (optional) receives the ComplianceIndexForm used.
double ComplianceIndex(const PressFeatures& f, int* form = nullptr);

/// The full form, from force, encoder indentation, PDC and electrodes; NaN if a needed feature is NaN.
double ComplianceIndexFull(const PressFeatures& f);
/// The recording form, from PDC and electrodes only; NaN if a needed feature is NaN.
double ComplianceIndexRecording(const PressFeatures& f);

}  // namespace palpate
