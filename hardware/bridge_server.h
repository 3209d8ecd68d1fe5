#pragma once
// BridgeServer: the driver side of the bridge protocol (bridge_protocol.h), for a process that owns a WAM and a
// BioTac, real or emulated (`palpate emulator`). It creates the socket file with permissions 0600, accepts one
// client whose uid it checks with SO_PEERCRED, answers the handshake, and then sends arm states and frames and
// polls torque commands. Not real-time itself: a driver calls it from its own loop. It refuses to replace a socket
// another server still listens on (it connects to it first), and removes its socket file when destroyed. A torque
// command that is not finite is an error, never applied; finite ones are clamped to the torque limits if given.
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
#include <stdexcept>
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
  /// The joints' torque limits (N m, num_joints values), as the arm's own safety applies them: a finite command
  /// beyond one is clamped to it (Command::clamped counts them). Empty: commands are passed on as they came. A
  /// command that is not finite is refused either way: Poll returns kError naming the joint.
  Eigen::VectorXd torque_limit;
};

/// Accept gave up because its should_stop said so (a signal).
class AcceptInterrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class BridgeServer {
 public:
  /// Creates and listens on the socket file path (0600). A stale socket file there (no server behind it) is
  /// replaced; a live one (a server accepts connections on it) or any other file is refused. Throws
  /// std::runtime_error saying what failed.
  BridgeServer(const std::string& path, BridgeServerOptions options = {});
  /// Over an already-connected SOCK_SEQPACKET socket (one end of a socketpair); takes ownership of fd.
  static std::unique_ptr<BridgeServer> FromConnectedSocket(int fd, BridgeServerOptions options = {});
  ~BridgeServer();
  BridgeServer(const BridgeServer&) = delete;
  BridgeServer& operator=(const BridgeServer&) = delete;

  const std::string& path() const { return path_; }
  /// Waits up to timeout_s for a client (socket file servers), checks its uid, and does the handshake, giving the
  /// client hello_timeout_s to say hello. Throws std::runtime_error on timeout, a foreign uid or a bad hello;
  /// after a refused client the server still listens (call Accept again). should_stop (may be null) is polled
  /// every 50 ms: when it returns true Accept throws AcceptInterrupted.
  void Accept(double timeout_s, double hello_timeout_s = 2.0, bool (*should_stop)() = nullptr);
  /// The handshake alone (for FromConnectedSocket).
  void Handshake(double timeout_s);
  /// Drops the client (Accept may take another).
  void DropClient();
  /// Answers every client waiting to connect with a refusing hello_ack ("busy: serving another client") and
  /// closes it, so it hears why at once instead of timing out. Non-blocking; a serving loop calls it each period.
  void RefuseWaitingClients();
  std::int64_t refused_clients() const { return refused_; }
  bool connected() const { return client_fd_ >= 0; }

  /// False if the client is gone (the socket closed).
  bool SendArmState(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                    const Eigen::Ref<const Eigen::VectorXd>& qdot);
  bool SendFrame(const BioTacFrame& frame);
  bool SendFault(const std::string& message);
  /// Sends bytes as they are (tests: malformed records). The next regular record still uses the next sequence.
  bool SendRaw(const void* bytes, std::size_t n);
  /// The sequence number the next record will carry (tests: force an out-of-order record).
  std::uint32_t next_sequence() const { return tx_sequence_ + 1; }
  void set_next_sequence(std::uint32_t s) { tx_sequence_ = s - 1; }

  struct Command {
    enum class Kind { kNone, kTorque, kStop, kClosed, kError } kind = Kind::kNone;
    Eigen::VectorXd tau;               ///< kTorque: the latest command
    std::string text;                  ///< kStop: the reason; kError: what was wrong
    std::int64_t torque_commands = 0;  ///< received so far
    std::int64_t clamped = 0;          ///< of those, limited to BridgeServerOptions.torque_limit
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
  std::int64_t clamped_ = 0;
  std::int64_t refused_ = 0;
  Eigen::VectorXd last_tau_;
};

}  // namespace palpate
