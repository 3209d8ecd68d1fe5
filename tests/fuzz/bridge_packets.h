#pragma once
// Fuzz inputs of the bridge targets: a sequence of packets, each [flags: u8][length: u8][length bytes]. Flag bit 0
// recomputes the packet's CRC (its last 4 bytes, over the bytes before them, as bridge_protocol.h defines it), so
// the fuzzer gets past the CRC check and reaches what the records say; bit 1 also sets the magic and version. A
// truncated last packet is cut to the bytes there are.

#include <cstdint>
#include <cstring>
#include <vector>

#include "hardware/bridge_protocol.h"

namespace palpate::fuzz {

inline std::vector<std::vector<std::uint8_t>> BridgePackets(const std::uint8_t* data, std::size_t size) {
  std::vector<std::vector<std::uint8_t>> packets;
  std::size_t i = 0;
  while (i + 2 <= size) {
    const std::uint8_t flags = data[i];
    const std::size_t n = std::min<std::size_t>(data[i + 1], size - i - 2);
    std::vector<std::uint8_t> p(data + i + 2, data + i + 2 + n);
    i += 2 + n;
    if ((flags & 2) && p.size() >= sizeof(bridge::RecordHeader)) {
      std::memcpy(p.data(), &bridge::kBridgeMagic, sizeof(bridge::kBridgeMagic));
      std::memcpy(p.data() + 4, &bridge::kBridgeVersion, sizeof(bridge::kBridgeVersion));
    }
    if ((flags & 1) && p.size() >= bridge::kCrcBytes) {
      const std::uint32_t crc = bridge::Crc32(p.data(), p.size() - bridge::kCrcBytes);
      std::memcpy(p.data() + p.size() - bridge::kCrcBytes, &crc, bridge::kCrcBytes);
    }
    packets.push_back(std::move(p));
  }
  return packets;
}

}  // namespace palpate::fuzz
