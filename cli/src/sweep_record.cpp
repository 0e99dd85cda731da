// sweep.json and runs.jsonl, typed and checked (see sweep_record.hpp).
#include "cli/sweep_record.hpp"

#include <algorithm>
#include <filesystem>

#include "autonomy/seed_tree.hpp"
#include "cli/workers.hpp"
#include "engine/errors.hpp"
#include "engine/state_hash.hpp"
#include "sim/durable.hpp"

namespace adit {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string digestOf(const std::string& path) {
  const std::optional<std::string> text = readWholeFile(path);
  if (!text) throw InputError(path + ": gone since the scenario was loaded");
  StateHasher h;
  std::size_t i = 0;
  for (; i + 8 <= text->size(); i += 8) {
    std::uint64_t w = 0;
    for (int k = 0; k < 8; ++k) w |= static_cast<std::uint64_t>(static_cast<unsigned char>((*text)[i + k])) << (8 * k);
    h.add(w);
  }
  for (; i < text->size(); ++i) h.add(static_cast<std::uint64_t>(static_cast<unsigned char>((*text)[i])));
  h.add(static_cast<std::uint64_t>(text->size()));
  return hashHex(h.value());
}

std::string normalised(const std::string& path) { return fs::absolute(path).lexically_normal().string(); }

}  // namespace

std::uint64_t sweepRunSeed(std::uint64_t base, int index) {
  // The base seed's children (the sweeps documented so far keep their seeds), cut short
  // enough to type in a replay command.
  return childSeed(base, static_cast<std::uint64_t>(index)) % 1'000'000'000'000ull;
}

SweepIdentity SweepIdentity::of(const ScenarioDef& def, const std::string& file, std::uint64_t base_seed, int runs,
                                int shard, int shards, const Overrides& sets) {
  SweepIdentity s;
  s.scenario = def.name;
  s.file = normalised(file);
  for (const std::string& in : def.inputs) s.inputs[normalised(in)] = digestOf(in);
  s.build = digestOf(selfExecutable());
  s.base_seed = base_seed;
  s.runs = runs;
  s.shard = shard;
  s.shards = shards;
  for (const auto& [k, v] : sets) s.sets.push_back(k + "=" + v);
  return s;
}

void SweepIdentity::addInput(const std::string& path) { inputs[normalised(path)] = digestOf(path); }

std::string SweepIdentity::id() const {
  StateHasher h;
  json j = *this;
  j.erase("shard");  // sharding splits a sweep; it is the same experiment
  j.erase("shards");
  for (const char c : j.dump()) h.add(static_cast<std::uint64_t>(static_cast<unsigned char>(c)));
  return hashHex(h.value());
}

void SweepIdentity::requireSame(const SweepIdentity& o, const std::string& where, bool same_shard) const {
  auto differ = [&](const std::string& what, const std::string& was, const std::string& now) {
    throw InputError(where + " holds another sweep (" + what + " was " + was + ", now " + now +
                     "); choose another --out to start afresh");
  };
  if (o.file != file) differ("file", o.file, file);
  if (o.base_seed != base_seed) differ("base_seed", std::to_string(o.base_seed), std::to_string(base_seed));
  if (o.runs != runs) differ("runs", std::to_string(o.runs), std::to_string(runs));
  if (o.shards != shards) differ("shards", std::to_string(o.shards), std::to_string(shards));
  if (same_shard && o.shard != shard) differ("shard", std::to_string(o.shard), std::to_string(shard));
  if (o.sets != sets) differ("sets", json(o.sets).dump(), json(sets).dump());
  if (o.flown_by != flown_by)
    differ("flown by", o.flown_by.empty() ? "adit's stack" : o.flown_by, flown_by.empty() ? "adit's stack" : flown_by);
  for (const auto& [f, d] : inputs) {
    const auto it = o.inputs.find(f);
    if (it == o.inputs.end())
      throw InputError(where + ": the scenario now reads " + f + ", which it did not when the sweep started; " +
                       "an edited scenario is another experiment: choose another --out");
    if (it->second != d)
      throw InputError(where + ": " + f + " changed since the sweep started (digest " + it->second + ", now " + d +
                       "); an edited scenario is another experiment: choose another --out");
  }
  for (const auto& [f, d] : o.inputs)
    if (!inputs.count(f))
      throw InputError(where + ": the scenario no longer reads " + f + "; an edited scenario is another " +
                       "experiment: choose another --out");
  if (o.build != build)
    throw InputError(where + ": the sweep was started by another adit build (digest " + o.build + ", this one " +
                     build + "); finish it with that build, or choose another --out");
}

void to_json(json& j, const SweepIdentity& s) {
  j = {{"scenario", s.scenario}, {"file", s.file},           {"inputs", s.inputs},
       {"build", s.build},       {"base_seed", s.base_seed}, {"runs", s.runs},
       {"shard", s.shard},       {"shards", s.shards},       {"sets", s.sets}};
  if (!s.flown_by.empty()) j["flown_by"] = s.flown_by;  // absent for adit's own stack: its ids unchanged
}

void from_json(const json& j, SweepIdentity& s) {
  j.at("scenario").get_to(s.scenario);
  j.at("file").get_to(s.file);
  j.at("inputs").get_to(s.inputs);
  j.at("build").get_to(s.build);
  j.at("base_seed").get_to(s.base_seed);
  j.at("runs").get_to(s.runs);
  j.at("shard").get_to(s.shard);
  j.at("shards").get_to(s.shards);
  j.at("sets").get_to(s.sets);
  s.flown_by = j.value("flown_by", std::string());
}

std::optional<SweepIdentity> readIdentity(const std::string& dir) {
  const std::string path = dir + "/sweep.json";
  const std::optional<std::string> text = readWholeFile(path);
  if (!text) return std::nullopt;
  try {
    return json::parse(*text).get<SweepIdentity>();
  } catch (const std::exception& e) {
    throw InputError(path + ": not a sweep of this adit (" + e.what() + "); remove the folder or choose another --out");
  }
}

void to_json(json& j, const SweepLine& l) {
  auto opt = [](const auto& v) { return v ? json(*v) : json(nullptr); };
  j = {{"index", l.index},
       {"seed", l.seed},
       {"sweep", l.sweep},
       {"wall_s", l.wall_s},
       {"exit_code", l.exit_code},
       {"status", l.status},
       {"success", l.success},
       {"parameters", l.parameters},
       {"collision", opt(l.collision)},
       {"near_miss", opt(l.near_miss)},
       {"min_separation_m", opt(l.min_separation_m)},
       {"min_clearance_m", opt(l.min_clearance_m)},
       {"expectations", json::array()},
       {"near_miss_m", l.near_miss_m},
       {"state_hash", l.state_hash},
       {"reason", l.reason},
       {"replay", l.replay}};
  for (const SweepScore& e : l.expectations)
    j["expectations"].push_back({{"name", e.name}, {"pass", e.passed}, {"robustness", opt(e.robustness)}});
  j["log_weight"] = l.log_weight;
  j["draws"] = json::array();
  for (const DrawRecord& d : l.draws) j["draws"].push_back(drawRecordToJson(d));
}

void from_json(const json& j, SweepLine& l) {
  auto opt = [&](const char* k, auto& v) {
    const json& x = j.at(k);
    if (x.is_null())
      v.reset();
    else
      v = x.get<typename std::decay_t<decltype(v)>::value_type>();
  };
  j.at("index").get_to(l.index);
  j.at("seed").get_to(l.seed);
  j.at("sweep").get_to(l.sweep);
  j.at("wall_s").get_to(l.wall_s);
  j.at("exit_code").get_to(l.exit_code);
  j.at("status").get_to(l.status);
  j.at("success").get_to(l.success);
  l.parameters.clear();
  for (auto it = j.at("parameters").begin(); it != j.at("parameters").end(); ++it) l.parameters[it.key()] = it.value();
  opt("collision", l.collision);
  opt("near_miss", l.near_miss);
  opt("min_separation_m", l.min_separation_m);
  opt("min_clearance_m", l.min_clearance_m);
  l.expectations.clear();
  for (const json& e : j.at("expectations")) {
    SweepScore s;
    e.at("name").get_to(s.name);
    e.at("pass").get_to(s.passed);
    if (!e.at("robustness").is_null()) s.robustness = e.at("robustness").get<double>();
    l.expectations.push_back(s);
  }
  j.at("log_weight").get_to(l.log_weight);
  l.draws.clear();
  for (const json& d : j.at("draws")) l.draws.push_back(drawRecordFromJson(d, "draws"));
  j.at("near_miss_m").get_to(l.near_miss_m);
  j.at("state_hash").get_to(l.state_hash);
  j.at("reason").get_to(l.reason);
  j.at("replay").get_to(l.replay);
  static const char* statuses[] = {"pass", "fail", "timeout", "crash", "error"};
  if (std::find(std::begin(statuses), std::end(statuses), l.status) == std::end(statuses))
    throw std::invalid_argument("status \"" + l.status + "\" is none of pass, fail, timeout, crash, error");
}

RunsFile readRuns(const std::string& path, const SweepIdentity& identity) {
  RunsFile out;
  const std::optional<std::string> text = readWholeFile(path);
  if (!text) return out;
  std::map<int, std::pair<SweepLine, std::string>> by_index;  // the line and its text
  const std::string id = identity.id();
  std::size_t at = 0;
  for (int number = 1; at < text->size(); ++number) {
    const std::size_t nl = text->find('\n', at);
    const bool whole = nl != std::string::npos;
    const std::string raw = text->substr(at, whole ? nl - at : std::string::npos);
    at = whole ? nl + 1 : text->size();
    const std::string where = path + ":" + std::to_string(number);
    if (raw.empty()) {
      out.dropped.push_back(where + ": empty");
      continue;
    }
    SweepLine l;
    try {
      if (!whole) throw std::invalid_argument("no newline at its end");
      l = json::parse(raw).get<SweepLine>();
    } catch (const std::exception& e) {
      out.dropped.push_back(where + ": " + (whole ? std::string("unreadable (") + e.what() + ")" : "cut short") +
                            "; that run is redone");
      continue;
    }
    auto refuse = [&](const std::string& why) {
      throw InputError(where + ": " + why + ":\n  " + raw + "\nremove that line, or choose another --out");
    };
    if (l.sweep != id) refuse("a line of another sweep (" + l.sweep + ", this one " + id + ")");
    if (!identity.inShard(l.index))
      refuse("index " + std::to_string(l.index) + " is not a run of this sweep (" + std::to_string(identity.runs) +
             " runs" +
             (identity.shards > 1 ? ", shard " + std::to_string(identity.shard) + "/" + std::to_string(identity.shards)
                                  : "") +
             ")");
    if (l.seed != sweepRunSeed(identity.base_seed, l.index))
      refuse("seed " + std::to_string(l.seed) + " is not the seed of run " + std::to_string(l.index) + " (" +
             std::to_string(sweepRunSeed(identity.base_seed, l.index)) + ")");
    const auto it = by_index.find(l.index);
    if (it == by_index.end()) {
      by_index.emplace(l.index, std::make_pair(l, raw));
    } else if (json(it->second.first) != json(l)) {
      throw InputError(where + ": run " + std::to_string(l.index) + " is recorded twice, differently:\n  " +
                       it->second.second + "\n  " + raw + "\nremove the wrong one, or choose another --out");
    } else {
      out.dropped.push_back(where + ": the same as an earlier line of run " + std::to_string(l.index));
    }
  }
  for (auto& [i, p] : by_index) out.lines.push_back(std::move(p.first));
  out.needs_rewrite = !out.dropped.empty();
  return out;
}

std::string runsText(const std::vector<SweepLine>& lines) {
  std::string s;
  for (const SweepLine& l : lines) s += json(l).dump() + "\n";
  return s;
}

}  // namespace adit
