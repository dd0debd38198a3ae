// Where the designer's SLSQP starts come from (designer_detail.hpp): the closed-form families of
// the same size, the seed's ZV-ZO, the previous count's best grown by one impulse, random points.

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "design/designer_detail.hpp"
#include "inshape/registry.hpp"

namespace inshape::design_detail {

// The best shaper of one count as a start for the next: a zero impulse appended (a -N, +N pair for
// the alternating classes).
std::vector<Impulse> grown(const DesignSpec& spec, std::vector<Impulse> p) {
  const double tn = p.back().time;
  if (spec.amplitudes == AmplitudeClass::kUnityMagnitude || spec.amplitudes == AmplitudeClass::kSpecifiedNegative) {
    const double neg = spec.amplitudes == AmplitudeClass::kUnityMagnitude ? 1.0 : spec.negative_amplitude;
    p.push_back({-neg, tn + 0.02});
    p.push_back({neg, tn + 0.04});
  } else {
    p.push_back({0.0, tn + 0.05});
  }
  return p;
}

// Start points: closed-form families of the same size, the previous n's best, random.
std::vector<std::vector<double>> starting_points(const Context& ctx, const Problem& problem,
                                                 const std::vector<Impulse>* previous, Random& random) {
  const DesignSpec& spec = ctx.spec;
  const int n = problem.n;
  std::vector<std::vector<double>> points;
  auto from_impulses = [&](const std::vector<Impulse>& p) {
    if (static_cast<int>(p.size()) != n) return;
    std::vector<double> x(static_cast<std::size_t>(problem.dimension()));
    for (int i = 0; i < n; ++i) {
      const int v = problem.amplitude_variable[static_cast<std::size_t>(i)];
      if (v >= 0) x[static_cast<std::size_t>(v)] = p[static_cast<std::size_t>(i)].amplitude;
    }
    for (int k = 1; k < n; ++k)
      x[static_cast<std::size_t>(problem.free_amplitudes + k - 1)] = p[static_cast<std::size_t>(k)].time - p[static_cast<std::size_t>(k) - 1].time;
    points.push_back(std::move(x));
  };
  if (previous) from_impulses(grown(spec, *previous));
  // The nearest closed forms, at the first mode (normalized time).
  const VibrationConstraint& first = spec.constraints.front();
  const Mode m(1.0 / (first.mode.period() / ctx.tau_ref), std::min(first.mode.damping(), 0.2));
  const double v = first.kind == VibrationConstraint::Kind::kSpecifiedInsensitivity ? first.vtol : 0.05;
  // The closed-form families of the shaper table that are designer starts, in their start order
  // (registry.hpp ShaperSpecInfo::Family::start_rank), with the row's defaults, the spec's vtol
  // where the row says so, the spec's N, and n - 2 derivatives (zvdn: n impulses).
  const ShaperRegistry& table = family_registry();
  std::vector<const ShaperSpecInfo*> rows;
  for (const ShaperSpecInfo& row : table.rows())
    if (row.family && row.family->start_rank) rows.push_back(&row);
  std::stable_sort(rows.begin(), rows.end(), [](const ShaperSpecInfo* a, const ShaperSpecInfo* b) {
    return *a->family->start_rank < *b->family->start_rank;
  });
  for (const ShaperSpecInfo* row : rows) {
    std::map<std::string, double, std::less<>> values;
    for (const ShaperSpecKey& k : row->keys) {
      if (k.default_value) values[k.name] = *k.default_value;
      if (k.name == "vtol" && row->family->start_with_spec_vtol) values[k.name] = v;
      if (k.name == "negative" && spec.amplitudes == AmplitudeClass::kSpecifiedNegative)
        values[k.name] = spec.negative_amplitude;
      if (k.name == "n") values[k.name] = n - 2;
    }
    try {
      from_impulses(table.build(ShaperSpecValues(*row, std::move(values), {}), m).shaper.impulses());
    } catch (const std::exception&) {  // outside the family's range: no start
    }
  }
  // Seed eq 6 (the published ZV-ZO) for zero-overtravel problems.
  if (spec.overtravel != OvertravelConstraint::kNone && n == 3)
    from_impulses({{0.8164, 0.0}, {1.0, 0.6451 * m.period()}, {-0.8164, 0.7902 * m.period()}});

  const int random_starts = std::max(spec.starts - static_cast<int>(points.size()), spec.starts / 2);
  for (int s = 0; s < random_starts; ++s) {
    std::vector<double> x(static_cast<std::size_t>(problem.dimension()));
    for (int i = 0; i < problem.free_amplitudes; ++i)
      x[static_cast<std::size_t>(i)] = random.uniform(problem.lower[static_cast<std::size_t>(i)], problem.upper[static_cast<std::size_t>(i)]);
    const double total = random.uniform(0.25, 0.8) * std::max(1, n - 1) * ctx.longest_period;
    std::vector<double> parts(static_cast<std::size_t>(n - 1));
    double sum = 0.0;
    for (double& q : parts) q = -std::log(1.0 - random.uniform()) + 1e-3, sum += q;
    for (int k = 1; k < n; ++k) x[static_cast<std::size_t>(problem.free_amplitudes + k - 1)] = total * parts[static_cast<std::size_t>(k - 1)] / sum;
    points.push_back(std::move(x));
  }
  return points;
}

}  // namespace inshape::design_detail
