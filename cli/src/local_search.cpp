#include "cli/local_search.hpp"

#include <algorithm>
#include <cmath>

namespace adit {

Proposal kernelAround(const SweepLine& centre, const LocalSearchDef& d) {
  Proposal q;
  for (const DrawRecord& r : centre.draws) {
    ProposalDist p;
    p.kind = r.kind;
    if (r.kind == DistKind::Uniform) {
      // A Beta with mean m and sd width_u: concentration m (1 - m) / sd^2 - 1, at least 2 near
      // the ends of the range, where a Beta that narrow would not keep the mean.
      const double m = std::clamp(r.coord, 0.01, 0.99);
      const double c = std::max(m * (1 - m) / (d.width_u * d.width_u) - 1.0, 2.0);
      p.alpha = m * c, p.beta = (1 - m) * c;
    } else if (r.kind == DistKind::Normal || r.kind == DistKind::TruncNormal) {
      p.mean = r.coord, p.sd = d.width_z;
    } else {
      if (r.kind == DistKind::Integer && r.n > 1000) continue;
      const std::vector<double> declared =
          r.kind == DistKind::Choice ? r.nominal : std::vector<double>(static_cast<std::size_t>(r.n), 1.0);
      const std::size_t at = static_cast<std::size_t>(std::lround(r.coord));
      double rest = 0.0;
      for (std::size_t i = 0; i < declared.size(); ++i)
        if (i != at) rest += declared[i];
      p.p.assign(declared.size(), 0.0);
      for (std::size_t i = 0; i < declared.size(); ++i)
        p.p[i] = i == at ? (rest > 0 ? d.keep : 1.0) : rest > 0 ? (1 - d.keep) * declared[i] / rest : 0.0;
    }
    q.draws[r.path] = p;
  }
  return q;
}

std::vector<const LocalSearch::Candidate*> LocalSearch::best(int n) const {
  std::vector<const Candidate*> c;
  for (const Candidate& x : pool_)
    if (!used_.count({x.stage, x.index})) c.push_back(&x);
  const auto first = [](const Candidate* a, const Candidate* b) {
    return a->score != b->score ? a->score < b->score : a->stage != b->stage ? a->stage < b->stage : a->index < b->index;
  };
  const std::size_t k = std::min(c.size(), static_cast<std::size_t>(std::max(n, 0)));
  std::partial_sort(c.begin(), c.begin() + static_cast<std::ptrdiff_t>(k), c.end(), first);
  c.resize(k);
  return c;
}

std::vector<Proposal> LocalSearch::plan(int runs) {
  std::vector<Proposal> slots{Proposal{}};
  centres_.assign(1, std::nullopt);
  if (stage_ == 0) return slots;
  const int kernels = std::max(1, runs / std::max(1, def_.runs_per_centre) - 1);
  for (const Candidate* c : best(kernels)) {
    slots.push_back(kernelAround(c->line, def_));
    centres_.emplace_back(std::make_pair(c->stage, c->index));
  }
  return slots;
}

void LocalSearch::record(const std::vector<SweepLine>& lines) {
  for (const auto& c : centres_)
    if (c) used_.insert(*c);
  for (const SweepLine& l : lines)
    if (const std::optional<double> s = eventScore(event_, l); s && !std::isnan(*s))  // NaN would not order
      pool_.push_back({*s, stage_, l.index, l});
  centres_.clear();
  ++stage_;
}

}  // namespace adit
