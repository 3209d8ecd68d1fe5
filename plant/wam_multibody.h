#pragma once
// WamMultibody: the Simbody WAM with cable drives, the BH8-280 hand, one finger (joints fixed) and the BioTac body,
// as an ODE right-hand side for the plant block (the lead composes it with the skin contact).
//
// State x (28 doubles): [q(7) u(7) theta_m(7) omega_m(7)]: link angles and rates (Simbody), drive angles and rates
// (kept outside Simbody, in joint units). Per joint j:
//   link:   M(q) udot + h(q, u) = tau_cable + tau_friction + J_B^T F_Bo_W
//   drive:  I_m,j omega_m,j' = tau_cmd,j - tau_cable,j
//   tau_cable,j    = tau_spring,j(theta_m,j - q_j) + c_j (omega_m,j - u_j)
//   tau_spring,j   = CableSpringTorque (wam_parameters.h): soft about the load the drive is seated at, stiff away
//   c_j            = 2 zeta sqrt(dtau_spring,j/dd I_m,j), the damping of the drive mode at its tangent stiffness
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
// - Cable law (docs/contact-drive.md): a stiff cable k_hi,j in series with a slack that a load change of about
//   tau0,j takes up, centred on the seat torque tau_s,j (the gravity torque of the pressing pose), so that the
//   drive's stiffness is k_lo,j = r k_hi,j for small load changes and k_hi,j for large. Rules: k_hi,j = s tau_cont,j^2
//   / (1 N m) (CableStiffnessRule: the 10 N deflection is dominated by the wrist cables, as the seed paper says, while
//   gravity sags the arm by millimetres), tau0,j = b tau_cont,j (CableSlackRule), r = 0.1 chosen; s and b fitted by
//   FitCableDrive (cable_drive_fit.h) so that in the pressing pose with the drives locked the facet deflects 4.5 mm
//   at 1 N and 13.6 mm at 10 N along its normal (the paper's Figure 9 on aluminium, skin excluded).
// - Damping: zeta = WamConfig.cable_damping_ratio = 0.3, the damping ratio of the rotor oscillating against a link
//   held still (the drive mode), at the law's tangent stiffness.
// - Drive modes: sqrt(k_hi/I_m) from 54 rad/s (J1) to 206 rad/s (J5, J6) loaded, sqrt(k_lo/I_m) = 0.32 of that at the
//   seat. The stiffest eigenvalue of the linearized 28-state system in the pressing pose (wam_multibody_test,
//   FastestEigenvalueOfTheDriveModes) is set by the smoothed Coulomb slope fc/v_c at u = 0, a real one at -503 1/s,
//   which bounds explicit steps (RK4: h < 2.8/503 = 5.6 ms); the drives are softest there.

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
  /// tau_cable of joint j at a stretch theta_m - q and its rate omega_m - u (damping included unless the options
  /// turn it off), what CalcDerivatives applies.
  double CalcCableTorque(int j, double stretch, double stretch_rate) const;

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
  // Joint j's drive damping (N m s/rad) at the spring torque it carries: 2 zeta sqrt(k_tangent I_m).
  double DriveDamping(int j, double spring_torque) const;
  WamConfig config_;
  WamMultibodyOptions options_;
  std::array<CableLaw, 7> laws_{};
  std::array<bool, 7> linear_{};            ///< the law is the linear spring k_hi d
  std::array<double, 7> linear_damping_{};  ///< 2 zeta sqrt(k_hi I_m), a linear drive's damping
  std::unique_ptr<Impl> impl_;
};

}  // namespace palpate
