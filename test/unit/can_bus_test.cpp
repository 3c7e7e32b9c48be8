// SocketCanBus's one-owner rule, on a machine without AF_CAN: the opener hands out one end of a socketpair that
// stands in for the bus. One thread owns the link (opens, receives, closes, reopens), another sends all the
// time, and the test brings the "bus" down and up under them. Runs plain and under ThreadSanitizer.
#include <gtest/gtest.h>

#include <linux/can.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstddef>
#include <cstring>
#include <string>

#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>
#include <vector>

#include "fuzzy_walker/io/can_bus.h"

using namespace fuzzy_walker;

namespace {
// The far end of the current link, as the test sees the bus; a new pair on every open.
struct FakeCan {
  std::mutex mutex;
  int peer{-1};
  int opens{0};
  bool allow{true};
  io::CanSocketOpener opener() {
    return [this](const std::string&, uint32_t, uint32_t, std::string* error) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!allow) {
        if (error) *error = "interface down";
        return -1;
      }
      int sv[2];
      if (::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, sv) < 0) return -1;
      if (peer >= 0) ::close(peer);
      peer = sv[1];
      ++opens;
      return sv[0];
    };
  }
  // the bus goes down: its end disappears, and no new link can open until up()
  void down() {
    std::lock_guard<std::mutex> lock(mutex);
    allow = false;
    if (peer >= 0) ::close(peer);
    peer = -1;
  }
  void up() {
    std::lock_guard<std::mutex> lock(mutex);
    allow = true;
  }
  int received() {  // frames that arrived at the current far end
    std::lock_guard<std::mutex> lock(mutex);
    int n = 0;
    struct can_frame cf;
    while (peer >= 0 && ::recv(peer, &cf, sizeof(cf), MSG_DONTWAIT) == static_cast<ssize_t>(sizeof(cf))) ++n;
    return n;
  }
  void injectFrame(uint32_t id) {
    std::lock_guard<std::mutex> lock(mutex);
    struct can_frame cf{};
    cf.can_id = id;
    cf.can_dlc = 8;
    if (peer >= 0) (void)::send(peer, &cf, sizeof(cf), MSG_NOSIGNAL);
  }
};

io::CanFrame motion() {
  io::CanFrame f;
  f.id = 0x111;
  f.dlc = 8;
  return f;
}
}  // namespace

TEST(SocketCanBus, SendsAndReceivesWholeFrames) {
  ::signal(SIGPIPE, SIG_IGN);
  FakeCan can;
  io::SocketCanBus bus("fake0", 0x200, 0x600, can.opener());
  std::string error;
  ASSERT_TRUE(bus.open(&error)) << error;
  EXPECT_TRUE(bus.isOpen());
  EXPECT_TRUE(bus.send(motion()));
  EXPECT_EQ(can.received(), 1);
  can.injectFrame(0x211);
  io::CanFrame f;
  ASSERT_EQ(bus.receive(&f, 100), io::CanRead::Frame);
  EXPECT_EQ(f.id, 0x211u);
  io::CanFrame bad = motion();
  bad.dlc = 9;
  EXPECT_FALSE(bus.send(bad));  // never sent: a frame longer than CAN allows
}

TEST(SocketCanBus, AFailedSendMarksTheLinkAndNeverClosesIt) {
  ::signal(SIGPIPE, SIG_IGN);
  FakeCan can;
  io::SocketCanBus bus("fake0", 0x200, 0x600, can.opener());
  ASSERT_TRUE(bus.open(nullptr));
  can.down();
  EXPECT_FALSE(bus.send(motion()));  // the far end is gone
  EXPECT_FALSE(bus.isOpen());        // marked ...
  EXPECT_FALSE(bus.send(motion()));  // ... and nothing more is written
  io::CanFrame f;
  EXPECT_EQ(bus.receive(&f, 10), io::CanRead::Closed);  // the owner learns it and closes
  std::string error;
  EXPECT_FALSE(bus.open(&error));
  EXPECT_EQ(error, "interface down");
  can.up();
  ASSERT_TRUE(bus.open(&error)) << error;
  EXPECT_TRUE(bus.send(motion()));
  EXPECT_EQ(can.received(), 1);
}

TEST(SocketCanBus, BusDownAndUpWhileFramesAreSent) {
  ::signal(SIGPIPE, SIG_IGN);
  FakeCan can;
  io::SocketCanBus bus("fake0", 0x200, 0x600, can.opener());
  std::atomic<bool> running{true};
  std::atomic<long> sent_ok{0}, sent_failed{0}, closed_seen{0};
  // the owner: a driver's receive thread
  std::thread owner([&] {
    io::CanFrame f;
    bool was_open = false;
    while (running) {
      if (!bus.isOpen()) {
        if (was_open) ++closed_seen;  // marked lost by a failed send, or closed by a receive
        was_open = false;
        if (!bus.open(nullptr)) {
          std::this_thread::sleep_for(std::chrono::milliseconds(1));
          continue;
        }
        was_open = true;
      }
      bus.receive(&f, 2);
    }
    bus.close();
  });
  // a sender: the driver's 50 Hz tick, here as fast as it can
  std::thread sender([&] {
    while (running) {
      if (bus.send(motion())) ++sent_ok;
      else ++sent_failed;
    }
  });
  int delivered = 0;
  for (int cycle = 0; cycle < 30; ++cycle) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    delivered += can.received();
    can.down();
    std::this_thread::sleep_for(std::chrono::milliseconds(3));
    can.up();
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const int after = can.received();
  running = false;
  sender.join();
  owner.join();
  EXPECT_GT(delivered, 30);     // frames flowed between the outages
  EXPECT_GT(after, 0);          // and flow again after the last one
  EXPECT_GT(sent_failed.load(), 0);  // while down, sends failed instead of writing anywhere
  // the owner saw outages and reopened after them (not necessarily every one: on a busy machine an 8 ms cycle
  // can pass without either thread running)
  EXPECT_GE(closed_seen.load(), 10);
  EXPECT_GE(can.opens, closed_seen.load() + 1);
  EXPECT_FALSE(bus.isOpen());
}

namespace {
// a wire name no other test run on this machine uses (abstract names are machine-wide)
std::string uniqueWire(const char* what) { return std::string(what) + "." + std::to_string(::getpid()); }
io::CanFrame frame(uint32_t id, uint8_t first) {
  io::CanFrame f;
  f.id = id;
  f.dlc = 8;
  f.data[0] = first;
  return f;
}
}  // namespace

TEST(UnixWireBus, CarriesFramesBothWaysAndFiltersAtTheHost) {
  const std::string wire = uniqueWire("both");
  io::UnixWireBus host(wire, io::UnixWireBus::End::Host, 0x200, 0x600), base(wire, io::UnixWireBus::End::Base);
  std::string error;
  ASSERT_TRUE(host.open(&error)) << error;
  ASSERT_TRUE(base.open(&error)) << error;
  ASSERT_TRUE(host.send(frame(0x111, 7)));
  io::CanFrame got;
  ASSERT_EQ(base.receive(&got, 1000), io::CanRead::Frame);
  EXPECT_EQ(got.id, 0x111u);
  EXPECT_EQ(got.data[0], 7);
  // the base's feedback block reaches the host; an id outside 0x200-0x3FF is filtered out, as SocketCAN's
  // kernel filter does for SocketCanBus
  ASSERT_TRUE(base.send(frame(0x421, 1)));
  ASSERT_TRUE(base.send(frame(0x211, 2)));
  ASSERT_EQ(host.receive(&got, 1000), io::CanRead::Frame);
  EXPECT_EQ(got.id, 0x211u);
  EXPECT_EQ(got.data[0], 2);
  EXPECT_EQ(host.receive(&got, 20), io::CanRead::Timeout);
  EXPECT_EQ(base.receive(&got, 0), io::CanRead::Timeout);  // a sender never hears itself
}

TEST(UnixWireBus, OneHolderPerEndAndNothingDeliveredWithoutAPeer) {
  const std::string wire = uniqueWire("holder");
  io::UnixWireBus host(wire, io::UnixWireBus::End::Host), second(wire, io::UnixWireBus::End::Host);
  std::string error;
  ASSERT_TRUE(host.open(&error)) << error;
  EXPECT_FALSE(second.open(&error));
  EXPECT_NE(error.find("another process holds"), std::string::npos) << error;
  EXPECT_FALSE(host.send(frame(0x111, 0)));  // no base end bound: the frame is lost, and send says so
  EXPECT_FALSE(host.send(frame(0x800, 0)));  // not a standard id
  host.close();
  EXPECT_FALSE(host.isOpen());
  EXPECT_EQ(host.receive(nullptr, 0), io::CanRead::Closed);
  EXPECT_TRUE(second.open(&error)) << error;  // the end is free again once closed
  io::UnixWireBus empty("", io::UnixWireBus::End::Host);
  EXPECT_FALSE(empty.open(&error));
  io::UnixWireBus long_name(std::string(200, 'x'), io::UnixWireBus::End::Host);  // past sun_path's 108 bytes
  error.clear();
  EXPECT_FALSE(long_name.open(&error));
  EXPECT_NE(error.find("too long"), std::string::npos) << error;
  EXPECT_FALSE(long_name.send(frame(0x111, 0)));
}

TEST(UnixWireBus, DropsDatagramsThatAreNotOneFrame) {
  const std::string wire = uniqueWire("stray");
  io::UnixWireBus host(wire, io::UnixWireBus::End::Host);
  std::string error;
  ASSERT_TRUE(host.open(&error)) << error;
  // a stray sender on the host's name: a short datagram, an oversized one, an error frame, then a real frame
  int fd = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  ASSERT_GE(fd, 0);
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  const std::string name = io::UnixWireBus::address(wire, io::UnixWireBus::End::Host);
  std::memcpy(a.sun_path + 1, name.data(), name.size());
  const socklen_t len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + 1 + name.size());
  char junk[64] = {1, 2, 3};
  ASSERT_EQ(::sendto(fd, junk, 5, 0, reinterpret_cast<sockaddr*>(&a), len), 5);
  ASSERT_EQ(::sendto(fd, junk, sizeof(junk), 0, reinterpret_cast<sockaddr*>(&a), len), 64);
  struct can_frame cf{};
  cf.can_id = CAN_ERR_FLAG | 0x40;
  ASSERT_EQ(::sendto(fd, &cf, sizeof(cf), 0, reinterpret_cast<sockaddr*>(&a), len), 16);
  cf.can_id = 0x291;
  cf.can_dlc = 2;
  cf.data[0] = 9;
  ASSERT_EQ(::sendto(fd, &cf, sizeof(cf), 0, reinterpret_cast<sockaddr*>(&a), len), 16);
  io::CanFrame got;
  ASSERT_EQ(host.receive(&got, 1000), io::CanRead::Frame);
  EXPECT_EQ(got.id, 0x291u);
  EXPECT_EQ(got.dlc, 2);
  EXPECT_EQ(got.data[0], 9);
  EXPECT_EQ(host.receive(&got, 10), io::CanRead::Timeout);
  ::close(fd);
}
