#pragma once
// The UDP side of an ATI Net F/T / Ethernet Axia80 RDT stream: one socket connected to the sensor, the 8-byte
// requests, and batched reception (recvmmsg) that hands on the records of well-formed packets and counts the
// rest. ROS-free; not thread-safe (one thread owns it: the driver's receive thread).
#include <cstdint>
#include <string>
#include <vector>

#include "fuzzy_walker/core/ft/rdt_protocol.h"

namespace fuzzy_walker {
namespace io {

class RdtClient {
 public:
  RdtClient() = default;
  ~RdtClient();
  RdtClient(const RdtClient&) = delete;
  RdtClient& operator=(const RdtClient&) = delete;

  /// Connects a UDP socket to address:port (an IPv4 address) with a receive buffer of rcvbuf bytes, which
  /// absorbs scheduling hiccups at 7.8 kHz. False with the reason.
  bool open(const std::string& address, int port, int rcvbuf, std::string* error);
  bool isOpen() const { return fd_ >= 0; }
  void close();
  /// Sends one request (core::rdt::kStartRealtime, kStop, kSetSoftwareBias, ...); false if it did not go out.
  bool send(uint16_t command, uint32_t sample_count = 0);
  /// Drops every datagram already queued (old data would only add latency).
  void drain();
  static constexpr int kBatch = 64;  // datagrams one receive() reads at most
  /// Waits up to timeout_ms for data, then reads what is queued (up to kBatch datagrams). The records of every
  /// well-formed packet are appended to *records, in order; a packet of a wrong length or truncated by the
  /// socket is dropped and counted in *malformed. Returns the number of datagrams read (0 on a timeout).
  int receive(int timeout_ms, std::vector<core::rdt::Record>* records, unsigned long* malformed);

 private:
  int fd_{-1};
  std::vector<core::rdt::Record> packet_;
};

}  // namespace io
}  // namespace fuzzy_walker
