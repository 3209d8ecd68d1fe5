#pragma once
#include <memory>
#include <string>

#include <Eigen/Core>

#include "systems/controllers/controller_math.h"
#include "systems/framework/leaf_system.h"
#include "systems/robot/robot_model.h"
#include "systems/sensors/biotac_frame.h"

namespace palpate {

struct OrientationServoConfig {
  double rate_hz = 500.0;            ///< update rate (the WAM's 500 Hz loop)
  std::string frame_name = "facet";  ///< the RobotModel frame whose orientation is servoed (P)
  enum class Mode { kStep, kProportional };
  /// kStep: Table 1 exactly, a fixed step per tick while the pair differs by more than the deadband.
  /// kProportional (optional variant): step = gain x (difference beyond the deadband), clamped to the step size.
  Mode mode = Mode::kStep;
  double deadband_counts = 4.0;  ///< |dE8 - dE9| (|dE7 - dE10|) at or below this: no step
  /// Frames averaged for each electrode's resting count while the servo is off (a running mean over the last
  /// this many frames). Table 1 compares the pairs' changes from rest, dE = E - E_rest: resting counts differ by
  /// hundreds between electrodes of one sensor (shared/data/biotac/README.md), so raw counts would turn the
  /// facet before any contact.
  int rest_frames = 50;
  /// Compare each electrode's change relative to its own resting count (then scaled back to counts by the pair's
  /// mean resting count, so deadband_counts keeps its meaning). An electrode's counts fall from rest toward a floor
  /// that is a fixed fraction of rest (BioTacSensorModelConfig::floor_fraction), so the same compression moves an
  /// electrode resting at 3620 counts 16% more than one resting at 3119: raw changes (Table 1 as printed) balance
  /// the pair with the facet turned ~2.5 deg in roll on the rubbers (tests/controllers/servo_null_study_test.cc).
  bool normalize_by_rest = true;
  /// Weight of E9's (pitch) and E10's (roll) normalized change against E8's and E7's: the pair balances where
  /// dE8/r8 = pitch_balance dE9/r9. The facet's electrodes are not placed symmetrically about the contact (E7 lies
  /// nearer the shaft, E10 nearer the tip), so on a flat surface E7 reads 10% more than E10 on hard materials and 7%
  /// less on the 00 rubbers (the skin wraps the shaft). 0.95 splits the difference: at 10 N the roll null lies within
  /// 1.3 deg of flat on all five materials (1.0: +2.6 deg on 30 00). Approximation tuned on the model's quasi-static
  /// contact (servo_null_study_test.cc measures it); on a real sensor, balance the pairs on a flat plate.
  double pitch_balance = 1.0;
  double roll_balance = 0.95;
  double pitch_step = 0.01 * M_PI / 180.0;          ///< Delta beta per tick (rad): 5 deg/s at 500 Hz
  double roll_step = 0.01 * M_PI / 180.0;           ///< Delta gamma per tick (rad)
  double proportional_gain = 0.002 * M_PI / 180.0;  ///< rad per count per tick (kProportional)
  double max_angle = 30.0 * M_PI / 180.0;  ///< |beta|, |gamma| are clamped here (the facet cannot turn further)
  /// Step adaptation (docs/contact-servo.md). Table 1's fixed step with the loop's delay is a relay with dead time:
  /// the facet follows the commanded angle about 70 ms late (the OSC's orientation lag) and the electrodes another
  /// frame later, so the servo keeps stepping past the null and hunts with an amplitude of step rate x delay x the
  /// pair's tilt sensitivity. That sensitivity is about 390 counts/deg on a rigid surface at 10 N and a few counts/deg
  /// on soft rubber, so no fixed deadband or step suits both. With adapt_step, each angle's step is halved whenever
  /// its direction reverses (an overshoot: the null lies within the last excursion) and doubled again, up to the
  /// full step, after adapt_grow_s of steps in one direction (the null moves away faster than the servo follows).
  /// Only the signs of the servo's own steps are used: nothing depends on the material.
  bool adapt_step = true;
  /// Steps in one direction for this long double the step. Longer than half a period of the force loop's ripple on
  /// a hard surface (1-3 Hz, a few tenths of a newton), which moves the roll pair's null: at 0.25 s the roll step
  /// grew back within each half period and followed the ripple (3.9 deg of turning in the hold on aluminium).
  double adapt_grow_s = 0.5;
  double adapt_min_fraction = 1.0 / 256;  ///< the step is never halved below this fraction of the full step
  Eigen::Vector3d K_o = Eigen::Vector3d::Constant(20.0);  ///< equation 1's orientation gain (1/s)
};

/// The seed paper's online orientation generation from tactile feedback (Table 1) and its velocity-based
/// quaternion orientation law (equations 1-2).
///
///   [ encoders (q; qdot, 14) ]      ->                      -> [ orientation_d (w, x, y, z of R_WP desired) ]
///   [ frame (BioTacFrame)    ]      -> OrientationServo     -> [ omega_r (3, W) = omega_d - K_o e_o           ]
///   [ enable (1)             ]      ->   (discrete, rate)   -> [ angles (beta, gamma)                         ]
///   [ orientation_ref (4)    ]      ->
///   [ omega_d (3)            ]      ->
///
/// Each tick, while enabled: if E8 > E9 (E8 less compressed: counts fall under compression), beta += step, if
/// E8 < E9, beta -= step; E7 vs E10 steps gamma the same way; a difference within the deadband leaves the angle.
/// With adapt_step each angle's step is halved when its direction reverses and doubled after adapt_grow_s one way.
/// The comparison is on changes from rest, normalized per electrode and balanced (PairDifference; the config says why).
/// R_WPd = R_WP0 R_local(beta, gamma) (Table 1's B_F R * R_local), converted to a unit quaternion with w >= 0.
/// R_WP0 is the forward kinematics of the facet frame latched on the tick the servo is enabled, and beta, gamma
/// accumulate from zero relative to it: composing the accumulated angles with the *current* FK every tick would add
/// the whole correction again each tick (the paper's beta_c is the current angle, i.e. the accumulated one here).
/// While disabled the servo passes orientation_ref through (the supervisor's desired orientation) and resets beta,
/// gamma; a zero orientation_ref (the supervisor before its first tick) gives the current FK orientation. omega_r uses the current FK orientation (equations 1-2, see QuaternionError). Outputs are computed from the
/// state: no direct feedthrough.
class OrientationServo final : public LeafSystem {
 public:
  /// Throws std::invalid_argument for a bad rate, negative deadband or steps, or a model without the frame.
  OrientationServo(const OrientationServoConfig& config, std::shared_ptr<const RobotModel> model);

  const OrientationServoConfig& config() const { return config_; }
  /// The step of one angle for one electrode pair (E_minus is the electrode on the side the positive angle moves
  /// deeper: E8 for pitch, E7 for roll). Public for tests.
  double Step(double e_deeper_side, double e_other_side, double step) const;
  /// The balanced difference of one pair's changes from rest (counts): dE_a - balance dE_b, each normalized by its
  /// resting count when normalize_by_rest (see the config). Positive: electrode a is the less compressed. Without
  /// resting counts (rest <= 1: no frame was seen while the servo was off) it is the raw dE_a - dE_b. Public for
  /// tests.
  double PairDifference(double dE_a, double rest_a, double dE_b, double rest_b, double balance) const;

  /// The adapted step (adapt_step): `raw` times the scale, after updating the scale, the last direction and the
  /// ticks in it. Public for tests.
  double AdaptStep(double raw, double& scale, double& last_sign, double& same_ticks) const;

  const VectorInputPort& encoders_port() const { return in_encoders_; }
  const AbstractInputPort<BioTacFrame>& frame_port() const { return in_frame_; }
  const VectorInputPort& enable_port() const { return in_enable_; }
  const VectorInputPort& orientation_ref_port() const { return in_ref_; }
  const VectorInputPort& omega_d_port() const { return in_omega_d_; }
  const VectorOutputPort& orientation_d_port() const { return orientation_d_out_; }
  const VectorOutputPort& omega_r_port() const { return omega_r_out_; }
  const VectorOutputPort& angles_port() const { return angles_out_; }

 private:
  void Update(const LeafContext& c, State& next) const;

  OrientationServoConfig config_;
  RobotModelAccess model_;
  VectorInputPort in_encoders_, in_enable_, in_ref_, in_omega_d_;
  AbstractInputPort<BioTacFrame> in_frame_;
  VectorOutputPort orientation_d_out_, omega_r_out_, angles_out_;
  // Discrete state.
  DiscreteStateSlot<2> angles_;  ///< beta, gamma
  DiscreteStateSlot<1> enabled_;
  DiscreteStateSlot<4> ref_;  ///< R_WP0 latched when enabled: w x y z
  DiscreteStateSlot<4> q_d_;  ///< w x y z
  DiscreteStateSlot<3> omega_r_;
  DiscreteStateSlot<4> rest_;           ///< E7..E10 at rest
  DiscreteStateSlot<1> rest_frames_;    ///< frames in the running mean of rest_
  DiscreteStateSlot<1> last_sequence_;  ///< the last frame's sequence number
  DiscreteStateSlot<2> step_scale_;     ///< adapt_step: pitch's and roll's step as a fraction of the full step
  DiscreteStateSlot<2> last_sign_;      ///< ... the direction of each angle's last step (-1, 0, +1)
  DiscreteStateSlot<2> same_ticks_;     ///< ... ticks stepped in that direction since the scale last changed
};

}  // namespace palpate
