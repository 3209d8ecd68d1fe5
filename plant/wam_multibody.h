#pragma once
// WamMultibody: the Simbody WAM with cable drives, the BH8-280 hand, one finger (joints fixed) and the BioTac body,
// as an ODE right-hand side for the plant block (the lead composes it with the skin contact).
//
// State x (28 doubles): [q(7) u(7) theta_m(7) omega_m(7)]: link angles and rates (Simbody), drive angles and rates
// (kept outside Simbody, in joint units). Per joint j:
//   link:   M(q) udot + h(q, u) = tau_cable + tau_friction + J_B^T F_Bo_W
//   drive:  I_m,j omega_m,j' = tau_cmd,j - tau_cable,j
//   tau_cable,j    = k_j (theta_m,j - q_j) + d_j (omega_m,j - u_j)
//   tau_friction,j = -fv_j u_j - fc_j tanh(u_j / v_c)
// The encoders read theta_m (drive side), so cable stretch is invisible to the controller, as on the real WAM.
//
// Choices (documented because they are not published):
// - Friction (Sousa 2014, identified at the joint with rigid cables) acts on the LINK coordinate: the identified
//   model relates commanded torque to link motion, and the links' larger inertia keeps the smoothed Coulomb term
//   less stiff than it would be on the rotors. Coulomb is smoothed as fc tanh(u / v_c), v_c = 0.05 rad/s
//   (WamConfig.coulomb_velocity_scale): 76% of fc at 0.05 rad/s, 99% above 0.13 rad/s. The smoothing is numerical,
//   not measured: its slope fc / v_c on the light wrist links sets the fastest eigenvalue of the arm (below), and
//   v_c = 0.01 rad/s made it -1920 1/s, which held the explicit integrators to ~1 ms steps and doubled the cost of
//   a press; at 0.05 rad/s it is -503 1/s and one step spans a 2 ms control period. The presses move the joints
//   at ~0.01 rad/s, where the friction is then about a quarter of fc: a weaker stick that the force loop's
//   integral action does not notice at hold.
// - The J2/J3 and J5/J6 cable differentials are ignored: each drive is one reflected inertia on its own joint.
// - Cable stiffness rule: k_j = s * tau_cont,j^2 / (1 N m) (CableStiffnessRule in wam_parameters.h: stiffness grows
//   with the square of what a drive is sized for, so the 10 N deflection is dominated by the wrist cables, as the
//   seed paper says, while gravity sags the arm by only millimetres). s is fitted by FitCableStiffness
//   (cable_drive_fit.h) so that, in the pressing pose with the drives locked, 10 N along the facet normal at the
//   facet deflects the fingertip 13.5 mm (the paper's ~15 mm encoder-measured indentation on aluminium, minus
//   ~1.4 mm of skin). Result s = 0.6631 1/(N m rad): k = 2599 4701 1664 476 31.6 31.6 1.23 N m/rad
//   (WamConfig.cable_stiffness). Gravity in the pressing pose stretches J2 by 7 mrad and J4 by 11 mrad: the true
//   fingertip sits about 8 mm below where the encoders put it.
// - Damping: d_j = 2 zeta sqrt(k_j I_m,j), zeta = WamConfig.cable_damping_ratio = 0.3, the damping ratio of the
//   rotor oscillating against a link held still (the drive mode).
// - Drive modes: sqrt(k/I_m) = 45 77 59 71 168 168 173 rad/s. The linearized 28-state system at rest in the pressing
//   pose (wam_multibody_test, FastestEigenvalueOfTheDriveModes): fastest eigenvalue -81 +/- 190i 1/s (|.| = 207)
//   with friction off; with friction on the smoothed Coulomb slope fc/v_c at u = 0 adds a real one at -503 1/s
//   (-1920 1/s with v_c = 0.01), which bounds explicit steps (RK4: h < 2.8/503 = 5.6 ms).

#include <array>
#include <memory>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "systems/robot/wam_parameters.h"

namespace palpate {

/// Who computes the link dynamics in CalcDerivatives and the BioTac kinematics.
enum class WamDynamics {
  kSimbody,  ///< Simbody's realization (the reference)
  kFast,     ///< ArticulatedBodyDynamics, compiled from the same Simbody model (agrees to ~1e-13)
};

/// Parses "simbody" / "fast"; throws ParseError (systems/common/text_parse.h) naming `what` otherwise.
WamDynamics ParseWamDynamics(const std::string& text, const std::string& what);
const char* WamDynamicsName(WamDynamics dynamics);

struct WamMultibodyOptions {
  bool friction = true;  ///< viscous + smoothed Coulomb joint friction
  bool damping = true;   ///< cable damping d_j
  /// The recursion by default: the same dynamics as Simbody's to ~1e-13 at about a tenth of the cost.
  WamDynamics dynamics = WamDynamics::kFast;
};

class WamMultibody {
 public:
  static constexpr int kNumJoints = 7;
  static constexpr int kNumStates = 28;
  using Vector6d = Eigen::Matrix<double, 6, 1>;

  explicit WamMultibody(const WamConfig& config, const WamMultibodyOptions& options = WamMultibodyOptions{});
  ~WamMultibody();
  WamMultibody(const WamMultibody&) = delete;
  WamMultibody& operator=(const WamMultibody&) = delete;

  int num_states() const { return kNumStates; }
  const WamConfig& config() const { return config_; }
  const std::array<double, 7>& stiffness() const { return k_; }
  const std::array<double, 7>& damping() const { return d_; }

  /// xdot = f(x, tau_cmd, F_Bo_W). F_Bo_W: spatial force [torque; force] on the BioTac body at B's origin, in W.
  /// Allocation-free apart from what Simbody allocates inside realize() (none with WamDynamics::kFast).
  void CalcDerivatives(const double* x, const Eigen::Ref<const Eigen::VectorXd>& tau_cmd, const Vector6d& F_Bo_W,
                       double* xdot);
  /// X_WB and V_WB = [w; v] of the BioTac frame B.
  Eigen::Isometry3d CalcBioTacPose(const double* x);
  Vector6d CalcBioTacVelocity(const double* x);
  /// Both at once, from one realization (what a right-hand side needs).
  void CalcBioTacKinematics(const double* x, Eigen::Isometry3d* X_WB, Vector6d* V_WB);
  /// Kinetic energy of links and rotors + gravity potential + cable spring energy (J). Always from Simbody.
  double CalcTotalEnergy(const double* x);
  /// A state at rest at link angles q with the drives wound up to hold the arm against gravity; tau_hold receives
  /// the drive torques that keep it there (= the gravity torques). The cable stretch is (theta_m - q) = g(q) / k.
  void MakeRestState(const Eigen::Ref<const Eigen::VectorXd>& q, double* x, Eigen::Ref<Eigen::VectorXd> tau_hold);

 private:
  struct Impl;
  void SetSimbodyState(const double* x);
  void SetFastState(const double* x);
  WamConfig config_;
  WamMultibodyOptions options_;
  std::array<double, 7> k_{}, d_{};
  std::unique_ptr<Impl> impl_;
};

}  // namespace palpate
