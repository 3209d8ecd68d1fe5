#pragma once
// Electrode-based force estimate of the seed paper (NORMAL AND TANGENTIAL FORCE EXTRACTION), with taring and the
// calibration file.

#include <array>
#include <limits>
#include <string>

#include <Eigen/Core>

#include "systems/sensors/biotac_frame.h"

namespace palpate {

/// The scales S of F = diag(S) N (E_rest - E) and where they came from; stored as JSON:
///   {"format": "palpate.force_calibration", "version": 1, "S": [Sx, Sy, Sz], "frame": "P",
///    "sensor_id": "...", "fitted_from": "...", "notes": "...",
///    "rms_error_N": [..3], "rms_error_percent": [..3],           (optional)
///    "pdc_knee_counts": k, "pdc_scale_N_per_count": s}           (optional, both or neither: the PDC fusion)
/// S is in newtons per count. Unset S is NaN: an estimator refuses to run without a calibration.
/// "frame" says along which axes the three scales act (absent: "B", as files written before it existed):
///   "B"  F_B = diag(S) N_B (E_rest - E), the seed paper's equation in the sensor frame (x_B the long axis);
///   "P"  F_P = diag(S) N_P (E_rest - E), N_P = R_PB N_B: the same equation with the electrode normals expressed in
///        the facet frame P (the paper's Figure 1B local frame), and F_B = R_BP F_P.
/// Why P is the default of the fits (ForceCalibrationFit): the electrodes sense normal force (the skin pressed onto
/// the facet electrodes) and tangential force (the skin dragged over the core, seen by the side and shaft
/// electrodes) with different sensitivities. With the facet parallel to the surface, as in the paper's calibration
/// and its presses, the P axes separate the two and each gets its own scale. In B the long axis mixes them
/// (x_B = 0.5 F_n + 0.866 F_t,axial) and a single Sx cannot scale both; worse, the electrodes that see the axial
/// drag (E17-E19, E2-E6, E12-E16) have normals with no x component, so N_B puts the drag along z_B and never along
/// x_B: on the simulated force plate the x_B error was 12.7% of the range in B, against 12.3% for an ideal normal
/// sensor blind to axial drag (diagrams/force_plate_calibration.cc).
struct ForceCalibration {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  enum class Frame { kSensor, kFacet };  ///< "B", "P"
  Eigen::Vector3d S{kNaN, kNaN, kNaN};
  Frame frame = Frame::kSensor;
  std::string sensor_id;
  std::string fitted_from;
  std::string notes;
  Eigen::Vector3d rms_error_N{kNaN, kNaN, kNaN};
  Eigen::Vector3d rms_error_percent{kNaN, kNaN, kNaN};
  /// Optional fusion with the fluid pressure ("pdc_knee_counts", "pdc_scale_N_per_count"; absent: the paper's
  /// electrode estimator alone): F_P.z += pdc_scale x max(0, PDC - PDC_rest - pdc_knee). The electrodes see the skin
  /// pressed onto the core; where a soft object wraps the fingertip much of the load is carried by the fluid instead
  /// (contact pressure balanced by fluid pressure, no gap change), which only PDC sees. A rigid plate's contact is
  /// small, and its PDC rise levels off (at ~720 counts above rest for this model; docs/skin-model.md): pressure
  /// beyond that knee is the wrap's load. The knee comes from the rigid-plate recording, the scale from one on a soft
  /// pad (CalibrateOnSimulatedForcePlate).
  double pdc_knee = kNaN;
  double pdc_scale = kNaN;

  bool valid() const { return S.allFinite(); }
  bool has_pdc_fusion() const { return std::isfinite(pdc_knee) && std::isfinite(pdc_scale); }
  /// Throws std::runtime_error naming the file and the field (or the JSON parse position) on any problem.
  static ForceCalibration Load(const std::string& path);
  /// Throws std::runtime_error if the file cannot be written or S is not finite.
  void Save(const std::string& path) const;
};

struct ForceEstimatorConfig {
  ForceCalibration calibration;
  /// Frames averaged for E_rest and the PDC resting level at the start (0.5 s at 100 Hz); the sensor must not touch
  /// anything during them.
  int tare_frames = 50;
  /// A contact is declared when PDC exceeds its resting mean by max(contact_pdc_sigmas x sigma, contact_pdc_min_counts).
  double contact_pdc_sigmas = 10.0;
  double contact_pdc_min_counts = 5.0;
};

/// One estimate. F is the force the fingertip applies to the object (what a force plate under it reads); the force
/// the object exerts on the sensor is -F. Pressing the facet onto a plate gives F along +z_P (positive F_P.z).
struct ForceEstimate {
  Eigen::Vector3d F_B = Eigen::Vector3d::Zero();  ///< N, sensor frame B
  Eigen::Vector3d F_P = Eigen::Vector3d::Zero();  ///< N, facet frame P
  bool tared = false;                             ///< false while E_rest is still being averaged (F is zero then)
  bool in_contact = false;                        ///< PDC above its resting level by the contact threshold
};

/// The seed paper's force estimator:  F = diag(Sx, Sy, Sz) N (E_rest - E),  with N the 3x19 matrix of electrode
/// normals (BioTacGeometry::N), in the sensor frame B or with the normals expressed in the facet frame P, as the
/// calibration says (ForceCalibration::frame). The paper writes (E - E_rest); counts FALL under compression, so with
/// drops E_rest - E the scales are positive and F is the force the fingertip applies to the object (see
/// ForceEstimate). E_rest is tared from the first tare_frames frames. Update() allocates nothing and never throws.
class ForceEstimator {
 public:
  static constexpr int kNumElectrodes = BioTacFrame::kNumElectrodes;
  using ElectrodeArray = std::array<double, kNumElectrodes>;

  /// Throws std::invalid_argument if the calibration is unset or the tare settings are not positive.
  explicit ForceEstimator(const ForceEstimatorConfig& config);

  /// N (E_rest - E): the uncalibrated sum of normals weighted by drops (counts), frame B.
  static Eigen::Vector3d WeightedNormalSum(const ElectrodeArray& drops);
  /// The force (N) in frame B from drops: diag(S) N drops, or R_BP diag(S) R_PB N drops for a facet-frame
  /// calibration.
  Eigen::Vector3d ForceFromDrops_B(const ElectrodeArray& drops) const;
  /// The same for any calibration scales S acting in `frame` (used by the fit, which has no estimator).
  static Eigen::Vector3d ForceFromWeightedSum_B(const Eigen::Vector3d& weighted_normal_sum_B, const Eigen::Vector3d& S,
                                                ForceCalibration::Frame frame);
  /// The calibration's PDC fusion applied to an electrode estimate F_B, for a PDC rise (counts above rest); F_B
  /// unchanged without a fusion. Shared by Evaluate() and ForceCalibrationFit::Evaluate.
  static Eigen::Vector3d WithPdcFusion_B(const ForceCalibration& calibration, const Eigen::Vector3d& F_B,
                                         double pdc_rise);
  /// A vector in B expressed in P (R_PB v).
  static Eigen::Vector3d ToFacetFrame(const Eigen::Vector3d& v_B);

  /// Feeds one frame: tares during the first tare_frames frames, then estimates.
  const ForceEstimate& Update(const BioTacFrame& frame);
  /// The estimate for frame with the current tare, changing nothing (zero force while not tared).
  ForceEstimate Evaluate(const BioTacFrame& frame) const;
  /// Forgets E_rest: the next tare_frames frames are averaged again (re-taring against baseline drift).
  void Retare();
  /// Sets E_rest and the PDC resting level directly (e.g. from a recording's pre-contact frames).
  void SetRest(const ElectrodeArray& electrode_rest, double pdc_rest, double pdc_sigma);

  bool tared() const { return estimate_.tared; }
  const ElectrodeArray& electrode_rest() const { return e_rest_; }
  double pdc_rest() const { return pdc_rest_; }
  double pdc_sigma() const { return pdc_sigma_; }
  double contact_threshold() const;
  const ForceEstimate& estimate() const { return estimate_; }
  const ForceEstimatorConfig& config() const { return config_; }

 private:
  ForceEstimatorConfig config_;
  ElectrodeArray e_rest_{}, e_sum_{};
  double pdc_rest_ = 0, pdc_sigma_ = 0, pdc_sum_ = 0, pdc_sum2_ = 0;
  int tare_count_ = 0;
  ForceEstimate estimate_;
};

}  // namespace palpate
