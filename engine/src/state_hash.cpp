#include "engine/state_hash.hpp"

#include <cstdio>
#include <cstring>

namespace adit {

void StateHasher::add(std::uint64_t x) {
  for (int i = 0; i < 8; ++i) {
    h_ ^= (x >> (8 * i)) & 0xff;
    h_ *= 0x100000001b3ull;
  }
}

void StateHasher::add(double x) {
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  add(bits);
}

void StateHasher::add(std::string_view bytes) {
  for (unsigned char c : bytes) {
    h_ ^= c;
    h_ *= 0x100000001b3ull;
  }
}

std::string hashHex(std::uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace adit
