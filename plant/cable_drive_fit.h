#pragma once
// FitCableDrive: the fit of the WAM's cable-drive law (CableSpringTorque, wam_parameters.h) to the seed paper's
// Figure 9 on aluminium: soft at first (about 6 mm of encoder-measured indentation at 1 N, skin included), then stiff
// (about 15 mm at 10 N). Rules: k_hi,j = s CableStiffnessRule(tau_cont,j), k_lo,j = r k_hi,j,
// tau0,j = CableSlackRule(b, tau_cont,j); r is given, s and b are the two numbers fitted to two deflections.
//
// The deflection is the nonlinear static one (Newton on the link equilibrium, gravity's change with q included) of the
// facet origin along the facet normal, under a force of the given size pushing the facet back along -z_P (the
// reaction of the surface it presses on), with the drives locked at the angles that hold the arm at the pose against
// gravity through the nonlinear law. The fit is about the operating point the press starts from: the drives are
// seated at the gravity torques of the pressing pose (the centre of each drive's soft zone), so the press's first
// newton meets every drive at its softest, whether gravity loads it heavily (the shoulder and elbow) or hardly (the
// wrist, whose gravity torque the press reverses at about 1.4 N). Uses DhRobotModel (no Simbody); cable_drive_fit_test checks
// it through the Simbody plant.

#include <array>

#include <Eigen/Core>

#include "systems/robot/wam_parameters.h"

namespace palpate {

struct CableDriveFitTargets {
  double force_low = kCableFitForceLow;              ///< N
  double deflection_low = kCableFitDeflectionLow;    ///< m
  double force_high = kCableFitForceHigh;            ///< N
  double deflection_high = kCableFitDeflectionHigh;  ///< m
  double soft_ratio = kCableSoftRatio;               ///< r = k_lo / k_hi, in (0, 1]
};

struct CableDriveFitResult {
  double scale = 0.0;                                                   ///< s (1/rad)
  double slack_fraction = 0.0;                                          ///< b
  std::array<double, 7> stiffness{}, soft_stiffness{}, slack_torque{};  ///< k_hi, k_lo (N m/rad), tau0 (N m)
  std::array<double, 7> seat_torque{};                                  ///< tau_s: the gravity torques at q_press (N m)
  double deflection_low = 0.0, deflection_high = 0.0;                   ///< at the fitted s, b (m)
  int iterations = 0;                                                   ///< of the outer search on b
};

/// `config` with its cable laws set by the three rules from s, r and b (the seat torques are left as they are).
WamConfig WithCableRules(const WamConfig& config, double scale, double soft_ratio, double slack_fraction);

/// Facet deflection (m, positive = pushed back) with the drives locked, for config's cable laws.
double CalcLockedDriveFacetDeflection(const WamConfig& config, const Eigen::Ref<const Eigen::VectorXd>& q,
                                      double force);

struct CableFitResult {
  double scale = 0.0;                 ///< s (1/rad)
  std::array<double, 7> stiffness{};  ///< k_j = s CableStiffnessRule(tau_cont,j) (N m/rad)
  double deflection = 0.0;            ///< at the fitted s (m)
  int iterations = 0;
};

/// The linear drives' fit (DefaultWamConfig's kCableLinearScale): k_j = s CableStiffnessRule(tau_cont,j) with
/// k_lo = k_hi and no slack, s such that CalcLockedDriveFacetDeflection(q_press, force) = target (13.5 mm at 10 N:
/// Figure 9's 15 mm less about 1.4 mm of skin). Throws std::invalid_argument for a force or target <= 0 and
/// std::runtime_error if it fails.
CableFitResult FitCableStiffness(const WamConfig& config, const Eigen::Ref<const Eigen::VectorXd>& q_press,
                                 double force = 10.0, double target = 0.0135);

/// Seats the drives at q_press (cable_seat_torque = the gravity torques there) and fits s and b so that the
/// locked-drive deflections at q_press are the targets. Throws std::invalid_argument for
/// targets out of range and std::runtime_error if no b in [1e-4, 10] reaches deflection_low.
CableDriveFitResult FitCableDrive(const WamConfig& config, const Eigen::Ref<const Eigen::VectorXd>& q_press,
                                  const CableDriveFitTargets& targets = CableDriveFitTargets{});

}  // namespace palpate
