#pragma once
// The BioTac's electrode geometry and the facet frame P, as fixed numbers of the sensor (no file is read).

#include <array>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace palpate {

/// The 19 impedance electrodes of the original BioTac in the sensor frame B (+x toward the tip, -z toward the pad,
/// origin at the tip-hemisphere centre), the facet frame P of the paper's Figure 1B, and the normal matrix N of the
/// paper's force equation (NORMAL AND TANGENTIAL FORCE EXTRACTION: F = diag(S) N (E - E_rest)).
/// Electrodes are named E1..E19 (1-based); every array and index here is 0-based (index 0 is E1).
class BioTacGeometry {
 public:
  static constexpr int kNumElectrodes = 19;
  using ElectrodeMatrix = Eigen::Matrix<double, 3, kNumElectrodes>;

  /// Electrode centre on the core surface (m), frame B. index 0..18.
  static Eigen::Vector3d electrode_position(int index);
  /// Outward unit normal of the core at the electrode, frame B.
  static Eigen::Vector3d electrode_normal(int index);
  /// All positions (m) as columns, frame B.
  static const ElectrodeMatrix& positions();
  /// The paper's N (3x19): column i is the outward unit normal of electrode i, frame B.
  static const ElectrodeMatrix& N();

  /// The facet frame P in B: origin at the E7-E10 centroid, z_P the facet's outward normal, y_P from E10 toward
  /// E7, x_P = y_P x z_P (from E8 toward E9). docs/conventions.md, "The facet frame P".
  static const Eigen::Isometry3d& X_BP();
  static Eigen::Matrix3d R_BP() { return X_BP().linear(); }
  static Eigen::Vector3d p_BP() { return X_BP().translation(); }

  /// "E7" for index 6. Throws std::out_of_range naming the index if it is not 0..18.
  static std::string ElectrodeName(int index);
  /// 6 for "E7" (also accepts "e7" and "E07"). Throws std::invalid_argument naming the text otherwise.
  static int ElectrodeIndex(const std::string& name);
  /// Index of E<k>, k = 1..19, without checks (for constants such as kE17 below).
  static constexpr int Index(int k) { return k - 1; }
};

}  // namespace palpate
