#pragma once
// The companion protocol's messages (protocol/companion.proto) to and from the plain data of
// the companion boundary (autonomy/companion.hpp). Exact both ways: doubles stay doubles,
// depth pixels stay float32, so a stack behind the socket sees what an in-process one sees.
// What a client sends is checked field by field: a ProtocolError names the field.
#include <cstdint>

#include "autonomy/companion.hpp"
#include "companion.pb.h"
#include "protocol/channel.hpp"
#include "protocol/shared_images.hpp"

namespace adit::protocol {

// Limits on what a client may send.
inline constexpr std::size_t kMaxClientMessageBytes = 1 << 20;
inline constexpr std::size_t kMaxNameChars = 64;
inline constexpr int kMaxStatesPerAction = 16, kMaxValuesPerAction = 64;
// adit's messages carry depth images: bounded far above any camera's size.
inline constexpr std::size_t kMaxAditMessageBytes = std::size_t{1} << 30;

// adit's side.
void encodeHello(const autonomy::CompanionConfig& c, companion::ToClient& out);
// shared: the step's images go into it where they fit (the client mapped it), else inline.
void encodeStep(const autonomy::CompanionInput& in, companion::ToClient& out, SharedImages* shared = nullptr);
// Throws ProtocolError for a message that is not a ClientHello, speaks another protocol
// version (both are named), or asks for a rate outside 1..physics_rate_hz.
autonomy::ClientHello decodeClientHello(const companion::ToAdit& m, std::uint32_t physics_rate_hz);
// Throws ProtocolError naming the first field that is missing, not finite, or out of range.
autonomy::CompanionOutput decodeAction(const companion::ToAdit& m);

// The client's side.
autonomy::CompanionConfig decodeHello(const companion::Hello& m);
// Reads adit's first message into `in`: its hello, of this protocol version (else a
// ProtocolError naming both versions and `client`), decoded.
autonomy::CompanionConfig receiveHello(Channel& ch, companion::ToClient& in, const std::string& client);
// shared: the file that ToClient.images gave (its ranges are checked against its size).
void decodeStep(const companion::Step& m, autonomy::CompanionInput& in, const SharedImages* shared = nullptr);
// Reads adit's next step into `step`, mapping a shared-images file announced on the way into
// `images`; false on the goodbye (the run is over). Anything else is a ProtocolError.
bool receiveStep(Channel& ch, companion::ToClient& in, autonomy::CompanionInput& step, SharedImages& images);
void encodeClientHello(const autonomy::ClientHello& h, companion::ToAdit& out);
void encodeAction(const autonomy::CompanionOutput& o, companion::ToAdit& out);

}  // namespace adit::protocol
