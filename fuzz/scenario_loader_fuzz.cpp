// libFuzzer target for the scenario loader and the mission runtime: any bytes as a scenario
// file must end in a loaded scenario or an InputError, never a crash, leak or hang. After a
// load it ticks the mission's script over a few simulated seconds with a made-up view.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "engine/errors.hpp"
#include "scripting/budget.hpp"
#include "scripting/scenario_def.hpp"
#include "scripting/script.hpp"
#include "../tests/support/temp_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The tests' own folder: removed when the process exits normally (libFuzzer does at the end
  // of its time); a crash leaves it, with the input that crashed.
  static const std::string path = adit::test::tempPath("input.lua");
  {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  adit::LuaBudget budget;  // small, so every input ends quickly
  budget.max_instructions = 2'000'000;
  budget.max_memory_bytes = 64u << 20;
  budget.max_cpu_s = 2.0;
  try {
    const adit::ScenarioDef def = adit::loadScenario(path, {}, 1, budget);
    adit::ScenarioScript& s = *def.script;
    s.begin();
    adit::ScriptView v;
    bool step_done = false;
    for (int i = 0; i < 300; ++i) {
      v.t_s = 0.01 * i;
      v.p_W.x() = 0.02 * i;
      if (s.due(v.t_s, step_done)) {
        const adit::ScriptTick k = s.tick(v, step_done);
        if (k.start_step >= 0) (void)s.step(k.start_step);
        if (k.finished) break;
      }
      step_done = i % 7 == 0;  // vehicle steps "finish" now and then
    }
    for (const adit::ExpectDef& e : def.expects)
      if (e.kind == adit::ExpectDef::Kind::UserCheck) (void)s.check(e.check, v);
  } catch (const adit::InputError&) {
    // a clear message for a bad scenario: what we want
  }
  return 0;
}
