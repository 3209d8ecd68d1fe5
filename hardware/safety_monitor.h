#pragma once
// SafetyMonitor: the checks that bring the arm to a safe stop, run by the hardware-clock executor every tick, and
// the safe-stop hold itself.
//
//   torque limit   a joint's command |tau_i| above its limit (seen before saturation) for longer than
//                  torque_over_limit_s -> kTorqueLimit. Shorter excursions are only saturated.
//   force limit    the contact force estimate above force_limit_N -> kForceLimit (off when <= 0).
//   stale sensor   no new BioTac frame (sequence number unchanged) for stale_frame_periods frame periods
//                  (3 x 10 ms = 30 ms at 100 Hz) -> kStaleSensor.
//   device values  each reading as it comes from the device, before any block sees it: joint angles and rates
//                  finite and within q_min..q_max and qdot_max, the arm's time stamp finite and never behind the
//                  previous one; a frame's time stamp finite and its counts within the 12-bit range 0..4095.
//                  Anything else is a broken encoder, driver or link, not a state of the arm -> kDeviceFault,
//                  whose detail names the device, the field and the value.
// Device faults and the watchdog are detected by the executor; all end in the same hold.
//
// The safe stop: zero force command and hold position. The controller (and with it every force command) is cut
// off, and the arm is held at the position it had when the stop began by a joint-space PD hold,
//   tau = Kp (q_hold - q) - Kd qdot [+ g(q) if a RobotModel is given],
// saturated to the torque limits: a torque any torque-controlled arm device can apply. After the hold time the
// executor hands over to the device's own hold (ArmDevice::SafeStop).
//
// Every per-tick call is allocation-free and noexcept; the reason text goes into a fixed buffer.

#include <Eigen/Core>

#include "hardware/arm_device.h"
#include "hardware/stop_reason.h"
#include "hardware/tactile_device.h"
#include "systems/robot/robot_model.h"
#include "systems/robot/wam_parameters.h"

namespace palpate {

struct SafetyLimits {
  /// rad beyond a WAM joint's mechanical stop that a drive-side reading may still show (cable stretch, encoder
  /// zero): a reading further out is not a pose the arm can be in.
  static constexpr double kWamReadingMargin = 0.5;
  /// rad/s: several times the fastest a WAM joint moves (about 3 rad/s); a faster reading is a broken encoder.
  static constexpr double kWamMaxRate = 20.0;

  Eigen::VectorXd torque_limit;       ///< N m per joint, > 0
  double torque_over_limit_s = 0.05;  ///< how long a command may ask for more than the limit
  double force_limit_N = 0.0;         ///< <= 0: no force check
  double stale_frame_periods = 3.0;   ///< frames stale after this many frame periods with no new frame
  bool require_tactile = true;        ///< false: no stale-frame check (arm-only diagrams)
  Eigen::VectorXd hold_kp, hold_kd;   ///< N m/rad, N m s/rad: the safe-stop PD hold
  /// The joint angles an arm reading may have (rad, one per joint); empty: any finite angle.
  Eigen::VectorXd q_min, q_max;
  double qdot_max = 0.0;  ///< rad/s: the largest joint rate a reading may have; <= 0: any finite

  /// The WAM's continuous joint torques as limits and libbarrett's joint PD gains for the hold (WamConfig),
  /// force limit 25 N (2.5 times the paper's 10 N press); readings within the joints' stops widened by
  /// kWamReadingMargin and at most kWamMaxRate.
  static SafetyLimits ForWam(const WamConfig& config);
  /// n joints with the same limit and hold gains (tests, small arms).
  static SafetyLimits Uniform(int n, double torque_limit, double kp, double kd);
};

class SafetyMonitor {
 public:
  /// frame_period: the tactile device's nominal frame period (s). Throws std::invalid_argument on bad limits.
  SafetyMonitor(SafetyLimits limits, double frame_period);

  const SafetyLimits& limits() const { return limits_; }
  int num_joints() const { return static_cast<int>(limits_.torque_limit.size()); }
  double stale_limit_s() const { return limits_.stale_frame_periods * frame_period_; }

  /// Starts a run at time t (s): the stale-frame clock starts here, the over-limit timers are cleared.
  void Reset(double t) noexcept;
  /// Checks tau (the command before saturation), then saturates it in place to the limits. saturated (may be
  /// null; num_joints() values): flags of a limiter upstream (TorqueLimiter's "saturated": nonzero where the joint
  /// asked for more than its limit before the controller clipped it), which count as over the limit too.
  StopReason CheckAndSaturateTorque(double t, Eigen::Ref<Eigen::VectorXd> tau,
                                    const double* saturated = nullptr) noexcept;
  StopReason CheckForce(double force_N) noexcept;
  StopReason CheckFrame(double t, const TactileReading& reading) noexcept;
  /// An arm reading from device (its name, for the detail) checked as "device values" above. kDeviceFault or
  /// kNone; the time stamp it passed is kept for the next check.
  StopReason CheckArmReading(const char* device, const ArmReading& reading) noexcept;
  /// A frame from device checked as "device values" above (a reading without a frame yet passes).
  StopReason CheckTactileReading(const char* device, const TactileReading& reading) noexcept;
  /// The detail text of the last reason returned.
  const char* detail() const noexcept { return detail_; }

  /// The safe-stop hold torque about q_hold (saturated). model (may be null) adds gravity compensation; its
  /// state is set to (q, 0).
  void CalcHoldTorque(const Eigen::Ref<const Eigen::VectorXd>& q_hold, const Eigen::Ref<const Eigen::VectorXd>& q,
                      const Eigen::Ref<const Eigen::VectorXd>& qdot, RobotModel* model,
                      Eigen::Ref<Eigen::VectorXd> tau) noexcept;

  /// Seconds each joint has been over its limit at the last check, since the first tick over it (0 when under).
  const Eigen::VectorXd& over_limit_time() const { return over_time_; }

 private:
  SafetyLimits limits_;
  double frame_period_;
  Eigen::VectorXd over_since_;  // per joint: time of the first tick over the limit (NaN while under)
  Eigen::VectorXd over_time_;
  Eigen::VectorXd zeros_, gravity_;
  std::uint32_t last_sequence_ = 0;
  bool have_frame_ = false;
  double last_new_frame_t_ = 0.0;
  bool have_arm_t_ = false;
  double last_arm_t_ = 0.0;
  char detail_[StopLatch::kDetailSize] = {};
};

}  // namespace palpate
