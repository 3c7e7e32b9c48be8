#include "fuzzy_walker/io/rdt_client.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>

namespace fuzzy_walker {
namespace io {

namespace rdt = core::rdt;

RdtClient::~RdtClient() { close(); }

bool RdtClient::open(const std::string& address, int port, int rcvbuf, std::string* error) {
  close();
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_port = htons(static_cast<uint16_t>(port));
  auto fail = [&](const char* what) {
    if (error) *error = std::string(what) + " " + address + ":" + std::to_string(port) + ": " + std::strerror(errno);
    close();
    return false;
  };
  if (port <= 0 || port > 65535) {
    errno = EINVAL;
    return fail("bad port for");
  }
  if (::inet_pton(AF_INET, address.c_str(), &sa.sin_addr) != 1) {
    errno = EINVAL;
    return fail("not an IPv4 address:");
  }
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) return fail("cannot open a UDP socket to");
  if (::connect(fd_, reinterpret_cast<sockaddr*>(&sa), sizeof(sa)) < 0) return fail("cannot connect UDP to");
  ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof(rcvbuf));  // best effort: the kernel may cap it
  return true;
}

void RdtClient::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool RdtClient::send(uint16_t command, uint32_t sample_count) {
  if (fd_ < 0) return false;
  const auto req = rdt::encodeRequest(command, sample_count);
  return ::send(fd_, req.data(), req.size(), 0) == static_cast<ssize_t>(req.size());
}

void RdtClient::drain() {
  if (fd_ < 0) return;
  uint8_t buf[2048];
  while (::recv(fd_, buf, sizeof(buf), MSG_DONTWAIT) > 0) {
  }
}

int RdtClient::receive(int timeout_ms, std::vector<rdt::Record>* records, unsigned long* malformed) {
  if (fd_ < 0) return 0;
  pollfd p{fd_, POLLIN, 0};
  if (::poll(&p, 1, timeout_ms) <= 0) return 0;
  // 2048 bytes: a buffered packet holds at most 40 records (1440 bytes); anything longer is truncated, flagged
  // by the kernel, and dropped
  static thread_local std::array<std::array<uint8_t, 2048>, kBatch> bufs;
  std::array<mmsghdr, kBatch> msgs{};
  std::array<iovec, kBatch> iov{};
  for (int i = 0; i < kBatch; ++i) {
    iov[i] = iovec{bufs[i].data(), bufs[i].size()};
    msgs[i].msg_hdr.msg_iov = &iov[i];
    msgs[i].msg_hdr.msg_iovlen = 1;
  }
  const int n = ::recvmmsg(fd_, msgs.data(), kBatch, MSG_DONTWAIT, nullptr);
  for (int i = 0; i < n; ++i) {
    const bool truncated = msgs[i].msg_hdr.msg_flags & MSG_TRUNC;
    if (truncated || rdt::decodePacket(bufs[i].data(), msgs[i].msg_len, &packet_) != rdt::Parse::Ok) {
      if (malformed) ++*malformed;
      continue;
    }
    records->insert(records->end(), packet_.begin(), packet_.end());
  }
  return n > 0 ? n : 0;
}

}  // namespace io
}  // namespace fuzzy_walker
