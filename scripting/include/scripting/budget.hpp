#pragma once
// The limits a scenario's Lua code runs under. They apply to loading the scenario and,
// counted afresh, to the run (mission functions, events and user checks).
#include <cstddef>
#include <cstdint>

namespace adit {

struct LuaBudget {
  std::uint64_t max_instructions = 200'000'000;
  std::size_t max_memory_bytes = 256u << 20;  // 256 MiB for the whole state
  double max_wall_s = 10.0;                   // wall time spent inside Lua
};

}  // namespace adit
