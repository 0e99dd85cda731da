#pragma once
// Reads a Lua table into C++ values with errors that name the key path and what was expected,
// and rejects unknown keys with "did you mean".
#include <Eigen/Core>
#include <set>
#include <string>
#include <utility>
#include <vector>

struct lua_State;

namespace adit {

std::string didYouMean(const std::string& word, const std::vector<std::string>& candidates);
// "a, b, c": a list of names for a message.
std::string joinNames(const std::vector<std::string>& names);

// --set key=value for any key a scenario sets, by its path (tunnel.profile.width,
// person[2].speed, sensors.depth.noise): TableReader takes the override instead of the
// scenario's value and records every path it reads, so unknown names can be refused.
struct KeyOverrides {
  const std::vector<std::pair<std::string, std::string>>* values = nullptr;
  std::set<std::string> paths;                               // every key path read
  std::vector<std::pair<std::string, std::string>> applied;  // overrides taken, in order
  bool used(const std::string& path) const {
    for (const auto& kv : applied)
      if (kv.first == path) return true;
    return false;
  }
};
void installOverrides(lua_State* L, KeyOverrides* k);  // nullptr: none from now on

class TableReader {
 public:
  TableReader(lua_State* L, int index, std::string path);
  bool has(const char* key);
  double number(const char* key, double fallback);
  double number(const char* key);  // required
  double positive(const char* key, double fallback);
  int integer(const char* key, int fallback);
  bool boolean(const char* key, bool fallback);
  std::string string(const char* key, const std::string& fallback);
  Eigen::Vector3d vec3(const char* key, const Eigen::Vector3d& fallback, bool allow_2d = false);
  Eigen::Vector3d vec3(const char* key, bool allow_2d = false);  // required
  // Pushes the field onto the stack (nil if absent) and marks it known; returns its Lua type.
  int push(const char* key);
  // Throws for keys that no accessor asked for. extra: keys accepted without reading.
  void finish(const std::vector<std::string>& extra = {});
  std::string keyPath(const std::string& key) const { return path_ + "." + key; }
  int index() const { return index_; }

 private:
  const std::string* override(const char* key);
  [[noreturn]] void typeError(const char* key, const char* expected);
  [[noreturn]] void missing(const char* key, const char* expected);
  lua_State* L_;
  int index_;
  std::string path_;
  std::set<std::string> known_;
};

// Reads {x, y, z} (or {x, y} when allow_2d) at the stack index.
Eigen::Vector3d readVec3(lua_State* L, int index, const std::string& path, bool allow_2d);
std::string luaTypeAndValue(lua_State* L, int index);
// The __kind tag of the table at index ("" for anything else): what the prelude's
// constructors (straight, takeoff, uniform, ...) made it.
std::string kindOf(lua_State* L, int index);
// A number as scenarios and reports show it (%.10g).
std::string formatNumber(double v);

}  // namespace adit
