#include "hardware/emulated/emulator_session.h"

#include <time.h>

#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

namespace palpate {
namespace {

double MonotonicS() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// The ground-truth CSV (see the header): rows into path.part, renamed to path by Close().
class TruthWriter {
 public:
  TruthWriter(const std::string& path, const EmulatedWamBioTac& device) : path_(path), device_(device) {
    if (path.empty()) return;
    part_ = path + ".part";
    file_ = std::fopen(part_.c_str(), "w");
    if (file_ == nullptr)
      throw std::runtime_error(fmt::format("ServeEmulator: cannot write the truth CSV '{}'", part_));
    std::fprintf(file_, "drv_t_s");
    for (const std::string& c : device.trace_columns()) std::fprintf(file_, ",%s", c.c_str());
    std::fprintf(file_, "\n");
    values_.resize(device.trace_columns().size());
  }
  ~TruthWriter() { Close(); }
  void Row(double t) {
    if (file_ == nullptr) return;
    device_.FillTraceRow(values_.data());
    std::fprintf(file_, "%.17g", t);  // exactly the double sent: the join key
    for (double v : values_) std::fprintf(file_, ",%.9g", v);
    std::fprintf(file_, "\n");
    ++rows_;
  }
  void Close() {
    if (file_ == nullptr) return;
    std::fclose(file_);
    file_ = nullptr;
    std::rename(part_.c_str(), path_.c_str());
  }
  long rows() const { return rows_; }

 private:
  std::string path_, part_;
  const EmulatedWamBioTac& device_;
  std::FILE* file_ = nullptr;
  std::vector<double> values_;
  long rows_ = 0;
};

// Applies a command; returns false (and sets r->end) when the session ends with it.
bool Apply(const BridgeServer::Command& c, EmulatedWamBioTac& device, EmulatorSessionResult* r) {
  r->torque_commands = c.torque_commands;
  switch (c.kind) {
    case BridgeServer::Command::Kind::kNone:
      return true;
    case BridgeServer::Command::Kind::kTorque:
      device.WriteTorque(c.tau);
      return true;
    case BridgeServer::Command::Kind::kStop:
      device.SafeStop(c.text.c_str());
      r->end = "stop: " + c.text;
      return false;
    case BridgeServer::Command::Kind::kClosed:
      device.SafeStop("client closed");
      r->end = "client closed";
      return false;
    case BridgeServer::Command::Kind::kError:
      device.SafeStop("client error");
      r->end = "client error: " + c.text;
      r->failed = true;
      return false;
  }
  return true;
}

}  // namespace

EmulatorSessionResult ServeEmulator(BridgeServer& server, EmulatedWamBioTac& device, double max_s,
                                    const std::string& truth_csv, const char* (*should_stop)()) {
  EmulatorSessionResult r;
  TruthWriter truth(truth_csv, device);
  if (device.state() == DeviceState::kUnconfigured) device.Configure();
  device.Activate();
  ArmReading arm;
  arm.q = Eigen::VectorXd::Zero(7);
  arm.qdot = Eigen::VectorXd::Zero(7);
  TactileReading frame;
  std::uint32_t last_seq = 0;
  bool have_frame = false;
  const bool lockstep = device.config().lockstep;
  auto send_new_frame = [&] {
    if (frame.valid && (!have_frame || frame.frame.sequence != last_seq)) {
      have_frame = true;
      last_seq = frame.frame.sequence;
      server.SendFrame(frame.frame);
      ++r.frames_sent;
    }
  };
  // Reads the world's arm state and frame; on a fault tells the client why and ends the session (false). In
  // lockstep the ReadArm advances the world one period under the last command applied.
  auto read_world = [&] {
    if (device.ReadArm(&arm) && device.ReadFrame(&frame)) return true;
    const std::string why = device.fault() ? device.fault() : "unknown";
    server.SendFault(why);
    r.end = "emulation fault: " + why;
    r.failed = true;
    return false;
  };
  // Real time: whatever came within a millisecond, so the loop goes on sending the states the world publishes
  // without a command. Lockstep: the command that answers the state just sent (the world does not move without it),
  // or none after kLockstepCommandTimeoutS. Into c, whose storage every period reuses.
  BridgeServer::Command c;
  auto next_command = [&] {
    if (!lockstep) return server.Poll(0.001, &c);
    const double give_up = MonotonicS() + kLockstepCommandTimeoutS;
    do {
      server.Poll(std::min(0.1, std::max(0.0, give_up - MonotonicS())), &c);
      server.RefuseWaitingClients();
    } while (c.kind == BridgeServer::Command::Kind::kNone && MonotonicS() < give_up &&
             !(should_stop != nullptr && should_stop() != nullptr));
  };
  // Real time: the world steps when a command arrives (sync_to_commands) or, without one, half a period after the
  // step's wall time; each state is sent as soon as the world published it, so the client's next tick reads the
  // state its command produced (as the in-process device gives it), whatever the phase between the loops. A loop
  // clocked by its own 2 ms here had an arbitrary phase against the client's: states up to a period older, which
  // bounced the finger off at contact (supervisor lost_contact). Lockstep: each read_world is the next period.
  const double t0 = MonotonicS();
  const double T = device.config().arm_period_s;
  double sent_t = -1.0;
  ArmReading next = arm;  // sized once: the real-time wait below rereads the world into it
  for (;;) {
    if (MonotonicS() - t0 > max_s) {
      r.end = "max time";
      break;
    }
    if (const char* why = should_stop != nullptr ? should_stop() : nullptr) {
      device.SafeStop(why);
      server.SendFault(fmt::format("the driver stopped ({})", why));
      r.end = fmt::format("stopped: {}", why);
      break;
    }
    server.RefuseWaitingClients();
    if (!read_world()) break;
    if (arm.t != sent_t) {  // always, in lockstep
      sent_t = arm.t;
      send_new_frame();  // the state's frame before it (the lockstep order; in real time it does no harm)
      if (!server.SendArmState(arm.t, arm.q, arm.qdot)) {
        r.end = "client closed";
        break;
      }
      ++r.arm_states_sent;
      truth.Row(arm.t);
    }
    next_command();
    if (lockstep && c.kind == BridgeServer::Command::Kind::kNone && should_stop != nullptr && should_stop())
      continue;  // the check at the top of the loop ends the session with the reason
    if (lockstep && c.kind == BridgeServer::Command::Kind::kNone) {
      device.SafeStop("client silent");
      r.end = fmt::format("client silent: no torque command for {} s (lockstep)", kLockstepCommandTimeoutS);
      break;
    }
    if (!Apply(c, device, &r)) {
      if (r.failed) server.SendFault(r.end);  // the client hears why its session ended
      break;
    }
    if (lockstep || c.kind != BridgeServer::Command::Kind::kTorque) continue;
    // Real time: the command starts the world's next step: wait for its state (the step takes well under a period
    // where the world keeps real time; the world's own lag limit faults it where it does not). A wake-up may be for
    // a state published before the command; ReadArm tells.
    const double give_up = MonotonicS() + 1.5 * T;
    while (device.ReadArm(&next) && next.t == sent_t && device.WaitPublished(give_up)) {}
  }
  device.Deactivate();
  r.refused_clients = static_cast<long>(server.refused_clients());
  truth.Close();
  r.truth_rows = truth.rows();
  return r;
}

}  // namespace palpate
