#include "hardware/emulated/emulator_session.h"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <thread>

namespace palpate {
namespace {

double MonotonicS() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace

EmulatorSessionResult ServeEmulator(BridgeServer& server, EmulatedWamBioTac& device, double max_s) {
  EmulatorSessionResult r;
  if (device.state() == DeviceState::kUnconfigured) device.Configure();
  device.Activate();
  ArmReading arm;
  arm.q = Eigen::VectorXd::Zero(7);
  arm.qdot = Eigen::VectorXd::Zero(7);
  TactileReading frame;
  std::uint32_t last_seq = 0;
  bool have_frame = false;
  const double t0 = MonotonicS();
  const double T = 0.002;
  for (long k = 1;; ++k) {
    if (MonotonicS() - t0 > max_s) {
      r.end = "max time";
      break;
    }
    if (!device.ReadArm(&arm) || !device.ReadFrame(&frame)) {
      const std::string why = device.fault() ? device.fault() : "unknown";
      server.SendFault(why);
      r.end = "emulation fault: " + why;
      break;
    }
    if (!server.SendArmState(arm.t, arm.q, arm.qdot)) {
      r.end = "client closed";
      break;
    }
    ++r.arm_states_sent;
    if (frame.valid && (!have_frame || frame.frame.sequence != last_seq)) {
      have_frame = true;
      last_seq = frame.frame.sequence;
      server.SendFrame(frame.frame);
      ++r.frames_sent;
    }
    const double wait = std::max(0.0, t0 + k * T - MonotonicS());
    const BridgeServer::Command c = server.Poll(wait);
    r.torque_commands = c.torque_commands;
    if (c.kind == BridgeServer::Command::Kind::kTorque) device.WriteTorque(c.tau);
    if (c.kind == BridgeServer::Command::Kind::kStop) {
      device.SafeStop(c.text.c_str());
      r.end = "stop: " + c.text;
      break;
    }
    if (c.kind == BridgeServer::Command::Kind::kClosed) {
      device.SafeStop("client closed");
      r.end = "client closed";
      break;
    }
    if (c.kind == BridgeServer::Command::Kind::kError) {
      device.SafeStop("client error");
      r.end = "client error: " + c.text;
      break;
    }
  }
  device.Deactivate();
  return r;
}

}  // namespace palpate
