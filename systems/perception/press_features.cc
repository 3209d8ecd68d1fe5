#include "systems/perception/press_features.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "systems/perception/compliance_index.h"
#include "systems/perception/line_fit.h"
#include "systems/sensors/biotac_geometry.h"

namespace palpate {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kPhasePress = 2, kPhaseHold = 3, kPhaseRetract = 4;

// The feature computation over any indexable sequence of samples; At(i) returns sample i (0 = oldest). Allocation
// free, so the online block (compliance_estimator.h) runs it every frame.
template <typename At>
PressFeatures Compute(const At& at, int n, double target, const PressFeatureOptions& o) {
  PressFeatures f;
  if (n <= 0) return f;
  bool has_phase = false, has_force = false, has_enc = false;
  for (int i = 0; i < n; ++i) {
    const PressSample& s = at(i);
    has_phase = has_phase || s.phase >= 0;
    has_force = has_force || std::isfinite(s.force_normal_est_N);
    has_enc = has_enc || std::isfinite(s.indentation_m);
  }
  const bool force_ok = has_force && target > 0;
  const double t0 = at(0).t;

  // --- Contact. With phases the supervisor said when (the press phase begins at its contact detection); without,
  // the longest run of samples in contact (a recording may tap before it squeezes, and slide after).
  double base_mean = 0, base_var = 0;
  int base_n = 0;
  for (int i = 0; i < n && at(i).t - t0 < o.baseline_s; ++i) {
    base_mean += at(i).pdc;
    ++base_n;
  }
  base_n = std::max(base_n, 1);
  base_mean /= base_n;
  for (int i = 0; i < base_n; ++i) base_var += (at(i).pdc - base_mean) * (at(i).pdc - base_mean);
  const double base_sigma = base_n > 1 ? std::sqrt(base_var / (base_n - 1)) : 0.0;
  const double pdc_threshold = base_mean + std::max(o.pdc_sigmas * base_sigma, o.pdc_min_counts);
  auto in_contact = [&](int i) {
    const PressSample& s = at(i);
    return (std::isfinite(s.force_normal_est_N) && s.force_normal_est_N >= o.contact_force_N) || s.pdc > pdc_threshold;
  };
  int onset = -1, contact_end = n - 1;  // contact is [onset, contact_end]
  if (has_phase) {
    for (int i = 0; i < n && onset < 0; ++i) {
      const int p = at(i).phase;
      if (p >= kPhasePress && p <= kPhaseRetract) onset = i;
    }
  }
  if (onset < 0) {
    double best = -1;
    int run_start = -1;
    for (int i = 0; i <= n; ++i) {
      const bool touch = i < n && in_contact(i);
      if (touch && run_start < 0) run_start = i;
      if (!touch && run_start >= 0) {
        const double duration = at(i - 1).t - at(run_start).t;
        if (i - run_start >= std::max(o.consecutive_samples, 1) && duration > best) {
          best = duration;
          onset = run_start;
          contact_end = i - 1;
        }
        run_start = -1;
      }
    }
  }
  if (onset < 0) return f;
  f.contact = true;
  f.t_contact_s = at(onset).t;

  // --- Tare: the samples out of contact before onset - guard (at least the first one). -------------------------
  std::array<double, 19> E_rest{};
  double pdc_rest = 0;
  int tare_n = 0;
  for (int i = 0; i < onset && at(i).t < f.t_contact_s - o.guard_s; ++i) {
    if (in_contact(i)) continue;
    pdc_rest += at(i).pdc;
    for (int k = 0; k < 19; ++k) E_rest[k] += at(i).E[k];
    ++tare_n;
  }
  if (tare_n == 0) {
    pdc_rest = at(0).pdc;
    for (int k = 0; k < 19; ++k) E_rest[k] = at(0).E[k];
    tare_n = 1;
  }
  pdc_rest /= tare_n;
  for (double& e : E_rest) e /= tare_n;
  // Indentation counts from the onset (the encoders' zero may be anywhere before it).
  const double d0 = std::isfinite(at(onset).indentation_m) ? at(onset).indentation_m : 0.0;
  auto depth_mm = [&](int i) { return (at(i).indentation_m - d0) * 1e3; };
  auto force = [&](int i) { return at(i).force_normal_est_N; };

  // --- Loading end and hold. -----------------------------------------------------------------------------------
  const double at_target = (1.0 - o.target_tolerance) * target;
  int load_end = -1, hold_begin = -1, hold_end = -1;  // hold is [hold_begin, hold_end]
  if (has_phase) {
    for (int i = onset; i < n; ++i) {
      if (at(i).phase == kPhaseHold) {
        if (hold_begin < 0) hold_begin = i;
        hold_end = i;
      } else if (hold_begin >= 0) {
        break;
      }
    }
    load_end = hold_begin;
  }
  if (load_end < 0 && force_ok) {
    for (int i = onset; i <= contact_end && load_end < 0; ++i) {
      if (force(i) >= at_target) load_end = i;
    }
    if (load_end >= 0) {
      hold_begin = hold_end = load_end;
      const double leave = (1.0 - 2.0 * o.target_tolerance) * target;
      while (hold_end + 1 <= contact_end && force(hold_end + 1) >= leave) ++hold_end;
    }
  }
  if (load_end < 0) {
    // No phase and no force at target (a recording, or a press stopped early): the PDC's level over the contact
    // (its mean, which a short overshoot at the squeeze does not lift much) stands in for the target.
    double level = 0;
    for (int i = onset; i <= contact_end; ++i) level += at(i).pdc - pdc_rest;
    level /= contact_end - onset + 1;
    load_end = contact_end;
    for (int i = onset; i <= contact_end; ++i) {
      if (at(i).pdc - pdc_rest >= (1.0 - o.hold_level_tolerance) * level) {
        load_end = i;
        break;
      }
    }
    // The hold starts at the PDC's peak within a second of reaching the level (a squeeze may overshoot; what
    // follows is the relaxation).
    hold_begin = load_end;
    for (int i = load_end; i <= contact_end && at(i).t - at(load_end).t <= 1.0; ++i) {
      if (at(i).pdc > at(hold_begin).pdc) hold_begin = i;
    }
    hold_end = hold_begin;
    while (hold_end + 1 <= contact_end && at(hold_end + 1).t - at(hold_begin).t <= o.hold_window_s) ++hold_end;
  }
  if (has_phase && hold_begin >= 0) contact_end = std::max(contact_end, hold_end);

  // --- Hold values. --------------------------------------------------------------------------------------------
  std::array<double, 19> drop{};
  double pdc_hold = 0;
  const int hold_n = hold_end - hold_begin + 1;
  for (int i = hold_begin; i <= hold_end; ++i) {
    pdc_hold += at(i).pdc;
    for (int k = 0; k < 19; ++k) drop[k] += at(i).E[k];
  }
  pdc_hold /= hold_n;
  for (int k = 0; k < 19; ++k) drop[k] = E_rest[k] - drop[k] / hold_n;
  f.pdc_saturation_counts = pdc_hold - pdc_rest;
  {
    double first = 0, last = 0;
    int n_first = 0, n_last = 0;
    for (int i = hold_begin; i <= hold_end; ++i) {
      if (at(i).t - at(hold_begin).t <= o.relaxation_window_s) {
        first += at(i).pdc;
        ++n_first;
      }
      if (at(hold_end).t - at(i).t <= o.relaxation_window_s) {
        last += at(i).pdc;
        ++n_last;
      }
    }
    const double rise_first = first / n_first - pdc_rest;
    if (at(hold_end).t - at(hold_begin).t >= 2.0 * o.relaxation_window_s && rise_first >= o.min_drop_counts) {
      f.pdc_relaxation = (first / n_first - last / n_last) / rise_first;
    }
  }
  f.e17_drop_counts = drop[BioTacGeometry::Index(17)];
  f.e7_e10_drop_counts = 0.25 * (drop[BioTacGeometry::Index(7)] + drop[BioTacGeometry::Index(8)] +
                                 drop[BioTacGeometry::Index(9)] + drop[BioTacGeometry::Index(10)]);
  f.e17_ratio = f.e7_e10_drop_counts >= o.min_drop_counts ? f.e17_drop_counts / f.e7_e10_drop_counts : kNaN;
  {
    double change = 0;
    for (int k = 0; k < 19; ++k) change += std::abs(drop[k]);
    if (f.pdc_saturation_counts >= o.min_drop_counts) f.electrode_change_per_pdc = change / f.pdc_saturation_counts;
  }
  {
    const auto& P = BioTacGeometry::positions();
    double w_sum = 0;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int k = 0; k < 19; ++k) {
      const double w = drop[k] >= o.min_drop_counts ? drop[k] : 0.0;
      w_sum += w;
      c += w * P.col(k);
    }
    if (w_sum > 0) {
      c /= w_sum;
      double m2 = 0;
      for (int k = 0; k < 19; ++k) {
        const double w = drop[k] >= o.min_drop_counts ? drop[k] : 0.0;
        m2 += w * (P.col(k) - c).squaredNorm();
      }
      f.electrode_spread_mm = 1e3 * std::sqrt(m2 / w_sum);
    }
  }

  // --- Loading fits over the band. -----------------------------------------------------------------------------
  LineFit f_on_d, d_on_f, lnf_on_lnd, pdc_on_f, pdc_on_t;
  const double band_lo = o.band_low * target, band_hi = o.band_high * target;
  const double pdc_lo = o.band_low * f.pdc_saturation_counts, pdc_hi = o.band_high * f.pdc_saturation_counts;
  // The final rise only: from the last sample below the band before the loading ends (a tap or a slip before it
  // would otherwise join the fit).
  int rise_begin = load_end;
  while (rise_begin > onset && (force_ok ? force(rise_begin) >= band_lo : at(rise_begin).pdc - pdc_rest >= pdc_lo)) {
    --rise_begin;
  }
  for (int i = rise_begin; i <= load_end; ++i) {
    const PressSample& s = at(i);
    if (force_ok) {
      const double F = force(i);
      if (F >= band_lo && F <= band_hi) {
        pdc_on_f.Add(F, s.pdc);
        pdc_on_t.Add(s.t, s.pdc);
        if (has_enc) {
          const double d = depth_mm(i);
          f_on_d.Add(d, F);
          d_on_f.Add(F, d);
          if (d > 0) lnf_on_lnd.Add(std::log(d), std::log(F));
        }
      }
    } else {
      const double rise = s.pdc - pdc_rest;
      if (f.pdc_saturation_counts > 0 && rise >= pdc_lo && rise <= pdc_hi) pdc_on_t.Add(s.t, s.pdc);
    }
  }
  f.slope_N_per_mm = f_on_d.Slope();
  f.force_exponent = lnf_on_lnd.Slope();
  f.pdc_per_N = pdc_on_f.Slope();
  f.pdc_rise_rate_counts_per_s = pdc_on_t.Slope();

  if (force_ok) {
    const double mid = o.mid_force_fraction * target;
    const double d_mid = d_on_f.At(mid);
    if (std::isfinite(d_mid)) f.indentation_per_N_mm = d_mid / mid;
    for (int i = onset; i < n; ++i) {
      if (force(i) >= at_target) {
        f.time_to_target_s = at(i).t - f.t_contact_s;
        break;
      }
    }
  }

  // --- Hysteresis: loop work over the whole contact / work done loading (through the hold, creep included). ----
  if (force_ok && has_enc) {
    double w_load = 0, w_net = 0;
    bool unloaded = false;
    for (int i = onset + 1; i < n; ++i) {
      const double F = force(i), Fp = force(i - 1);
      const double dd = depth_mm(i) - depth_mm(i - 1);
      if (!std::isfinite(F) || !std::isfinite(Fp) || !std::isfinite(dd)) continue;
      const double w = 0.5 * (F + Fp) * dd;
      w_net += w;
      if (i <= hold_end) w_load += w;
      if (i > hold_end && F < o.contact_force_N) {  // unloaded
        unloaded = true;
        break;
      }
    }
    if (unloaded && w_load > 0) f.hysteresis = w_net / w_load;
  }

  f.compliance_index = ComplianceIndex(f);
  f.recording_compliance_index = RecordingComplianceIndex(f);
  return f;
}

}  // namespace

const std::vector<std::string>& PressFeatures::Names() {
  static const std::vector<std::string> names = {"feat_slope_N_per_mm",
                                                 "feat_indentation_per_N_mm",
                                                 "feat_hysteresis",
                                                 "feat_force_exponent",
                                                 "feat_pdc_rise_rate_counts_per_s",
                                                 "feat_pdc_per_N",
                                                 "feat_pdc_saturation_counts",
                                                 "feat_pdc_relaxation",
                                                 "feat_e17_drop_counts",
                                                 "feat_e7_e10_drop_counts",
                                                 "feat_e17_ratio",
                                                 "feat_electrode_change_per_pdc",
                                                 "feat_time_to_target_s",
                                                 "feat_electrode_spread_mm",
                                                 "feat_compliance_index"};
  return names;
}

void PressFeatures::ValuesInto(std::array<double, kNumColumns>* out) const {
  *out = {slope_N_per_mm, indentation_per_N_mm,     hysteresis,       force_exponent,      pdc_rise_rate_counts_per_s,
          pdc_per_N,      pdc_saturation_counts,    pdc_relaxation,   e17_drop_counts,     e7_e10_drop_counts,
          e17_ratio,      electrode_change_per_pdc, time_to_target_s, electrode_spread_mm, compliance_index};
}

std::vector<double> PressFeatures::Values() const {
  std::array<double, kNumColumns> a;
  ValuesInto(&a);
  return std::vector<double>(a.begin(), a.end());
}

PressFeatures PressFeatures::FromValues(const std::vector<double>& v) {
  if (static_cast<int>(v.size()) != kNumColumns) {
    throw std::invalid_argument(
        fmt::format("PressFeatures::FromValues: {} values given, expected {} (the columns "
                    "of PressFeatures::Names())",
                    v.size(), kNumColumns));
  }
  PressFeatures f;
  f.slope_N_per_mm = v[0];
  f.indentation_per_N_mm = v[1];
  f.hysteresis = v[2];
  f.force_exponent = v[3];
  f.pdc_rise_rate_counts_per_s = v[4];
  f.pdc_per_N = v[5];
  f.pdc_saturation_counts = v[6];
  f.pdc_relaxation = v[7];
  f.e17_drop_counts = v[8];
  f.e7_e10_drop_counts = v[9];
  f.e17_ratio = v[10];
  f.electrode_change_per_pdc = v[11];
  f.time_to_target_s = v[12];
  f.electrode_spread_mm = v[13];
  f.compliance_index = v[14];
  f.contact = std::isfinite(v[6]);
  return f;
}

PressFeatures ComputePressFeatures(const std::vector<PressSample>& samples, double target_force_N,
                                   const PressFeatureOptions& options) {
  const PressSample* data = samples.data();
  return Compute([data](int i) -> const PressSample& { return data[i]; }, static_cast<int>(samples.size()),
                 target_force_N, options);
}

PressFeatures ComputePressFeaturesRing(const PressSample* data, int capacity, int head, int count,
                                       double target_force_N, const PressFeatureOptions& options) {
  if (capacity <= 0 || count <= 0) return PressFeatures{};
  count = std::min(count, capacity);
  return Compute([data, capacity, head](int i) -> const PressSample& { return data[(head + i) % capacity]; }, count,
                 target_force_N, options);
}

}  // namespace palpate
