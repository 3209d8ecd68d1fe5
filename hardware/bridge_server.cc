#include "hardware/bridge_server.h"

#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

namespace palpate {

BridgeServer::BridgeServer(const std::string& path, BridgeServerOptions options)
    : path_(path), options_(std::move(options)) {
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (path.empty() || path.size() >= sizeof(addr.sun_path))
    throw std::runtime_error(
        fmt::format("BridgeServer: socket path '{}' must be 1..{} bytes", path, sizeof(addr.sun_path) - 1));
  std::strcpy(addr.sun_path, path.c_str());
  struct stat st {};
  if (lstat(path.c_str(), &st) == 0) {
    if (!S_ISSOCK(st.st_mode))
      throw std::runtime_error(
          fmt::format("BridgeServer: '{}' exists and is not a socket; refusing to replace it", path));
    // A socket file outlives a server that crashed; one that still accepts connections has a live server behind
    // it, which unlinking would cut off from every new client.
    const int probe = socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
    const bool live = probe >= 0 && (connect(probe, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) == 0 ||
                                     errno == EAGAIN || errno == EINPROGRESS);
    if (probe >= 0) close(probe);
    if (live)
      throw std::runtime_error(
          fmt::format("BridgeServer: another driver is serving '{}' (it accepts connections); "
                      "refusing to take its socket over: stop it, or use another path",
                      path));
    unlink(path.c_str());
  }
  listen_fd_ = socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0);
  if (listen_fd_ < 0) throw std::runtime_error(fmt::format("BridgeServer: socket(): {}", std::strerror(errno)));
  // Create the file 0600 from the start (umask), not chmod'ed afterwards: no window where others could connect.
  const mode_t old_mask = umask(0177);
  const int b = bind(listen_fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr));
  const int bind_errno = errno;
  umask(old_mask);
  if (b != 0) {
    close(listen_fd_);
    throw std::runtime_error(fmt::format("BridgeServer: cannot bind '{}': {}", path, std::strerror(bind_errno)));
  }
  chmod(path.c_str(), 0600);
  if (listen(listen_fd_, 4) != 0) {
    close(listen_fd_);
    throw std::runtime_error(fmt::format("BridgeServer: listen on '{}': {}", path, std::strerror(errno)));
  }
  last_tau_ = Eigen::VectorXd::Zero(options_.num_joints);
}

std::unique_ptr<BridgeServer> BridgeServer::FromConnectedSocket(int fd, BridgeServerOptions options) {
  std::unique_ptr<BridgeServer> s(new BridgeServer());
  s->options_ = std::move(options);
  s->client_fd_ = fd;
  s->last_tau_ = Eigen::VectorXd::Zero(s->options_.num_joints);
  return s;
}

BridgeServer::~BridgeServer() {
  if (client_fd_ >= 0) close(client_fd_);
  if (listen_fd_ >= 0) {
    close(listen_fd_);
    if (!path_.empty()) unlink(path_.c_str());
  }
}

void BridgeServer::Accept(double timeout_s, double hello_timeout_s, bool (*should_stop)()) {
  if (listen_fd_ < 0) throw std::runtime_error("BridgeServer::Accept: not listening on a socket file");
  DropClient();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    if (should_stop != nullptr && should_stop())
      throw AcceptInterrupted(fmt::format("BridgeServer: stopped while waiting for a client on '{}'", path_));
    const double left = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0.0)
      throw std::runtime_error(fmt::format("BridgeServer: no client connected to '{}' within {} s", path_, timeout_s));
    pollfd p{listen_fd_, POLLIN, 0};
    const int r = poll(&p, 1, static_cast<int>(std::min(left, 0.05) * 1000.0) + 1);
    if (r < 0 && errno != EINTR) throw std::runtime_error(fmt::format("BridgeServer: poll: {}", std::strerror(errno)));
    if (r <= 0) continue;
    const int fd = accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
    if (fd < 0) {
      if (errno == EINTR || errno == EAGAIN || errno == ECONNABORTED) continue;
      throw std::runtime_error(fmt::format("BridgeServer: accept: {}", std::strerror(errno)));
    }
    ucred cred{};
    socklen_t len = sizeof(cred);
    if (getsockopt(fd, SOL_SOCKET, SO_PEERCRED, &cred, &len) != 0 || cred.uid != geteuid()) {
      close(fd);
      throw std::runtime_error(
          fmt::format("BridgeServer: refused a client of uid {} (we are uid {})", cred.uid, geteuid()));
    }
    client_fd_ = fd;
    try {
      // A client says hello as soon as it connects: one that does not within hello_timeout_s (stalled, or a
      // probe that closed) is dropped, so it cannot hold the socket against the clients queued behind it.
      Handshake(hello_timeout_s);
      return;
    } catch (const std::exception& e) {
      DropClient();
      std::fprintf(stderr, "%s; still waiting for a client on '%s'\n", e.what(), path_.c_str());
    }
  }
}

void BridgeServer::DropClient() {
  if (client_fd_ >= 0) close(client_fd_);
  client_fd_ = -1;
  tx_sequence_ = rx_sequence_ = 0;
}

void BridgeServer::RefuseWaitingClients() {
  if (listen_fd_ < 0) return;
  for (;;) {
    pollfd p{listen_fd_, POLLIN, 0};
    if (poll(&p, 1, 0) <= 0) return;
    const int fd = accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC | SOCK_NONBLOCK);
    if (fd < 0) return;
    // The refusal is the first record the client reads, where it expects its hello_ack.
    bridge::HelloAckPayload ack{};
    ack.accepted = 0;
    ack.num_joints = static_cast<std::uint32_t>(options_.num_joints);
    std::snprintf(ack.driver_name, sizeof(ack.driver_name), "busy: serving another client");
    std::uint8_t buf[bridge::kMaxRecordBytes];
    const std::size_t n = bridge::EncodeRecord(bridge::RecordType::kHelloAck, 1, &ack, sizeof(ack), buf);
    (void)!send(fd, buf, n, MSG_NOSIGNAL | MSG_DONTWAIT);
    close(fd);
    ++refused_;
  }
}

void BridgeServer::Handshake(double timeout_s) {
  std::uint8_t buf[bridge::kMaxRecordBytes + 64];
  pollfd p{client_fd_, POLLIN, 0};
  if (poll(&p, 1, static_cast<int>(timeout_s * 1000.0)) <= 0)
    throw std::runtime_error(fmt::format("BridgeServer: no hello from the client within {} s", timeout_s));
  const ssize_t n = recv(client_fd_, buf, sizeof(buf), MSG_TRUNC);
  if (n <= 0) throw std::runtime_error("BridgeServer: the client closed the connection before its hello");
  bridge::RecordHeader h;
  const bridge::DecodeError e = bridge::DecodeRecord(buf, static_cast<std::size_t>(n), &h);
  if (e != bridge::DecodeError::kOk)
    throw std::runtime_error(fmt::format("BridgeServer: bad hello: {}", bridge::DecodeErrorName(e)));
  if (h.type != static_cast<std::uint16_t>(bridge::RecordType::kHello) || h.sequence != 1)
    throw std::runtime_error(fmt::format("BridgeServer: expected hello with sequence 1, got {} with sequence {}",
                                         bridge::RecordTypeName(h.type), h.sequence));
  rx_sequence_ = 1;
  const auto hello = bridge::PayloadOf<bridge::HelloPayload>(buf);
  bridge::HelloAckPayload ack{};
  ack.num_joints = static_cast<std::uint32_t>(options_.num_joints);
  ack.frame_period_s = options_.frame_period_s;
  ack.arm_period_s = options_.arm_period_s;
  ack.flags = options_.lockstep ? bridge::kHelloAckLockstep : 0u;
  ack.accepted = static_cast<int>(hello.num_joints) == options_.num_joints ? 1u : 0u;
  std::snprintf(ack.driver_name, sizeof(ack.driver_name), "%s",
                ack.accepted ? options_.driver_name.c_str() : "joint count differs");
  SendRecord(bridge::RecordType::kHelloAck, &ack, sizeof(ack));
  if (!ack.accepted)
    throw std::runtime_error(
        fmt::format("BridgeServer: the client expects {} joints, we have {}", hello.num_joints, options_.num_joints));
}

bool BridgeServer::SendRecord(bridge::RecordType type, const void* payload, std::size_t bytes) {
  if (client_fd_ < 0) return false;
  std::uint8_t buf[bridge::kMaxRecordBytes];
  const std::size_t n = bridge::EncodeRecord(type, ++tx_sequence_, payload, bytes, buf);
  return send(client_fd_, buf, n, MSG_NOSIGNAL) == static_cast<ssize_t>(n);
}

bool BridgeServer::SendRaw(const void* bytes, std::size_t n) {
  if (client_fd_ < 0) return false;
  return send(client_fd_, bytes, n, MSG_NOSIGNAL) == static_cast<ssize_t>(n);
}

bool BridgeServer::SendArmState(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                                const Eigen::Ref<const Eigen::VectorXd>& qdot) {
  bridge::ArmStatePayload p{};
  p.t = t;
  p.num_joints = static_cast<std::uint32_t>(options_.num_joints);
  for (int i = 0; i < options_.num_joints && i < q.size(); ++i) {
    p.q[i] = q[i];
    p.qdot[i] = qdot[i];
  }
  return SendRecord(bridge::RecordType::kArmState, &p, sizeof(p));
}

bool BridgeServer::SendFrame(const BioTacFrame& frame) {
  const bridge::BioTacFramePayload p = bridge::ToPayload(frame);
  return SendRecord(bridge::RecordType::kBioTacFrame, &p, sizeof(p));
}

bool BridgeServer::SendFault(const std::string& message) {
  bridge::FaultPayload p{};
  std::snprintf(p.message, sizeof(p.message), "%s", message.c_str());
  return SendRecord(bridge::RecordType::kFault, &p, sizeof(p));
}

BridgeServer::Command BridgeServer::Poll(double timeout_s) {
  Command c;
  Poll(timeout_s, &c);
  return c;
}

void BridgeServer::Poll(double timeout_s, Command* out) {
  Command& c = *out;
  c.kind = Command::Kind::kNone;
  c.text.clear();
  c.tau = last_tau_;
  if (client_fd_ < 0) {
    c.kind = Command::Kind::kClosed;
    return;
  }
  int wait_ms = static_cast<int>(timeout_s * 1000.0);
  for (;;) {
    pollfd p{client_fd_, POLLIN, 0};
    const int r = poll(&p, 1, wait_ms);
    wait_ms = 0;
    if (r <= 0) break;
    std::uint8_t buf[bridge::kMaxRecordBytes + 64];
    const ssize_t n = recv(client_fd_, buf, sizeof(buf), MSG_TRUNC | MSG_DONTWAIT);
    if (n == 0 || (n < 0 && errno != EAGAIN)) {
      c.kind = Command::Kind::kClosed;
      break;
    }
    if (n < 0) break;
    bridge::RecordHeader h;
    const bridge::DecodeError e = bridge::DecodeRecord(buf, static_cast<std::size_t>(n), &h);
    if (e != bridge::DecodeError::kOk || h.sequence != rx_sequence_ + 1) {
      c.kind = Command::Kind::kError;
      c.text = e != bridge::DecodeError::kOk ? std::string("malformed record: ") + bridge::DecodeErrorName(e)
                                             : "out-of-order record";
      break;
    }
    rx_sequence_ = h.sequence;
    if (h.type == static_cast<std::uint16_t>(bridge::RecordType::kTorqueCommand)) {
      const auto t = bridge::PayloadOf<bridge::TorqueCommandPayload>(buf);
      int bad = -1;
      for (int i = 0; i < options_.num_joints && bad < 0; ++i)
        if (!std::isfinite(t.tau[i])) bad = i;
      if (bad >= 0) {
        // Never applied: the last finite command stays in c.tau, and the driver must hold.
        char text[96];
        std::snprintf(text, sizeof(text), "torque command %u: tau%d = %g is not finite (refused)", h.sequence, bad + 1,
                      t.tau[bad]);
        c.kind = Command::Kind::kError;
        c.text = text;
        break;
      }
      bool clamped = false;
      for (int i = 0; i < options_.num_joints; ++i) {
        last_tau_[i] = t.tau[i];
        if (options_.torque_limit.size() == options_.num_joints) {
          const double limit = options_.torque_limit[i];
          last_tau_[i] = std::max(-limit, std::min(limit, t.tau[i]));
          clamped = clamped || last_tau_[i] != t.tau[i];
        }
      }
      if (clamped) ++clamped_;
      c.tau = last_tau_;
      ++torque_commands_;
      if (c.kind == Command::Kind::kNone) c.kind = Command::Kind::kTorque;
    } else if (h.type == static_cast<std::uint16_t>(bridge::RecordType::kStop)) {
      const auto s = bridge::PayloadOf<bridge::StopPayload>(buf);
      c.kind = Command::Kind::kStop;
      c.text = std::string(s.reason, strnlen(s.reason, sizeof(s.reason)));
    }
  }
  c.torque_commands = torque_commands_;
  c.clamped = clamped_;
}

}  // namespace palpate
