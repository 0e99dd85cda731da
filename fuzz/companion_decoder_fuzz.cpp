// libFuzzer target: any bytes a companion client sends, through the channel's framing and
// the decoders adit applies to a client's messages, must end in a ProtocolError or a
// checked message: never a crash, a leak, a hang or unbounded memory.
#include <sys/socket.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>

#include "protocol/codec.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace adit;
  companion::ToAdit m;
  if (m.ParseFromArray(data, static_cast<int>(size))) {
    try {
      protocol::decodeAction(m);
    } catch (const protocol::ProtocolError&) {}
    try {
      protocol::decodeClientHello(m, 1000);
    } catch (const protocol::ProtocolError&) {}
  }
  // The same bytes as a stream: the length prefix, the size limit, a message cut short.
  if (size > 60000) return 0;  // one socket buffer, written before it is read
  int sv[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM, 0, sv) != 0) return 0;
  if (size > 0 && ::write(sv[1], data, size) != static_cast<ssize_t>(size)) {
    ::close(sv[0]);
    ::close(sv[1]);
    return 0;
  }
  ::close(sv[1]);
  protocol::Channel ch(sv[0]);
  for (int i = 0; i < 4; ++i) {
    try {
      ch.receive(m, 100, protocol::kMaxClientMessageBytes);
      protocol::decodeAction(m);
    } catch (const protocol::ProtocolError&) {
      break;
    }
  }
  return 0;
}
