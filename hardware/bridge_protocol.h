#pragma once
// The bridge protocol: how palpate (the client, hardware/bridge_device.h) talks to a driver process that owns a
// real WAM and BioTac (or `palpate emulator`, hardware/bridge_server.h) over a Unix-domain socket. Everything a
// driver author needs is in this header.
//
// Transport. A SOCK_SEQPACKET Unix-domain socket: each record is one packet (boundaries kept, in order, no loss).
// The driver creates the socket file with permissions 0600 and both sides check the peer with SO_PEERCRED: the
// peer must run under the same uid. Values are in host byte order (the socket never leaves the host).
//
// Record. Every record is, with no padding between the parts:
//     RecordHeader (16 bytes) | payload (fixed size for each type, below) | crc32 (uint32)
//   magic          uint32  kBridgeMagic 0x50414C50 ("PLAP" read as bytes in memory order P L A P, little-endian)
//   version        uint16  kBridgeVersion (2; version 1 had no flags in kHelloAck: a version 1 peer's records are
//                          "unsupported protocol version" here, as ours are there)
//   type           uint16  RecordType
//   sequence       uint32  per direction: the first record a side sends has sequence 1, each next one +1
//   payload_bytes  uint32  sizeof the type's payload (below); anything else is malformed
//   crc32          uint32  CRC-32 (IEEE 802.3, zlib's crc32) of the header and payload bytes
// A packet of the wrong length, a wrong magic, version, type or payload size, a bad CRC, or a sequence number
// that is not the previous one + 1 is a protocol fault: the receiving side stops (palpate: a safe stop with the
// reason) and does not try to resynchronize.
//
// Handshake and session.
//   client -> driver   kHello        {protocol version, num_joints, the client's tick period, pid}
//   driver -> client   kHelloAck     {accepted, num_joints, frame period, arm state period, driver name, flags}
//   driver -> client   kArmState     every arm period (e.g. 2 ms): t, drive-side q and qdot
//   driver -> client   kBioTacFrame  every frame (10 ms at 100 Hz): the raw frame
//   client -> driver   kTorqueCommand every client tick: joint torques (N m) to apply until the next one
//   client -> driver   kStop         the client stopped (reason text): the driver must hold the arm's position
//   driver -> client   kFault        the driver faulted (message): the client stops safely
// A driver that gets no torque command for a few of its own periods should hold position on its own: the client
// may be dead. A client that gets no arm state for its arm timeout (default 20 ms), or that sees the socket
// close, stops safely.
//
// Lockstep (kHelloAckLockstep in kHelloAck.flags; only an emulated world can offer it, e.g. `palpate emulator
// --lockstep` on a machine too slow to simulate the contact in real time). The driver's world then advances only
// on commands, not with the wall clock: after the handshake the driver sends the state of its first arm period,
// and then, for every kTorqueCommand it receives, applies it for one arm period, advances its world by that period
// and sends that period's kBioTacFrame (if the sensor produced one) and then its kArmState. Exactly one arm state
// per torque command, the frame before the arm state of the same world time. The client must run in lockstep too
// (a real-time client must refuse a lockstep driver, a lockstep client a real-time one): it waits for the next arm
// state at each tick, with a timeout long enough for a slow world step (a second, not 20 ms), and its tick period
// must equal the arm period. Timing in lockstep is the world's time: the client's stale-frame check counts ticks
// (world periods), not wall milliseconds. A lockstep driver that waits for a command longer than its own limit
// (seconds) ends the session with the arm holding its position.

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "systems/sensors/biotac_frame.h"

namespace palpate::bridge {

constexpr std::uint32_t kBridgeMagic = 0x50414C50u;
constexpr std::uint16_t kBridgeVersion = 2;
constexpr int kMaxJoints = 7;

enum class RecordType : std::uint16_t {
  kHello = 1,
  kHelloAck = 2,
  kArmState = 3,
  kBioTacFrame = 4,
  kTorqueCommand = 5,
  kStop = 6,
  kFault = 7,
};

struct RecordHeader {
  std::uint32_t magic;
  std::uint16_t version;
  std::uint16_t type;
  std::uint32_t sequence;
  std::uint32_t payload_bytes;
};
static_assert(sizeof(RecordHeader) == 16, "RecordHeader is 16 bytes on the wire");

struct HelloPayload {  // 24 bytes
  std::uint32_t protocol_version;
  std::uint32_t num_joints;
  double client_period_s;
  std::uint32_t client_pid;
  std::uint32_t reserved;
};
/// kHelloAck.flags: the driver's world runs in lockstep with the torque commands (see Lockstep above).
constexpr std::uint32_t kHelloAckLockstep = 1u;
struct HelloAckPayload {   // 64 bytes
  std::uint32_t accepted;  // 1: accepted; 0: refused (driver_name then says why)
  std::uint32_t num_joints;
  double frame_period_s;
  double arm_period_s;
  char driver_name[32];    // NUL-terminated
  std::uint32_t flags;     // kHelloAckLockstep, or 0 (real time); other bits are 0
  std::uint32_t reserved;  // 0
};
struct ArmStatePayload {  // 128 bytes
  double t;               // driver clock (s)
  double q[kMaxJoints];   // drive-side joint angles (rad); entries past num_joints are 0
  double qdot[kMaxJoints];
  std::uint32_t num_joints;
  std::uint32_t fault;  // nonzero: the arm faulted (then a kFault record follows)
};
struct BioTacFramePayload {                               // 104 bytes
  double t;                                               // sensor timestamp (s)
  std::uint32_t frame_sequence;                           // the BioTac's own frame counter
  std::uint16_t electrodes[BioTacFrame::kNumElectrodes];  // E1..E19, 12-bit counts
  std::uint16_t pdc;
  std::uint16_t pac[BioTacFrame::kPacPerFrame];
  std::uint16_t tdc;
  std::uint16_t tac;
  std::uint16_t reserved[2];
};
struct TorqueCommandPayload {  // 72 bytes
  double t;                    // client tick time (s)
  double tau[kMaxJoints];      // N m
  std::uint32_t num_joints;
  std::uint32_t reserved;
};
struct StopPayload {  // 64 bytes
  char reason[64];    // NUL-terminated
};
struct FaultPayload {  // 96 bytes
  char message[96];    // NUL-terminated
};
static_assert(sizeof(HelloPayload) == 24 && sizeof(HelloAckPayload) == 64 && sizeof(ArmStatePayload) == 128 &&
                  sizeof(BioTacFramePayload) == 104 && sizeof(TorqueCommandPayload) == 72 &&
                  sizeof(StopPayload) == 64 && sizeof(FaultPayload) == 96,
              "bridge payloads have the documented sizes (no implicit padding)");

constexpr std::size_t kCrcBytes = 4;
/// The largest record on the wire (header + largest payload + crc).
constexpr std::size_t kMaxRecordBytes = sizeof(RecordHeader) + sizeof(ArmStatePayload) + kCrcBytes;

/// The payload size of a record type, or 0 for an unknown type.
std::size_t PayloadBytes(std::uint16_t type);
const char* RecordTypeName(std::uint16_t type);

/// CRC-32 (IEEE, as zlib's crc32) of n bytes.
std::uint32_t Crc32(const void* data, std::size_t n);

/// Writes header + payload + crc into out (at least RecordBytes(type) bytes); returns the record's length.
std::size_t EncodeRecord(RecordType type, std::uint32_t sequence, const void* payload, std::size_t payload_bytes,
                         std::uint8_t* out);
template <typename P>
std::size_t Encode(RecordType type, std::uint32_t sequence, const P& payload, std::uint8_t* out) {
  return EncodeRecord(type, sequence, &payload, sizeof(P), out);
}

enum class DecodeError { kOk, kTooShort, kBadMagic, kBadVersion, kUnknownType, kBadLength, kBadCrc };
const char* DecodeErrorName(DecodeError e);

/// Validates one packet (length, magic, version, type, payload size, CRC) and fills *header; the payload starts
/// at data + sizeof(RecordHeader). Sequence numbers are the caller's to check.
DecodeError DecodeRecord(const std::uint8_t* data, std::size_t n, RecordHeader* header);

/// Copies the payload of a validated record.
template <typename P>
P PayloadOf(const std::uint8_t* data) {
  P p;
  std::memcpy(&p, data + sizeof(RecordHeader), sizeof(P));
  return p;
}

BioTacFramePayload ToPayload(const BioTacFrame& frame);
BioTacFrame FromPayload(const BioTacFramePayload& p);

}  // namespace palpate::bridge
