// io::RdtClient over loopback UDP against a bare socket standing in for the sensor, and the sample clock.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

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
  EXPECT_EQ(client.receive(50, &records, nullptr), 0);
  EXPECT_TRUE(records.empty());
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

TEST(SampleClock, RemovesReceiveJitterAndKeepsTheOrder) {
  rdt::SampleClock clock(1000.0);  // ft_sequence counts 1000 per second
  double last = -1;
  for (uint32_t k = 0; k < 2000; ++k) {
    // arrivals 5 ms late on average, with up to 4 ms of jitter; two records per batch share a receive time
    const double jitter = 0.004 * ((k * 7919) % 100) / 100.0;
    const double received = 100.0 + (k - k % 2) * 0.001 + 0.005 + jitter;
    const double s = clock.stamp(k, received);
    EXPECT_GT(s, last);
    if (k > 200) {
      EXPECT_NEAR(s, 100.0 + k * 0.001 + 0.005, 0.0011) << k;  // on the sensor's clock + the least delay
    }
    last = s;
  }
}

TEST(SampleClock, ReanchorsWhenTheCounterRestarts) {
  rdt::SampleClock clock(1000.0);
  for (uint32_t k = 0; k < 100; ++k) clock.stamp(5000000 + k, 10.0 + 0.001 * k);
  const double s = clock.stamp(1, 10.2);  // counter back to 1: 5000 s away on the sensor's clock
  EXPECT_NEAR(s, 10.2, 1e-9);
  EXPECT_NEAR(clock.stamp(2, 10.201), 10.201, 1e-3);
}

// The receive clock set back (NTP, a user) or forward: the stamps follow it at once, evenly spaced again, rather
// than crawling on from the old timeline.
TEST(SampleClock, FollowsAReceiveClockThatIsSet) {
  for (double step : {-60.0, +60.0}) {
    rdt::SampleClock clock(1000.0);
    uint32_t k = 0;
    for (; k < 500; ++k) clock.stamp(k, 1000.0 + 0.001 * k + 0.002);
    const double first = clock.stamp(k, 1000.0 + 0.001 * k + 0.002 + step);
    EXPECT_NEAR(first, 1000.0 + 0.001 * k + 0.002 + step, 1e-9) << step;
    double last = first;
    for (++k; k < 1000; ++k) {
      const double s = clock.stamp(k, 1000.0 + 0.001 * k + 0.002 + step);
      EXPECT_NEAR(s - last, 0.001, 1e-6) << step << " " << k;
      last = s;
    }
  }
}

// The receive clock stops for 170 ms while the records keep coming (the host's clock delivered late, as a
// simulated clock can be), then catches up: the stamps keep the sensor's spacing throughout.
TEST(SampleClock, AStalledReceiveClockDoesNotBunchTheStamps) {
  rdt::SampleClock clock(1000.0);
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
  rdt::SampleClock clock(1000.0);
  double last = clock.stamp(0, 10.0);
  for (uint32_t k = 1; k < 100; ++k) {
    const double lag = k % 3 == 0 ? 0.010 : 0.0;  // 10 records of sensor time
    const double s = clock.stamp(10 * k, 10.0 + 0.010 * k - lag);
    EXPECT_GE(s - last, 0.5 * 0.010 - 1e-9) << k;
    last = s;
  }
}

// A start-up on a loaded host: the stream's first 150 records arrive 0.35 s late, so that is the least delay
// learnt; then they arrive 2 ms late (+ up to 1 ms of jitter). Once every record has stayed below the learnt
// offset for half a second, the stamps close up by 5 % of the sensor's time (their rate, which the contact test
// differentiates against, stays within 5 % of the sensor's), and sit on the sensor's clock + 2 ms within ten
// seconds. Before, they closed up by 0.1 % of the sensor's time: six minutes.
TEST(SampleClock, ALoadedStartUpIsCorrectedWithinSeconds) {
  rdt::SampleClock clock(1000.0);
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
