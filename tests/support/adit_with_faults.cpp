// `adit` with fault hooks for the tests, never shipped: ADIT_TEST_ABORT_SEED=S makes
// `run --seed S` abort as a crash would (the sweep's crash handling is tested with it; a
// sweep spawns its own executable, so its runs carry the hook too).
#include <cstdlib>
#include <string>

#include "cli/commands.hpp"

int main(int argc, char** argv) {
  const char* abort_seed = std::getenv("ADIT_TEST_ABORT_SEED");
  if (abort_seed != nullptr && argc > 1 && std::string(argv[1]) == "run")
    for (int i = 2; i + 1 < argc; ++i)
      if (std::string(argv[i]) == "--seed" && std::string(argv[i + 1]) == abort_seed) std::abort();
  return adit::mainEntry(argc, argv);
}
