#include <gtest/gtest.h>

#include "fuzzy_walker/core/ft/rdt_protocol.h"

using namespace fuzzy_walker::core::rdt;

TEST(Rdt, RequestPacksAll32BitsOfTheCount) {
  EXPECT_EQ(encodeRequest(kStartRealtime), (std::array<uint8_t, 8>{0x12, 0x34, 0x00, 0x02, 0, 0, 0, 0}));
  EXPECT_EQ(encodeRequest(kStartBuffered, 0x00012345), (std::array<uint8_t, 8>{0x12, 0x34, 0x00, 0x03, 0x00, 0x01, 0x23, 0x45}));
  EXPECT_EQ(encodeRequest(kSetSoftwareBias)[3], 0x42);  // 0x42, not decimal 42
  uint16_t cmd;
  uint32_t n;
  const auto r = encodeRequest(kStop, 7);
  ASSERT_TRUE(decodeRequest(r.data(), r.size(), &cmd, &n));
  EXPECT_EQ(cmd, kStop);
  EXPECT_EQ(n, 7u);
  EXPECT_FALSE(decodeRequest(r.data(), 7, &cmd, &n));
  const uint8_t bad[8] = {0x12, 0x35, 0, 2, 0, 0, 0, 0};
  EXPECT_FALSE(decodeRequest(bad, 8, &cmd, &n));
}

TEST(Rdt, RealtimeAndBufferedPackets) {
  Record a;
  a.rdt_sequence = 1;
  a.ft_sequence = 1000;
  a.status = 0;
  a.counts = {1000000, -2000000, 3000000, 1000000, -500000, 4000000};
  uint8_t buf[36 * 40];
  encodeRecord(a, buf);
  // hand-checked bytes of the first fields (big-endian)
  EXPECT_EQ(buf[3], 1);
  EXPECT_EQ(buf[4] << 24 | buf[5] << 16 | buf[6] << 8 | buf[7], 1000);
  EXPECT_EQ(buf[16], 0xFF);  // -2000000 = 0xFFE17B80
  std::vector<Record> out;
  ASSERT_EQ(decodePacket(buf, 36, &out), Parse::Ok);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].counts, a.counts);
  for (int i = 1; i < 40; ++i) {
    Record r = a;
    r.rdt_sequence = 1 + i;
    encodeRecord(r, buf + 36 * i);
  }
  ASSERT_EQ(decodePacket(buf, 36 * 40, &out), Parse::Ok);
  ASSERT_EQ(out.size(), 40u);
  EXPECT_EQ(out[39].rdt_sequence, 40u);
  const Wrench w = scale(out[0], 1e6, 1e6);
  EXPECT_DOUBLE_EQ(w.force[0], 1.0);
  EXPECT_DOUBLE_EQ(w.force[1], -2.0);
  EXPECT_DOUBLE_EQ(w.torque[2], 4.0);  // no axis flip
}

TEST(Rdt, MalformedPacketsAreRejected) {
  uint8_t buf[36 * 41] = {};
  std::vector<Record> out(3);
  for (std::size_t len : {std::size_t(0), std::size_t(35), std::size_t(37), std::size_t(71), std::size_t(36 * 41)}) {
    EXPECT_EQ(decodePacket(buf, len, &out), Parse::BadLength) << len;
    EXPECT_TRUE(out.empty());
  }
}

TEST(Rdt, StatusBits) {
  EXPECT_TRUE(statusBitNames(0).empty());
  EXPECT_FALSE(statusIsError(0));
  EXPECT_FALSE(statusIsError(1u << 3));   // busy
  EXPECT_FALSE(statusIsError(1u << 16));  // monitor latched
  EXPECT_TRUE(statusIsError(1u << 2));
  EXPECT_TRUE(statusIsError(0x80000000u));
  const auto names = statusBitNames((1u << 2) | (1u << 31) | (1u << 10));
  ASSERT_EQ(names.size(), 3u);
  EXPECT_EQ(names[0], "broken gage");
  EXPECT_EQ(names[1], "error");
  EXPECT_EQ(names[2], "reserved bits set");
}

TEST(Rdt, SequenceTracking) {
  SequenceTracker t;
  uint32_t lost = 0;
  EXPECT_EQ(t.update(5), SequenceTracker::Kind::First);
  EXPECT_EQ(t.update(6), SequenceTracker::Kind::InOrder);
  EXPECT_EQ(t.update(9, &lost), SequenceTracker::Kind::Gap);
  EXPECT_EQ(lost, 2u);
  EXPECT_EQ(t.update(9), SequenceTracker::Kind::Duplicate);
  EXPECT_EQ(t.update(8), SequenceTracker::Kind::Late);
  EXPECT_EQ(t.update(10), SequenceTracker::Kind::InOrder);
  EXPECT_EQ(t.lost(), 2u);
  EXPECT_EQ(t.duplicates(), 1u);
  EXPECT_EQ(t.late(), 1u);
  // the stream restarts (driver re-sent start after a silence, or the sensor rebooted): a new First, not late
  EXPECT_EQ(t.update(1), SequenceTracker::Kind::First);
  EXPECT_EQ(t.update(2), SequenceTracker::Kind::InOrder);
  EXPECT_EQ(t.restarts(), 1u);
  EXPECT_EQ(t.late(), 1u);
  SequenceTracker w;
  w.update(0xFFFFFFFFu);
  EXPECT_EQ(w.update(0u), SequenceTracker::Kind::InOrder);  // wrap-around
}
