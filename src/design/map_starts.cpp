// The designer's map path (designer_detail.hpp): the shipped solution maps (design_maps.inc, `make
// maps`) as starts, polished by SLSQP and certified like any start.

#include <algorithm>
#include <chrono>
#include <cmath>

#include "design/designer_detail.hpp"
#include "inshape/families.hpp"

namespace inshape::design_detail {

namespace {

// ---- The map path ------------------------------------------------------------------------------
// A map start polished by SLSQP (with the band exchange) and certified like any start. The map was
// made by the multi-start, so a start interpolated between grid points of the same branch lands on
// that branch; when the polished duration exceeds the map's interpolated duration by more than
// kBranchSlack the branch may have changed inside the cell, and the corners' own shapers are
// polished too, nearest first, until one lands on the branch (the shortest certified one wins).
constexpr double kBranchSlack = 0.015;
// Counts predicted within 1 / (1 - threshold) (1 + kCountSlack) of the shortest are polished.
constexpr double kCountSlack = 0.02;
// Once the map path has spent this many SLSQP evaluations (~40 us each at 7-9 impulses) a count
// stops at its first certified start and the ring search stops: it bounds the worst case.
constexpr long kSearchBudget = 1500;
// A map result longer than the prediction (the threshold's allowance included) by more than this
// also polishes the count's shapers of the grid points around the cell.
constexpr double kTrustSlack = 0.05;
// A polish starts next to the optimum: SLSQP converges in tens of evaluations when the start is on
// the branch (measured: 10-80 per round), so a polish that needs more is abandoned early for the next start
// (or the multi-start).
constexpr StartLimits kPolishLimits{.evaluations = 250, .rounds = 8, .stall = 40};
// A grown start (one impulse more than a solved count) is further from its optimum.
constexpr StartLimits kGrowLimits{.evaluations = 300, .rounds = 4, .stall = 40};

// The spec asks nothing the maps were not made with (besides the mode, I and zeta).
bool map_defaults(const DesignSpec& spec) {
  const DesignSpec d;
  return spec.constraints.size() == 1 && spec.objective == DesignObjective::kMinimumDuration &&
         !spec.min_spacing_s && !spec.cluster_window_s && !spec.max_partial_sum && !spec.min_partial_sum &&
         spec.starts == d.starts && spec.seed == d.seed && spec.max_impulses == d.max_impulses &&
         (spec.impulses.has_value() || spec.improvement_threshold == d.improvement_threshold);
}

std::vector<double> to_x(const Problem& problem, const std::vector<Impulse>& p) {
  std::vector<double> x(static_cast<std::size_t>(problem.dimension()));
  for (int i = 0; i < problem.n; ++i) {
    const int v = problem.amplitude_variable[static_cast<std::size_t>(i)];
    if (v >= 0) x[static_cast<std::size_t>(v)] = p[static_cast<std::size_t>(i)].amplitude;
  }
  for (int k = 1; k < problem.n; ++k)
    x[static_cast<std::size_t>(problem.free_amplitudes + k - 1)] =
        p[static_cast<std::size_t>(k)].time - p[static_cast<std::size_t>(k) - 1].time;
  return x;
}

// One polish of a (normalized) start; a certified attempt or nothing. `stalled` (if given) tells
// whether the polish was stopped by the stall rule rather than failed or certified.
// The stall rule is applied to the zero-overtravel designs only: there it was measured (SI-ZO, 0 of
// 102 grid points longer, docs/performance.md); on SI and UM-SI the same rule stopped slow polishes
// that would have certified and lengthened 3 of 204 points (up to 13.5 %), and their map path already
// meets the time goal.
std::optional<Attempt> polish(const Context& ctx, Problem& problem, const std::vector<Impulse>& start, Counters& counters,
                              StartLimits limits = kPolishLimits, bool* stalled = nullptr) {
  if (stalled) *stalled = false;
  if (static_cast<int>(start.size()) != problem.n) return std::nullopt;
  if (problem.overtravel != OvertravelConstraint::kZero) limits.stall = 0;
  // The start's band peaks become samples before the first solve: near the optimum they are where
  // the band constraint is active, so the exchange rarely needs a second round.
  const Certificate c = certify(ctx, start);
  for (const BandSample& b : c.peaks) {
    if (band_vibration(start, b.omega, b.zeta) < 0.5 * b.vtol) continue;
    const bool known = std::any_of(problem.samples.begin(), problem.samples.end(), [&](const BandSample& q) {
      return std::abs(q.omega - b.omega) < 1e-9 * b.omega && q.zeta == b.zeta;
    });
    if (!known) problem.samples.push_back(b);
  }
  Attempt a = run_start(ctx, problem, to_x(problem, start), counters, limits);
  if (stalled) *stalled = a.status == kStalled;
  if (a.impulses.empty() || !(a.certificate.violation <= 1.0)) return std::nullopt;
  return a;
}

namespace maps = design_detail::maps;

ImpulseCountRow row(const Context& ctx, int n, const Attempt& a) {
  return ImpulseCountRow{n, true, a.impulses.back().time * ctx.tau_ref};
}

double seconds_since(Clock::time_point start_time) {
  return std::chrono::duration<double>(Clock::now() - start_time).count();
}

// Step 1, ZV-ZO: our Table I fit (zv_zo_fit.cpp, error ~1e-8) is the map; one polish makes it exact.
std::optional<DesignResult> zv_zo_from_fit(const Context& ctx, Counters& counters, Clock::time_point start_time) {
  const DesignSpec& spec = ctx.spec;
  const VibrationConstraint& c = spec.constraints.front();
  const double zeta = c.mode.damping();
  if (c.derivatives != 0 || spec.overtravel != OvertravelConstraint::kZero ||
      spec.amplitudes != AmplitudeClass::kBounded || spec.impulses.value_or(0) != 3 || zeta > 0.3)
    return std::nullopt;
  Problem problem = make_problem(ctx, 3);
  std::optional<Attempt> a = polish(ctx, problem, zv_zo(Mode(1.0, zeta)).impulses(), counters);
  if (!a) return std::nullopt;
  return finish(ctx, *a, counters, seconds_since(start_time), {row(ctx, 3, *a)}, "map");
}

// Step 2, the map of an insensitivity design: its family, the cell of the grid (I, zeta) the spec
// falls in, the cell's corners and the map's prediction of each count's duration.
struct MapCell {
  struct Corner {
    maps::Point point;
    double weight;
  };
  maps::Family family;
  int ci = 0, cj = 0;   // the cell's lower grid indices
  double u = 0.0, v = 0.0;  // bilinear position inside it
  std::vector<Corner> corners;  // heaviest first
  std::vector<std::pair<int, double>> predicted;  // count, duration (normalized); ascending n

  double predicted_of(int n) const {
    for (const auto& [m, d] : predicted)
      if (m == n) return d;
    return INFINITY;
  }
};

std::optional<maps::Family> map_family(const DesignSpec& spec) {
  if (spec.overtravel == OvertravelConstraint::kZero && spec.amplitudes == AmplitudeClass::kBounded)
    return maps::Family::kSiZo;
  if (spec.overtravel == OvertravelConstraint::kNone && spec.amplitudes == AmplitudeClass::kPositive)
    return maps::Family::kSi;
  if (spec.overtravel == OvertravelConstraint::kNone && spec.amplitudes == AmplitudeClass::kUnityMagnitude)
    return maps::Family::kUmSi;
  return std::nullopt;
}

std::optional<MapCell> locate_cell(const Context& ctx) {
  const DesignSpec& spec = ctx.spec;
  const VibrationConstraint& c = spec.constraints.front();
  const double f = c.mode.frequency_hz(), zeta = c.mode.damping();
  const std::optional<maps::Family> family = map_family(spec);
  if (!family) return std::nullopt;
  MapCell cell;
  cell.family = *family;
  const double width = (c.band_hi_hz - c.band_lo_hz) / f;
  if (c.vtol != maps::kVtol || std::abs(0.5 * (c.band_lo_hz + c.band_hi_hz) - f) > 1e-9 * f) return std::nullopt;
  const double i_hi = maps::insensitivity_at(maps::kInsensitivityCount - 1);
  const double z_hi = maps::damping_at(maps::kDampingCount - 1);
  if (width < maps::kInsensitivityLo - 1e-12 || width > i_hi + 1e-12 || zeta > z_hi + 1e-12) return std::nullopt;

  // The cell and its bilinear weights; corners of (numerically) zero weight are dropped, so on a
  // grid point only that point counts.
  const auto locate = [](double value, double lo, double step, int count, int& index, double& frac) {
    const double pos = (value - lo) / step;
    index = std::clamp(static_cast<int>(std::floor(pos)), 0, count - 2);
    frac = std::clamp(pos - index, 0.0, 1.0);
  };
  locate(width, maps::kInsensitivityLo, maps::kInsensitivityStep, maps::kInsensitivityCount, cell.ci, cell.u);
  locate(zeta, maps::kDampingLo, maps::kDampingStep, maps::kDampingCount, cell.cj, cell.v);
  // An anchor (an extra point the generator solved off the grid, maps.hpp) acts as a grid point.
  std::optional<maps::Point> anchor = maps::anchor_point(cell.family, width, zeta);
  if (anchor) cell.corners.push_back({std::move(*anchor), 1.0});
  for (int di = 0; di < 2 && !anchor; ++di)
    for (int dj = 0; dj < 2; ++dj) {
      const double w = (di ? cell.u : 1 - cell.u) * (dj ? cell.v : 1 - cell.v);
      if (w < 1e-9) continue;
      maps::Point p = maps::point(cell.family, cell.ci + di, cell.cj + dj);
      if (!p.solved) return std::nullopt;  // a hole in the map: the multi-start decides
      cell.corners.push_back({std::move(p), w});
    }
  std::sort(cell.corners.begin(), cell.corners.end(),
            [](const MapCell::Corner& a, const MapCell::Corner& b) { return a.weight > b.weight; });

  // The map's prediction of each count's duration: the weighted mean over the corners that store it
  // (a count missing at a corner, e.g. 2 impulses beyond the ZV's insensitivity, is predicted from
  // the others only).
  std::vector<std::pair<int, double>>& predicted = cell.predicted;
  for (const MapCell::Corner& k : cell.corners)
    for (const CountSolution& s : k.point.solutions)
      if (s.n <= spec.max_impulses && std::none_of(predicted.begin(), predicted.end(), [&](const auto& q) { return q.first == s.n; }))
        predicted.push_back({s.n, 0.0});
  std::sort(predicted.begin(), predicted.end());
  for (auto& [n, d] : predicted) {
    double w_sum = 0.0;
    for (const MapCell::Corner& k : cell.corners)
      if (const CountSolution* s = k.point.find(n)) w_sum += k.weight, d += k.weight * s->impulses.back().time;
    d /= w_sum;
  }
  if (predicted.empty()) return std::nullopt;
  return cell;
}

// Step 3, the polishes of one cell: the counts solved so far (ascending n), under one evaluation
// budget (kSearchBudget) for the whole search.
class MapSearch {
 public:
  MapSearch(const Context& ctx, Counters& counters, const MapCell& cell)
      : ctx_(ctx), counters_(counters), cell_(cell), evaluations_before_(counters.evaluations) {}

  // One count polished from the map: the corners' interpolated shaper (when every corner stores
  // the count), then the corners' own shapers nearest first, until one lands on the map's branch
  // (within kBranchSlack of the prediction); the shortest certified of them.
  std::optional<Attempt> solve_count(int n) {
    Problem problem = make_problem(ctx_, n);
    std::vector<std::pair<double, const CountSolution*>> have;
    for (const MapCell::Corner& k : cell_.corners)
      if (const CountSolution* s = k.point.find(n)) have.push_back({k.weight, s});
    if (have.empty()) return std::nullopt;
    const double expected = cell_.predicted_of(n);
    double weights = 0.0;
    for (const auto& [w, s] : have) weights += w;
    std::vector<std::vector<Impulse>> starts;
    if (have.size() == cell_.corners.size() && have.size() > 1) {
      std::vector<Impulse> mix(static_cast<std::size_t>(n), Impulse{0.0, 0.0});
      for (const auto& [w, s] : have)
        for (std::size_t k = 0; k < mix.size(); ++k)
          mix[k].amplitude += w / weights * s->impulses[k].amplitude, mix[k].time += w / weights * s->impulses[k].time;
      starts.push_back(std::move(mix));
    }
    for (const auto& [w, s] : have) starts.push_back(s->impulses);
    std::optional<Attempt> best;
    // The stopped start closest to meeting the band (the peak of V over it at its start): when no
    // start certifies, it gets a second polish without the stall rule. Some polishes do certify after
    // a slow phase (the fragile SI-ZO cell I 0.26375, zeta 0.07 of the bench: its 6-impulse shaper).
    const std::vector<Impulse>* retry = nullptr;
    double retry_peak = INFINITY;
    for (const std::vector<Impulse>& start : starts) {
      if (best && over_budget()) break;
      bool stalled = false;
      std::optional<Attempt> a = polish(ctx_, problem, start, counters_, kPolishLimits, &stalled);
      if (stalled) {
        const Certificate c0 = certify(ctx_, start);
        const double peak = c0.bands.empty() ? 0.0 : c0.bands.front().max_vibration / c0.bands.front().vtol;
        if (peak < retry_peak) retry_peak = peak, retry = &start;
      }
      if (a && (!best || a->objective < best->objective)) best = std::move(a);
      if (best && best->objective <= expected * (1 + kBranchSlack)) break;  // on the map's branch
    }
    if (!best && retry) {
      StartLimits patient = kPolishLimits;
      patient.stall = 0;
      best = polish(ctx_, problem, *retry, counters_, patient);
    }
    return best;
  }

  // The count's shapers stored at the 12 grid points around the cell, polished nearest first until
  // one is within `target`: a bounded wider search where the corners' branches fail here.
  std::optional<Attempt> ring_polish(int n, double target) {
    Problem problem = make_problem(ctx_, n);
    std::vector<std::pair<double, std::vector<Impulse>>> ring;  // squared grid distance, shaper
    const int ci = cell_.ci, cj = cell_.cj;
    for (int i = ci - 1; i <= ci + 2; ++i)
      for (int j = cj - 1; j <= cj + 2; ++j) {
        if (i >= ci && i <= ci + 1 && j >= cj && j <= cj + 1) continue;  // the corners
        if (i < 0 || j < 0 || i >= maps::kInsensitivityCount || j >= maps::kDampingCount) continue;
        const maps::Point p = maps::point(cell_.family, i, j);
        if (const CountSolution* s = p.find(n)) {
          const double du = i - ci - cell_.u, dv = j - cj - cell_.v;
          ring.push_back({du * du + dv * dv, s->impulses});
        }
      }
    std::sort(ring.begin(), ring.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    std::optional<Attempt> best;
    for (const auto& [distance, start] : ring) {
      if (over_budget()) break;
      std::optional<Attempt> a = polish(ctx_, problem, start, counters_);
      if (a && (!best || a->objective < best->objective)) best = std::move(a);
      if (best && best->objective <= target) break;
    }
    return best;
  }

  std::optional<Attempt> grow(int n, const std::vector<Impulse>& top) {
    Problem problem = make_problem(ctx_, n);
    return polish(ctx_, problem, grown(ctx_.spec, top), counters_, kGrowLimits);
  }

  void add(int n, std::optional<Attempt> a) {
    if (a) solved_.emplace_back(n, std::move(*a));
    std::sort(solved_.begin(), solved_.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  }
  double shortest_solved() const {
    double d = INFINITY;
    for (const auto& [n, a] : solved_) d = std::min(d, a.objective);
    return d;
  }
  std::vector<std::pair<int, Attempt>>& solved() { return solved_; }

 private:
  bool over_budget() const { return counters_.evaluations - evaluations_before_ > kSearchBudget; }

  const Context& ctx_;
  Counters& counters_;
  const MapCell& cell_;
  const long evaluations_before_;
  std::vector<std::pair<int, Attempt>> solved_;
};

// Step 4, automatic n, predicted from the map (the issue's "predict n from the map instead of trying
// every n from 3 up"): first the count the map predicts shortest, grown by one impulse while that
// gains (the map stores counts up to one past the multi-start's choice at its grid points; off the
// grid one more can pay), then, fewest first, only the smaller counts the map predicts within the
// improvement threshold of that (plus kCountSlack for the interpolation) and the corners' own
// choices: the first that certifies within the threshold of the shortest polished duration is the
// choice, so the counts above it need no polish. Returns the shortest duration the map predicts
// (over the counts every corner has), for the trust check.
double search_automatic(const DesignSpec& spec, const MapCell& cell, MapSearch& search) {
  const std::vector<std::pair<int, double>>& predicted = cell.predicted;
  const auto shortest = std::min_element(predicted.begin(), predicted.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
  const int step = spec.amplitudes == AmplitudeClass::kUnityMagnitude ? 2 : 1;
  // The trust check uses counts every corner has (one missing at a corner may be infeasible
  // there and over-optimistic here).
  double predicted_shortest = INFINITY;
  for (const auto& [n, d] : predicted) {
    const int count = n;  // clang 14 cannot capture a structured binding in a lambda
    if (std::all_of(cell.corners.begin(), cell.corners.end(), [&](const MapCell::Corner& k) { return k.point.find(count) != nullptr; }))
      predicted_shortest = std::min(predicted_shortest, d);
  }
  if (!std::isfinite(predicted_shortest)) predicted_shortest = shortest->second;
  search.add(shortest->first, search.solve_count(shortest->first));
  // Growing pays only where the counts still gain: the map's top count is more than the threshold
  // shorter than the count below it (else the multi-start's stepwise rule stops below the top,
  // and a grown count can only change the choice by gaining more than the threshold in one step).
  // Measured: without this test the grown polishes were a fifth of SI-ZO's evaluations, and half
  // of its median time (many end on a zero-amplitude impulse appended to the top, certified at
  // the top's duration plus the appended gap); with it, 0 of 306 grid points get longer than the
  // multi-start (docs/performance.md, issue 12, fifth pass).
  const int stored_top = predicted.back().first;
  const double below_top = cell.predicted_of(stored_top - step);
  const bool growing_pays =
      !std::isfinite(below_top) || (below_top - cell.predicted_of(stored_top)) / below_top > spec.improvement_threshold;
  std::vector<std::pair<int, Attempt>>& solved = search.solved();
  if (!solved.empty() && shortest->first == stored_top && growing_pays) {
    for (int extra = 0; extra < 2; ++extra) {
      const Attempt& top = solved.back().second;
      const int n = solved.back().first + step;
      if (n > spec.max_impulses || !(top.objective <= search.shortest_solved())) break;
      std::optional<Attempt> a = search.grow(n, top.impulses);
      if (!a || !(a->objective < top.objective)) break;
      search.add(n, std::move(a));
    }
  }
  if (solved.empty()) {  // the predicted shortest count did not certify: every stored count
    for (const auto& [n, d] : predicted)
      if (n != shortest->first) search.add(n, search.solve_count(n));
  } else {  // fewest first
    for (const auto& [n, d] : predicted) {
      if (n >= shortest->first) break;
      // A corner's own choice is polished whatever its prediction: a count feasible at some
      // corners only (2 impulses beyond the ZV's insensitivity) is mispredicted by the mean.
      const int count = n;  // clang 14 cannot capture a structured binding in a lambda
      const bool corner_choice = std::any_of(cell.corners.begin(), cell.corners.end(),
                                             [&](const MapCell::Corner& k) { return k.point.chosen_n == count; });
      if (!corner_choice && d > search.shortest_solved() / (1 - spec.improvement_threshold) * (1 + kCountSlack)) continue;
      search.add(n, search.solve_count(n));
      // The fewest impulses within the threshold of the shortest: the larger counts cannot be
      // chosen. Measured against the map's prediction too, when the shortest count's polish
      // landed above it (off its branch): then the next counts are polished as well.
      const double reference = std::min(search.shortest_solved(), shortest->second * (1 + kBranchSlack));
      const auto it = std::find_if(solved.begin(), solved.end(), [&](const auto& s) { return s.first == count; });
      if (it != solved.end() && (it->second.objective - reference) / it->second.objective <= spec.improvement_threshold)
        break;
    }
  }
  return predicted_shortest;
}

}  // namespace

std::optional<DesignResult> from_map(const Context& ctx, Counters& counters, Clock::time_point start_time, bool& trusted) {
  trusted = true;
  const DesignSpec& spec = ctx.spec;
  if (!map_defaults(spec)) return std::nullopt;
  const VibrationConstraint& c = spec.constraints.front();
  if (c.damping_range) return std::nullopt;
  if (std::abs(ctx.tau_ref - c.mode.period()) > 1e-12 * c.mode.period()) return std::nullopt;
  if (c.kind == VibrationConstraint::Kind::kZeroVibration) return zv_zo_from_fit(ctx, counters, start_time);

  const std::optional<MapCell> cell = locate_cell(ctx);
  if (!cell) return std::nullopt;
  MapSearch search(ctx, counters, *cell);
  double predicted_shortest = INFINITY;
  if (spec.impulses) {
    if (!std::isfinite(cell->predicted_of(*spec.impulses))) return std::nullopt;
    predicted_shortest = cell->predicted_of(*spec.impulses);
    search.add(*spec.impulses, search.solve_count(*spec.impulses));
  } else {
    predicted_shortest = search_automatic(spec, *cell, search);
  }
  std::vector<std::pair<int, Attempt>>& solved = search.solved();
  if (solved.empty()) {  // Step 5, nothing certified from the corners: the ring, predicted shortest count first
    std::vector<std::pair<int, double>> order = cell->predicted;
    if (spec.impulses) order = {{*spec.impulses, cell->predicted_of(*spec.impulses)}};
    std::sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
    for (const auto& [n, d] : order) {
      search.add(n, search.ring_polish(n, d * (1 + kBranchSlack)));
      if (!solved.empty()) break;
    }
  }
  if (solved.empty()) return std::nullopt;
  // Step 6, automatic n over the polished counts: the fewest impulses whose duration is within the
  // improvement threshold of the shortest, (d_n - d_min) / d_n <= threshold. Given the same
  // shaper per count this is never longer than the multi-start's stepwise rule (go to n + 1 while
  // the gain exceeds the threshold): every count below the stepwise choice n_s is longer than
  // d_{n_s} / (1 - threshold) >= d_min / (1 - threshold), so this picks n_s or a shorter shaper.
  double shortest = INFINITY;
  for (const auto& [n, a] : solved) shortest = std::min(shortest, a.objective);
  std::size_t pick = 0;
  while ((solved[pick].second.objective - shortest) / solved[pick].second.objective > spec.improvement_threshold) ++pick;
  std::vector<ImpulseCountRow> table;
  for (const auto& [n, a] : solved) table.push_back(row(ctx, n, a));
  const double limit = spec.impulses ? predicted_shortest * (1 + kTrustSlack)
                                         : predicted_shortest / (1 - spec.improvement_threshold) * (1 + kTrustSlack);
  trusted = solved[pick].second.objective <= limit;
  if (!trusted) {
    // Well above the prediction: the branch was lost inside the cell; the grid points around it.
    const int n = solved[pick].first;
    std::optional<Attempt> a = search.ring_polish(n, limit);
    if (a && a->objective < solved[pick].second.objective) solved[pick].second = std::move(*a), table[pick] = row(ctx, n, solved[pick].second);
    trusted = solved[pick].second.objective <= limit;
  }
  return finish(ctx, solved[pick].second, counters, seconds_since(start_time), std::move(table), "map");
}

std::optional<std::vector<Impulse>> polish_start(const DesignSpec& spec, const std::vector<Impulse>& start) {
  validate(spec);
  const Context ctx = make_context(spec);
  Counters counters;
  Problem problem = make_problem(ctx, static_cast<int>(start.size()));
  if (problem.equality_count() > problem.dimension()) return std::nullopt;
  // Offline, so the generous limits (the map data was generated with these).
  std::optional<Attempt> a = polish(ctx, problem, start, counters, StartLimits{.evaluations = 1000, .rounds = 15});
  if (!a) return std::nullopt;
  return a->impulses;
}

}  // namespace inshape::design_detail
