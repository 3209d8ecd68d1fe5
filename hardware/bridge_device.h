#pragma once
// BridgeDevice: the arm and the BioTac of a driver process, reached over the bridge protocol (bridge_protocol.h).
// One object is both the ArmDevice and the TactileDevice: give the same pointer to both ExecutorDevices fields.
//
// A receiver thread (outside the real-time loop) reads the driver's records, validates them and publishes the
// latest arm state and frame through seqlocks; the real-time side reads those and sends torque commands with
// non-blocking sends, so neither blocks the loop. Anything wrong on the wire (malformed record, bad CRC, wrong
// magic or version, out-of-order sequence, the driver's kFault, the socket closing because the driver died, no
// arm state within arm_timeout_s) becomes fault() with a message: the executor then stops safely.

#include <atomic>
#include <cstdint>
#include <string>
#include <thread>

#include "hardware/arm_device.h"
#include "hardware/bridge_protocol.h"
#include "hardware/seqlock.h"
#include "hardware/stop_reason.h"
#include "hardware/tactile_device.h"

namespace palpate {

struct BridgeDeviceOptions {
  std::string socket_path;        ///< the driver's socket file (ignored with an already-connected fd)
  int num_joints = 7;
  double period_s = 0.002;        ///< the executor's tick period, told to the driver in the hello
  double connect_timeout_s = 2.0; ///< connect + handshake + first arm state
  double arm_timeout_s = 0.02;    ///< no arm state for this long: a fault
};

class BridgeDevice final : public ArmDevice, public TactileDevice {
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

 private:
  struct ArmSnapshot {
    bridge::ArmStatePayload state;
    double received_s;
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
};

}  // namespace palpate
