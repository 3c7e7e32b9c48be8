#pragma once
// A CAN link behind an interface, so the driver runs on SocketCAN (walker, vcan), on an in-process wire
// (simulator, tests) or on a wire between processes (simulator in a process of its own) unchanged. ROS-free.
#include <atomic>
#include <cstdint>
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "fuzzy_walker/io/can_frame.h"

namespace fuzzy_walker {
namespace io {

enum class CanRead { Frame, Timeout, BusError, Closed };

/// The error class bit of a bus-off (linux/can/error.h CAN_ERR_BUSOFF) in receive()'s *detail. A bus-off
/// controller recovers only by the interface's restart (`ip link set can0 type can restart-ms 100`, doc/can.md):
/// reopening the socket does not clear it.
constexpr uint32_t kCanErrorBusOff = 0x40;

/// Threading contract: one thread owns the link. It alone calls open(), close() and receive() (a driver's
/// receive thread, or the owner after joining it). send() may come from any thread at any time: it never opens or
/// closes the link, and never writes into a descriptor that is being closed.
class CanBus {
 public:
  virtual ~CanBus() = default;
  virtual bool open(std::string* error) = 0;
  virtual void close() = 0;
  virtual bool isOpen() const = 0;
  /// False if the frame could not be sent (link down, buffer full); it never blocks. A send that finds the link
  /// gone marks it, so that the owner's next receive() reports Closed and the owner reopens it.
  virtual bool send(const io::CanFrame& frame) = 0;
  /// Waits up to timeout_ms for one frame. BusError: an error frame arrived (bus-off, controller problems);
  /// *detail gets the kernel's error class bits. Closed: the link is gone and must be reopened.
  virtual CanRead receive(io::CanFrame* frame, int timeout_ms, uint32_t* detail = nullptr) = 0;
};

/// Opens the link: a bound, filtered socket that reads and writes whole `struct can_frame`s, or -1 with *error.
using CanSocketOpener = std::function<int(const std::string& interface, uint32_t filter_id, uint32_t filter_mask,
                                          std::string* error)>;
/// A raw SocketCAN socket on `interface` whose kernel filter admits filter_id/filter_mask (standard data frames)
/// and error frames.
int openSocketCan(const std::string& interface, uint32_t filter_id, uint32_t filter_mask, std::string* error);

/// Raw SocketCAN on `interface` (e.g. can0, vcan0); by default the filter admits the base's feedback block
/// 0x200-0x3FF. The descriptor has one owner (the thread that calls open/close/receive); send() writes under the
/// same lock that close() takes, so a frame can never go into a descriptor number that has been closed and
/// reused, and a failed send only marks the link down. `opener` is injectable so the ownership can be tested on
/// a machine without AF_CAN (a socketpair standing in for the bus).
class SocketCanBus : public CanBus {
 public:
  explicit SocketCanBus(std::string interface, uint32_t filter_id = 0x200, uint32_t filter_mask = 0x600,
                        CanSocketOpener opener = openSocketCan);
  ~SocketCanBus() override;
  bool open(std::string* error) override;
  void close() override;
  bool isOpen() const override;
  bool send(const io::CanFrame& frame) override;
  CanRead receive(io::CanFrame* frame, int timeout_ms, uint32_t* detail = nullptr) override;

 private:
  std::string interface_;
  uint32_t filter_id_, filter_mask_;
  CanSocketOpener opener_;
  mutable std::mutex mutex_;  // held by send() while it writes, and by open()/close() while they change fd_
  int fd_{-1};
  std::atomic<bool> link_lost_{false};  // a send found the interface gone: the owner reopens
};

/// A wire between two processes on one machine: each end is a Unix datagram socket bound to an abstract name
/// (`\0fuzzy_walker/can/<wire>/host` or `.../base`), so the simulated base can run in a process of its own (niced,
/// and out of the stack's CPU figure) and still speak the real frames. One datagram is one `struct can_frame`, as
/// on SocketCAN. A frame sent while the other end is not bound is lost and send() returns false, as a CAN frame
/// nobody acknowledges is not delivered; a full receiver drops (the socket is non-blocking), as a full socket does.
/// The host end applies filter_id/filter_mask in user space, as the kernel filter does on SocketCAN. Only one
/// process may hold each end: open() fails with the holder named while another one has it. Threading as
/// SocketCanBus: one owner opens, closes and receives; send() from any thread.
class UnixWireBus : public CanBus {
 public:
  enum class End { Host, Base };
  UnixWireBus(std::string wire, End end, uint32_t filter_id = 0, uint32_t filter_mask = 0);
  ~UnixWireBus() override;
  bool open(std::string* error) override;
  void close() override;
  bool isOpen() const override;
  bool send(const io::CanFrame& frame) override;
  CanRead receive(io::CanFrame* frame, int timeout_ms, uint32_t* detail = nullptr) override;
  /// The abstract socket name of one end (without the leading NUL), for messages and tests.
  static std::string address(const std::string& wire, End end);

 private:
  std::string wire_;
  End end_;
  uint32_t filter_id_, filter_mask_;
  mutable std::mutex mutex_;  // held by send() while it writes, and by open()/close() while they change fd_
  int fd_{-1};
};

/// A wire joining any number of in-process endpoints: a frame sent on one arrives at every other one.
class InProcessWire : public std::enable_shared_from_this<InProcessWire> {
 public:
  /// The wire called `name`, created on first use (endpoints in one process find each other by name).
  static std::shared_ptr<InProcessWire> named(const std::string& name);
  std::unique_ptr<CanBus> endpoint();

 private:
  friend class InProcessBus;
  struct Queue {
    std::mutex mutex;
    std::condition_variable cv;
    std::deque<io::CanFrame> frames;
    bool open{false};
  };
  void deliver(const Queue* from, const io::CanFrame& f);
  std::mutex mutex_;
  std::vector<std::weak_ptr<Queue>> queues_;
};

class InProcessBus : public CanBus {
 public:
  explicit InProcessBus(std::shared_ptr<InProcessWire> wire);
  bool open(std::string* error) override;
  void close() override;
  bool isOpen() const override;
  bool send(const io::CanFrame& frame) override;
  CanRead receive(io::CanFrame* frame, int timeout_ms, uint32_t* detail = nullptr) override;

 private:
  std::shared_ptr<InProcessWire> wire_;
  std::shared_ptr<InProcessWire::Queue> queue_;
};

}  // namespace io
}  // namespace fuzzy_walker
