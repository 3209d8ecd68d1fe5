#pragma once
// BridgeServer: the driver side of the bridge protocol (bridge_protocol.h), for a process that owns a WAM and a
// BioTac, real or emulated (`palpate emulator`). It creates the socket file with permissions 0600, accepts one
// client whose uid it checks with SO_PEERCRED, answers the handshake, and then sends arm states and frames and
// polls torque commands. Not real-time itself: a driver calls it from its own loop.
//
//   BridgeServer server("/run/user/1000/palpate.sock", {.driver_name = "wam-driver"});
//   server.Accept(10.0);                          // blocks until a client said hello (throws on refusal/timeout)
//   for (;;) {
//     server.SendArmState(t, q, qdot);            // every arm period
//     if (new_frame) server.SendFrame(frame);     // every 10 ms
//     BridgeServer::Command c = server.Poll(0.0); // latest torques / stop / closed
//   }

#include <cstdint>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "hardware/bridge_protocol.h"
#include "systems/sensors/biotac_frame.h"

namespace palpate {

struct BridgeServerOptions {
  int num_joints = 7;
  double frame_period_s = 0.01;
  double arm_period_s = 0.002;
  std::string driver_name = "palpate-driver";
  /// The world advances one arm period per torque command (kHelloAckLockstep: an emulated world only); the
  /// driver's loop must then keep the lockstep order of bridge_protocol.h.
  bool lockstep = false;
};

class BridgeServer {
 public:
  /// Creates and listens on the socket file path (0600; a stale socket file there is replaced, any other file
  /// is refused). Throws std::runtime_error saying what failed.
  BridgeServer(const std::string& path, BridgeServerOptions options = {});
  /// Over an already-connected SOCK_SEQPACKET socket (one end of a socketpair); takes ownership of fd.
  static std::unique_ptr<BridgeServer> FromConnectedSocket(int fd, BridgeServerOptions options = {});
  ~BridgeServer();
  BridgeServer(const BridgeServer&) = delete;
  BridgeServer& operator=(const BridgeServer&) = delete;

  const std::string& path() const { return path_; }
  /// Waits for a client (socket file servers), checks its uid, and does the handshake. Throws
  /// std::runtime_error on timeout, a foreign uid or a bad hello.
  void Accept(double timeout_s);
  /// The handshake alone (for FromConnectedSocket).
  void Handshake(double timeout_s);
  bool connected() const { return client_fd_ >= 0; }

  /// False if the client is gone (the socket closed).
  bool SendArmState(double t, const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qdot);
  bool SendFrame(const BioTacFrame& frame);
  bool SendFault(const std::string& message);
  /// Sends bytes as they are (tests: malformed records). The next regular record still uses the next sequence.
  bool SendRaw(const void* bytes, std::size_t n);
  /// The sequence number the next record will carry (tests: force an out-of-order record).
  std::uint32_t next_sequence() const { return tx_sequence_ + 1; }
  void set_next_sequence(std::uint32_t s) { tx_sequence_ = s - 1; }

  struct Command {
    enum class Kind { kNone, kTorque, kStop, kClosed, kError } kind = Kind::kNone;
    Eigen::VectorXd tau;   ///< kTorque: the latest command
    std::string text;      ///< kStop: the reason; kError: what was wrong
    std::int64_t torque_commands = 0;  ///< received so far
  };
  /// Reads everything the client sent (waiting up to timeout_s for the first packet) and returns the latest:
  /// a stop or a closed socket win over torques.
  Command Poll(double timeout_s);
  /// The same into *out, reusing its storage: allocation-free once out->tau has the joints' size (a stop's or an
  /// error's text longer than the string's capacity aside). For a loop that polls every period.
  void Poll(double timeout_s, Command* out);

 private:
  BridgeServer() = default;
  bool SendRecord(bridge::RecordType type, const void* payload, std::size_t bytes);

  std::string path_;
  BridgeServerOptions options_;
  int listen_fd_ = -1;
  int client_fd_ = -1;
  std::uint32_t tx_sequence_ = 0;
  std::uint32_t rx_sequence_ = 0;
  std::int64_t torque_commands_ = 0;
  Eigen::VectorXd last_tau_;
};

}  // namespace palpate
