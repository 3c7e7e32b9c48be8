#pragma once
// A CAN link behind an interface, so the driver runs on SocketCAN (walker, vcan) or on an in-process wire
// (simulator, tests) unchanged. ROS-free.
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "fuzzy_walker/core/ranger_protocol.h"

namespace fuzzy_walker {
namespace io {

enum class CanRead { Frame, Timeout, BusError, Closed };

class CanBus {
 public:
  virtual ~CanBus() = default;
  virtual bool open(std::string* error) = 0;
  virtual void close() = 0;
  virtual bool isOpen() const = 0;
  /// False if the frame could not be queued (link down, buffer full); the link may then be closed.
  virtual bool send(const core::CanFrame& frame) = 0;
  /// Waits up to timeout_ms for one frame. BusError: an error frame arrived (bus-off, controller problems);
  /// *detail gets the kernel's error class bits. Closed: the link is gone and must be reopened.
  virtual CanRead receive(core::CanFrame* frame, int timeout_ms, uint32_t* detail = nullptr) = 0;
};

/// Raw SocketCAN socket on `interface` (e.g. can0, vcan0). The kernel filter admits `filter_id`/`filter_mask`
/// (default: the base's feedback block 0x200-0x3FF) and error frames are enabled.
class SocketCanBus : public CanBus {
 public:
  explicit SocketCanBus(std::string interface, uint32_t filter_id = 0x200, uint32_t filter_mask = 0x600);
  ~SocketCanBus() override;
  bool open(std::string* error) override;
  void close() override;
  bool isOpen() const override { return fd_ >= 0; }
  bool send(const core::CanFrame& frame) override;
  CanRead receive(core::CanFrame* frame, int timeout_ms, uint32_t* detail) override;

 private:
  std::string interface_;
  uint32_t filter_id_, filter_mask_;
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
    std::deque<core::CanFrame> frames;
    bool open{false};
  };
  void deliver(const Queue* from, const core::CanFrame& f);
  std::mutex mutex_;
  std::vector<std::weak_ptr<Queue>> queues_;
};

class InProcessBus : public CanBus {
 public:
  explicit InProcessBus(std::shared_ptr<InProcessWire> wire);
  bool open(std::string* error) override;
  void close() override;
  bool isOpen() const override;
  bool send(const core::CanFrame& frame) override;
  CanRead receive(core::CanFrame* frame, int timeout_ms, uint32_t* detail) override;

 private:
  std::shared_ptr<InProcessWire> wire_;
  std::shared_ptr<InProcessWire::Queue> queue_;
};

}  // namespace io
}  // namespace fuzzy_walker
