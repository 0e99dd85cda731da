// The subcommands' one flag parser (cli/flags.hpp).
#include "cli/flags.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdlib>

#include "engine/errors.hpp"
#include "scripting/table_reader.hpp"

namespace adit {

std::uint64_t parseWhole(const std::string& flag, const std::string& v, std::uint64_t max) {
  errno = 0;
  char* end = nullptr;
  const unsigned long long n = std::strtoull(v.c_str(), &end, 10);
  if (v.empty() || v.find_first_not_of("0123456789") != std::string::npos || errno == ERANGE || n > max)
    throw InputError(flag + " " + v + ": expected a whole number up to " + std::to_string(max));
  return n;
}

Flags::Flags(const std::vector<std::string>& args, const std::vector<std::string>& with_value,
             const std::vector<std::string>& switches) {
  std::vector<std::string> all = with_value;
  all.insert(all.end(), switches.begin(), switches.end());
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& f = args[i];
    if (f.rfind("--", 0) != 0) {
      positional_.push_back(f);
    } else if (std::find(switches.begin(), switches.end(), f) != switches.end()) {
      values_[f] = "";
    } else if (std::find(with_value.begin(), with_value.end(), f) != with_value.end()) {
      if (i + 1 >= args.size()) throw InputError(f + ": missing value");
      const std::string& v = args[++i];
      if (f == "--set") {
        const auto eq = v.find('=');
        if (eq == std::string::npos || eq == 0) throw InputError("--set " + v + ": expected key=value");
        sets_.emplace_back(v.substr(0, eq), v.substr(eq + 1));
      }
      values_[f] = v;
    } else {
      throw InputError("unknown option " + f + didYouMean(f, all));
    }
  }
}

std::string Flags::text(const std::string& flag, const std::string& fallback) const {
  const auto it = values_.find(flag);
  return it == values_.end() ? fallback : it->second;
}

std::uint64_t Flags::seed(const std::string& flag, std::uint64_t fallback) const {
  return has(flag) ? parseWhole(flag, text(flag), UINT64_MAX) : fallback;
}

std::vector<std::uint64_t> Flags::seedRange(const std::string& flag, std::uint64_t fallback,
                                            std::uint64_t max_count) const {
  if (!has(flag)) return {fallback};
  const std::string v = text(flag);
  const auto dots = v.find("..");
  const std::string example = flag + " 1..10";
  auto whole = [&](const std::string& part) {
    if (part.empty() || part.find_first_not_of("0123456789") != std::string::npos)
      throw InputError(flag + " " + v + ": expected seeds as A..B or one seed, e.g. " + example);
    return parseWhole(flag, part, UINT64_MAX);
  };
  const std::uint64_t a = whole(v.substr(0, dots));
  const std::uint64_t b = dots == std::string::npos ? a : whole(v.substr(dots + 2));
  if (b < a) throw InputError(flag + " " + v + ": the first seed is above the last; e.g. " + example);
  if (b - a >= max_count)
    throw InputError(flag + " " + v + ": more than " + std::to_string(max_count) + " seeds; at most " +
                     std::to_string(max_count) + " (adit sweep runs more)");
  std::vector<std::uint64_t> seeds;
  for (std::uint64_t s = a;; ++s) {
    seeds.push_back(s);
    if (s == b) break;
  }
  return seeds;
}

std::uint64_t Flags::count(const std::string& flag, std::uint64_t fallback, std::uint64_t min,
                           std::uint64_t max) const {
  if (!has(flag)) return fallback;
  const std::uint64_t n = parseWhole(flag, text(flag), max);
  if (n < min) throw InputError(flag + " " + text(flag) + ": expected a whole number >= " + std::to_string(min));
  return n;
}

double Flags::seconds(const std::string& flag, double fallback) const {
  if (!has(flag)) return fallback;
  const std::string v = text(flag);
  char* end = nullptr;
  const double s = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || !(s > 0) || !(s < 1e9)) throw InputError(flag + " " + v + ": expected seconds > 0");
  return s;
}

}  // namespace adit
