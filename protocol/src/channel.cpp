#include "protocol/channel.hpp"

#include <arpa/inet.h>
#include <google/protobuf/message_lite.h>
#include <google/protobuf/stubs/logging.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sched.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <mutex>

namespace adit::protocol {
namespace {

std::int64_t nowMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

std::string timeoutText(int timeout_ms) {
  char b[64];
  std::snprintf(b, sizeof b, "no answer within %.3g s", timeout_ms / 1000.0);
  return b;
}

}  // namespace

Channel::Channel(int fd) : fd_(fd) {
  // libprotobuf logs a bad UTF-8 string to stderr as it refuses the message: a client must
  // not be able to fill adit's terminal. The refusal itself comes back as our ProtocolError.
  static std::once_flag quiet;
  std::call_once(quiet, [] { google::protobuf::SetLogHandler(nullptr); });
}

Channel::~Channel() {
  if (fd_ >= 0) ::close(fd_);
  if (received_fd_ >= 0) ::close(received_fd_);
}

void Channel::send(const google::protobuf::MessageLite& m, int attach_fd) {
  const std::size_t n = m.ByteSizeLong();
  out_.clear();
  std::size_t v = n;
  do {
    out_.push_back(static_cast<char>((v & 0x7f) | (v > 0x7f ? 0x80 : 0)));
    v >>= 7;
  } while (v != 0);
  const std::size_t head = out_.size();
  out_.resize(head + n);
  if (!m.SerializeToArray(out_.data() + head, static_cast<int>(n))) throw ProtocolError("could not encode a message");
  std::size_t done = 0;
  while (done < out_.size()) {
    iovec io{out_.data() + done, out_.size() - done};
    msghdr h{};
    h.msg_iov = &io;
    h.msg_iovlen = 1;
    alignas(cmsghdr) char control[CMSG_SPACE(sizeof(int))];
    if (attach_fd >= 0 && done == 0) {  // the descriptor rides with the message's first byte
      h.msg_control = control;
      h.msg_controllen = sizeof control;
      cmsghdr* c = CMSG_FIRSTHDR(&h);
      c->cmsg_level = SOL_SOCKET;
      c->cmsg_type = SCM_RIGHTS;
      c->cmsg_len = CMSG_LEN(sizeof(int));
      std::memcpy(CMSG_DATA(c), &attach_fd, sizeof attach_fd);
    }
    const ssize_t w = ::sendmsg(fd_, &h, MSG_NOSIGNAL);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) throw ProtocolError(std::string("the connection is closed (") + std::strerror(errno) + ")");
    done += static_cast<std::size_t>(w);
  }
}

std::size_t Channel::take(long got) {
  if (got == 0) throw ProtocolError(end_ == 0 ? "closed" : "closed in the middle of a message");
  if (got < 0) throw ProtocolError(std::string("the connection failed (") + std::strerror(errno) + ")");
  end_ += static_cast<std::size_t>(got);
  return static_cast<std::size_t>(got);
}

// A recv that also takes the file descriptors a peer attaches (SCM_RIGHTS): the last one is
// kept for takeFd(), any other is closed, so a peer cannot leak descriptors into this process.
long Channel::readSome(int flags) {
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(int) * 4)];
  iovec io{buf_.data() + end_, buf_.size() - end_};
  msghdr h{};
  h.msg_iov = &io;
  h.msg_iovlen = 1;
  h.msg_control = control;
  h.msg_controllen = sizeof control;
  const ssize_t got = ::recvmsg(fd_, &h, flags | MSG_CMSG_CLOEXEC);
  if (got < 0) return got;
  for (cmsghdr* c = CMSG_FIRSTHDR(&h); c != nullptr; c = CMSG_NXTHDR(&h, c)) {
    if (c->cmsg_level != SOL_SOCKET || c->cmsg_type != SCM_RIGHTS) continue;
    const std::size_t n = (c->cmsg_len - CMSG_LEN(0)) / sizeof(int);
    for (std::size_t i = 0; i < n; ++i) {
      int fd;
      std::memcpy(&fd, CMSG_DATA(c) + i * sizeof(int), sizeof fd);
      if (received_fd_ >= 0) ::close(received_fd_);
      received_fd_ = fd;
    }
  }
  return got;
}

int Channel::takeFd() {
  const int fd = received_fd_;
  received_fd_ = -1;
  return fd;
}

bool Channel::spin() {
  if (spin_us_ <= 0) return false;
  const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(spin_us_);
  do {
    const long got = readSome(MSG_DONTWAIT);
    if (got < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) {
      ::sched_yield();
      continue;
    }
    take(got);
    return true;
  } while (std::chrono::steady_clock::now() < until);
  return false;
}

void Channel::fill(std::size_t n, std::int64_t deadline_ms) {
  if (end_ - start_ >= n) return;
  if (start_ > 0) {  // move the unread bytes to the front
    std::memmove(buf_.data(), buf_.data() + start_, end_ - start_);
    end_ -= start_;
    start_ = 0;
  }
  if (buf_.size() < n) buf_.resize(std::max(n, std::size_t{65536}));
  while (end_ < n) {
    if (spin()) continue;
    int wait = -1;
    if (deadline_ms >= 0) {
      const std::int64_t left = deadline_ms - nowMs();
      if (left <= 0) throw ProtocolError("timeout");
      wait = static_cast<int>(std::min<std::int64_t>(left, 1 << 30));
    }
    pollfd p{fd_, POLLIN, 0};
    const int r = ::poll(&p, 1, wait);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) throw ProtocolError(std::string("poll: ") + std::strerror(errno));
    if (r == 0) throw ProtocolError("timeout");
    const long got = readSome(0);
    if (got < 0 && (errno == EINTR || errno == EAGAIN)) continue;
    take(got);
  }
}

void Channel::receive(google::protobuf::MessageLite& m, int timeout_ms, std::size_t max_bytes) {
  const std::int64_t deadline = timeout_ms < 0 ? -1 : nowMs() + timeout_ms;
  try {
    std::uint64_t len = 0;
    for (int i = 0;; ++i) {
      if (i == 10) throw ProtocolError("malformed message: its length prefix is not a varint");
      fill(1, deadline);
      const auto b = static_cast<unsigned char>(buf_[start_++]);
      len |= static_cast<std::uint64_t>(b & 0x7f) << (7 * i);
      if ((b & 0x80) == 0) break;
    }
    if (len > max_bytes)
      throw ProtocolError("a message of " + std::to_string(len) + " bytes, more than the limit of " +
                          std::to_string(max_bytes));
    fill(static_cast<std::size_t>(len), deadline);
    const bool ok = m.ParseFromArray(buf_.data() + start_, static_cast<int>(len));
    start_ += static_cast<std::size_t>(len);
    if (!ok) throw ProtocolError("malformed message: its bytes are not a " + m.GetTypeName());
  } catch (const ProtocolError& e) {
    if (std::strcmp(e.what(), "timeout") == 0) throw ProtocolError(timeoutText(timeout_ms));
    if (std::strcmp(e.what(), "closed") == 0) throw ProtocolError("the peer closed the connection");
    throw;
  }
}

void enlargeBuffers(int fd) {
  const int bytes = 4 << 20;
  ::setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &bytes, sizeof bytes);
  ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &bytes, sizeof bytes);
}

int connectTo(const std::string& address) {
  int fd = -1;
  if (address.rfind("unix:", 0) == 0) {
    const std::string path = address.substr(5);
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    if (path.empty() || path.size() >= sizeof a.sun_path) throw ProtocolError("bad socket path in '" + address + "'");
    std::memcpy(a.sun_path, path.c_str(), path.size() + 1);
    fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd < 0 || ::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
      const int e = errno;
      if (fd >= 0) ::close(fd);
      throw ProtocolError("cannot connect to '" + address + "': " + std::strerror(e));
    }
    enlargeBuffers(fd);
    return fd;
  }
  if (address.rfind("tcp:", 0) == 0) {
    const std::string rest = address.substr(4);
    const auto colon = rest.rfind(':');
    sockaddr_in a{};
    a.sin_family = AF_INET;
    char* end = nullptr;
    const long port = colon == std::string::npos ? -1 : std::strtol(rest.c_str() + colon + 1, &end, 10);
    if (port <= 0 || port > 65535 || *end != '\0' ||
        inet_pton(AF_INET, rest.substr(0, colon).c_str(), &a.sin_addr) != 1)
      throw ProtocolError("bad address '" + address + "': expected tcp:IPV4:PORT");
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd < 0 || ::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
      const int e = errno;
      if (fd >= 0) ::close(fd);
      throw ProtocolError("cannot connect to '" + address + "': " + std::strerror(e));
    }
    const int one = 1;
    ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    enlargeBuffers(fd);
    return fd;
  }
  throw ProtocolError("bad address '" + address + "': expected unix:PATH or tcp:IPV4:PORT");
}

}  // namespace adit::protocol
