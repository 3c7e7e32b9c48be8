#include "fuzzy_walker/io/can_bus.h"

#include <cerrno>
#include <chrono>
#include <cstring>
#include <map>

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

namespace fuzzy_walker {
namespace io {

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

bool SocketCanBus::send(const core::CanFrame& f) {
  if (f.dlc > 8 || f.id > CAN_SFF_MASK) return false;
  struct can_frame cf;
  std::memset(&cf, 0, sizeof(cf));
  cf.can_id = f.id;
  cf.can_dlc = f.dlc;
  std::memcpy(cf.data, f.data.data(), f.dlc);
  std::lock_guard<std::mutex> lock(mutex_);
  if (fd_ < 0 || link_lost_) return false;
  const ssize_t n = ::write(fd_, &cf, sizeof(cf));
  if (n == static_cast<ssize_t>(sizeof(cf))) return true;
  // the interface is gone (down, unplugged): report it; the owner's receive loop closes and reopens the link
  if (errno == ENETDOWN || errno == ENXIO || errno == ENODEV || errno == EPIPE || errno == ECONNRESET) link_lost_ = true;
  return false;
}

// Only the owning thread calls this (and open/close), so reading fd_ here races with nothing; the lock is taken
// only to close.
CanRead SocketCanBus::receive(core::CanFrame* f, int timeout_ms, uint32_t* detail) {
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
  f->id = cf.can_id & CAN_SFF_MASK;
  f->dlc = cf.can_dlc > 8 ? 8 : cf.can_dlc;
  f->data.fill(0);
  std::memcpy(f->data.data(), cf.data, f->dlc);
  return CanRead::Frame;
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

void InProcessWire::deliver(const Queue* from, const core::CanFrame& f) {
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

bool InProcessBus::send(const core::CanFrame& f) {
  if (!isOpen() || f.dlc > 8) return false;
  wire_->deliver(queue_.get(), f);
  return true;
}

CanRead InProcessBus::receive(core::CanFrame* f, int timeout_ms, uint32_t*) {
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
