#pragma once
// A press with known answers, for the perception tests: force ramps at rate_N_per_s to the target, holds, ramps
// back; the encoder indentation follows F = k d while loading and a steeper line back (residual d1 at F = 0), so
// the loop work over the loading work is d1 / D; PDC rises pdc_per_N counts per newton, E7-E10 fall facet_per_N
// and E17 e17_per_N counts per newton.

#include <cmath>
#include <vector>

#include "systems/perception/press_features.h"

namespace palpate::test {

struct SyntheticPress {
  double dt = 0.01, approach_s = 1.0, target_N = 10.0, rate_N_per_s = 4.0, hold_s = 3.0, after_s = 1.0;
  double k_N_per_mm = 2.0;         ///< loading slope
  double residual_fraction = 0.3;  ///< d1 / D
  double pdc_rest = 850, pdc_per_N = 20;
  double facet_per_N = 30, e17_per_N = 6;
  double e_rest = 3300;
  bool phases = true;
  bool force = true, encoders = true;

  std::vector<PressSample> Samples() const {
    std::vector<PressSample> out;
    const double ramp = target_N / rate_N_per_s;
    const double D = target_N / k_N_per_mm;  // mm
    const double d1 = residual_fraction * D;
    const double total = approach_s + 2 * ramp + hold_s + after_s;
    for (int i = 0; i * dt <= total + 1e-9; ++i) {
      const double t = i * dt;
      double F = 0, d = 0;
      int phase = 1;
      if (t < approach_s) {
        phase = 1;
      } else if (t < approach_s + ramp) {
        phase = 2;
        F = rate_N_per_s * (t - approach_s);
        d = F / k_N_per_mm;
      } else if (t < approach_s + ramp + hold_s) {
        phase = 3;
        F = target_N;
        d = D;
      } else if (t < approach_s + 2 * ramp + hold_s) {
        phase = 4;
        F = target_N - rate_N_per_s * (t - approach_s - ramp - hold_s);
        d = d1 + (D - d1) * F / target_N;
      } else {
        phase = 5;
        F = 0;
        d = d1 - 0.5 * (t - approach_s - 2 * ramp - hold_s);  // retracting, off the object
      }
      PressSample s;
      s.t = t;
      s.force_normal_est_N = force ? F : NAN;
      s.indentation_m = encoders ? d * 1e-3 : NAN;
      s.pdc = pdc_rest + pdc_per_N * F;
      s.E.fill(e_rest);
      for (int k = 7; k <= 10; ++k) s.E[k - 1] -= facet_per_N * F;
      s.E[16] -= e17_per_N * F;
      s.phase = phases ? phase : -1;
      out.push_back(s);
    }
    return out;
  }
};

}  // namespace palpate::test
