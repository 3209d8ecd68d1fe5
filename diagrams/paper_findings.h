#pragma once
// The seed paper's findings (its Figures 6, 7, 9, 10 and 11, the servo's behaviour and the spatial spread of the
// skin's deformation) measured on the presses of `palpate experiment`, each beside the paper's number and a
// criterion it is checked against. docs/results-vs-paper.md says what each finding measures and how.
//
//   rows of one press (ExplorationTrace) --MeasurePress--> PressMeasurement (one per material)
//   PressMeasurement of every material --ComparePaperFindings--> PaperFinding rows --> Markdown table

#include <array>
#include <limits>
#include <string>
#include <vector>

#include "diagrams/exploration_trace.h"

namespace palpate {

/// The estimated normal forces (N) at which a press's encoder indentation is read (the paper's Figure 9 names the
/// curves' shape at 1 N and 10 N; 5 N is the middle of the press).
inline constexpr std::array<double, 3> kFindingForceLevelsN = {1.0, 5.0, 10.0};

/// How far below its rest E17 must fall to count as falling (counts), PressFeatureOptions::min_drop_counts.
inline constexpr double kE17FallCounts = 5.0;

/// What one press measured for the findings. NaN where the trace does not give the quantity; `missing` then says
/// why for each NaN field, in words.
struct PressMeasurement {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::string material;
  double modulus_MPa = kNaN;
  double target_force_N = kNaN;
  bool contact = false;  ///< the trace has a press phase (the supervisor's press or hold rows)
  bool hold = false;     ///< the trace has hold rows
  /// Encoder indentation (mm) at each of kFindingForceLevelsN estimated: the least-squares line of indentation on
  /// F_est over the press and hold rows with F_est within 20% of the level, read at the level; with fewer than 5
  /// such rows, the indentation where F_est first crosses the level (interpolated between two rows).
  std::array<double, 3> indentation_at_force_mm = {kNaN, kNaN, kNaN};
  /// PDC's final rise (counts): PDC over the last second of the hold less its rest level (frames of the first
  /// 0.5 s, as PressSummary).
  double pdc_final_rise_counts = kNaN;
  /// The estimated normal force (N) at which PDC first reaches 90% of its final rise after contact (interpolated).
  double force_at_pdc_90_percent_N = kNaN;
  /// Estimated normal force gained (N) in the first 0.5 s after contact (the first press row), interpolated in t.
  double force_gain_first_half_second_N = kNaN;
  /// From contact to F_est >= 95% of the target (s), PressSummary's definition.
  double time_to_target_s = kNaN;
  /// Sum of |d beta| + |d gamma| between trace rows (deg) in the press phase and in the hold phase.
  double servo_turn_press_deg = kNaN, servo_turn_hold_deg = kNaN;
  /// The true tilt between facet normal and surface normal (deg) over the whole hold: its mean and its largest |.|.
  double hold_tilt_error_mean_deg = kNaN, hold_tilt_error_max_deg = kNaN;
  /// The true force along the BioTac's long axis x_B (N), mean over the last second of the hold.
  double axial_tangential_hold_N = kNaN;
  /// E17's largest rise above its rest level (counts) from contact to its lowest point after contact (its fall),
  /// on a centred 5-row moving mean (50 ms at 100 Hz), so that the sensor's noise is not counted as a rise. 0 if it
  /// never rises. NaN if its lowest point is not kE17FallCounts below rest (e17_fell false).
  double e17_rise_before_fall_counts = kNaN;
  bool e17_fell = false;
  /// The E17 drop over the mean E7-E10 drop at the PDC maximum: RecordingFeatures::e17_ratio of the trace as a
  /// recording, the number `palpate features --recording trace.csv` prints as "e17_ratio".
  double e17_ratio = kNaN;
  std::vector<std::string> missing;  ///< why a field is NaN ("no hold phase", ...), one entry per reason
};

/// Measures one press from its trace rows (time order). target_force_N is what the press regulated to.
PressMeasurement MeasurePress(const std::string& material, double modulus_MPa, double target_force_N,
                              const std::vector<TraceRow>& rows);

/// Whether a finding's criterion holds for this run.
enum class FindingVerdict {
  kYes,
  kNo,
  kReportOnly,     ///< the issue asks for the number, with no criterion
  kNotMeasurable,  ///< a press it needs did not run or did not give the quantity (this_run says which)
};
/// "yes", "no", "reported", "not measurable".
const char* VerdictName(FindingVerdict verdict);

/// One row of the paper-vs-run table.
struct PaperFinding {
  std::string figure;     ///< "Fig 9", "Fig 10", ..., or the behaviour's name ("servo")
  std::string finding;    ///< what is compared, in a few words
  std::string paper;      ///< the paper's number or description
  std::string criterion;  ///< what must hold for "yes" (empty for kReportOnly)
  std::string this_run;   ///< this run's numbers, each named with its unit
  FindingVerdict verdict = FindingVerdict::kNotMeasurable;
};

/// The findings over the presses of one experiment (any order; a material the paper names but this run did not
/// press makes the findings that need it kNotMeasurable). Orderings ("grows from aluminium to 30 00") go from the
/// stiffest to the softest press by modulus.
std::vector<PaperFinding> ComparePaperFindings(const std::vector<PressMeasurement>& presses);

/// The rows as a Markdown section: a "## Paper vs this run" heading, a line on what it is, and the table
/// | figure | finding | paper | this run | criterion | holds |.
std::string PaperFindingsMarkdown(const std::vector<PaperFinding>& findings);

/// The label the table gives a material: "Al", "50A", "30A", "50 00", "30 00" for the paper's five, else its name.
std::string FindingMaterialLabel(const std::string& material);

}  // namespace palpate
