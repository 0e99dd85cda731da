#include "scripting/lua_state.hpp"

#include <pthread.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <condition_variable>
#include <cstdio>
#include <map>
#include <mutex>
#include <thread>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <new>
#include <string>
#include <vector>

#include "scripting/table_reader.hpp"

namespace adit {
namespace {

// The allocator of the state: counts bytes and refuses to pass the memory budget.
struct Memory {
  std::size_t limit = 0, used = 0;
  bool exceeded = false;
};

constexpr int kHookEvery = 1000;
const char kBudgetKey = 0;

// CPU seconds of this thread: the time budget counts work done, not the machine's load.
double threadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Built in place in a Lua userdata (freed without a destructor: trivially destructible only).
struct Budget {
  std::uint64_t max_instructions;
  double max_cpu_s;
  const Memory* memory;
  std::uint64_t used = 0;
  double spent_s = 0.0;  // inside Lua, before the current entry
  double entered_s = threadCpuSeconds();
  // Once a budget is exceeded the script is over: every later attempt to run it raises
  // this message again, and no pcall, xpcall or coroutine can catch it for good.
  bool exhausted = false;
  char message[512] = {0};
  char label[256] = {0};  // the scenario file, for the watchdog's message
  // CPU time of the last count hook: while hooks keep coming, Lua is not stuck in a C call
  // and the hook itself will stop it (under the sanitizers a hook interval can be seconds).
  std::atomic<double> last_hook_s{0.0};
  double inside(double now_s = threadCpuSeconds()) const { return spent_s + (now_s - entered_s); }
};

// A library call that runs long without coming back to Lua (a pathological string.find) is
// never seen by the hook. This thread watches every entry into Lua on the entering thread's
// CPU clock and ends the process (exit 2, bad input) once one has used its time budget and a
// grace besides: no scenario can hang adit.
class Watchdog {
 public:
  static Watchdog& get() {
    static Watchdog* w = new Watchdog;  // never destroyed: the thread may outlive main
    return *w;
  }
  void enter(const void* key, double budget_left_s, const char* label, const std::atomic<double>* last_hook_s) {
    clockid_t clock;
    if (pthread_getcpuclockid(pthread_self(), &clock) != 0) return;
    timespec now{};
    clock_gettime(clock, &now);
    const double grace = std::max(5.0, 0.5 * budget_left_s);
    std::lock_guard<std::mutex> lock(m_);
    active_[key] = {clock, now.tv_sec + 1e-9 * now.tv_nsec + budget_left_s + grace, grace, label, last_hook_s};
    if (!thread_.joinable()) thread_ = std::thread([this] { watch(); });
  }
  void leave(const void* key) {
    std::lock_guard<std::mutex> lock(m_);
    active_.erase(key);
  }

 private:
  struct Entry {
    clockid_t clock;
    double deadline_s, grace_s;
    const char* label;
    const std::atomic<double>* last_hook_s;
  };
  void watch() {
    for (;;) {
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      std::lock_guard<std::mutex> lock(m_);
      for (const auto& [key, e] : active_) {
        timespec now{};
        if (clock_gettime(e.clock, &now) != 0) continue;
        const double t = now.tv_sec + 1e-9 * now.tv_nsec;
        if (t <= e.deadline_s || t - e.last_hook_s->load() <= e.grace_s) continue;  // the hook still runs
        std::fprintf(stderr,
                     "adit: error: %s: time budget exceeded inside a library call that Lua cannot interrupt "
                     "(a string pattern that backtracks without end?)\n",
                     e.label[0] != '\0' ? e.label : "the scenario");
        std::fflush(stderr);
        ::_exit(2);
      }
    }
  }
  std::mutex m_;
  std::map<const void*, Entry> active_;
  std::thread thread_;
};

Budget& budgetOf(lua_State* L) {
  lua_rawgetp(L, LUA_REGISTRYINDEX, &kBudgetKey);
  auto* b = static_cast<Budget*>(lua_touserdata(L, -1));
  lua_pop(L, 1);
  return *b;
}

void* budgetAlloc(void* ud, void* ptr, std::size_t old_size, std::size_t new_size) {
  auto* m = static_cast<Memory*>(ud);
  if (ptr == nullptr) old_size = 0;
  if (new_size == 0) {
    std::free(ptr);
    m->used -= old_size;
    return nullptr;
  }
  if (new_size > old_size && m->used + (new_size - old_size) > m->limit) {
    m->exceeded = true;
    return nullptr;  // Lua raises "not enough memory"
  }
  void* p = std::realloc(ptr, new_size);
  if (p != nullptr) m->used = m->used - old_size + new_size;
  return p;
}

// "file:line: " of the innermost scenario line from stack level `from` out (the prelude's
// own lines are skipped: the user's line is further out).
void pushUserWhere(lua_State* L, int from) {
  lua_Debug ar;
  for (int level = from; lua_getstack(L, level, &ar) != 0; ++level) {
    if (lua_getinfo(L, "Sl", &ar) == 0 || ar.currentline <= 0) continue;
    if (std::string(ar.source) == "=adit") continue;
    lua_pushfstring(L, "%s:%d: ", ar.short_src, ar.currentline);
    return;
  }
  lua_pushliteral(L, "");
}

// Raises the budget's message, recording it the first time (where names the user's line).
[[noreturn]] void raiseExhausted(lua_State* L, Budget* b, const char* what) {
  if (!b->exhausted) {
    pushUserWhere(L, 0);  // in a hook, level 0 is the running Lua function
    const std::string m = std::string(lua_tostring(L, -1)) + what;
    lua_pop(L, 1);
    std::snprintf(b->message, sizeof b->message, "%s", m.c_str());
    b->exhausted = true;
  }
  lua_pushstring(L, b->message);
  lua_error(L);
  std::abort();  // lua_error does not return
}

// The budget, if it has been exceeded (the allocator's hard stop included).
Budget* exhaustedBudget(lua_State* L) {
  Budget* b = &budgetOf(L);
  if (!b->exhausted && b->memory->exceeded) {
    const std::string m = "memory budget exceeded (" + std::to_string(b->memory->limit >> 20) + " MiB)";
    std::snprintf(b->message, sizeof b->message, "%s", m.c_str());
    b->exhausted = true;
  }
  return b->exhausted ? b : nullptr;
}

void countHook(lua_State* L, lua_Debug*) {
  Budget* b = &budgetOf(L);
  const double now_s = threadCpuSeconds();  // one clock read per hook: it is a system call
  b->last_hook_s.store(now_s);
  if (b->exhausted) raiseExhausted(L, b, "");
  b->used += kHookEvery;
  char what[160];
  if (b->used > b->max_instructions) {
    std::snprintf(what, sizeof what, "instruction budget exceeded (%llu instructions; an endless loop?)",
                  static_cast<unsigned long long>(b->max_instructions));
    raiseExhausted(L, b, what);
  }
  // The hook can name the line; the allocator's hard stop (10 % further) cannot.
  if (b->memory->used > b->memory->limit / 10 * 9) {
    std::snprintf(what, sizeof what, "memory budget exceeded (%d MiB)", static_cast<int>(b->memory->limit >> 20));
    raiseExhausted(L, b, what);
  }
  if (b->inside(now_s) > b->max_cpu_s) {
    std::snprintf(what, sizeof what, "time budget exceeded (%g s of CPU inside Lua)", b->max_cpu_s);
    raiseExhausted(L, b, what);
  }
}

// pcall and xpcall as Lua's own (yieldable, with a continuation), except that an exceeded
// budget goes on up: the script cannot catch its own end.
int finishPcall(lua_State* L, int status, lua_KContext extra) {
  if (Budget* b = exhaustedBudget(L)) raiseExhausted(L, b, "");
  if (status != LUA_OK && status != LUA_YIELD) {
    lua_pushboolean(L, 0);
    lua_pushvalue(L, -2);
    return 2;
  }
  return lua_gettop(L) - static_cast<int>(extra);
}

int finalPcall(lua_State* L) {
  luaL_checkany(L, 1);
  lua_pushboolean(L, 1);
  lua_insert(L, 1);
  const int status = lua_pcallk(L, lua_gettop(L) - 2, LUA_MULTRET, 0, 0, finishPcall);
  return finishPcall(L, status, 0);
}

// The message handler of xpcall (upvalue 1), not run once the budget is spent: the budget's
// error is raised inside the count hook, where no hook runs, so a handler that looped then
// could never be stopped.
int guardedHandler(lua_State* L) {
  if (Budget* b = exhaustedBudget(L)) {
    lua_pushstring(L, b->message);
    return 1;
  }
  lua_pushvalue(L, lua_upvalueindex(1));
  lua_insert(L, 1);
  lua_call(L, lua_gettop(L) - 1, 1);
  return 1;
}

int finalXpcall(lua_State* L) {
  const int n = lua_gettop(L);
  luaL_checktype(L, 2, LUA_TFUNCTION);
  lua_pushvalue(L, 2);
  lua_pushcclosure(L, guardedHandler, 1);
  lua_replace(L, 2);
  lua_pushboolean(L, 1);
  lua_pushvalue(L, 1);
  lua_rotate(L, 3, 2);
  const int status = lua_pcallk(L, n - 2, LUA_MULTRET, 2, 2, finishPcall);
  return finishPcall(L, status, 2);
}

// coroutine.resume and coroutine.close (upvalue 1), which return an error as false, msg: an
// exceeded budget goes on up instead.
int finalCoroutineCall(lua_State* L) {
  const int n = lua_gettop(L);
  lua_pushvalue(L, lua_upvalueindex(1));
  lua_insert(L, 1);
  lua_call(L, n, LUA_MULTRET);
  if (Budget* b = exhaustedBudget(L)) raiseExhausted(L, b, "");
  return lua_gettop(L);
}

// setmetatable without finalisers: a __gc runs outside every budget (no hook runs inside a
// finaliser), so one that never returns would hang adit.
int noFinaliserSetmetatable(lua_State* L) {
  // Raw access, as the collector's own: a metatable's own __index cannot hide the field.
  if (lua_istable(L, 2) && (lua_pushliteral(L, "__gc"), lua_rawget(L, 2)) != LUA_TNIL)
    return luaL_error(L, "finalisers (__gc) are not available in scenarios");
  lua_settop(L, 2);
  lua_pushvalue(L, lua_upvalueindex(1));
  lua_insert(L, 1);
  lua_call(L, 2, 1);
  return 1;
}

// Replaces table[name] by fn with the old value as its upvalue.
void wrapField(lua_State* L, int table, const char* name, lua_CFunction fn) {
  table = lua_absindex(L, table);
  lua_getfield(L, table, name);
  lua_pushcclosure(L, fn, 1);
  lua_setfield(L, table, name);
}

int unknownGlobal(lua_State* L) {
  const char* name = lua_tostring(L, 2);
  if (name == nullptr) return 0;
  std::vector<std::string> known;
  lua_pushnil(L);
  while (lua_next(L, 1) != 0) {
    lua_pop(L, 1);
    if (lua_type(L, -1) == LUA_TSTRING) known.emplace_back(lua_tostring(L, -1));
  }
  for (const char* lib : {"io", "os", "package", "debug", "dofile", "loadfile", "load", "rawset", "rawget"})
    if (std::string(name) == lib)
      return luaL_error(L,
                        "unknown name '%s': scenarios run sandboxed, without io, os, package, debug, load, dofile, "
                        "loadfile, rawset and rawget (modules: require \"name\" from the scenario's folder)",
                        name);
  const std::string hint = didYouMean(name, known);
  return luaL_error(L, "unknown name '%s'%s", name, hint.c_str());
}

int newGlobal(lua_State* L) {
  const char* name = lua_tostring(L, 2);
  return luaL_error(L,
                    "assignment to unknown global '%s' while the mission runs (globals are fixed once the "
                    "scenario has loaded; use a local, or give the global a value at the top of the file)",
                    name != nullptr ? name : "?");
}

}  // namespace

void LuaStateDeleter::operator()(lua_State* L) const {
  if (L == nullptr) return;
  void* ud = nullptr;
  lua_getallocf(L, &ud);
  lua_close(L);
  delete static_cast<Memory*>(ud);
}

LuaPtr newSandboxedState(const LuaBudget& budget) {
  auto* mem = new Memory{budget.max_memory_bytes};
  LuaPtr L(lua_newstate(budgetAlloc, mem));
  if (!L) {
    delete mem;
    throw std::runtime_error("cannot create a Lua state (out of memory)");
  }
  lua_State* s = L.get();
  lua_atpanic(s, [](lua_State* p) -> int { throw std::runtime_error(lua_tostring(p, -1)); });
  static const luaL_Reg libs[] = {{LUA_GNAME, luaopen_base},
                                  {LUA_TABLIBNAME, luaopen_table},
                                  {LUA_STRLIBNAME, luaopen_string},
                                  {LUA_MATHLIBNAME, luaopen_math},
                                  {LUA_UTF8LIBNAME, luaopen_utf8},
                                  {LUA_COLIBNAME, luaopen_coroutine},
                                  {nullptr, nullptr}};
  for (const luaL_Reg* lib = libs; lib->func != nullptr; ++lib) {
    luaL_requiref(s, lib->name, lib->func, 1);
    lua_pop(s, 1);
  }
  for (const char* name : {"dofile", "loadfile", "load", "require", "collectgarbage", "rawset", "rawget"}) {
    lua_pushnil(s);
    lua_setglobal(s, name);
  }
  lua_getglobal(s, "string");
  lua_pushnil(s);
  lua_setfield(s, -2, "dump");
  lua_pop(s, 1);
  lua_register(s, "pcall", finalPcall);
  lua_register(s, "xpcall", finalXpcall);
  lua_pushglobaltable(s);
  wrapField(s, -1, "setmetatable", noFinaliserSetmetatable);
  lua_pop(s, 1);
  lua_getglobal(s, "coroutine");
  wrapField(s, -1, "resume", finalCoroutineCall);
  wrapField(s, -1, "close", finalCoroutineCall);
  lua_pop(s, 1);
  auto* b = static_cast<Budget*>(lua_newuserdatauv(s, sizeof(Budget), 0));
  new (b) Budget{budget.max_instructions, budget.max_cpu_s, mem};
  lua_rawsetp(s, LUA_REGISTRYINDEX, &kBudgetKey);
  lua_sethook(s, countHook, LUA_MASKCOUNT, kHookEvery);
  return L;
}

void lockGlobalReads(lua_State* L) {
  lua_pushglobaltable(L);
  lua_newtable(L);
  lua_pushcfunction(L, unknownGlobal);
  lua_setfield(L, -2, "__index");
  lua_pushstring(L, "the global table is locked");  // getmetatable/setmetatable cannot undo the lock
  lua_setfield(L, -2, "__metatable");
  lua_setmetatable(L, -2);
  lua_pop(L, 1);
}

void lockGlobalWrites(lua_State* L) {
  lua_pushglobaltable(L);
  if (lua_getmetatable(L, -1) == 0) lua_newtable(L);
  lua_pushcfunction(L, newGlobal);
  lua_setfield(L, -2, "__newindex");
  lua_setmetatable(L, -2);
  lua_pop(L, 1);
}

void luaWhereUser(lua_State* L) {
  pushUserWhere(L, 1);
  if (lua_rawlen(L, -1) > 0) return;
  lua_pop(L, 1);
  luaL_where(L, 1);
}

void budgetEnter(lua_State* L) {
  Budget& b = budgetOf(L);
  b.entered_s = threadCpuSeconds();
  b.last_hook_s.store(b.entered_s);
  Watchdog::get().enter(&b, b.max_cpu_s - b.spent_s, b.label, &b.last_hook_s);
}

void budgetLeave(lua_State* L) {
  Budget& b = budgetOf(L);
  Watchdog::get().leave(&b);
  b.spent_s = b.inside();
}

void setBudgetLabel(lua_State* L, const std::string& label) {
  std::snprintf(budgetOf(L).label, sizeof budgetOf(L).label, "%s", label.c_str());
}

void resetBudget(lua_State* L, const LuaBudget& budget) {
  Budget& b = budgetOf(L);
  b.max_instructions = budget.max_instructions;
  b.max_cpu_s = budget.max_cpu_s;
  b.used = 0;
  b.spent_s = 0.0;
}

bool budgetExhausted(lua_State* L, std::string* message) {
  const Budget* b = exhaustedBudget(L);
  if (b != nullptr && message != nullptr) *message = b->message;
  return b != nullptr;
}

std::string luaFailure(lua_State* L, int index) {
  if (std::string m; budgetExhausted(L, &m)) return m;
  if (memoryBudgetExceeded(L)) {
    void* ud = nullptr;
    lua_getallocf(L, &ud);
    return "memory budget exceeded (" + std::to_string(static_cast<Memory*>(ud)->limit >> 20) + " MiB)";
  }
  const char* msg = lua_tostring(L, index);
  return msg != nullptr ? msg : "error object is not a string";
}

bool memoryBudgetExceeded(lua_State* L) {
  void* ud = nullptr;
  lua_getallocf(L, &ud);
  return static_cast<Memory*>(ud)->exceeded;
}

}  // namespace adit
