// io::RdtClient over loopback UDP against a bare socket standing in for the sensor, and the sample clock.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "fuzzy_walker/io/rdt_client.h"

using namespace fuzzy_walker;
namespace rdt = core::rdt;

namespace {
// A UDP socket on loopback that answers whoever sent it the last request.
struct FakeSensor {
  int fd{-1};
  int port{0};
  sockaddr_in client{};
  socklen_t client_len{sizeof(sockaddr_in)};
  FakeSensor() {
    fd = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in sa{};
    sa.sin_family = AF_INET;
    sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ::bind(fd, reinterpret_cast<sockaddr*>(&sa), sizeof(sa));
    socklen_t len = sizeof(sa);
    ::getsockname(fd, reinterpret_cast<sockaddr*>(&sa), &len);
    port = ntohs(sa.sin_port);
  }
  ~FakeSensor() { ::close(fd); }
  std::vector<uint8_t> request() {
    std::vector<uint8_t> buf(64);
    const ssize_t n = ::recvfrom(fd, buf.data(), buf.size(), 0, reinterpret_cast<sockaddr*>(&client), &client_len);
    buf.resize(n > 0 ? n : 0);
    return buf;
  }
  void sendRecords(uint32_t first, int count, std::size_t extra_bytes = 0) {
    std::vector<uint8_t> buf(rdt::kRecordSize * count + extra_bytes, 0);
    for (int i = 0; i < count; ++i) {
      rdt::Record r;
      r.rdt_sequence = first + i;
      r.ft_sequence = 10 * (first + i);
      r.counts = {1000000, 0, 0, 0, 0, 2000000};
      rdt::encodeRecord(r, buf.data() + rdt::kRecordSize * i);
    }
    ::sendto(fd, buf.data(), buf.size(), 0, reinterpret_cast<sockaddr*>(&client), client_len);
  }
};
}  // namespace

TEST(RdtClient, SendsRequestsAndReceivesGoodPacketsCountingTheRest) {
  FakeSensor sensor;
  io::RdtClient client;
  std::string error;
  ASSERT_TRUE(client.open("127.0.0.1", sensor.port, 1 << 20, &error)) << error;
  ASSERT_TRUE(client.send(rdt::kStartBuffered));
  const std::vector<uint8_t> req = sensor.request();
  uint16_t command = 0;
  uint32_t count = 1;
  ASSERT_TRUE(rdt::decodeRequest(req.data(), req.size(), &command, &count));
  EXPECT_EQ(command, rdt::kStartBuffered);
  EXPECT_EQ(count, 0u);

  sensor.sendRecords(1, 1);       // a real-time packet
  sensor.sendRecords(2, 3);       // a buffered packet of three records
  sensor.sendRecords(5, 1, 14);   // 50 bytes: not a whole number of records
  sensor.sendRecords(6, 80);      // 2880 bytes: more than 40 records, and truncated by the 2048-byte buffer
  sensor.sendRecords(86, 2);
  std::vector<rdt::Record> records;
  unsigned long malformed = 0;
  int datagrams = 0;
  for (int i = 0; i < 10 && datagrams < 5; ++i) datagrams += client.receive(200, &records, &malformed);
  EXPECT_EQ(datagrams, 5);
  EXPECT_EQ(malformed, 2u);
  ASSERT_EQ(records.size(), 6u);
  const uint32_t want[] = {1, 2, 3, 4, 86, 87};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(records[i].rdt_sequence, want[i]);
  EXPECT_EQ(records[0].counts[5], 2000000);
}

TEST(RdtClient, DrainDropsWhatIsQueuedAndReceiveTimesOut) {
  FakeSensor sensor;
  io::RdtClient client;
  ASSERT_TRUE(client.open("127.0.0.1", sensor.port, 1 << 20, nullptr));
  client.send(rdt::kStartRealtime);
  sensor.request();
  for (uint32_t k = 1; k <= 20; ++k) sensor.sendRecords(k, 1);
  ::usleep(50000);
  client.drain();
  std::vector<rdt::Record> records;
  // nothing queued: it waits the whole timeout (the driver judges a silent sensor on it), then reports none
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(client.receive(50, &records, nullptr), 0);
  EXPECT_GE(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 0.049);
  EXPECT_TRUE(records.empty());
  EXPECT_EQ(client.receive(0, &records, nullptr), 0);  // and a zero timeout only looks
}

TEST(RdtClient, RefusesBadAddressesAndSendsNothingClosed) {
  io::RdtClient client;
  std::string error;
  EXPECT_FALSE(client.open("not-an-address", 49152, 1 << 20, &error));
  EXPECT_NE(error.find("not an IPv4 address"), std::string::npos) << error;
  EXPECT_FALSE(client.open("127.0.0.1", 70000, 1 << 20, &error));
  EXPECT_FALSE(client.isOpen());
  EXPECT_FALSE(client.send(rdt::kStop));
  std::vector<rdt::Record> records;
  EXPECT_EQ(client.receive(10, &records, nullptr), 0);
}

// Both kinds of receive clock: the wall clock (false), which cannot stall, and a simulated one (true).
const bool kClocks[] = {false, true};

TEST(SampleClock, RemovesReceiveJitterAndKeepsTheOrder) {
  for (bool can_stall : kClocks) {
    rdt::SampleClock clock(1000.0, can_stall);  // ft_sequence counts 1000 per second
    double last = -1;
    for (uint32_t k = 0; k < 2000; ++k) {
      // up to 4 ms of jitter; two records per batch share a receive time. On the wall clock, each batch told
      // its newest record first (as FtDriver does), the least delay is the newest's: 5 ms. On a simulated clock
      // (no newest(); the stamps' original case) the arrivals are 5 ms late plus each record's own jitter.
      const double jitter = 0.004 * (((can_stall ? k : k - k % 2) * 7919) % 100) / 100.0;
      const double received = 100.0 + (k - k % 2) * 0.001 + (can_stall ? 0.005 : 0.006) + jitter;
      if (!can_stall && k % 2 == 0) clock.newest(k + 1, received);
      const double s = clock.stamp(k, received);
      EXPECT_GT(s, last);
      if (!can_stall) {
        EXPECT_LE(s, received + 1e-9) << k;
      }
      if (k > 200) {
        EXPECT_NEAR(s, 100.0 + k * 0.001 + 0.005, 0.0011) << can_stall << " " << k;  // the least delay: 5 ms
      }
      last = s;
    }
  }
}

TEST(SampleClock, ReanchorsWhenTheCounterRestarts) {
  for (bool can_stall : kClocks) {
    rdt::SampleClock clock(1000.0, can_stall);
    for (uint32_t k = 0; k < 100; ++k) clock.stamp(5000000 + k, 10.0 + 0.001 * k);
    const double s = clock.stamp(1, 10.2);  // counter back to 1: 5000 s away on the sensor's clock
    EXPECT_NEAR(s, 10.2, 1e-9);
    EXPECT_NEAR(clock.stamp(2, 10.201), 10.201, 1e-3);
  }
}

// The receive clock set back (NTP, a user) or forward: the stamps follow it, evenly spaced again, rather than
// crawling on from the old timeline. Set back, at once; set forward, once the new offset has held for 50 ms of
// sensor time (until then it could be a backlog's first record, see below), the records before on the old one.
TEST(SampleClock, FollowsAReceiveClockThatIsSet) {
  for (bool can_stall : kClocks) for (double step : {-60.0, +60.0}) {
    rdt::SampleClock clock(1000.0, can_stall);
    uint32_t k = 0;
    for (; k < 500; ++k) clock.stamp(k, 1000.0 + 0.001 * k + 0.002);
    const uint32_t set_at = k;
    double last = 0.0;
    bool followed = false;
    for (; k < 1000; ++k) {
      const double received = 1000.0 + 0.001 * k + 0.002 + step;
      const double s = clock.stamp(k, received);
      if (!followed && std::fabs(s - received) < 1e-9) {
        followed = true;  // re-anchored on this record
        EXPECT_LE(k - set_at, step < 0 ? 0u : 51u) << step;
      } else if (followed) {
        EXPECT_NEAR(s - last, 0.001, 1e-6) << step << " " << k;
      } else {
        EXPECT_NEAR(s, 1000.0 + 0.001 * k + 0.002, 1e-6) << step << " " << k;  // the old timeline
      }
      last = s;
    }
    EXPECT_TRUE(followed) << step;
  }
}

// The receive thread descheduled for 0.8 s on a loaded host (or the sensor's packets held up as long): the
// backlog comes in one batch, its first record 0.8 s late, its last on time. That is a jump beyond re-anchoring,
// yet re-anchoring on it would stamp the rest of the backlog after its receipt (by up to 0.4 s, while the new
// delay was learnt): a loaded run of ft_driver_handle.test saw stamps 0.1-0.23 s after their receipt for
// seconds. The backlog is stamped on the sensor's clock, before its receipt, and the stamps stay on it after.
TEST(SampleClock, ABacklogAfterADescheduledReceiveThreadIsNotAClockStep) {
  for (bool can_stall : {false}) {  // the wall clock: a simulated one follows a larger delay slowly (above)
    rdt::SampleClock clock(1000.0, can_stall);
    uint32_t k = 0;
    double last = -1.0;
    for (; k < 1000; ++k) last = clock.stamp(k, 10.0 + 0.001 * k + 0.002);
    for (double silence : {0.8, 2.5, 0.6}) {
      const uint32_t batch_end = k + static_cast<uint32_t>(silence * 1000.0);
      const double batch_received = 10.0 + 0.001 * batch_end + 0.002;
      clock.newest(batch_end, batch_received);
      for (; k <= batch_end; ++k) {
        const double s = clock.stamp(k, batch_received);
        EXPECT_LE(s, batch_received + 1e-9) << k;
        EXPECT_NEAR(s, 10.0 + 0.001 * k + 0.002, 1e-5) << can_stall << " " << k;
        EXPECT_GT(s, last);
        last = s;
      }
      for (uint32_t end = k + 1000; k < end; ++k) {
        const double received = 10.0 + 0.001 * k + 0.002;
        const double s = clock.stamp(k, received);
        EXPECT_NEAR(s, received, 1e-5) << can_stall << " " << k;
        last = s;
      }
    }
  }
}

// The stream's first records are a backlog (the sensor had been sending before the receive thread first ran):
// 800 records, then prompt ones, 2 ms late (+ up to 1 ms of jitter). On the wall clock no stamp comes after its
// receipt, and the stamps sit on the sensor's clock + 2 ms from the first prompt record on. Read in one batch
// (FtDriver reads all that is queued before stamping), anchored on its newest record, the backlog keeps the
// sensor's spacing; read in batches of 64, each lowering the delay, it closes up at no less than half the
// sensor's spacing where it can and on its receipt where it cannot. Anchored on the oldest record, the delay
// learnt was the backlog's and the stamps ran up to 0.43 s after their receipt, for eight seconds.
TEST(SampleClock, AStartUpBacklogOnTheWallClockIsStampedBeforeItsReceipt) {
  for (uint32_t batch_size : {800u, 64u}) {
    rdt::SampleClock clock(1000.0, false);
    double last = -1.0;
    uint32_t k = 0;
    const double backlog_read = 10.0 + 0.800;  // records 0..799, sampled from 10.0 on
    for (int batch = 0; k < 800; ++batch) {
      const uint32_t end = std::min<uint32_t>(k + batch_size, 800);
      const double received = backlog_read + 0.0002 * batch;
      clock.newest(end - 1, received);
      for (; k < end; ++k) {
        const double s = clock.stamp(k, received);
        // squeezed onto its receipt, the stamps still increase, by 1 us a record
        EXPECT_LE(s, received + (batch_size == 800 ? 1e-9 : 0.001)) << k;
        EXPECT_GT(s, last) << k;
        if (batch_size == 800 && k > 0) {
          EXPECT_NEAR(s - last, 0.001, 1e-6) << k;  // one batch: the sensor's spacing
        }
        last = s;
      }
    }
    for (; k < 3000; ++k) {
      const double truth = 10.0 + 0.001 * k;
      const double received = truth + 0.002 + 0.001 * ((k * 7919) % 100) / 100.0;
      clock.newest(k, received);
      const double s = clock.stamp(k, received);
      EXPECT_LE(s, received + (batch_size == 800 || k > 810 ? 1e-9 : 0.001)) << k;
      EXPECT_GT(s, last) << k;
      if (k > 1000) {
        EXPECT_NEAR(s, truth + 0.002, 0.0011) << batch_size << " " << k;
      }
      last = s;
    }
  }
}

// Bad input: a batch whose named newest record is far ahead of the stream (a corrupt ft_sequence, 5 s on the
// sensor's clock) is no evidence of a shorter delay. Taking it as such made every record of the batch a jump,
// each re-anchored and bunched on the receipt; now the batch stays on the sensor's clock, and so do the records
// after it.
TEST(SampleClock, AFarAheadNewestRecordIsNoEvidence) {
  rdt::SampleClock clock(1000.0, false);
  uint32_t k = 0;
  double last = -1.0;
  for (; k < 1000; ++k) last = clock.stamp(k, 10.0 + 0.001 * k + 0.002);
  for (int batch = 0; batch < 3; ++batch) {
    const double received = 10.0 + 0.001 * (k + 9) + 0.002;
    clock.newest(k + 5000, received);
    for (const uint32_t end = k + 10; k < end; ++k) {
      const double s = clock.stamp(k, received);
      EXPECT_NEAR(s, 10.0 + 0.001 * k + 0.002, 1e-6) << k;
      EXPECT_GT(s, last);
      last = s;
    }
  }
  for (const uint32_t end = k + 100; k < end; ++k) {
    const double s = clock.stamp(k, 10.0 + 0.001 * k + 0.002);
    EXPECT_NEAR(s, 10.0 + 0.001 * k + 0.002, 1e-6) << k;
  }
}

// The receive clock stops for 170 ms while the records keep coming (the host's clock delivered late, as a
// simulated clock can be), then catches up: the stamps keep the sensor's spacing throughout.
TEST(SampleClock, AStalledReceiveClockDoesNotBunchTheStamps) {
  rdt::SampleClock clock(1000.0, true);  // a receive clock that can stall
  uint32_t k = 0;
  double last = 0.0;
  for (; k < 500; ++k) last = clock.stamp(k, 10.0 + 0.001 * k + 0.002);
  const double stalled = 10.0 + 0.001 * k + 0.002;
  for (int i = 0; i < 170; ++i, ++k) {
    const double s = clock.stamp(k, stalled);  // the receive clock stands still
    EXPECT_GE(s - last, 0.999 * 0.001 - 1e-9) << i;
    last = s;
  }
  for (int i = 0; i < 500; ++i, ++k) {
    const double s = clock.stamp(k, 10.0 + 0.001 * k + 0.002);
    EXPECT_GE(s - last, 0.999 * 0.001 - 1e-9) << i;
    EXPECT_LE(s - last, 0.0011 + 1e-9) << i;
    last = s;
  }
}

// While the least delay is still being learnt (a stream's first records), a receive clock one step behind every
// so often (a simulated clock delivered late) still cannot put two records on one stamp.
TEST(SampleClock, LearningTheDelayNeverBunchesTheStamps) {
  rdt::SampleClock clock(1000.0, true);  // a receive clock that can stall
  double last = clock.stamp(0, 10.0);
  for (uint32_t k = 1; k < 100; ++k) {
    const double lag = k % 3 == 0 ? 0.010 : 0.0;  // 10 records of sensor time
    const double s = clock.stamp(10 * k, 10.0 + 0.010 * k - lag);
    EXPECT_GE(s - last, 0.5 * 0.010 - 1e-9) << k;
    last = s;
  }
}

// A loaded host descheduling the receive thread: every 0.4 s the records of 150 ms arrive in one late batch
// (the last of it promptly), between them 2 ms late (+ up to 1 ms of jitter). No stamp may come after its
// record's receipt: a sample stamped later than it arrived makes the data look fresher than it is. An offset that
// rose by 0.1 % of each late record's excess would gain about 11 ms a batch, and stamp the prompt records after it
// ahead of their receipt.
TEST(SampleClock, LateBatchesNeverPutAStampAfterItsReceipt) {
  for (bool can_stall : {false}) {  // the wall clock: a simulated one follows a larger delay slowly (above)
    rdt::SampleClock clock(1000.0, can_stall);
    uint32_t k = 0;
    double last = -1.0;
    for (; k < 1000; ++k) last = clock.stamp(k, 10.0 + 0.001 * k + 0.002 + 0.001 * ((k * 7919) % 100) / 100.0);
    for (int burst = 0; burst < 10; ++burst) {
      const uint32_t batch_end = k + 150;
      const double batch_received = 10.0 + 0.001 * batch_end + 0.002;
      for (; k <= batch_end; ++k) {
        const double s = clock.stamp(k, batch_received);
        EXPECT_LE(s, batch_received + 1e-9) << k;
        EXPECT_GT(s, last);
        last = s;
      }
      for (uint32_t end = k + 250; k < end; ++k) {
        const double received = 10.0 + 0.001 * k + 0.002 + 0.001 * ((k * 7919) % 100) / 100.0;
        const double s = clock.stamp(k, received);
        EXPECT_LE(s, received + 1e-9) << k;
        EXPECT_NEAR(s, 10.0 + 0.001 * k + 0.002, 0.0011) << k;
        EXPECT_GT(s, last);
        last = s;
      }
    }
  }
}

// A delay that grows for good (the receive clock slewed forward by 0.3 s, less than a re-anchoring jump): once
// every record has kept it for half a second, the stamps follow it at no more than 5 % above the sensor's rate,
// and sit on the sensor's clock + the new delay within ten seconds.
TEST(SampleClock, APersistentLargerDelayIsFollowed) {
  for (bool can_stall : {false}) {  // the wall clock: a simulated one follows a larger delay slowly (above)
    rdt::SampleClock clock(1000.0, can_stall);
    uint32_t k = 0;
    double last = -1.0;
    for (; k < 1000; ++k) last = clock.stamp(k, 10.0 + 0.001 * k + 0.002);
    for (; k < 12000; ++k) {
      const double truth = 10.0 + 0.001 * k;
      const double received = truth + 0.302 + 0.001 * ((k * 7919) % 100) / 100.0;
      const double s = clock.stamp(k, received);
      EXPECT_LE(s, received + 1e-9) << k;
      EXPECT_GE(s - last, 0.001 - 1e-9) << k;
      EXPECT_LE(s - last, 1.05 * 0.001 + 1e-9) << k;
      if (k > 1000 + 8000) {
        EXPECT_NEAR(s, truth + 0.302, 0.0011) << k;
      }
      last = s;
    }
  }
}

// A start-up on a loaded host: the stream's first 150 records arrive 0.35 s late, so that is the least delay
// learnt; then they arrive 2 ms late (+ up to 1 ms of jitter). Once every record has stayed below the learnt
// offset for half a second, the stamps close up by 5 % of the sensor's time (their rate, which the contact test
// differentiates against, stays within 5 % of the sensor's), and sit on the sensor's clock + 2 ms within ten
// seconds. Before, they closed up by 0.1 % of the sensor's time: six minutes.
TEST(SampleClock, ALoadedStartUpIsCorrectedWithinSeconds) {
  rdt::SampleClock clock(1000.0, true);  // a receive clock that can stall
  double last = -1.0;
  uint32_t k = 0;
  for (; k < 150; ++k) last = clock.stamp(k, 10.0 + 0.001 * k + 0.35 + 0.0001 * (k % 7));
  ASSERT_NEAR(last, 10.0 + 0.001 * k + 0.35, 0.01);  // learnt the loaded delay
  for (; k < 12000; ++k) {
    const double truth = 10.0 + 0.001 * k;
    const double s = clock.stamp(k, truth + 0.002 + 0.001 * ((k * 7919) % 100) / 100.0);
    EXPECT_GE(s - last, 0.95 * 0.001 - 1e-9) << k;  // at least 95 % of the sensor's spacing
    if (k > 150 + 8500) {
      EXPECT_NEAR(s, truth + 0.002, 0.0011) << k;
    }
    last = s;
  }
}
