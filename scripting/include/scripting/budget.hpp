#pragma once
// The limits a scenario's Lua code runs under. They apply to loading the scenario and,
// counted afresh, to the run (mission functions, events and user checks). A limit reached is
// final: the script cannot catch it (pcall, xpcall and coroutines pass it on) and is not run
// again.
#include <cstddef>
#include <cstdint>

namespace adit {

struct LuaBudget {
  std::uint64_t max_instructions = 200'000'000;
  std::size_t max_memory_bytes = 256u << 20;  // 256 MiB for the whole state
  // CPU time of adit's thread spent inside Lua: it stops slow library calls (string.rep of
  // megabytes in a loop) that few instructions make, and a loaded machine does not trip it.
  double max_cpu_s = 10.0;
};

}  // namespace adit
