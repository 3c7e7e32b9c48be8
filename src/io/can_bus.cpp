#include "fuzzy_walker/io/can_bus.h"

#include <cerrno>
#include <chrono>
#include <cstring>
#include <algorithm>
#include <cstddef>
#include <map>

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

namespace fuzzy_walker {
namespace io {

static_assert(kCanErrorBusOff == CAN_ERR_BUSOFF, "the bus-off class bit is the kernel's");

namespace {
// A standard data frame as the kernel's struct can_frame, both ways (SocketCAN and the unix wire carry the same)
bool encode(const io::CanFrame& f, struct can_frame* cf) {
  if (f.dlc > 8 || f.id > CAN_SFF_MASK) return false;
  std::memset(cf, 0, sizeof(*cf));
  cf->can_id = f.id;
  cf->can_dlc = f.dlc;
  std::memcpy(cf->data, f.data.data(), f.dlc);
  return true;
}

void decode(const struct can_frame& cf, io::CanFrame* f) {
  f->id = cf.can_id & CAN_SFF_MASK;
  f->dlc = cf.can_dlc > 8 ? 8 : cf.can_dlc;
  f->data.fill(0);
  std::memcpy(f->data.data(), cf.data, f->dlc);
}
}  // namespace

int openSocketCan(const std::string& interface, uint32_t filter_id, uint32_t filter_mask, std::string* error) {
  int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  auto fail = [&](const char* what) {
    if (error) *error = std::string(what) + " on " + interface + ": " + std::strerror(errno);
    if (fd >= 0) ::close(fd);
    return -1;
  };
  if (fd < 0) return fail("socket(PF_CAN)");
  struct ifreq ifr;
  std::memset(&ifr, 0, sizeof(ifr));
  std::strncpy(ifr.ifr_name, interface.c_str(), IFNAMSIZ - 1);
  if (::ioctl(fd, SIOCGIFINDEX, &ifr) < 0) return fail("no such interface");
  // a socket binds to a down interface too, and then fails at once on every read: the owner would reopen it
  // in a tight loop, so a down interface is a failed open (retried at the owner's reconnect period)
  struct ifreq flags = ifr;
  if (::ioctl(fd, SIOCGIFFLAGS, &flags) < 0) return fail("SIOCGIFFLAGS");
  if (!(flags.ifr_flags & IFF_UP)) {
    errno = ENETDOWN;
    return fail("interface is down");
  }
  struct can_filter filter;
  filter.can_id = filter_id;
  filter.can_mask = filter_mask | CAN_EFF_FLAG | CAN_RTR_FLAG;  // standard data frames only
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, &filter, sizeof(filter)) < 0) return fail("CAN_RAW_FILTER");
  const can_err_mask_t errors = CAN_ERR_MASK;
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &errors, sizeof(errors)) < 0) return fail("CAN_RAW_ERR_FILTER");
  struct sockaddr_can addr;
  std::memset(&addr, 0, sizeof(addr));
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (::bind(fd, reinterpret_cast<struct sockaddr*>(&addr), sizeof(addr)) < 0) return fail("bind");
  return fd;
}

SocketCanBus::SocketCanBus(std::string interface, uint32_t filter_id, uint32_t filter_mask, CanSocketOpener opener)
    : interface_(std::move(interface)), filter_id_(filter_id), filter_mask_(filter_mask), opener_(std::move(opener)) {}

SocketCanBus::~SocketCanBus() { close(); }

bool SocketCanBus::open(std::string* error) {
  close();
  const int fd = opener_(interface_, filter_id_, filter_mask_, error);
  if (fd < 0) return false;
  std::lock_guard<std::mutex> lock(mutex_);
  fd_ = fd;
  link_lost_ = false;
  return true;
}

void SocketCanBus::close() {
  std::lock_guard<std::mutex> lock(mutex_);  // waits for a send in progress: nothing writes into a closed number
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool SocketCanBus::isOpen() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return fd_ >= 0 && !link_lost_;
}

bool SocketCanBus::send(const io::CanFrame& f) {
  struct can_frame cf;
  if (!encode(f, &cf)) return false;
  std::lock_guard<std::mutex> lock(mutex_);
  if (fd_ < 0 || link_lost_) return false;
  // never blocks under the lock: a full transmit queue (a bus that does not acknowledge, bus-off) is a failed send,
  // counted by the driver, not a send thread that waits with the lock held
  const ssize_t n = ::send(fd_, &cf, sizeof(cf), MSG_DONTWAIT | MSG_NOSIGNAL);
  if (n == static_cast<ssize_t>(sizeof(cf))) return true;
  // the interface is gone (down, unplugged): report it; the owner's receive loop closes and reopens the link
  if (errno == ENETDOWN || errno == ENXIO || errno == ENODEV || errno == EPIPE || errno == ECONNRESET) link_lost_ = true;
  return false;
}

// Only the owning thread calls this (and open/close), so reading fd_ here races with nothing; the lock is taken
// only to close.
CanRead SocketCanBus::receive(io::CanFrame* f, int timeout_ms, uint32_t* detail) {
  int fd;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    fd = fd_;
  }
  if (fd < 0) return CanRead::Closed;
  if (link_lost_) {
    close();
    return CanRead::Closed;
  }
  struct pollfd p{fd, POLLIN, 0};
  const int r = ::poll(&p, 1, timeout_ms);
  if (r == 0) return CanRead::Timeout;
  if (r < 0) return errno == EINTR ? CanRead::Timeout : CanRead::Closed;
  if (p.revents & (POLLERR | POLLHUP | POLLNVAL)) {
    close();
    return CanRead::Closed;
  }
  struct can_frame cf;
  const ssize_t n = ::read(fd, &cf, sizeof(cf));
  if (n != static_cast<ssize_t>(sizeof(cf))) {
    close();
    return CanRead::Closed;
  }
  if (cf.can_id & CAN_ERR_FLAG) {
    if (detail) *detail = cf.can_id & CAN_ERR_MASK;
    return CanRead::BusError;
  }
  decode(cf, f);
  return CanRead::Frame;
}

namespace {
// sockaddr_un for an abstract name: sun_path[0] is NUL, the length counts only the bytes used
socklen_t abstractAddress(const std::string& name, sockaddr_un* a) {
  std::memset(a, 0, sizeof(*a));
  a->sun_family = AF_UNIX;
  const size_t n = std::min(name.size(), sizeof(a->sun_path) - 1);
  std::memcpy(a->sun_path + 1, name.data(), n);
  return static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + 1 + n);
}
}  // namespace

std::string UnixWireBus::address(const std::string& wire, End end) {
  return "fuzzy_walker/can/" + wire + (end == End::Host ? "/host" : "/base");
}

UnixWireBus::UnixWireBus(std::string wire, End end, uint32_t filter_id, uint32_t filter_mask)
    : wire_(std::move(wire)), end_(end), filter_id_(filter_id), filter_mask_(filter_mask) {}

UnixWireBus::~UnixWireBus() { close(); }

bool UnixWireBus::open(std::string* error) {
  close();
  const std::string name = address(wire_, end_);
  if (wire_.empty() || name.size() + 1 >= sizeof(sockaddr_un::sun_path)) {
    if (error) *error = "unix wire name empty or too long: \"" + wire_ + "\"";
    return false;
  }
  const int fd = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd < 0) {
    if (error) *error = std::string("socket(AF_UNIX): ") + std::strerror(errno);
    return false;
  }
  sockaddr_un a;
  const socklen_t len = abstractAddress(name, &a);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), len) < 0) {
    if (error)
      *error = "cannot bind @" + name + ": " + std::strerror(errno) +
               (errno == EADDRINUSE ? " (another process holds this end of the wire)" : "");
    ::close(fd);
    return false;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  fd_ = fd;
  return true;
}

void UnixWireBus::close() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool UnixWireBus::isOpen() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return fd_ >= 0;
}

bool UnixWireBus::send(const io::CanFrame& f) {
  struct can_frame cf;
  if (!encode(f, &cf)) return false;
  sockaddr_un peer;
  const socklen_t len = abstractAddress(address(wire_, end_ == End::Host ? End::Base : End::Host), &peer);
  std::lock_guard<std::mutex> lock(mutex_);
  if (fd_ < 0) return false;
  // ECONNREFUSED: the other end is not bound (not started, or restarting); EAGAIN: its queue is full
  return ::sendto(fd_, &cf, sizeof(cf), MSG_NOSIGNAL | MSG_DONTWAIT, reinterpret_cast<sockaddr*>(&peer), len) ==
         static_cast<ssize_t>(sizeof(cf));
}

CanRead UnixWireBus::receive(io::CanFrame* f, int timeout_ms, uint32_t*) {
  int fd;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    fd = fd_;
  }
  if (fd < 0) return CanRead::Closed;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(std::max(0, timeout_ms));
  for (;;) {
    const int left = static_cast<int>(std::max<int64_t>(
        0, std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()).count()));
    struct pollfd p{fd, POLLIN, 0};
    const int r = ::poll(&p, 1, left);
    if (r == 0) return CanRead::Timeout;
    if (r < 0) return errno == EINTR ? CanRead::Timeout : CanRead::Closed;
    if (p.revents & (POLLERR | POLLNVAL)) {
      close();
      return CanRead::Closed;
    }
    struct can_frame cf;
    const ssize_t n = ::recv(fd, &cf, sizeof(cf), MSG_DONTWAIT | MSG_TRUNC);
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) continue;
    if (n < 0) {
      close();
      return CanRead::Closed;
    }
    // a datagram that is not one whole frame (a stray sender on the name) is dropped, not taken as a frame
    if (n != static_cast<ssize_t>(sizeof(cf)) || (cf.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_ERR_FLAG))) continue;
    const uint32_t id = cf.can_id & CAN_SFF_MASK;
    if ((id & filter_mask_) != (filter_id_ & filter_mask_)) continue;
    decode(cf, f);
    return CanRead::Frame;
  }
}

std::shared_ptr<InProcessWire> InProcessWire::named(const std::string& name) {
  static std::mutex mutex;
  static std::map<std::string, std::weak_ptr<InProcessWire>> wires;
  std::lock_guard<std::mutex> lock(mutex);
  std::shared_ptr<InProcessWire> w = wires[name].lock();
  if (!w) {
    w = std::make_shared<InProcessWire>();
    wires[name] = w;
  }
  return w;
}

std::unique_ptr<CanBus> InProcessWire::endpoint() { return std::unique_ptr<CanBus>(new InProcessBus(shared_from_this())); }

void InProcessWire::deliver(const Queue* from, const io::CanFrame& f) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto& weak : queues_) {
    std::shared_ptr<Queue> q = weak.lock();
    if (!q || q.get() == from) continue;
    std::lock_guard<std::mutex> ql(q->mutex);
    if (!q->open || q->frames.size() >= 1024) continue;  // a reader that stopped reading drops, like a full socket
    q->frames.push_back(f);
    q->cv.notify_one();
  }
}

InProcessBus::InProcessBus(std::shared_ptr<InProcessWire> wire) : wire_(std::move(wire)) {
  queue_ = std::make_shared<InProcessWire::Queue>();
  std::lock_guard<std::mutex> lock(wire_->mutex_);
  wire_->queues_.push_back(queue_);
}

bool InProcessBus::open(std::string*) {
  std::lock_guard<std::mutex> lock(queue_->mutex);
  queue_->open = true;
  return true;
}

void InProcessBus::close() {
  std::lock_guard<std::mutex> lock(queue_->mutex);
  queue_->open = false;
  queue_->frames.clear();
  queue_->cv.notify_all();
}

bool InProcessBus::isOpen() const {
  std::lock_guard<std::mutex> lock(queue_->mutex);
  return queue_->open;
}

bool InProcessBus::send(const io::CanFrame& f) {
  if (!isOpen() || f.dlc > 8) return false;
  wire_->deliver(queue_.get(), f);
  return true;
}

CanRead InProcessBus::receive(io::CanFrame* f, int timeout_ms, uint32_t*) {
  std::unique_lock<std::mutex> lock(queue_->mutex);
  if (!queue_->open) return CanRead::Closed;
  if (!queue_->cv.wait_for(lock, std::chrono::milliseconds(timeout_ms),
                           [this] { return !queue_->frames.empty() || !queue_->open; }))
    return CanRead::Timeout;
  if (!queue_->open) return CanRead::Closed;
  *f = queue_->frames.front();
  queue_->frames.pop_front();
  return CanRead::Frame;
}

}  // namespace io
}  // namespace fuzzy_walker
