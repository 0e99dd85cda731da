#pragma once
// The one command-line parser of every subcommand: the flags it declares (with a value or
// without), typed getters that name the flag in their errors, and the positional
// arguments. An unknown flag is refused with "did you mean"; a flag given twice keeps the
// last value, except --set, which accumulates.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "scripting/scenario_def.hpp"

namespace adit {

class Flags {
 public:
  Flags(const std::vector<std::string>& args, const std::vector<std::string>& with_value,
        const std::vector<std::string>& switches);
  bool has(const std::string& flag) const { return values_.count(flag) > 0; }
  std::string text(const std::string& flag, const std::string& fallback = "") const;
  // A seed: any whole number that fits 64 bits.
  std::uint64_t seed(const std::string& flag = "--seed", std::uint64_t fallback = 1) const;
  // Seeds "A..B" (A <= B, at most max_count of them) or one seed "A"; fallback when absent.
  std::vector<std::uint64_t> seedRange(const std::string& flag, std::uint64_t fallback, std::uint64_t max_count) const;
  // A whole number in [min, max].
  std::uint64_t count(const std::string& flag, std::uint64_t fallback, std::uint64_t min, std::uint64_t max) const;
  double seconds(const std::string& flag, double fallback) const;  // > 0
  const Overrides& sets() const { return sets_; }                  // every --set key=value, in order
  const std::vector<std::string>& positional() const { return positional_; }

 private:
  std::map<std::string, std::string> values_;  // a switch has ""
  Overrides sets_;
  std::vector<std::string> positional_;
};

// A whole number that fits 64 bits and is at most max; the message names the flag.
std::uint64_t parseWhole(const std::string& flag, const std::string& v, std::uint64_t max);

}  // namespace adit
