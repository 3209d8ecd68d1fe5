#include "systems/perception/compliance_index.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace palpate {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

// The index and the recording index share -ln(electrode_change_per_pdc): for the same fluid pressure a rigid object deforms the skin over
// the electrodes more than a soft one, which gives way instead. It needs neither force nor encoders, and of all
// the features it moves least with the pose: on the simulated slabs (aluminium, neoprene 50A, 1.7 MPa, 30A,
// 0.41 MPa, 50 00, 0.11 MPa, 30 00) it is 4.99 4.54 4.34 3.89 3.26 2.48 2.28 2.09, and aluminium stays within
// 4.91-4.99 and neoprene within 4.50-4.56 over another seed and tilts of 10/5 and 15/0 degrees with 2-3 mm
// offsets.
//
// The index (force and encoders): -ln(change per PDC) + 0.1 ln(indentation per newton at mid-force, mm/N).
//  - Indentation per newton (encoders) is physically monotone in softness at one pose (the object's compliance in
//    series with the arm's and the skin's), but the arm's share dominates on hard objects and changes with the
//    pose: 1.25 1.13 1.15 1.20 1.30 1.54 1.69 1.88 mm/N on the slabs above, aluminium tilted 1.90. With weight
//    0.1 it adds the object's give where it is large (the 00 samples, where the PDC curves saturate) and cannot
//    undo the order of the hard ones.
//  - PDC per newton is strongly ordered at one pose (16 22 24 36 61 112 132 153 counts/N) but the pose moves it
//    by more than a material step (aluminium tilted 38, neoprene tilted 40), so it is left to the classifier.
//  - The E17 ratio swaps aluminium and neoprene (0.055 vs 0.051), so it is left out.
// Index on the slabs: -1.585 -1.501 -1.453 -1.341 -1.155 -0.863 -0.770 -0.675.
double ComplianceIndex(const PressFeatures& f) {
  if (!(f.electrode_change_per_pdc > 0) || !(f.indentation_per_N_mm > 0)) return kNaN;
  return -std::log(f.electrode_change_per_pdc) + 0.1 * std::log(f.indentation_per_N_mm);
}

// The recording index (no force, no encoders): ln(E17 ratio) + ln(max(PDC relaxation, 0.003)) - ln(change per PDC).
//  - E17 ratio: the envelopment of a soft object reaching the lateral electrode E17 (the seed paper's Figure 11).
//  - PDC relaxation over the first hold_window_s of a held grip: a viscoelastic object relaxes under a
//    position-held gripper. The floor keeps the log finite for rigid objects, whose relaxation is noise near 0.
// Medians over the 30 penn-bolt files per object (bouncy foam, cork, metal bar): E17 ratio 0.63 0.41 0.40,
// relaxation 0.080 0.023 0.018, change per PDC 2.81 3.04 3.10; recording index -4.02 -5.86 -6.24. No one cue is enough on
// its own: one of the two fingers gives the metal bar a larger E17 ratio than cork.
double RecordingComplianceIndex(const PressFeatures& f) {
  if (!(f.e17_ratio > 0) || !std::isfinite(f.pdc_relaxation) || !(f.electrode_change_per_pdc > 0)) return kNaN;
  return std::log(f.e17_ratio) + std::log(std::max(f.pdc_relaxation, 0.003)) - std::log(f.electrode_change_per_pdc);
}

}  // namespace palpate
