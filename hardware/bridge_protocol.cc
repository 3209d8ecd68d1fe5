#include "hardware/bridge_protocol.h"

#include <zlib.h>

namespace palpate::bridge {

std::size_t PayloadBytes(std::uint16_t type) {
  switch (static_cast<RecordType>(type)) {
    case RecordType::kHello:
      return sizeof(HelloPayload);
    case RecordType::kHelloAck:
      return sizeof(HelloAckPayload);
    case RecordType::kArmState:
      return sizeof(ArmStatePayload);
    case RecordType::kBioTacFrame:
      return sizeof(BioTacFramePayload);
    case RecordType::kTorqueCommand:
      return sizeof(TorqueCommandPayload);
    case RecordType::kStop:
      return sizeof(StopPayload);
    case RecordType::kFault:
      return sizeof(FaultPayload);
  }
  return 0;
}

const char* RecordTypeName(std::uint16_t type) {
  switch (static_cast<RecordType>(type)) {
    case RecordType::kHello:
      return "hello";
    case RecordType::kHelloAck:
      return "hello_ack";
    case RecordType::kArmState:
      return "arm_state";
    case RecordType::kBioTacFrame:
      return "biotac_frame";
    case RecordType::kTorqueCommand:
      return "torque_command";
    case RecordType::kStop:
      return "stop";
    case RecordType::kFault:
      return "fault";
  }
  return "unknown";
}

std::uint32_t Crc32(const void* data, std::size_t n) {
  const uLong c = crc32(0L, Z_NULL, 0);
  return static_cast<std::uint32_t>(crc32(c, static_cast<const Bytef*>(data), static_cast<uInt>(n)));
}

std::size_t EncodeRecord(RecordType type, std::uint32_t sequence, const void* payload, std::size_t payload_bytes,
                         std::uint8_t* out) {
  RecordHeader h{kBridgeMagic, kBridgeVersion, static_cast<std::uint16_t>(type), sequence,
                 static_cast<std::uint32_t>(payload_bytes)};
  std::memcpy(out, &h, sizeof(h));
  std::memcpy(out + sizeof(h), payload, payload_bytes);
  const std::uint32_t crc = Crc32(out, sizeof(h) + payload_bytes);
  std::memcpy(out + sizeof(h) + payload_bytes, &crc, kCrcBytes);
  return sizeof(h) + payload_bytes + kCrcBytes;
}

const char* DecodeErrorName(DecodeError e) {
  switch (e) {
    case DecodeError::kOk:
      return "ok";
    case DecodeError::kTooShort:
      return "record shorter than its header";
    case DecodeError::kBadMagic:
      return "bad magic";
    case DecodeError::kBadVersion:
      return "unsupported protocol version";
    case DecodeError::kUnknownType:
      return "unknown record type";
    case DecodeError::kBadLength:
      return "record length does not match its type";
    case DecodeError::kBadCrc:
      return "CRC mismatch";
  }
  return "?";
}

DecodeError DecodeRecord(const std::uint8_t* data, std::size_t n, RecordHeader* header) {
  if (n < sizeof(RecordHeader) + kCrcBytes) return DecodeError::kTooShort;
  std::memcpy(header, data, sizeof(RecordHeader));
  if (header->magic != kBridgeMagic) return DecodeError::kBadMagic;
  if (header->version != kBridgeVersion) return DecodeError::kBadVersion;
  const std::size_t payload = PayloadBytes(header->type);
  if (payload == 0) return DecodeError::kUnknownType;
  if (header->payload_bytes != payload || n != sizeof(RecordHeader) + payload + kCrcBytes)
    return DecodeError::kBadLength;
  std::uint32_t crc;
  std::memcpy(&crc, data + sizeof(RecordHeader) + payload, kCrcBytes);
  if (crc != Crc32(data, sizeof(RecordHeader) + payload)) return DecodeError::kBadCrc;
  return DecodeError::kOk;
}

BioTacFramePayload ToPayload(const BioTacFrame& f) {
  BioTacFramePayload p{};
  p.t = f.t;
  p.frame_sequence = f.sequence;
  for (int i = 0; i < BioTacFrame::kNumElectrodes; ++i) p.electrodes[i] = f.electrodes[static_cast<std::size_t>(i)];
  p.pdc = f.pdc;
  for (int i = 0; i < BioTacFrame::kPacPerFrame; ++i) p.pac[i] = f.pac[static_cast<std::size_t>(i)];
  p.tdc = f.tdc;
  p.tac = f.tac;
  return p;
}

BioTacFrame FromPayload(const BioTacFramePayload& p) {
  BioTacFrame f;
  f.t = p.t;
  f.sequence = p.frame_sequence;
  for (int i = 0; i < BioTacFrame::kNumElectrodes; ++i) f.electrodes[static_cast<std::size_t>(i)] = p.electrodes[i];
  f.pdc = p.pdc;
  for (int i = 0; i < BioTacFrame::kPacPerFrame; ++i) f.pac[static_cast<std::size_t>(i)] = p.pac[i];
  f.tdc = p.tdc;
  f.tac = p.tac;
  return f;
}

}  // namespace palpate::bridge
