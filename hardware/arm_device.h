#pragma once
// ArmDevice: a torque-controlled arm as the real-time loop sees it: read drive-side joint angles and rates, write
// joint torques. Read/Write/SafeStop are called from the real-time thread (SafeStop also from the watchdog thread)
// and must not block, allocate or throw.

#include <Eigen/Core>

#include "hardware/device.h"

namespace palpate {

/// One reading of the arm. The executor sizes q and qdot to num_joints() once; ReadArm fills them in place.
struct ArmReading {
  double t = 0.0;        ///< device timestamp (s, the device's own clock)
  Eigen::VectorXd q;     ///< drive-side (motor encoder) joint angles, rad
  Eigen::VectorXd qdot;  ///< drive-side joint rates, rad/s
};

class ArmDevice : public virtual Device {
 public:
  virtual int num_joints() const = 0;
  /// Fills *out with the latest reading. False on a fault (see fault()).
  virtual bool ReadArm(ArmReading* out) noexcept = 0;
  /// Commands joint torques (N m), size num_joints(). False on a fault.
  virtual bool WriteTorque(const Eigen::Ref<const Eigen::VectorXd>& tau) noexcept = 0;
  /// Tells the device to hold its position on its own from now on (brakes, its own PD hold, or a stop record to
  /// the driver), after the executor's own safe-stop hold. Thread-safe; reason is kept only for the call.
  virtual void SafeStop(const char* reason) noexcept = 0;
};

}  // namespace palpate
