#pragma once
#include <memory>
#include <optional>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "systems/controllers/controller_math.h"
#include "systems/framework/leaf_system.h"
#include "systems/robot/robot_model.h"
#include "systems/sensors/biotac_frame.h"

namespace palpate {

/// The phases of the exploratory movement (the paper's reach / normal contact / press, then hold and retract).
enum class ExplorationPhase { kReach = 0, kApproach = 1, kPress = 2, kHold = 3, kRetract = 4, kDone = 5, kStopped = 6 };
/// Why the supervisor stopped (its "stop_reason" output). Not hardware/stop_reason.h's StopReason, which says why a
/// hardware run ended; the executor's safety monitor and this supervisor stop independently.
enum class SupervisorStopReason {
  kNone = 0,
  kForceOverLimit = 1,
  kLostContact = 2,
  kEstimatorSaturated = 3,
  kNoContact = 4,
};
/// "reach", "approach", ...
const char* PhaseName(ExplorationPhase phase);
/// The phase a "phase" signal (the supervisor's output, a trace's column) carries; nullopt for a number that is no
/// phase.
std::optional<ExplorationPhase> PhaseOf(double phase_signal);
/// PhaseName of the signal; "unknown" for a number that is no phase.
const char* PhaseName(double phase_signal);
/// "none", "force_over_limit", "lost_contact", "estimator_saturated", "no_contact".
const char* StopReasonName(SupervisorStopReason reason);
/// StopReasonName of a "stop_reason" signal; "unknown" for a number that is no reason.
const char* StopReasonName(double reason_signal);

struct ExplorationSupervisorConfig {
  double rate_hz = 500.0;
  std::string frame_name = "facet";
  /// X_WP at the end of the reach, given a priori (the paper: "provided a priori or estimated by machine vision").
  /// The approach then moves along its z_P (the facet normal, toward the object).
  Eigen::Isometry3d approach_pose = Eigen::Isometry3d::Identity();
  double reach_duration_s = 2.0;        ///< minimum-jerk reach from the first tick's pose
  double approach_speed = 0.01;         ///< m/s along z_P of approach_pose
  double approach_max_distance = 0.08;  ///< m: no contact by then -> stop (kNoContact)
  double contact_force_N = 0.5;         ///< contact: F_P.z at or above this ...
  double contact_pdc_counts = 30.0;     ///< ... or PDC this far above its level at the approach start (or first frame)
  double target_force_N = 10.0;         ///< the press's normal force
  double force_rate_N_per_s = 4.0;      ///< ramp of F_des (press up, unload down)
  /// Press: F_des stops rising while the facet is not yet normal to the surface, i.e. while an electrode pair
  /// (E8/E9, E7/E10) is out of balance by more than this: |r_a - r_b| / mean(r_a, r_b), r the drop from rest as a
  /// fraction of the resting count. The paper: the robot "took longer to reach 10 N on soft materials because it
  /// needed to constantly adjust its fingertip orientation". Without the wait, from aluminium tilted 20 deg the force
  /// loop pressed the facet's edge to 35-43 N (the edge reads low) before the servo, at 5 deg/s, had turned the
  /// facet, and the press was lost (diagrams/scenarios/no_align_wait.yaml). 0 disables the wait.
  double align_imbalance = 0.25;
  double align_min_force_N = 1.0;  ///< ... once F_des has reached this (drops at the first touch are noise)
  double align_min_drop = 0.02;    ///< ... with mean(r_a, r_b) floored here (2% of rest)
  double align_max_wait_s = 3.0;   ///< total wait per press, after which the ramp goes on regardless
  /// Press and hold: the tangential setpoint (the contact point p_c) moves against the estimated tangential force,
  /// v = -tangential_admittance F_t (m/s per N), at most tangential_max_speed: the paper's force controller
  /// "gradually decreased the tangential force to close to zero". The cable stretch under the press (invisible to
  /// the encoders) slides the fingertip along its long axis; with the setpoint held the skin's drag grew to ~0.55 N
  /// per newton of normal force and unloaded the electrodes. 0 holds the setpoint.
  double tangential_admittance = 0.01;
  double tangential_max_speed = 0.02;  ///< m/s
  double hold_duration_s = 3.0;
  double retract_distance = 0.05;     ///< m along -z_P after unloading
  double retract_duration_s = 1.5;    ///< minimum-jerk
  double max_force_N = 25.0;          ///< |F| above this -> stop (kForceOverLimit)
  double lost_contact_force_N = 0.2;  ///< F_P.z below this (and PDC back below contact_pdc_counts) in press/hold
  double lost_contact_time_s = 0.1;   ///< ... for this long -> stop (kLostContact)
  int electrode_min_count = 0;        ///< an electrode at or below this is saturated (12-bit ADC rails)
  int electrode_max_count = 4095;     ///< ... or at or above this
};

/// The phase logic around the controllers (docs/architecture.md, "Data flow").
///
///   [ encoders (14) ] ->                         -> [ position_d (3, W), velocity_d (3, W)     ]
///   [ force (3, P)  ] -> ExplorationSupervisor   -> [ orientation_d (4), omega_d (3, W)        ]
///   [ frame         ] ->   (discrete, rate)      -> [ force_d (3, P), force_enable, servo_enable ]
///                                                -> [ compliant_axis (3, W), phase, stop_reason ]
///   reach:    minimum-jerk path (s = 10 tau^3 - 15 tau^4 + 6 tau^5) from the first tick's facet pose to approach_pose
///             (position linear, orientation slerp, both along s).
///   approach: p_d moves along the approach normal at approach_speed until contact (force or PDC threshold).
///   press:    F_des = (0, 0, F_n) in P ramps from the contact force to the target at force_rate (pausing while the
///             E8/E9 or E7/E10 pair is out of balance, align_imbalance, for at most align_max_wait_s); servo and force
///             loop on. The OSC must not fight the force loop along the facet normal n (z_P in W, current FK):
///             compliant_axis = n makes the OSC drop its position stiffness along n, and p_d's component along n
///             is set to the measured one (p_d = p_c + n n^T (p - p_c), p_c the contact point), so the force loop
///             alone moves the finger along n while the OSC holds the tangential position and the orientation;
///             p_c itself moves slowly against the estimated tangential force (tangential_admittance).
///   hold:     F_des at the target for hold_duration.
///   retract:  unload (F_des ramps down to 0), then servo and force loop off and a minimum-jerk retreat of
///             retract_distance along -n from the measured pose; then done (holds the final pose).
/// Faults (any phase before done): |F| over max_force, an estimator saturated (an electrode on an ADC rail, or a
/// non-finite force), lost contact during press/hold, no contact within approach_max_distance. Each is a safe stop:
/// hold the facet pose measured at the fault, zero force command, servo and force loop off; stop_reason says why.
/// An all-zero frame is taken as "no frame yet" (the sensor's first frame has not arrived) and not as saturation.
class ExplorationSupervisor final : public LeafSystem {
 public:
  ExplorationSupervisor(const ExplorationSupervisorConfig& config, std::shared_ptr<const RobotModel> model);
  const ExplorationSupervisorConfig& config() const { return config_; }

  /// The supervisor's state (one abstract state value): the phase logic's memory, then the outputs it holds.
  struct SupervisorState {
    bool initialized = false;  ///< the first tick has run
    ExplorationPhase phase = ExplorationPhase::kReach;
    SupervisorStopReason stop_reason = SupervisorStopReason::kNone;
    double phase_start_s = 0.0;  ///< when the phase began (retract: when the unload ended)
    /// The latched facet pose: the reach's start, the approach pose, the contact point p_c (moved against the
    /// tangential force), the pose at the unload's end or at a fault.
    Eigen::Vector3d p0 = Eigen::Vector3d::Zero();
    Eigen::Quaterniond q0 = Eigen::Quaterniond::Identity();
    double force_des_N = 0.0;     ///< F_des along z_P
    double pdc_rest = 0.0;        ///< PDC at the approach start (-1: latch it from the first real frame)
    double lost_contact_s = 0.0;  ///< how long the contact has looked lost
    bool unloaded = false;        ///< retract: the unload has ended, the retreat runs
    Eigen::Vector4d electrode_rest = Eigen::Vector4d::Zero();  ///< E7..E10 at the approach start
    double align_waited_s = 0.0;                               ///< the press's wait for the facet to align so far
    // The outputs.
    Eigen::Vector3d position_d = Eigen::Vector3d::Zero(), velocity_d = Eigen::Vector3d::Zero();
    /// w x y z; a zero quaternion until the first tick: "no pose yet" for the servo and the OSC.
    Eigen::Vector4d orientation_d = Eigen::Vector4d::Zero();
    Eigen::Vector3d omega_d = Eigen::Vector3d::Zero(), force_d = Eigen::Vector3d::Zero();
    bool force_enable = false, servo_enable = false;
    Eigen::Vector3d compliant_axis = Eigen::Vector3d::Zero();
  };
  /// The state in a context of a diagram holding this supervisor.
  const SupervisorState& state(const Context& root) const;

  const VectorInputPort& encoders_port() const { return in_enc_; }
  const VectorInputPort& force_port() const { return in_f_; }
  const AbstractInputPort<BioTacFrame>& frame_port() const { return in_frame_; }
  const VectorOutputPort& position_d_port() const { return out_.position_d; }
  const VectorOutputPort& velocity_d_port() const { return out_.velocity_d; }
  const VectorOutputPort& orientation_d_port() const { return out_.orientation_d; }
  const VectorOutputPort& omega_d_port() const { return out_.omega_d; }
  const VectorOutputPort& force_d_port() const { return out_.force_d; }
  const VectorOutputPort& force_enable_port() const { return out_.force_enable; }
  const VectorOutputPort& servo_enable_port() const { return out_.servo_enable; }
  const VectorOutputPort& compliant_axis_port() const { return out_.compliant_axis; }
  /// The phase as a number (static_cast<double>(ExplorationPhase)), for logs and the trace.
  const VectorOutputPort& phase_port() const { return out_.phase; }
  const VectorOutputPort& stop_reason_port() const { return out_.stop_reason; }

 private:
  void Update(const LeafContext& c, State& next) const;

  ExplorationSupervisorConfig config_;
  RobotModelAccess model_;
  double dt_ = 0.002;
  VectorInputPort in_enc_, in_f_;
  AbstractInputPort<BioTacFrame> in_frame_;
  struct Outputs {
    VectorOutputPort position_d, velocity_d, orientation_d, omega_d, force_d, force_enable, servo_enable,
        compliant_axis, phase, stop_reason;
  } out_;
  AbstractStateSlot<SupervisorState> state_;
};

}  // namespace palpate
