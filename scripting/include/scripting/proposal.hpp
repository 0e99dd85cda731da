#pragma once
// Sampling a scenario's distributions from another density (importance sampling), with the
// exact log-likelihood ratio of every draw. Each proposal lives in the standard coordinate
// of the distribution it replaces, so it keeps that distribution's support whatever the
// declared bounds are (they may come from earlier draws):
//   uniform(a, b)                    u = (x - a) / (b - a) in [0, 1): Beta(alpha, beta)
//   normal(m, s)                     z = (x - m) / s: Normal(mean, sd)
//   truncnormal(m, s, lo, hi)        z = (x - m) / s in the declared bounds: Normal(mean, sd)
//                                    truncated to them
//   choice { ... }, integer(a, b)    the index (x - a for integer): a probability per index
// The scenario's own distributions are the proposal Beta(1, 1), Normal(0, 1) and the declared
// weights. A path the proposal does not name, or names with a different number of choices,
// is drawn from its own distribution as always (its ratio is 1).
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "engine/rng.hpp"

namespace adit {

enum class DistKind { Uniform, Integer, Normal, TruncNormal, Choice };
const char* distKindName(DistKind k);
std::optional<DistKind> distKindFrom(const std::string& name);

struct ProposalDist {
  DistKind kind = DistKind::Uniform;
  // The share of the scenario's own distribution mixed in (defensive importance sampling,
  // Hesterberg 1995): the draw's likelihood ratio is then at most 1 / defensive.
  double defensive = 0.0;
  double alpha = 1.0, beta = 1.0;  // uniform
  double mean = 0.0, sd = 1.0;     // normal, truncnormal (in z)
  std::vector<double> p;           // choice, integer: sums to 1; > 0 where the scenario's is
};

struct Proposal {
  std::map<std::string, ProposalDist> draws;  // by key path, as report.json's parameters
};
// Throws InputError naming the key (a Beta or Normal parameter that is not positive and
// finite, a probability below 0). A choice proposal that gives a choice the scenario can make
// no probability (or one it cannot make some) is refused when it is drawn.
Proposal proposalFromJson(const nlohmann::json& j, const std::string& where);
nlohmann::json proposalToJson(const Proposal& p);
Proposal readProposal(const std::string& path);  // InputError naming the file

// One value a run drew: in its standard coordinate, with the log density of the scenario's
// distribution (log_p) and of what it was drawn from (log_q; equal when not steered).
struct DrawRecord {
  std::string path;
  DistKind kind = DistKind::Uniform;
  double coord = 0.0;
  double log_p = 0.0, log_q = 0.0;
  std::vector<double> nominal;  // choice: the scenario's probability of each index; integer: empty
  int n = 0;                    // choice, integer: how many values it can take
};
nlohmann::json drawRecordToJson(const DrawRecord& d);
// Throws InputError naming where and the key.
DrawRecord drawRecordFromJson(const nlohmann::json& j, const std::string& where);

// A distribution as the scenario declared it (its parameters as read at the draw).
struct DeclaredDist {
  DistKind kind = DistKind::Uniform;
  double a = 0.0, b = 0.0;              // uniform, integer
  double mean = 0.0, sd = 0.0;          // normal, truncnormal
  double lo = 0.0, hi = 0.0;            // truncnormal
  std::vector<double> values, weights;  // choice
};
// One draw of d from r: from q when given (q->kind must be d.kind), else from d itself, the
// way the scenario's own draws have always been made. Sets v to the value and returns the
// record of path. InputError when q does not keep d's support.
DrawRecord drawValue(Rng& r, const DeclaredDist& d, const ProposalDist* q, const std::string& path, double& v);

// The pieces, exposed for tests and the cross-entropy fit.
double normalCdf(double x);
double logNormalPdf(double z);  // standard normal
double logBetaPdf(double u, double alpha, double beta);
double sampleBeta(Rng& r, double alpha, double beta);
// log of the probability mass of the standard normal between lo and hi (either may be inf).
double logNormalMass(double lo, double hi);

}  // namespace adit
