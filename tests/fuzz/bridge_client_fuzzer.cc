// Fuzz target: the client side of the bridge protocol (BridgeDevice, what `palpate deploy` uses) reading what a
// driver sends: the hello_ack of the handshake (Configure), then arm states, frames and faults on the receiver
// thread (Activate, ReadArm, ReadFrame). The packets (bridge_packets.h) are sent over a SOCK_SEQPACKET socketpair,
// whose other end is then shut, so every run ends; the input's first byte picks real time or lockstep. A refusal
// (std::exception, a device fault) is the expected outcome; anything else (a sanitizer report, a crash, a hang) is
// a defect.
#include <sys/socket.h>
#include <unistd.h>

#include <exception>

#include "hardware/bridge_device.h"
#include "tests/fuzz/bridge_packets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace palpate;  // NOLINT: a fuzz target's one function
  if (size < 1) return 0;
  BridgeDeviceOptions options;
  options.lockstep = (data[0] & 1) != 0;
  options.connect_timeout_s = 0.05;
  options.lockstep_arm_timeout_s = 0.05;
  int fds[2];
  if (socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, fds) != 0) return 0;
  for (const auto& p : fuzz::BridgePackets(data + 1, size - 1))
    if (send(fds[1], p.data(), p.size(), MSG_DONTWAIT | MSG_NOSIGNAL) < 0) break;
  shutdown(fds[1], SHUT_WR);
  try {
    BridgeDevice device(fds[0], options);
    device.Configure();
    device.Activate();
    ArmReading arm;
    arm.q.resize(device.num_joints());
    arm.qdot.resize(device.num_joints());
    TactileReading frame;
    const Eigen::VectorXd tau = Eigen::VectorXd::Zero(device.num_joints());
    for (int i = 0; i < 8; ++i) {
      const bool arm_ok = device.ReadArm(&arm);
      device.ReadFrame(&frame);
      if (!arm_ok || !device.WriteTorque(tau)) break;
    }
    device.SafeStop("fuzz");
    device.Deactivate();
  } catch (const std::exception&) {}
  close(fds[1]);
  return 0;
}
