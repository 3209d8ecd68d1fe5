// Fuzz target: the driver side of the bridge protocol (BridgeServer) reading what a client sends: the record
// decoder (DecodeRecord) on every packet, the handshake (a hello), then torque commands and stops (Poll). The
// packets (bridge_packets.h) are sent over a SOCK_SEQPACKET socketpair, whose other end is then shut, so every run
// ends. A refusal (std::exception from the handshake, kError from Poll) is the expected outcome; anything else
// (a sanitizer report, a crash, a hang) is a defect.
#include <sys/socket.h>
#include <unistd.h>

#include <exception>

#include "hardware/bridge_server.h"
#include "tests/fuzz/bridge_packets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace palpate;  // NOLINT: a fuzz target's one function
  // The decoder alone, on the raw input as one packet.
  bridge::RecordHeader h{};
  if (bridge::DecodeRecord(data, size, &h) == bridge::DecodeError::kOk) {
    volatile const char* name = bridge::RecordTypeName(h.type);
    (void)name;
  }
  int fds[2];
  if (socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, fds) != 0) return 0;
  for (const auto& p : fuzz::BridgePackets(data, size))
    if (send(fds[1], p.data(), p.size(), MSG_DONTWAIT | MSG_NOSIGNAL) < 0) break;
  shutdown(fds[1], SHUT_WR);
  try {
    auto server = BridgeServer::FromConnectedSocket(fds[0], {});
    server->Handshake(0.1);
    BridgeServer::Command c;
    for (int i = 0; i < 256; ++i) {
      server->Poll(0.0, &c);
      if (c.kind == BridgeServer::Command::Kind::kClosed || c.kind == BridgeServer::Command::Kind::kError) break;
      if (c.kind == BridgeServer::Command::Kind::kTorque) {
        volatile double sink = c.tau.size() ? c.tau.sum() : 0.0;
        (void)sink;
      }
    }
  } catch (const std::exception&) {}
  close(fds[1]);
  return 0;
}
