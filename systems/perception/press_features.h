#pragma once
// Features of one press: what a robot measures of a press, reduced to a row of numbers that a classifier
// or the compliance index (compliance_index.h) turns into a judgement of the object's softness.

#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace palpate {

/// One sample of a press's time series, what a robot measures (no ground truth).
struct PressSample {
  double t = 0;                   ///< s
  double force_normal_est_N = 0;  ///< estimated normal force (facet frame z), what the controller regulates; NaN
                                  ///< when no force estimate exists (a recording without calibration)
  double indentation_m = NAN;     ///< facet travel along its normal since contact, from encoders; NaN for recordings
  double pdc = 0;                 ///< counts
  std::array<double, 19> E{};     ///< electrode counts E1..E19 (E[0] is E1)
  int phase = 0;                  ///< supervisor phase (systems/controllers/exploration_supervisor.h), -1 unknown
};

/// How a press is segmented. The defaults suit the simulated press (target 10 N, 100 Hz) and the penn-bolt
/// recordings (squeeze until PDC rose by 100-200 counts).
struct PressFeatureOptions {
  // Contact onset (used when no sample carries a phase; with phases the onset is the first press-phase sample).
  double contact_force_N = 0.5;  ///< contact when the force estimate reaches this ...
  double baseline_s = 0.5;       ///< ... or PDC rises above mean + max(pdc_sigmas sigma, pdc_min_counts) of
  double pdc_sigmas = 10.0;      ///<     the first baseline_s seconds ...
  double pdc_min_counts = 5.0;
  int consecutive_samples = 3;  ///< ... for this many samples in a row; the onset is the first of them
  double guard_s = 0.1;         ///< samples closer than this before the onset are left out of the tare
  // Bands over which slopes are fitted: fractions of the target force (or, without force, of the PDC saturation).
  double band_low = 0.25;
  double band_high = 0.75;
  double mid_force_fraction = 0.5;  ///< indentation per newton is read where the loading force crosses this
  double target_tolerance = 0.05;   ///< "at target": force >= (1 - tolerance) x target
  double min_drop_counts = 5.0;     ///< electrode drops below this are noise (ratio NaN, spread weights 0)
  /// Without phases or force at target (a recording), the hold is the first hold_window_s seconds after the PDC
  /// first reaches (1 - hold_level_tolerance) x its mean rise over the contact.
  double hold_window_s = 3.0;
  double hold_level_tolerance = 0.1;
  double relaxation_window_s = 0.5;  ///< PDC relaxation compares the first and last this-many seconds of the hold
};

/// The features of one press (the contact is the first press phase with phases, else the longest run of samples
/// in contact; its tare the non-contact samples before it). Fields carry the unit of their CSV name (N/mm, mm, counts, s), not SI, because they
/// are read as a table. NaN where not measurable (no encoders in a recording, no force estimate, no hold, ...).
struct PressFeatures {
  // Force vs encoder indentation (need force and encoders).
  double slope_N_per_mm = NAN;        ///< loading, least squares of F on indentation over the band
  double indentation_per_N_mm = NAN;  ///< secant at mid-force: indentation at F = mid_force_fraction x target
                                      ///< (least-squares line of indentation on F over the band) / that force
  double hysteresis = NAN;            ///< loop work / loading work: (int F dd over the whole contact) divided by
                                      ///< int F dd up to the end of the hold; 0 elastic, 1 fully dissipative.
                                      ///< Negative when the force estimate leads the encoders around the loop
                                      ///< (arm vibration, estimator lag). NaN without the unload: a simulated
                                      ///< press reaches it only with a scenario duration_s past the hold
  double force_exponent = NAN;        ///< d ln F / d ln indentation over the band (1 linear, 1.5 Hertz sphere)
  // PDC (fluid pressure), tared.
  double pdc_rise_rate_counts_per_s = NAN;  ///< loading, least squares of PDC on t over the band
  double pdc_per_N = NAN;                   ///< loading, least squares of PDC on F over the band (needs force)
  double pdc_saturation_counts = NAN;       ///< PDC rise at hold (mean over the hold)
  /// (PDC rise at the hold's start - at its end) / rise at its start: a held grip on a viscoelastic object relaxes
  /// (position-held recordings); under force control the object creeps instead and this stays near 0.
  double pdc_relaxation = NAN;
  // Electrodes (drops E_rest - E, positive = compressed), at hold.
  double e17_drop_counts = NAN;
  double e7_e10_drop_counts = NAN;  ///< mean of E7..E10
  double e17_ratio = NAN;           ///< e17_drop / e7_e10_drop (NaN if e7_e10_drop < min_drop_counts)
  /// Sum over E1..E19 of |E_rest - E| at hold / PDC rise at hold: for the same fluid pressure a rigid object
  /// deforms the skin (and so the electrodes) more than a soft one, which gives way instead.
  double electrode_change_per_pdc = NAN;
  double time_to_target_s = NAN;  ///< from contact onset to force >= (1 - tolerance) target
  /// Curvature feature: drop-weighted RMS distance (mm) of the electrodes from the drop centroid, at hold. A flat
  /// object spreads the deformation over the facet, a small sphere concentrates it; softness also spreads it,
  /// which is why the paper says curvature must be estimated together with compliance.
  double electrode_spread_mm = NAN;
  double compliance_index = NAN;  ///< ComplianceIndex (compliance_index.h); higher = softer; NaN without force
                                  ///< and encoders

  // Diagnostics (not columns).
  bool contact = false;
  double t_contact_s = NAN;
  /// RecordingComplianceIndex (compliance_index.h): another quantity than compliance_index, for recordings with
  /// PDC and electrodes only; not a column.
  double recording_compliance_index = NAN;

  /// CSV column names, stable order (all start with "feat_").
  static const std::vector<std::string>& Names();
  /// The values in Names() order.
  std::vector<double> Values() const;
  /// Number of columns (Names().size()), for allocation-free users.
  static constexpr int kNumColumns = 15;
  /// The values into a caller's array (no allocation).
  void ValuesInto(std::array<double, kNumColumns>* out) const;
  /// The inverse of Values (for a row read back from results.csv); throws std::invalid_argument on a wrong size.
  static PressFeatures FromValues(const std::vector<double>& values);
};

/// Features of one press from its samples (time order). target_force_N is the force the press regulated to (the
/// band and mid-force are fractions of it); with target_force_N <= 0 or no force in the samples the force-based
/// features are NaN. Does not allocate (the online block calls the same core).
PressFeatures ComputePressFeatures(const std::vector<PressSample>& samples, double target_force_N,
                                   const PressFeatureOptions& options = {});

/// The same over a ring buffer: sample i (0 = oldest) is data[(head + i) % capacity], i < count.
PressFeatures ComputePressFeaturesRing(const PressSample* data, int capacity, int head, int count,
                                       double target_force_N, const PressFeatureOptions& options = {});

}  // namespace palpate
