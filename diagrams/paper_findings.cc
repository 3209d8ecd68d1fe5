#include "diagrams/paper_findings.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

#include <fmt/format.h>

#include "systems/controllers/exploration_supervisor.h"
#include "systems/perception/line_fit.h"
#include "systems/sensors/biotac_recording.h"
#include "systems/sensors/recording_features.h"

namespace palpate {
namespace {

using Phase = ExplorationPhase;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// A PDC rise smaller than this (counts, a few times the sensor's noise) has no 90% point worth reading.
constexpr double kMinPdcRiseCounts = 5.0;

bool In(const TraceRow& row, Phase phase) { return PhaseOf(row.phase) == phase; }
bool InContact(const TraceRow& row) { return In(row, Phase::kPress) || In(row, Phase::kHold); }

// The paper's five materials, stiffest first, and the names the table gives them.
const std::vector<std::pair<std::string, std::string>>& PaperMaterials() {
  static const std::vector<std::pair<std::string, std::string>> materials = {{"aluminum", "Al"},
                                                                             {"neoprene_50a", "50A"},
                                                                             {"polyurethane_30a", "30A"},
                                                                             {"polyurethane_50oo", "50 00"},
                                                                             {"polyurethane_30oo", "30 00"}};
  return materials;
}

// y at x on the segment from (x0, y0) to (x1, y1); y0 where the segment has no extent in x.
double Interpolate(double x0, double y0, double x1, double y1, double x) {
  return x1 == x0 ? y0 : y0 + (y1 - y0) * (x - x0) / (x1 - x0);
}

// Encoder indentation (mm) at estimated force `level`: the line of indentation on force over the press and hold rows
// within 20% of the level, read at the level; with fewer than 5 rows in that band, the first crossing.
double IndentationAtForce(const std::vector<TraceRow>& rows, int contact, double level) {
  LineFit fit;
  double crossing = kNaN;
  for (int i = contact; i < static_cast<int>(rows.size()); ++i) {
    const TraceRow& r = rows[i];
    if (!InContact(r)) continue;
    const double f = r.F_est_P.z(), d = r.indentation_encoder * 1e3;
    if (std::abs(f - level) <= 0.2 * level) fit.Add(f, d);
    if (std::isnan(crossing) && f >= level) {
      const TraceRow& a = rows[std::max(contact, i - 1)];
      crossing = a.F_est_P.z() < level ? Interpolate(a.F_est_P.z(), a.indentation_encoder * 1e3, f, d, level) : d;
    }
  }
  const double at = fit.At(level);
  return fit.n >= 5 && std::isfinite(at) ? at : crossing;
}

// The trace's rows as the recording trace.csv is (its t and frames), for RecordingFeatures.
BioTacRecording AsRecording(const std::vector<TraceRow>& rows) {
  BioTacRecording rec;
  rec.source = "the press's trace";
  rec.rows.reserve(rows.size());
  for (const TraceRow& r : rows) {
    BioTacRecordingRow row = BioTacRecordingRow::FromFrame(r.frame);
    row.t = r.t;
    rec.rows.push_back(row);
  }
  return rec;
}

std::string Number(double v, int decimals) {
  return std::isfinite(v) ? fmt::format("{:.{}f}", v, decimals) : std::string("n/a");
}

// The presses of one experiment, stiffest first, with the lookups the findings need.
struct Run {
  std::vector<const PressMeasurement*> presses;  // stiffest first

  const PressMeasurement* Find(const std::string& material) const {
    for (const PressMeasurement* p : presses)
      if (p->material == material) return p;
    return nullptr;
  }
  // The presses of the named paper materials that this run pressed, in the order named.
  std::vector<const PressMeasurement*> Of(const std::vector<std::string>& materials) const {
    std::vector<const PressMeasurement*> out;
    for (const std::string& m : materials)
      if (const PressMeasurement* p = Find(m)) out.push_back(p);
    return out;
  }
};

using Field = std::function<double(const PressMeasurement&)>;

// "Al 5.10, 50A 5.21 mm" of field over presses; a press without the value shows "n/a (why)".
std::string PerMaterial(const std::vector<const PressMeasurement*>& presses, const Field& field, int decimals,
                        const std::string& unit) {
  std::string out;
  for (const PressMeasurement* p : presses) {
    if (!out.empty()) out += ", ";
    const double v = field(*p);
    out += FindingMaterialLabel(p->material) + " " + Number(v, decimals);
    if (!std::isfinite(v)) {
      std::string why;
      for (const std::string& m : p->missing) why += (why.empty() ? "" : "; ") + m;
      if (!why.empty()) out += " (" + why + ")";
    }
  }
  return out + (unit.empty() ? "" : " " + unit);
}

bool AllFinite(const std::vector<const PressMeasurement*>& presses, const Field& field) {
  for (const PressMeasurement* p : presses)
    if (!std::isfinite(field(*p))) return false;
  return !presses.empty();
}

// Largest less smallest of field over presses (all finite).
double Spread(const std::vector<const PressMeasurement*>& presses, const Field& field) {
  double lo = INFINITY, hi = -INFINITY;
  for (const PressMeasurement* p : presses) {
    lo = std::min(lo, field(*p));
    hi = std::max(hi, field(*p));
  }
  return hi - lo;
}

// Whether field never falls from one press to the next (stiffest to softest).
bool Grows(const std::vector<const PressMeasurement*>& presses, const Field& field) {
  for (std::size_t i = 1; i < presses.size(); ++i)
    if (field(*presses[i]) < field(*presses[i - 1])) return false;
  return true;
}

// A new row of out, not measurable until its block says otherwise (an empty criterion: reported only). The
// reference is valid until the next row is added.
PaperFinding& AddFinding(std::vector<PaperFinding>* out, const char* figure, const char* finding, const char* paper,
                         const char* criterion) {
  const std::string c = criterion;
  out->push_back(
      {figure, finding, paper, c, "", c.empty() ? FindingVerdict::kReportOnly : FindingVerdict::kNotMeasurable});
  return out->back();
}

FindingVerdict Verdict(bool holds) { return holds ? FindingVerdict::kYes : FindingVerdict::kNo; }

// "not pressed: 50A, 30A" for the named paper materials this run lacks ("" if it has them all).
std::string NotPressed(const Run& run, const std::vector<std::string>& materials) {
  std::string out;
  for (const std::string& m : materials)
    if (!run.Find(m)) out += (out.empty() ? "" : ", ") + FindingMaterialLabel(m);
  return out.empty() ? out : "; not pressed: " + out;
}

}  // namespace

std::string FindingMaterialLabel(const std::string& material) {
  for (const auto& [name, label] : PaperMaterials())
    if (name == material) return label;
  return material;
}

const char* VerdictName(FindingVerdict verdict) {
  switch (verdict) {
    case FindingVerdict::kYes:
      return "yes";
    case FindingVerdict::kNo:
      return "no";
    case FindingVerdict::kReportOnly:
      return "reported";
    case FindingVerdict::kNotMeasurable:
      return "not measurable";
  }
  return "?";
}

PressMeasurement MeasurePress(const std::string& material, double modulus_MPa, double target_force_N,
                              const std::vector<TraceRow>& trace) {
  PressMeasurement m;
  m.material = material;
  m.modulus_MPa = modulus_MPa;
  m.target_force_N = target_force_N;
  // The measured fields as trace.csv holds them, so that the numbers are those of the files the run wrote.
  std::vector<TraceRow> rows;
  rows.reserve(trace.size());
  for (const TraceRow& r : trace) rows.push_back(ExplorationTrace::AsWritten(r));
  const int n = static_cast<int>(rows.size());

  int contact = -1;
  for (int i = 0; i < n && contact < 0; ++i)
    if (InContact(rows[i])) contact = i;
  if (contact < 0) {
    m.missing.push_back(rows.empty() ? "empty trace" : "no contact (no press phase)");
    return m;
  }
  m.contact = true;
  const double t_contact = rows[contact].t;

  // Resting levels: the frames of the first 0.5 s (before the reach ends), as PressSummary's.
  int rest_n = 0;
  double pdc_rest = 0, e17_rest = 0;
  for (const TraceRow& r : rows) {
    if (r.t > 0.5) break;
    if (r.frame.sequence == 0) continue;
    pdc_rest += r.frame.pdc;
    e17_rest += r.frame.E(17);
    ++rest_n;
  }
  pdc_rest = rest_n > 0 ? pdc_rest / rest_n : kNaN;
  e17_rest = rest_n > 0 ? e17_rest / rest_n : kNaN;
  if (rest_n == 0) m.missing.push_back("no sensor frame in the first 0.5 s (no rest level)");

  for (std::size_t k = 0; k < kFindingForceLevelsN.size(); ++k) {
    m.indentation_at_force_mm[k] = IndentationAtForce(rows, contact, kFindingForceLevelsN[k]);
    if (std::isnan(m.indentation_at_force_mm[k]))
      m.missing.push_back(fmt::format("F_est never reached {:g} N", kFindingForceLevelsN[k]));
  }

  // Time to target, force gained in 0.5 s, servo turning.
  m.servo_turn_press_deg = 0;
  m.servo_turn_hold_deg = 0;
  for (int i = contact; i < n; ++i) {
    const TraceRow& b = rows[i];
    if (std::isnan(m.time_to_target_s) && b.F_est_P.z() >= 0.95 * target_force_N) m.time_to_target_s = b.t - t_contact;
    if (std::isnan(m.force_gain_first_half_second_N) && i > contact && b.t >= t_contact + 0.5) {
      const TraceRow& a = rows[i - 1];
      m.force_gain_first_half_second_N =
          Interpolate(a.t, a.F_est_P.z(), b.t, b.F_est_P.z(), t_contact + 0.5) - rows[contact].F_est_P.z();
    }
    if (i == contact) continue;
    const TraceRow& a = rows[i - 1];
    const double turn_deg = (std::abs(b.beta - a.beta) + std::abs(b.gamma - a.gamma)) * 180.0 / M_PI;
    if (In(b, Phase::kPress)) m.servo_turn_press_deg += turn_deg;
    if (In(b, Phase::kHold)) m.servo_turn_hold_deg += turn_deg;
  }
  if (std::isnan(m.time_to_target_s))
    m.missing.push_back(fmt::format("F_est never reached 95% of the {:g} N target", target_force_N));
  if (std::isnan(m.force_gain_first_half_second_N)) m.missing.push_back("the trace ends within 0.5 s of contact");

  // The hold: the tilt over all of it; PDC and the axial force over its last second (PressSummary's window).
  int hold_first = -1, hold_last = -1;
  for (int i = contact; i < n; ++i)
    if (In(rows[i], Phase::kHold)) {
      if (hold_first < 0) hold_first = i;
      hold_last = i;
    }
  if (hold_first < 0) {
    m.servo_turn_hold_deg = kNaN;
    m.missing.push_back("no hold phase");
  } else {
    m.hold = true;
    double tilt_sum = 0, tilt_max = 0;
    int tilt_n = 0;
    for (int i = hold_first; i <= hold_last; ++i) {
      if (!In(rows[i], Phase::kHold)) continue;
      tilt_sum += std::abs(rows[i].tilt_error_deg);
      tilt_max = std::max(tilt_max, std::abs(rows[i].tilt_error_deg));
      ++tilt_n;
    }
    m.hold_tilt_error_mean_deg = tilt_sum / tilt_n;
    m.hold_tilt_error_max_deg = tilt_max;
    double pdc = 0, axial = 0;
    int window = 0;
    for (int i = hold_last; i >= hold_first && rows[hold_last].t - rows[i].t <= 1.0 + 1e-9; --i) {
      if (!In(rows[i], Phase::kHold)) continue;
      pdc += rows[i].frame.pdc;
      axial += rows[i].F_ref_B.x();
      ++window;
    }
    m.axial_tangential_hold_N = axial / window;
    m.pdc_final_rise_counts = pdc / window - pdc_rest;
    // The force at 90% of the final rise.
    if (m.pdc_final_rise_counts >= kMinPdcRiseCounts) {
      const double level = 0.9 * m.pdc_final_rise_counts;
      for (int i = contact; i < n; ++i) {
        const double rise = rows[i].frame.pdc - pdc_rest;
        if (rise < level) continue;
        const TraceRow& a = rows[std::max(contact, i - 1)];
        const double rise_a = a.frame.pdc - pdc_rest;
        m.force_at_pdc_90_percent_N =
            rise_a < level ? Interpolate(rise_a, a.F_est_P.z(), rise, rows[i].F_est_P.z(), level) : rows[i].F_est_P.z();
        break;
      }
    } else if (std::isfinite(m.pdc_final_rise_counts)) {
      m.missing.push_back(fmt::format("PDC rose only {:.1f} counts", m.pdc_final_rise_counts));
    }
  }

  // E17 before it falls: on a centred 5-row mean, its largest rise above rest from contact to its lowest point
  // (the fall; a short dip on impact before a rise is not the fall).
  if (std::isfinite(e17_rest)) {
    std::vector<double> e17(static_cast<std::size_t>(n - contact));
    for (int i = contact; i < n; ++i) {
      double sum = 0;
      int k = 0;
      for (int j = std::max(0, i - 2); j <= std::min(n - 1, i + 2); ++j, ++k) sum += rows[j].frame.E(17);
      e17[i - contact] = sum / k - e17_rest;
    }
    const auto lowest = std::min_element(e17.begin(), e17.end());
    m.e17_fell = *lowest <= -kE17FallCounts;
    if (m.e17_fell)
      m.e17_rise_before_fall_counts = std::max(0.0, *std::max_element(e17.begin(), lowest + 1));
    else
      m.missing.push_back(fmt::format("E17 never fell {:g} counts below rest", kE17FallCounts));
  }

  const RecordingFeatures features = RecordingFeatures::Extract(AsRecording(rows));
  m.e17_ratio = features.e17_ratio;
  if (!std::isfinite(m.e17_ratio)) m.missing.push_back("E7-E10 did not drop (no E17 ratio)");
  return m;
}

std::vector<PaperFinding> ComparePaperFindings(const std::vector<PressMeasurement>& measurements) {
  Run run;
  for (const PressMeasurement& p : measurements) run.presses.push_back(&p);
  std::stable_sort(run.presses.begin(), run.presses.end(), [](const PressMeasurement* a, const PressMeasurement* b) {
    return a->modulus_MPa > b->modulus_MPa;
  });
  const auto& all = run.presses;
  const std::vector<std::string> hard = {"aluminum", "neoprene_50a", "polyurethane_30a"};
  const std::vector<std::string> soft = {"polyurethane_50oo", "polyurethane_30oo"};
  std::vector<std::string> five;
  for (const auto& [name, label] : PaperMaterials()) five.push_back(name);
  std::vector<PaperFinding> out;
  // A finding over several presses: NotMeasurable unless every press needed gives the field and there are at
  // least `needed` of them.
  auto measurable = [](const std::vector<const PressMeasurement*>& presses, const Field& f, std::size_t needed) {
    return presses.size() >= needed && AllFinite(presses, f);
  };

  // Figure 9: encoder indentation against estimated force.
  const auto at = [](std::size_t k) {
    return Field([k](const PressMeasurement& p) { return p.indentation_at_force_mm[k]; });
  };
  const Field at1 = at(0), at5 = at(1), at10 = at(2);
  {
    PaperFinding& f =
        AddFinding(&out, "Fig 9", "indentation at 1 N alike",
                   "trajectories alike up to about 6 mm and 1 N (skin and the first stretch of the joints)",
                   "5-7 mm on every material, spread (largest - smallest) at most 1.5 mm");
    f.this_run = "encoder indentation at 1 N estimated: " + PerMaterial(all, at1, 2, "mm") + NotPressed(run, five);
    if (measurable(all, at1, 2)) {
      const double spread = Spread(all, at1);
      bool in_band = true;
      for (const PressMeasurement* p : all) in_band = in_band && at1(*p) >= 5.0 && at1(*p) <= 7.0;
      f.this_run += fmt::format("; spread {:.2f} mm", spread);
      f.verdict = Verdict(in_band && spread <= 1.5);
    }
  }
  {
    PaperFinding& f = AddFinding(&out, "Fig 9", "indentation at 5 N grows with softness",
                                 "trajectories diverge from 6 to 12 mm with the samples' compliance",
                                 "indentation at 5 N does not fall from aluminium to 30 00");
    f.this_run = "encoder indentation at 5 N estimated: " + PerMaterial(all, at5, 2, "mm") + NotPressed(run, five);
    if (measurable(all, at5, 2)) {
      f.this_run += fmt::format("; spread {:.2f} mm", Spread(all, at5));
      f.verdict = Verdict(Grows(all, at5));
    }
  }
  {
    PaperFinding& f = AddFinding(&out, "Fig 9", "reconverge at 10 N",
                                 "reconverge at about 15 mm and 10 N (dominated by the wrist cables' stretch)",
                                 "spread at 10 N smaller than at 5 N and at most 2.5 mm");
    f.this_run = "encoder indentation at 10 N estimated: " + PerMaterial(all, at10, 2, "mm") + NotPressed(run, five);
    if (measurable(all, at10, 2) && AllFinite(all, at5)) {
      const double s10 = Spread(all, at10), s5 = Spread(all, at5);
      f.this_run += fmt::format("; spread at 10 N {:.2f} mm, at 5 N {:.2f} mm", s10, s5);
      f.verdict = Verdict(s10 < s5 && s10 <= 2.5);
    }
  }

  // Figure 10: fluid pressure.
  const Field pdc90 = [](const PressMeasurement& p) { return p.force_at_pdc_90_percent_N; };
  const Field pdc_rise = [](const PressMeasurement& p) { return p.pdc_final_rise_counts; };
  {
    PaperFinding& f = AddFinding(&out, "Fig 10", "PDC plateaus early on the hard three",
                                 "PDC plateaus (or declines) after 2.87 N on aluminium, 50A and 30A",
                                 "PDC reaches 90% of its final rise below 4 N estimated on Al, 50A and 30A");
    f.this_run =
        "estimated force at 90% of the final PDC rise: " + PerMaterial(all, pdc90, 2, "N") + NotPressed(run, hard);
    const auto h = run.Of(hard);
    if (measurable(h, pdc90, 1)) {
      bool below = true;
      for (const PressMeasurement* p : h) below = below && pdc90(*p) < 4.0;
      f.verdict = Verdict(below);
    }
  }
  {
    PaperFinding& f = AddFinding(&out, "Fig 10", "soft samples saturate higher",
                                 "higher saturation pressures for softer surfaces (they envelop the fingertip)",
                                 "final PDC rise of 50 00 and 30 00 at least 1.4x aluminium's");
    f.this_run = "final PDC rise (hold, above rest): " + PerMaterial(all, pdc_rise, 0, "counts");
    const PressMeasurement* al = run.Find("aluminum");
    const auto s = run.Of(soft);
    if (al && std::isfinite(al->pdc_final_rise_counts) && al->pdc_final_rise_counts > 0 && measurable(s, pdc_rise, 1)) {
      bool higher = true;
      std::string ratios;
      for (const PressMeasurement* p : s) {
        const double r = p->pdc_final_rise_counts / al->pdc_final_rise_counts;
        higher = higher && r >= 1.4;
        ratios += fmt::format("{}{} {:.2f}x", ratios.empty() ? "" : ", ", FindingMaterialLabel(p->material), r);
      }
      f.this_run += "; relative to Al: " + ratios;
      f.verdict = Verdict(higher);
    }
    f.this_run += NotPressed(run, {"aluminum", "polyurethane_50oo", "polyurethane_30oo"});
  }

  // Figure 7: the force's rise and the time to target.
  const Field gain = [](const PressMeasurement& p) { return p.force_gain_first_half_second_N; };
  {
    PaperFinding& f = AddFinding(&out, "Fig 7", "initial rise alike",
                                 "the initial rates of rise of force were similar for all materials",
                                 "force gained in the first 0.5 s after contact within +-25% of the materials' mean");
    f.this_run = "estimated force gained in the first 0.5 s after contact: " + PerMaterial(all, gain, 2, "N") +
                 NotPressed(run, five);
    if (measurable(all, gain, 2)) {
      double mean = 0;
      for (const PressMeasurement* p : all) mean += gain(*p) / all.size();
      double worst = 0;
      for (const PressMeasurement* p : all) worst = std::max(worst, std::abs(gain(*p) - mean));
      if (mean > 0) {
        f.this_run += fmt::format("; mean {:.2f} N, largest deviation from it {:.0f}%", mean, 100 * worst / mean);
        f.verdict = Verdict(worst <= 0.25 * mean);
      } else {
        f.this_run += fmt::format("; mean {:.2f} N (no rise)", mean);
        f.verdict = FindingVerdict::kNo;
      }
    }
  }
  const Field ttt = [](const PressMeasurement& p) { return p.time_to_target_s; };
  const Field turn_press = [](const PressMeasurement& p) { return p.servo_turn_press_deg; };
  const Field turn_hold = [](const PressMeasurement& p) { return p.servo_turn_hold_deg; };
  {
    PaperFinding& f =
        AddFinding(&out, "Fig 7", "softer takes longer to the target",
                   "50 00 and 30 00 take longer to reach 10 N: the fingertip keeps re-orienting on soft materials",
                   "time to target does not fall from aluminium to 30 00");
    f.this_run = "time from contact to 95% of the target: " + PerMaterial(all, ttt, 2, "s") +
                 "; servo turning in the press: " + PerMaterial(all, turn_press, 1, "deg") +
                 "; in the hold: " + PerMaterial(all, turn_hold, 1, "deg") + NotPressed(run, five);
    if (measurable(all, ttt, 2)) f.verdict = Verdict(Grows(all, ttt));
  }
  {
    PaperFinding& f =
        AddFinding(&out, "Fig 7", "servo turns more on the soft samples",
                   "the longer press on 50 00 and 30 00 is the fingertip constantly re-orienting",
                   "servo turning in the press larger on each of 50 00, 30 00 than on each of Al, 50A, 30A");
    f.this_run =
        "servo turning in the press (the orientation steps' sizes summed): " + PerMaterial(all, turn_press, 1, "deg") +
        NotPressed(run, five);
    const auto h = run.Of(hard), s = run.Of(soft);
    if (measurable(h, turn_press, 1) && measurable(s, turn_press, 1)) {
      double hard_max = 0, soft_min = INFINITY;
      for (const PressMeasurement* p : h) hard_max = std::max(hard_max, turn_press(*p));
      for (const PressMeasurement* p : s) soft_min = std::min(soft_min, turn_press(*p));
      f.verdict = Verdict(soft_min > hard_max);
    }
  }

  // The servo on the hard surface.
  const PressMeasurement* al = run.Find("aluminum");
  {
    PaperFinding& f = AddFinding(&out, "servo", "settles in the hold (aluminium)",
                                 "Fig 5: the pitch and roll corrections happen in the press, then settle",
                                 "servo turns less than 3 deg during the hold on aluminium");
    f.this_run = "servo turning in the hold: " + PerMaterial(all, turn_hold, 1, "deg");
    if (!al) f.this_run += "; aluminium not pressed";
    if (al && std::isfinite(al->servo_turn_hold_deg)) f.verdict = Verdict(al->servo_turn_hold_deg < 3.0);
  }
  {
    const Field tilt_max = [](const PressMeasurement& p) { return p.hold_tilt_error_max_deg; };
    const Field tilt_mean = [](const PressMeasurement& p) { return p.hold_tilt_error_mean_deg; };
    PaperFinding& f = AddFinding(&out, "servo", "facet normal to the surface (aluminium)",
                                 "the servo keeps the flat facet orthogonal to the surface (Table 1)",
                                 "true facet tilt error below 2 deg throughout the hold on aluminium");
    f.this_run = "true facet tilt error in the hold, largest: " + PerMaterial(all, tilt_max, 2, "deg") +
                 "; mean: " + PerMaterial(all, tilt_mean, 2, "deg");
    if (!al) f.this_run += "; aluminium not pressed";
    if (al && std::isfinite(al->hold_tilt_error_max_deg)) f.verdict = Verdict(al->hold_tilt_error_max_deg < 2.0);
  }

  // Figure 6: the axial tangential force.
  {
    const Field axial = [](const PressMeasurement& p) { return p.axial_tangential_hold_N; };
    PaperFinding& f =
        AddFinding(&out, "Fig 6", "axial tangential force at hold",
                   "about 4 N at 10 N normal, as the facet's 30 deg tilt to the BioTac's long axis implies", "");
    f.this_run = "true force along x_B, last second of the hold: " + PerMaterial(all, axial, 2, "N");
    if (!measurable(all, axial, 1)) f.verdict = FindingVerdict::kNotMeasurable;
  }

  // Figure 11: E17 before it falls.
  {
    const Field e17 = [](const PressMeasurement& p) { return p.e17_rise_before_fall_counts; };
    PaperFinding& f = AddFinding(&out, "Fig 11", "E17 falls from the start",
                                 "E17's impedance rises (its counts fall) from the first contact on every material",
                                 "E17 rises at most 3 counts above rest before it falls, on every material");
    f.this_run = "E17's largest rise above rest before it falls (50 ms mean): " + PerMaterial(all, e17, 1, "counts") +
                 NotPressed(run, five);
    if (measurable(all, e17, 1)) {
      bool small = true;
      for (const PressMeasurement* p : all) small = small && e17(*p) <= 3.0;
      f.verdict = Verdict(small);
    }
  }

  // The spread of the skin's deformation: E17 against the facet's electrodes.
  const Field ratio = [](const PressMeasurement& p) { return p.e17_ratio; };
  {
    PaperFinding& f =
        AddFinding(&out, "spread", "spatial spread on aluminium",
                   "lateral electrodes see the contact's spread; the same ratio on real BioTac recordings is "
                   "0.30-0.33 on rigid objects, 1.10 on foam",
                   "E17 drop / mean E7-E10 drop at the PDC maximum between 0.2 and 0.45 on aluminium");
    f.this_run = "E17 / E7-E10 drop ratio (palpate features' e17_ratio): " + PerMaterial(all, ratio, 3, "");
    if (!al) f.this_run += "; aluminium not pressed";
    if (al && std::isfinite(al->e17_ratio)) f.verdict = Verdict(al->e17_ratio >= 0.2 && al->e17_ratio <= 0.45);
  }
  {
    PaperFinding& f = AddFinding(&out, "spread", "spatial spread ranks by compliance",
                                 "softer materials envelop the fingertip further from the contact's centre",
                                 "the E17 / E7-E10 ratio does not fall from aluminium to 30 00");
    f.this_run = "E17 / E7-E10 drop ratio: " + PerMaterial(all, ratio, 3, "") + NotPressed(run, five);
    if (measurable(all, ratio, 2)) f.verdict = Verdict(Grows(all, ratio));
  }
  return out;
}

std::string PaperFindingsMarkdown(const std::vector<PaperFinding>& findings) {
  // A cell's text without the characters that would end the cell or the row.
  auto cell = [](std::string text) {
    for (char& c : text)
      if (c == '|' || c == '\n' || c == '\r') c = ' ';
    return text;
  };
  std::string md =
      "\n## Paper vs this run\n\n"
      "Each of the paper's findings beside this run's numbers, and whether its criterion holds "
      "(docs/results-vs-paper.md says how each is measured). \"not measurable\": a press the finding needs did not "
      "run or did not give the quantity, named in the row.\n\n"
      "| figure | finding | paper | this run | criterion | holds |\n|---|---|---|---|---|---|\n";
  for (const PaperFinding& f : findings)
    md += fmt::format("| {} | {} | {} | {} | {} | {} |\n", cell(f.figure), cell(f.finding), cell(f.paper),
                      cell(f.this_run), f.criterion.empty() ? "(none: reported)" : cell(f.criterion),
                      VerdictName(f.verdict));
  return md;
}

}  // namespace palpate
