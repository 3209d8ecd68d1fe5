#pragma once
// ExplorationTrace: the recorder of one simulated (or deployed) press. At the trace rate (the BioTac's 100 Hz by
// default) it records everything the seed paper's Figures 5-11 plot, keeps the rows in memory for the summary, and
// streams them to trace.csv as it goes. trace.csv starts with the recording columns (t_s, E1..E19, PDC, PAC, TDC,
// TAC, Fx_ref, Fy_ref, Fz_ref: the true force the fingertip applies, in B), so a trace is also a valid recording
// for `palpate calibrate` and `palpate features`.
//
//   frame (BioTacFrame) ------------+
//   encoders (14) ------------------+
//   force_P_est (3), force_B_est (3)+--> ExplorationTrace --> trace.csv, rows()
//   phase (1), stop_reason (1) -----+
//   force_d (3, P: F_des) ----------+
//   servo_angles (2: beta, gamma) --+
//   contact_wrench_B (6: truth) ----+
//   object_indentation (2: truth) --+
//   contact_normal_W (3: truth) ----+
//   biotac_pose (X_WB: truth) ------+

#include <array>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "systems/controllers/controller_math.h"
#include "systems/framework/leaf_system.h"
#include "systems/sensors/biotac_frame.h"

namespace palpate {

struct TraceRow {
  double t = 0;
  BioTacFrame frame;
  Eigen::Vector3d F_ref_B = Eigen::Vector3d::Zero();   ///< true force of the fingertip on the object, B
  Eigen::Vector3d F_true_P = Eigen::Vector3d::Zero();  ///< the same in the facet frame P (z: normal)
  Eigen::Vector3d F_est_P = Eigen::Vector3d::Zero();
  Eigen::Vector3d F_est_B = Eigen::Vector3d::Zero();
  /// The supervisor's desired force in P (z: the press's F_des ramp; flat while the press pauses to align).
  Eigen::Vector3d F_des_P = Eigen::Vector3d::Zero();
  double phase = 0, stop_reason = 0;
  double beta = 0, gamma = 0;                               ///< the servo's pitch and roll corrections (rad)
  Eigen::Vector3d p_WP_encoders = Eigen::Vector3d::Zero();  ///< facet position from the drive-side encoders
  Eigen::Vector3d z_P_encoders = Eigen::Vector3d::Zero();   ///< facet normal from the encoders
  /// The true facet normal (the links' pose, X_WB R_BP) vs the true surface normal under the contact (deg): what the
  /// orientation servo, which sees only the skin, aligns.
  double tilt_error_deg = 0;
  /// The facet normal the robot believes (drive-side encoders) vs the true surface normal (deg). It differs from
  /// tilt_error_deg by the cable stretch under the press (the wrist cables turn the facet ~3 deg at 10 N).
  double tilt_error_encoders_deg = 0;
  double indentation_encoder = 0;  ///< facet travel along its normal since the press began (m, encoders)
  double object_indentation_max = 0, object_indentation_mean = 0;  ///< truth (m)
  Eigen::Matrix<double, 7, 1> q = Eigen::Matrix<double, 7, 1>::Zero();
  /// The BioTac's true pose (the links' side, truth; kept in memory for the viewer's frames, not in trace.csv).
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
};

struct ExplorationTraceOptions {
  double rate_hz = 100.0;
  std::string csv_path;     ///< empty: memory only
  int reserve_rows = 4000;  ///< rows preallocated (40 s at 100 Hz)
};

class ExplorationTrace final : public LeafSystem {
 public:
  ExplorationTrace(ExplorationTraceOptions options, std::shared_ptr<const RobotModel> model);
  ~ExplorationTrace() override;

  const std::vector<TraceRow>& rows(const Context& root) const;
  void Flush(const Context& root) const;
  /// The CSV header (recording columns first).
  static std::string CsvHeader();
  /// The measured fields of a row a press's features read (t, F_est_P, indentation_encoder) at the precision
  /// trace.csv holds them, so that features computed in memory equal those computed from the file (summary.json,
  /// `palpate features` and a sweep's rows agree to the last digit). The other fields are kept as they are.
  static TraceRow AsWritten(const TraceRow& row);

  struct Storage;

 private:
  void Record(const LeafContext& c) const;
  ExplorationTraceOptions options_;
  RobotModelAccess model_;
  int storage_ = -1;
  int in_frame_, in_enc_, in_fp_, in_fb_, in_phase_, in_reason_, in_fd_, in_angles_, in_wrench_, in_indent_, in_normal_,
      in_pose_;
};

}  // namespace palpate
