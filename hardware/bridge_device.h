#pragma once
// BridgeDevice: the arm and the BioTac of a driver process, reached over the bridge protocol (bridge_protocol.h).
// One object is both the ArmDevice and the TactileDevice: give the same pointer to both ExecutorDevices fields.
//
// A receiver thread (outside the real-time loop) reads the driver's records, validates them and publishes the
// latest arm state and frame through seqlocks; the real-time side reads those and sends torque commands with
// non-blocking sends, so neither blocks the loop. Anything wrong on the wire (malformed record, bad CRC, wrong
// magic or version, out-of-order sequence, the driver's kFault, the socket closing because the driver died, no
// arm state within arm_timeout_s) becomes fault() with a message: the executor then stops safely.
//
// Lockstep (options.lockstep; the driver must say so in its hello_ack, bridge_protocol.h): the driver's world
// advances one arm period per torque command, so there is no wall-clock rate to hold it to. ReadArm then waits
// for the arm state that answers the previous command (the receiver thread posts a semaphore), for up to
// lockstep_arm_timeout_s of wall time: a slow world step is not a fault, a dead or stuck driver still is (and a
// closed socket wakes the wait at once). Every tick thus reads a new state of the next world period, and the
// executor's tick time is the world's time (run it with OverrunPolicy::kCatchUp). Both sides must agree: a
// lockstep client refuses a real-time driver and a real-time client a lockstep driver (Configure throws), and in
// lockstep the driver's arm period must equal the client's tick period.
//
// Also a TraceSource: drv_t_s (the driver's time stamp of the arm state the tick read: the key to the driver's
// own records, e.g. `palpate emulator --truth-csv`) and drv_age_ms (how long before the read it arrived).

#include <semaphore.h>

#include <atomic>
#include <cstdint>
#include <string>
#include <thread>

#include "hardware/arm_device.h"
#include "hardware/bridge_protocol.h"
#include "hardware/seqlock.h"
#include "hardware/stop_reason.h"
#include "hardware/tactile_device.h"
#include "hardware/trace_source.h"

namespace palpate {

struct BridgeDeviceOptions {
  std::string socket_path;  ///< the driver's socket file (ignored with an already-connected fd)
  int num_joints = 7;
  double period_s = 0.002;         ///< the executor's tick period, told to the driver in the hello
  double connect_timeout_s = 2.0;  ///< connect + handshake + first arm state
  double arm_timeout_s = 0.02;     ///< no arm state for this long: a fault (real time)
  /// The world advances one arm period per command (the driver must run in lockstep too; see above).
  bool lockstep = false;
  /// Lockstep: the longest wall time one world period (the driver's step plus the round trip) may take before it
  /// is a fault. Well above a slow step (a soft object's contact onset: 5-15 ms on a 2-core VM) and below the
  /// executor's lockstep watchdog (2 s in `palpate deploy`), so a dead driver's reason is the bridge's.
  double lockstep_arm_timeout_s = 1.0;
};

class BridgeDevice final : public ArmDevice, public TactileDevice, public TraceSource {
 public:
  explicit BridgeDevice(BridgeDeviceOptions options);
  /// Over an already-connected SOCK_SEQPACKET socket (a socketpair in tests); takes ownership of fd.
  BridgeDevice(int connected_fd, BridgeDeviceOptions options);
  ~BridgeDevice() override;

  std::string name() const override;
  /// Connects (checking the driver's uid with SO_PEERCRED) and does the handshake. Throws std::runtime_error.
  void Configure() override;
  /// Starts the receiver thread and waits for the first arm state. Throws std::runtime_error on timeout or fault.
  void Activate() override;
  void Deactivate() override;
  const char* fault() const noexcept override;

  int num_joints() const override { return options_.num_joints; }
  bool ReadArm(ArmReading* out) noexcept override;
  bool WriteTorque(const Eigen::Ref<const Eigen::VectorXd>& tau) noexcept override;
  void SafeStop(const char* reason) noexcept override;

  double frame_period() const override { return frame_period_s_; }
  bool ReadFrame(TactileReading* out) noexcept override;

  std::int64_t records_received() const { return received_.load(); }
  const std::string& driver_name() const { return driver_name_; }
  /// What the driver's last hello_ack said, also when Configure refused the driver for it (a driver whose lockstep
  /// differs from options().lockstep is refused, so after a Configure that succeeded the two agree).
  bool driver_lockstep() const { return driver_lockstep_; }
  double driver_arm_period() const { return driver_arm_period_s_; }
  /// Ticks whose ReadArm waited for the driver's state (lockstep), and the longest such wait (s).
  std::int64_t lockstep_waits() const { return waits_; }
  double lockstep_max_wait_s() const { return max_wait_s_; }

  /// TraceSource: drv_t_s, drv_age_ms.
  std::vector<std::string> trace_columns() const override { return {"drv_t_s", "drv_age_ms"}; }
  void FillTraceRow(double* out) const noexcept override;

 private:
  struct ArmSnapshot {
    bridge::ArmStatePayload state;
    double received_s;
    std::int64_t count;  // arm states received before and including this one
  };
  struct FrameSnapshot {
    BioTacFrame frame;
    double received_s;
  };
  void ReceiveLoop() noexcept;
  void Fail(const char* message) noexcept;
  bool Send(bridge::RecordType type, const void* payload, std::size_t bytes) noexcept;

  BridgeDeviceOptions options_;
  int fd_ = -1;
  bool owns_path_connection_ = true;
  double frame_period_s_ = 0.01;
  std::string driver_name_;
  std::thread receiver_;
  std::atomic<bool> quit_{false};
  std::atomic<std::uint32_t> tx_sequence_{0};
  std::uint32_t rx_sequence_ = 0;
  SeqLock<ArmSnapshot> arm_;
  SeqLock<FrameSnapshot> frame_;
  StopLatch fault_;
  std::atomic<std::int64_t> received_{0};
  std::atomic<bool> stop_sent_{false};
  int send_again_ = 0;
  bool driver_lockstep_ = false;
  double driver_arm_period_s_ = 0.0;
  sem_t arm_posted_;                 // posted per arm state and on a fault: lockstep ReadArm waits on it
  std::int64_t arm_count_ = 0;       // receiver thread: arm states received
  std::int64_t consumed_count_ = 0;  // real-time thread: the count of the state the last ReadArm returned
  std::int64_t waits_ = 0;
  double max_wait_s_ = 0.0;
  double read_t_ = 0.0, read_age_s_ = 0.0;  // the last ReadArm's state: its time stamp and age (trace)
};

}  // namespace palpate
