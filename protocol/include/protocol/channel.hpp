#pragma once
// One end of a companion-protocol connection: length-delimited protobuf messages (a varint
// byte count, then the bytes) over a stream socket, each read bounded in size and in wall
// time. Nothing the peer sends can make it hang or crash: every failure is a ProtocolError
// that says what happened.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace google::protobuf {
class MessageLite;
}

namespace adit::protocol {

struct ProtocolError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Channel {
 public:
  explicit Channel(int fd);  // takes ownership
  ~Channel();
  Channel(const Channel&) = delete;
  Channel& operator=(const Channel&) = delete;
  // Throws ProtocolError when the peer is gone. attach_fd >= 0: the descriptor travels with
  // the message (SCM_RIGHTS; a Unix socket only).
  void send(const google::protobuf::MessageLite& m, int attach_fd = -1);
  // Reads one message into m. timeout_ms < 0: no limit. Throws ProtocolError("no answer
  // within ..."), when the peer closed the connection, when the message is longer than
  // max_bytes, or when its bytes do not parse as m's type.
  void receive(google::protobuf::MessageLite& m, int timeout_ms, std::size_t max_bytes);
  // Before a read sleeps, poll the socket for up to spin_us microseconds, giving the CPU to
  // any other runnable process between polls (sched_yield). In lockstep the peer answers
  // within tens to hundreds of microseconds, and a sleeping read pays a wake-up per message
  // (60 to 180 us measured on a two-core VM, bench/bench_mission --onboard-process); a
  // waiting side that polls pays none. 0 (the default): always sleep.
  void setSpin(int spin_us) { spin_us_ = spin_us; }
  int fd() const { return fd_; }
  // The descriptor that came with the messages read so far (the latest; -1: none), now the
  // caller's to close.
  int takeFd();

 private:
  void fill(std::size_t n, std::int64_t deadline_ms);  // until buf_ holds n unread bytes
  bool spin();                                         // true: bytes arrived while polling
  std::size_t take(long got);                          // a recv's result into buf_
  long readSome(int flags);                            // recvmsg into buf_, keeping a descriptor
  int fd_;
  int received_fd_ = -1;
  int spin_us_ = 0;
  std::string out_;
  std::vector<char> buf_;
  std::size_t start_ = 0, end_ = 0;
};

// Gives the socket buffers room for a whole depth frame (a 320 x 240 float image is 300 KiB;
// the default buffers hold less, so each frame would take several wake-ups of both sides).
void enlargeBuffers(int fd);

// Connects to a companion address ("unix:/path/to/socket" or "tcp:127.0.0.1:PORT"); throws
// ProtocolError naming the address.
int connectTo(const std::string& address);

// How long adit and adit-onboard poll before a read sleeps (Channel::setSpin): 2 ms covers
// nearly every lockstep answer and every step of the reference mission except those that
// render or map a depth frame.
inline constexpr int kLockstepSpinUs = 2000;

}  // namespace adit::protocol
