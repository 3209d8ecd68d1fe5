#include "hardware/bridge_device.h"

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

#include "hardware/realtime_platform.h"

namespace palpate {
namespace {

double MonotonicS() noexcept {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Receives one packet within timeout_s; returns its length, 0 on close, -1 on timeout, -2 on error.
long ReceivePacket(int fd, std::uint8_t* buf, std::size_t cap, double timeout_s) {
  pollfd p{fd, POLLIN, 0};
  const int r = poll(&p, 1, static_cast<int>(timeout_s * 1000.0));
  if (r == 0) return -1;
  if (r < 0) return errno == EINTR ? -1 : -2;
  const ssize_t n = recv(fd, buf, cap, MSG_TRUNC);
  if (n < 0) return -2;
  return static_cast<long>(n);
}

}  // namespace

BridgeDevice::BridgeDevice(BridgeDeviceOptions options) : options_(std::move(options)) {
  if (options_.num_joints < 1 || options_.num_joints > bridge::kMaxJoints)
    throw std::invalid_argument(fmt::format("BridgeDevice: num_joints = {}; the protocol carries 1..{} joints",
                                            options_.num_joints, bridge::kMaxJoints));
  if (options_.lockstep && !(options_.lockstep_arm_timeout_s > 0.0))
    throw std::invalid_argument("BridgeDevice: lockstep_arm_timeout_s must be positive");
  sem_init(&arm_posted_, 0, 0);
}

BridgeDevice::BridgeDevice(int connected_fd, BridgeDeviceOptions options) : BridgeDevice(std::move(options)) {
  fd_ = connected_fd;
  owns_path_connection_ = false;
}

BridgeDevice::~BridgeDevice() {
  Deactivate();
  if (fd_ >= 0) close(fd_);
  sem_destroy(&arm_posted_);
}

std::string BridgeDevice::name() const {
  return options_.socket_path.empty() ? std::string("bridge") : "bridge:" + options_.socket_path;
}

const char* BridgeDevice::fault() const noexcept { return fault_.triggered() ? fault_.detail_c_str() : nullptr; }

void BridgeDevice::Fail(const char* message) noexcept {
  fault_.Trigger(StopReason::kDeviceFault, message);
  sem_post(&arm_posted_);  // wake a lockstep ReadArm at once
}

void BridgeDevice::Configure() {
  fault_.Reset();
  arm_.Clear();
  frame_.Clear();
  rx_sequence_ = 0;
  tx_sequence_.store(0);
  stop_sent_.store(false);
  while (sem_trywait(&arm_posted_) == 0) {}
  arm_count_ = consumed_count_ = waits_ = 0;
  max_wait_s_ = read_t_ = read_age_s_ = 0.0;
  driver_lockstep_ = false;
  driver_arm_period_s_ = 0.0;
  if (owns_path_connection_) {
    if (fd_ >= 0) close(fd_);
    fd_ = socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0);
    if (fd_ < 0) throw std::runtime_error(fmt::format("BridgeDevice: socket(): {}", std::strerror(errno)));
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    if (options_.socket_path.size() >= sizeof(addr.sun_path))
      throw std::runtime_error(fmt::format("BridgeDevice: socket path '{}' is longer than {} bytes",
                                           options_.socket_path, sizeof(addr.sun_path) - 1));
    std::strcpy(addr.sun_path, options_.socket_path.c_str());
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(options_.connect_timeout_s);
    while (connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) {
      if ((errno != ENOENT && errno != ECONNREFUSED && errno != EAGAIN) || std::chrono::steady_clock::now() > deadline)
        throw std::runtime_error(
            fmt::format("BridgeDevice: cannot connect to the driver at '{}': {} (is the driver "
                        "or `palpate emulator --socket {}` running?)",
                        options_.socket_path, std::strerror(errno), options_.socket_path));
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  if (fd_ < 0) throw std::runtime_error("BridgeDevice: no socket");
  ucred cred{};
  socklen_t len = sizeof(cred);
  if (getsockopt(fd_, SOL_SOCKET, SO_PEERCRED, &cred, &len) != 0)
    throw std::runtime_error(fmt::format("BridgeDevice: SO_PEERCRED: {}", std::strerror(errno)));
  if (cred.uid != geteuid())
    throw std::runtime_error(fmt::format("BridgeDevice: the driver at '{}' runs as uid {}, not ours ({}): refused",
                                         options_.socket_path, cred.uid, geteuid()));
  bridge::HelloPayload hello{};
  hello.protocol_version = bridge::kBridgeVersion;
  hello.num_joints = static_cast<std::uint32_t>(options_.num_joints);
  hello.client_period_s = options_.period_s;
  hello.client_pid = static_cast<std::uint32_t>(getpid());
  if (!Send(bridge::RecordType::kHello, &hello, sizeof(hello)))
    throw std::runtime_error(fmt::format("BridgeDevice: sending the hello failed: {}", fault() ? fault() : ""));
  std::uint8_t buf[bridge::kMaxRecordBytes + 64];
  const long n = ReceivePacket(fd_, buf, sizeof(buf), options_.connect_timeout_s);
  if (n <= 0)
    throw std::runtime_error(fmt::format("BridgeDevice: no hello_ack from the driver at '{}' within {} s ({})",
                                         options_.socket_path, options_.connect_timeout_s,
                                         n == 0 ? "it closed the connection"
                                                : "timeout: the driver is stuck, or busy with a client that does "
                                                  "not speak the protocol"));
  bridge::RecordHeader h;
  const bridge::DecodeError e = bridge::DecodeRecord(buf, static_cast<std::size_t>(n), &h);
  if (e != bridge::DecodeError::kOk)
    throw std::runtime_error(fmt::format("BridgeDevice: bad hello_ack: {}", bridge::DecodeErrorName(e)));
  if (h.type != static_cast<std::uint16_t>(bridge::RecordType::kHelloAck) || h.sequence != 1)
    throw std::runtime_error(fmt::format("BridgeDevice: expected hello_ack with sequence 1, got {} with sequence {}",
                                         bridge::RecordTypeName(h.type), h.sequence));
  rx_sequence_ = 1;
  const auto ack = bridge::PayloadOf<bridge::HelloAckPayload>(buf);
  char name[sizeof(ack.driver_name) + 1] = {};
  std::memcpy(name, ack.driver_name, sizeof(ack.driver_name));
  driver_name_ = name;
  if (!ack.accepted) throw std::runtime_error(fmt::format("BridgeDevice: the driver refused us: {}", driver_name_));
  if (static_cast<int>(ack.num_joints) != options_.num_joints)
    throw std::runtime_error(
        fmt::format("BridgeDevice: the driver has {} joints, we expect {}", ack.num_joints, options_.num_joints));
  frame_period_s_ = ack.frame_period_s > 0 ? ack.frame_period_s : 0.01;
  // Kept before the checks below, so a refused driver's mode stays readable (driver_lockstep()).
  driver_arm_period_s_ = ack.arm_period_s;
  driver_lockstep_ = (ack.flags & bridge::kHelloAckLockstep) != 0;
  if (driver_lockstep_ && !options_.lockstep)
    throw std::runtime_error(
        fmt::format("BridgeDevice: the driver '{}' runs its world in lockstep (one arm period "
                    "per torque command) but this client runs in real time: run the client in "
                    "lockstep too (`palpate deploy --lockstep`)",
                    driver_name_));
  if (!driver_lockstep_ && options_.lockstep)
    throw std::runtime_error(
        fmt::format("BridgeDevice: lockstep asked for, but the driver '{}' runs in real time "
                    "(its hello_ack has no lockstep flag; `palpate emulator --lockstep` does)",
                    driver_name_));
  if (driver_lockstep_ && std::abs(ack.arm_period_s - options_.period_s) > 1e-9)
    throw std::runtime_error(
        fmt::format("BridgeDevice: in lockstep the tick period ({} ms) must equal the driver's "
                    "arm period ({} ms): the world advances one arm period per tick",
                    options_.period_s * 1e3, ack.arm_period_s * 1e3));
  set_state(DeviceState::kConfigured);
}

void BridgeDevice::Activate() {
  if (state() != DeviceState::kConfigured) throw std::runtime_error("BridgeDevice::Activate: Configure() first");
  quit_.store(false);
  receiver_ = std::thread([this] { ReceiveLoop(); });
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(options_.connect_timeout_s);
  ArmSnapshot s;
  while (!arm_.Read(&s)) {
    if (fault_.triggered() || std::chrono::steady_clock::now() > deadline) {
      const std::string why = fault_.triggered() ? fault_.detail() : "timeout";
      Deactivate();
      throw std::runtime_error(fmt::format("BridgeDevice: no arm state from the driver ({})", why));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  set_state(DeviceState::kActive);
}

void BridgeDevice::Deactivate() {
  quit_.store(true);
  if (receiver_.joinable()) receiver_.join();
  if (state() == DeviceState::kActive) set_state(DeviceState::kConfigured);
}

void BridgeDevice::ReceiveLoop() noexcept {
  std::uint8_t buf[bridge::kMaxRecordBytes + 64];
  char text[StopLatch::kDetailSize];
  while (!quit_.load(std::memory_order_acquire) && !fault_.triggered()) {
    const long n = ReceivePacket(fd_, buf, sizeof(buf), 0.01);
    if (n == -1) continue;
    if (n == 0) {
      Fail("the driver closed the connection (the driver process died or stopped)");
      return;
    }
    if (n < 0 && errno == ECONNRESET) {
      // A peer that dies with our records still unread resets the connection instead of closing it.
      Fail("the driver closed the connection (reset: the driver process died)");
      return;
    }
    if (n < 0) {
      std::snprintf(text, sizeof(text), "receiving from the driver failed: %s", std::strerror(errno));
      Fail(text);
      return;
    }
    if (static_cast<std::size_t>(n) > sizeof(buf)) {
      std::snprintf(text, sizeof(text), "malformed record: %ld bytes, longer than any record", n);
      Fail(text);
      return;
    }
    bridge::RecordHeader h;
    const bridge::DecodeError e = bridge::DecodeRecord(buf, static_cast<std::size_t>(n), &h);
    if (e != bridge::DecodeError::kOk) {
      std::snprintf(text, sizeof(text), "malformed record from the driver (%ld bytes): %s", n,
                    bridge::DecodeErrorName(e));
      Fail(text);
      return;
    }
    if (h.sequence != rx_sequence_ + 1) {
      std::snprintf(text, sizeof(text), "out-of-order record from the driver: %s with sequence %u, expected %u",
                    bridge::RecordTypeName(h.type), h.sequence, rx_sequence_ + 1);
      Fail(text);
      return;
    }
    rx_sequence_ = h.sequence;
    received_.fetch_add(1);
    const double now = MonotonicS();
    switch (static_cast<bridge::RecordType>(h.type)) {
      case bridge::RecordType::kArmState: {
        ArmSnapshot s{bridge::PayloadOf<bridge::ArmStatePayload>(buf), now, arm_count_ + 1};
        if (static_cast<int>(s.state.num_joints) != options_.num_joints) {
          std::snprintf(text, sizeof(text), "arm state with %u joints, expected %d", s.state.num_joints,
                        options_.num_joints);
          Fail(text);
          return;
        }
        arm_.Write(s);
        ++arm_count_;
        if (options_.lockstep) sem_post(&arm_posted_);  // only the lockstep ReadArm waits for it
        if (s.state.fault != 0) {
          std::snprintf(text, sizeof(text), "the driver reports an arm fault (code %u)", s.state.fault);
          Fail(text);
          return;
        }
        break;
      }
      case bridge::RecordType::kBioTacFrame: {
        FrameSnapshot f{bridge::FromPayload(bridge::PayloadOf<bridge::BioTacFramePayload>(buf)), now};
        frame_.Write(f);
        break;
      }
      case bridge::RecordType::kFault: {
        const auto p = bridge::PayloadOf<bridge::FaultPayload>(buf);
        std::snprintf(text, sizeof(text), "the driver faulted: %.*s", static_cast<int>(sizeof(p.message)), p.message);
        Fail(text);
        return;
      }
      default:
        std::snprintf(text, sizeof(text), "unexpected %s record from the driver", bridge::RecordTypeName(h.type));
        Fail(text);
        return;
    }
  }
}

bool BridgeDevice::Send(bridge::RecordType type, const void* payload, std::size_t bytes) noexcept {
  std::uint8_t buf[bridge::kMaxRecordBytes];
  const std::uint32_t seq = tx_sequence_.fetch_add(1) + 1;
  const std::size_t n = bridge::EncodeRecord(type, seq, payload, bytes, buf);
  const ssize_t r = send(fd_, buf, n, MSG_DONTWAIT | MSG_NOSIGNAL);
  if (r == static_cast<ssize_t>(n)) {
    send_again_ = 0;
    return true;
  }
  char text[128];
  if (r < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
    // The driver is not keeping up; a few in a row mean it is stuck.
    if (++send_again_ < 20) return true;
    std::snprintf(text, sizeof(text), "the driver has not read our records for %d sends", send_again_);
  } else if (r < 0 && (errno == EPIPE || errno == ECONNRESET)) {
    std::snprintf(text, sizeof(text), "the driver closed the connection (%s: the driver process died)",
                  std::strerror(errno));
  } else {
    std::snprintf(text, sizeof(text), "sending to the driver failed: %s", r < 0 ? std::strerror(errno) : "short send");
  }
  Fail(text);
  return false;
}

bool BridgeDevice::ReadArm(ArmReading* out) noexcept {
  if (fault_.triggered()) return false;
  ArmSnapshot s;
  if (options_.lockstep) {
    // The state answering the previous tick's command: wait for it as long as a slow world step may take.
    const double t0 = MonotonicS();
    const double deadline = t0 + options_.lockstep_arm_timeout_s;
    bool waited = false;
    for (;;) {
      if (arm_.Read(&s) && s.count > consumed_count_) break;
      if (fault_.triggered()) return false;
      if (MonotonicS() >= deadline) {
        char text[160];
        std::snprintf(text, sizeof(text),
                      "lockstep: no new arm state from the driver for %.0f ms (timeout %.0f ms): the driver's world "
                      "is stuck or the driver is gone",
                      (MonotonicS() - t0) * 1e3, options_.lockstep_arm_timeout_s * 1e3);
        Fail(text);
        return false;
      }
      waited = true;
      realtime::WaitPostedUntil(&arm_posted_, deadline, /*take_all=*/true);
    }
    if (waited) {
      ++waits_;
      max_wait_s_ = std::max(max_wait_s_, MonotonicS() - t0);
    }
    if (s.count != consumed_count_ + 1) {
      // More than one state per command: the driver is not in lockstep after all.
      char text[128];
      std::snprintf(text, sizeof(text), "lockstep: %lld arm states arrived for one torque command",
                    static_cast<long long>(s.count - consumed_count_));
      Fail(text);
      return false;
    }
    consumed_count_ = s.count;
  } else if (!arm_.Read(&s)) {
    Fail("no arm state from the driver yet");
    return false;
  }
  const double age = MonotonicS() - s.received_s;
  read_t_ = s.state.t;
  read_age_s_ = age;
  if (!options_.lockstep && age > options_.arm_timeout_s) {
    char text[128];
    std::snprintf(text, sizeof(text), "no arm state from the driver for %.1f ms (timeout %.1f ms)", age * 1e3,
                  options_.arm_timeout_s * 1e3);
    Fail(text);
    return false;
  }
  out->t = s.state.t;
  for (int i = 0; i < options_.num_joints; ++i) {
    out->q[i] = s.state.q[i];
    out->qdot[i] = s.state.qdot[i];
  }
  return true;
}

bool BridgeDevice::WriteTorque(const Eigen::Ref<const Eigen::VectorXd>& tau) noexcept {
  if (fault_.triggered() || stop_sent_.load(std::memory_order_acquire)) return !fault_.triggered();
  bridge::TorqueCommandPayload p{};
  p.t = MonotonicS();
  p.num_joints = static_cast<std::uint32_t>(options_.num_joints);
  for (int i = 0; i < options_.num_joints; ++i) p.tau[i] = tau[i];
  return Send(bridge::RecordType::kTorqueCommand, &p, sizeof(p));
}

void BridgeDevice::SafeStop(const char* reason) noexcept {
  if (stop_sent_.exchange(true) || fd_ < 0) return;
  bridge::StopPayload p{};
  std::snprintf(p.reason, sizeof(p.reason), "%s", reason ? reason : "stop");
  Send(bridge::RecordType::kStop, &p, sizeof(p));
}

void BridgeDevice::FillTraceRow(double* out) const noexcept {
  out[0] = read_t_;
  out[1] = read_age_s_ * 1e3;
}

bool BridgeDevice::ReadFrame(TactileReading* out) noexcept {
  if (fault_.triggered()) return false;
  FrameSnapshot f;
  if (frame_.Read(&f)) {
    out->frame = f.frame;
    out->received_s = f.received_s;
    out->valid = true;
  }
  return true;
}

}  // namespace palpate
