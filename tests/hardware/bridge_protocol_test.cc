#include "hardware/bridge_protocol.h"

#include <gtest/gtest.h>

namespace palpate::bridge {
namespace {

TEST(BridgeProtocol, Crc32MatchesTheStandardCheckValue) {
  // The CRC-32/IEEE check value of "123456789".
  EXPECT_EQ(Crc32("123456789", 9), 0xCBF43926u);
}

TEST(BridgeProtocol, RoundTripsAFrame) {
  BioTacFrame f;
  f.t = 1.25;
  f.sequence = 42;
  for (int i = 0; i < 19; ++i) f.electrodes[static_cast<std::size_t>(i)] = static_cast<std::uint16_t>(3000 + i);
  f.pdc = 2100;
  f.pac.fill(2048);
  f.pac[21] = 7;
  f.tdc = 2500;
  f.tac = 12;
  std::uint8_t buf[kMaxRecordBytes];
  const std::size_t n = Encode(RecordType::kBioTacFrame, 9, ToPayload(f), buf);
  EXPECT_EQ(n, 16u + 104u + 4u);
  RecordHeader h;
  ASSERT_EQ(DecodeRecord(buf, n, &h), DecodeError::kOk);
  EXPECT_EQ(h.sequence, 9u);
  EXPECT_EQ(h.type, static_cast<std::uint16_t>(RecordType::kBioTacFrame));
  const BioTacFrame g = FromPayload(PayloadOf<BioTacFramePayload>(buf));
  EXPECT_EQ(g.t, 1.25);
  EXPECT_EQ(g.sequence, 42u);
  EXPECT_EQ(g.E(19), 3018);
  EXPECT_EQ(g.pac[21], 7);
  EXPECT_EQ(g.tac, 12);
}

TEST(BridgeProtocol, RejectsCorruptRecords) {
  TorqueCommandPayload p{};
  p.tau[0] = 1.5;
  p.num_joints = 7;
  std::uint8_t good[kMaxRecordBytes];
  const std::size_t n = Encode(RecordType::kTorqueCommand, 1, p, good);
  RecordHeader h;
  auto corrupt = [&](std::size_t byte, std::uint8_t value) {
    std::uint8_t b[kMaxRecordBytes];
    std::memcpy(b, good, n);
    b[byte] = value;
    return DecodeRecord(b, n, &h);
  };
  EXPECT_EQ(corrupt(0, 0x00), DecodeError::kBadMagic);
  EXPECT_EQ(corrupt(4, 9), DecodeError::kBadVersion);
  EXPECT_EQ(corrupt(6, 99), DecodeError::kUnknownType);
  EXPECT_EQ(corrupt(6, static_cast<std::uint8_t>(RecordType::kStop)), DecodeError::kBadLength);
  EXPECT_EQ(corrupt(30, good[30] ^ 0x10), DecodeError::kBadCrc);  // a payload bit flipped
  EXPECT_EQ(corrupt(n - 1, good[n - 1] ^ 0x01), DecodeError::kBadCrc);
  EXPECT_EQ(DecodeRecord(good, n - 1, &h), DecodeError::kBadLength);  // truncated
  EXPECT_EQ(DecodeRecord(good, 10, &h), DecodeError::kTooShort);
  EXPECT_EQ(DecodeRecord(good, n, &h), DecodeError::kOk);
}

}  // namespace
}  // namespace palpate::bridge
