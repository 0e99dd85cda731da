// adit-onboard: adit's onboard stack (the people tracker, the mapper and the
// tunnel-inspection planner) as a companion-computer process. It speaks the companion
// protocol to the address in $ADIT_COMPANION and links only the autonomy library and the
// protocol: nothing of the world. The same OnboardStack flies in-process, so a run through
// it has the same state_hash (tests/sim/companion_process_test.cpp).
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "autonomy/onboard_stack.hpp"
#include "protocol/codec.hpp"

using namespace adit;

int main(int argc, char** argv) {
  if (argc > 1) {
    std::fprintf(stderr,
                 "usage: ADIT_COMPANION=unix:PATH|tcp:HOST:PORT adit-onboard\n"
                 "adit starts it for `adit run --onboard-process`; see docs/external-autonomy.md\n");
    return 2;
  }
  const char* address = std::getenv("ADIT_COMPANION");
  if (address == nullptr || *address == '\0') {
    std::fprintf(stderr, "adit-onboard: ADIT_COMPANION is not set (adit sets it when it starts a client)\n");
    return 2;
  }
  try {
    protocol::Channel ch(protocol::connectTo(address));
    ch.setSpin(protocol::kLockstepSpinUs);
    companion::ToClient in;
    companion::ToAdit out;
    const autonomy::CompanionConfig config = protocol::receiveHello(ch, in, "adit-onboard");
    autonomy::OnboardStack stack(config);
    autonomy::ClientHello hello = stack.hello();
    hello.shared_images = std::string(address).rfind("unix:", 0) == 0;  // depth frames without copies
    protocol::encodeClientHello(hello, out);
    ch.send(out);
    autonomy::CompanionInput step;
    protocol::SharedImages images;
    while (protocol::receiveStep(ch, in, step, images)) {
      protocol::encodeAction(stack.exchange(step), out);
      ch.send(out);
    }
    // The map, where adit writes its own in-process one.
    if (const char* dir = std::getenv("ADIT_RUN_DIR"); dir != nullptr && *dir != '\0' && stack.mapper()) {
      try {
        stack.mapper()->write(std::string(dir) + "/map.bt");
      } catch (const std::runtime_error& e) {
        std::fprintf(stderr, "adit-onboard: %s\n", e.what());
        return 1;
      }
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "adit-onboard: %s\n", e.what());
    return 1;
  }
}
