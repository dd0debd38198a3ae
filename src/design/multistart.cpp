// The designer's multi-start (designer_detail.hpp): many deterministic SLSQP starts per impulse
// count, over the counts (automatic n) or at the count given, bounded in time.

#include <algorithm>
#include <chrono>
#include <limits>

#include <fmt/format.h>

#include "design/designer_detail.hpp"
#include "inshape/error.hpp"

namespace inshape::design_detail {

namespace {

struct FixedResult {
  std::optional<Attempt> best;      // certified
  std::optional<Attempt> closest;   // smallest violation, when nothing certified
};

// A given impulse count's search is bounded in time (issue 27: si-zo with n=30 ran for minutes, its
// cost grows as about n^4). After each start the time the whole count would take is projected from
// the starts done, and one start past twice its share stops it at once; past the bound the design
// stops with the time it would take (a DesignError) instead of running on unseen.
constexpr double kFixedCountBudgetS = 30.0;

std::string human_seconds(double s) {
  if (s < 120) return fmt::format("{:.0f} s", s);
  if (s < 7200) return fmt::format("{:.0f} min", s / 60);
  return fmt::format("{:.1f} h", s / 3600);
}

// `bounded`: a count the caller gave (the time bound above applies); the automatic search's counts
// are bounded by its largest count instead (15 for the named designs).
FixedResult solve_fixed(const Context& ctx, int n, const std::vector<Impulse>* previous, int starts, Counters& counters,
                        bool bounded = false) {
  const auto began = std::chrono::steady_clock::now();
  Problem problem = make_problem(ctx, n);
  Random random(ctx.spec.seed * 0x9E3779B97F4A7C15ULL + static_cast<std::uint64_t>(n));
  DesignSpec local = ctx.spec;
  local.starts = starts;
  const Context local_ctx{local, ctx.tau_ref, ctx.longest_period, ctx.initial_samples};
  FixedResult result;
  // More equations than unknowns: generically infeasible (and SLSQP refuses the problem).
  if (problem.equality_count() > problem.dimension()) return result;
  std::vector<std::vector<double>> points = starting_points(local_ctx, problem, previous, random);
  int done = 0;
  // The bound is for the default 24 starts and grows with more (a thorough search of 240 starts may
  // take ten times as long). One start may take twice its share: a start past that means the count
  // would take at least twice the bound, and it is stopped there rather than finished first
  // (si-zo, n=30: one start took 13 s).
  const double default_starts = DesignSpec{}.starts;
  const double budget = kFixedCountBudgetS * std::max(1.0, static_cast<double>(points.size()) / default_starts);
  const double per_start = 2.0 * kFixedCountBudgetS / default_starts;
  for (std::vector<double>& x : points) {
    std::optional<std::chrono::steady_clock::time_point> deadline;
    if (bounded)
      deadline = std::chrono::steady_clock::now() +
                 std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(per_start));
    Attempt a = run_start(ctx, problem, std::move(x), counters, {}, deadline);
    ++done;
    if (ctx.spec.progress) ctx.spec.progress({n, done, static_cast<int>(points.size())});
    const double spent = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
    if (a.timed_out)
      throw DesignError(fmt::format(
          "design: {} impulses would take more than {} (start {} of {} ran past {:.1f} s; the search for a given "
          "count is bounded at {:.0f} s): give fewer impulses (the cost grows as about n^4) or leave n automatic",
          n, human_seconds(per_start * static_cast<double>(points.size())), done, points.size(), per_start, budget));
    const double projected = spent / done * static_cast<double>(points.size());
    if (bounded && done < static_cast<int>(points.size()) && projected > budget)
      throw DesignError(fmt::format(
          "design: {} impulses would take about {} ({} of {} starts took {:.1f} s; the search for a given count "
          "is bounded at {:.0f} s): give fewer impulses (the cost grows as about n^4) or leave n automatic",
          n, human_seconds(projected), done, points.size(), spent, budget));
    if (a.impulses.empty()) continue;
    if (a.certificate.violation <= 1.0) {
      if (!result.best || a.objective < result.best->objective - 1e-12) result.best = std::move(a);
    } else if (!result.closest || a.certificate.violation < result.closest->certificate.violation) {
      result.closest = std::move(a);
    }
  }
  return result;
}

std::string describe(const DesignSpec& spec) {
  std::string s = fmt::format("{} amplitudes", to_string(spec.amplitudes));
  for (const VibrationConstraint& c : spec.constraints) {
    if (c.kind == VibrationConstraint::Kind::kZeroVibration)
      s += fmt::format(", V = 0 at {:.6g} Hz (zeta {}{})", c.mode.frequency_hz(), c.mode.damping(),
                       c.derivatives ? fmt::format(", {} derivatives", c.derivatives) : "");
    else
      s += fmt::format(", V <= {} over [{:.6g}, {:.6g}] Hz (I = {:.4g})", c.vtol, c.band_lo_hz, c.band_hi_hz,
                       (c.band_hi_hz - c.band_lo_hz) / c.mode.frequency_hz());
  }
  if (spec.overtravel == OvertravelConstraint::kZero) s += ", xbar+ = 0";
  if (spec.overtravel == OvertravelConstraint::kAtMost) s += fmt::format(", xbar+ <= {}", spec.max_overtravel);
  return s;
}

}  // namespace

DesignResult multistart(const DesignSpec& spec, std::vector<design_detail::CountSolution>* per_count,
                        Clock::time_point start_time, Counters counters) {
  const Context ctx = make_context(spec);
  const double tau_ref = ctx.tau_ref;
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - start_time).count(); };
  auto keep = [&](int n, const Attempt& a) {
    if (per_count) per_count->push_back({n, a.impulses});
  };
  const bool alternating = spec.amplitudes == AmplitudeClass::kUnityMagnitude || spec.amplitudes == AmplitudeClass::kSpecifiedNegative;
  const int step = alternating ? 2 : 1;
  int n_min = spec.overtravel == OvertravelConstraint::kZero ? 3 : (alternating ? 3 : 2);

  if (spec.impulses) {
    const int fixed = *spec.impulses;
    FixedResult r = solve_fixed(ctx, fixed, nullptr, spec.starts, counters, true);
    if (r.best) {
      keep(fixed, *r.best);
      return finish(ctx, *r.best, counters, elapsed(), {{fixed, true, r.best->impulses.back().time * tau_ref}},
                    "multistart");
    }
    // Hint: the smallest larger n that works, with a lighter search.
    std::string hint;
    const std::vector<Impulse>* prev = nullptr;
    for (int n = fixed + step; n <= std::min(fixed + 4 * step, 40); n += step) {
      FixedResult probe;
      try {
        probe = solve_fixed(ctx, n, prev, std::max(4, spec.starts / 2), counters, true);
      } catch (const DesignError&) {
        break;  // the next count is beyond the time bound: no hint
      }
      if (probe.best) {
        hint = fmt::format("; needs at least {} impulses", n);
        break;
      }
    }
    throw DesignError(fmt::format(
        "design: no certified {}-impulse shaper for {} after {} starts{}{}", fixed, describe(spec),
        spec.starts,
        r.closest ? fmt::format(" (closest: {} violated by {:.3g}x its tolerance)", r.closest->certificate.worst,
                                r.closest->certificate.violation)
                  : "",
        hint));
  }

  std::vector<ImpulseCountRow> table;
  std::optional<Attempt> best, previous;
  std::optional<Attempt> closest;
  for (int n = n_min; n <= spec.max_impulses; n += step) {
    FixedResult r = solve_fixed(ctx, n, previous ? &previous->impulses : nullptr, spec.starts, counters);
    if (!r.best) {
      table.push_back({n, false, std::numeric_limits<double>::quiet_NaN()});
      if (r.closest && (!closest || r.closest->certificate.violation < closest->certificate.violation)) closest = r.closest;
      if (best) break;
      continue;
    }
    table.push_back({n, true, r.best->impulses.back().time * tau_ref});
    keep(n, *r.best);
    previous = r.best;
    if (best) {
      const double gain = (best->objective - r.best->objective) / best->objective;
      if (gain > spec.improvement_threshold) best = r.best;
      else break;
    } else {
      best = r.best;
    }
  }
  if (!best)
    throw DesignError(fmt::format("design: no certified shaper with up to {} impulses for {}{}", spec.max_impulses,
                                  describe(spec),
                                  closest ? fmt::format(" (closest: {} violated by {:.3g}x its tolerance)",
                                                        closest->certificate.worst, closest->certificate.violation)
                                          : ""));
  return finish(ctx, *best, counters, elapsed(), std::move(table), "multistart");
}

DesignResult design_multistart(const DesignSpec& spec, std::vector<CountSolution>* per_count) {
  validate(spec);
  if (const auto m = merge_duplicates(spec)) return expand(design_multistart(m->spec, per_count), *m, spec);
  return multistart(spec, per_count, Clock::now(), {});
}

}  // namespace inshape::design_detail
