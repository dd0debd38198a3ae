// The maneuver campaign (issue 21): random sequences of what an operator does -- accelerate, hold,
// slow to creep, creep, stop, pause, re-engage, reverse, tap, chatter, E-stop; stepped and ramped,
// quantized or not -- over random modes, sample periods, shaper pairs and both directions, through
// the default (balanced) dual filter. Asserted for every sequence: the maneuver invariant
// (tests/maneuvers.hpp: no output against a held command, the stop return bounded by the ZO
// shaper's own factor of the speed the fall started from, no move ending behind its start), the
// output exactly 0 at rest, the predicted stop exact at random instants, the residual vibration
// no more than the digitized shapers' own, and the filter's settled() claim (the output equals the
// command while it holds). Printed: the campaign's statistics and the distance deadband chatter
// travels (issue 21 item 2). INSHAPE_MANEUVERS sets the count (CI: 1e5; `make soak`: 1e7),
// INSHAPE_MANEUVERS_THREADS the threads (default: every core); the results do not depend on the
// thread count (sequence i draws from its own stream, maneuvers::stream_seed(seed, i)). Debugging
// aids: INSHAPE_MANEUVERS_FIRST=i starts the campaign at sequence i (with INSHAPE_MANEUVERS=1: that
// sequence alone), INSHAPE_MANEUVERS_TRACE=i prints sequence i's command, output and position,
// INSHAPE_MANEUVERS_RULE3 prints every sequence that breaks rule 3.
#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "inshape/families.hpp"
#include "inshape/filter.hpp"
#include "inshape/named_designs.hpp"
#include "maneuvers.hpp"

using inshape::traces::residual_swing;

using namespace inshape;

namespace {

const char* const kPairNames[] = {"zv/zv-zo", "zvd/zv-zo", "ei/si-zo", "zv/si-zo"};
constexpr std::size_t kPairKinds = 4;

struct Pair {
  Mode mode;
  std::size_t kind;  // index into kPairNames
  std::string name;
  Shaper accel, decel;
};

// A fixed set of modes (cable lengths 2-20 m) x shaper pairs, designed once.
const std::vector<Pair>& pairs() {
  static const std::vector<Pair> all = [] {
    std::vector<Pair> p;
    for (double length : {2.0, 3.5, 5.0, 8.0, 12.0, 20.0}) {
      const Mode m = Mode::from_cable_length(length);
      const Shaper si_zo = design_si_zo(m, 0.1).shaper;
      p.push_back({m, 0, kPairNames[0], zv(m), zv_zo(m)});
      p.push_back({m, 1, kPairNames[1], zvd(m), zv_zo(m)});
      p.push_back({m, 2, kPairNames[2], ei(m), si_zo});
      p.push_back({m, 3, kPairNames[3], zv(m), si_zo});
    }
    return p;
  }();
  return all;
}

constexpr double kPeriods[] = {0.005, 0.01, 0.02};
constexpr std::size_t kPeriodCount = 3;

// The residual of a digitized shaper's unit step at the mode (what the filter can at best leave).
double own_residual(const DigitalShaper& d, const Mode& m, double ts) {
  std::vector<double> y(d.max_delay() + 1, 0.0);
  for (std::size_t n = 0; n < y.size(); ++n)
    for (std::size_t j = 0; j < d.taps(); ++j) y[n] += d.delay(j) <= n ? d.amplitude(j) : 0.0;
  return residual_swing(y, m, ts);
}

// What a sequence's pair and period fix, computed once per (pair, period) instead of per sequence.
struct Case {
  const Pair* pair = nullptr;
  double ts = 0.0;
  FilterConfig config;
  std::size_t capacity = 0;
  double rho = 0.0;   // the ZO shaper's return factor (max partial sum - 1), rule 2
  double own = 0.0;   // max of the two digitized shapers' own residuals
  maneuvers::Residual residual;
};

const std::vector<Case>& cases() {
  static const std::vector<Case> all = [] {
    std::vector<Case> c;
    for (const Pair& p : pairs())
      for (double ts : kPeriods) {
        FilterConfig cfg;
        cfg.sample_period = ts;
        cfg.mode = p.mode;
        cfg.accel_shaper = p.accel;
        cfg.decel_shaper = p.decel;
        cfg.predict = false;
        const OperatorFilter f(cfg);
        const DigitalShaper da = DigitalShaper::from(p.accel, ts, p.mode), dd = DigitalShaper::from(p.decel, ts, p.mode);
        c.push_back({&p, ts, cfg, f.capacity_samples(), dd.max_partial_sum() - 1.0,
                     std::max(own_residual(da, p.mode, ts), own_residual(dd, p.mode, ts)),
                     maneuvers::Residual(p.mode, ts)});
      }
    return c;
  }();
  return all;
}

// Under AddressSanitizer (make sanitize) a sequence costs ~10x: a smaller campaign there.
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define INSHAPE_UNDER_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define INSHAPE_UNDER_ASAN 1
#endif
std::size_t campaign_size() {
  const char* e = std::getenv("INSHAPE_MANEUVERS");
#ifdef INSHAPE_UNDER_ASAN
  const std::size_t fallback = 2000;
#else
  const std::size_t fallback = 100000;
#endif
  return e ? static_cast<std::size_t>(std::atof(e)) : fallback;
}

// The debugging aids (a dump of the first offending sequence, the first holds printed) mean "the
// first in sequence order": they run the campaign on one thread.
bool debugging() { return std::getenv("INSHAPE_MANEUVERS_DUMP") || std::getenv("INSHAPE_MANEUVERS_HOLDS"); }

std::size_t thread_count(std::size_t count) {
  if (debugging()) return 1;
  std::size_t n = std::thread::hardware_concurrency();
  if (const char* e = std::getenv("INSHAPE_MANEUVERS_THREADS")) n = static_cast<std::size_t>(std::atoi(e));
  return std::clamp<std::size_t>(n, 1, std::max<std::size_t>(1, count / 64));
}

void dump(const Pair& p, double ts, std::size_t at, const std::vector<double>& u) {
  FILE* fp = std::fopen(std::getenv("INSHAPE_MANEUVERS_DUMP"), "w");
  if (!fp) return;
  std::fprintf(fp, "%s %.17g %.17g %zu\n", p.name.c_str(), p.mode.frequency_hz(), ts, at);
  for (double c : u) std::fprintf(fp, "%.17g\n", c);
  std::fclose(fp);
}

// The checks that fail the test, each reported (the first few, in sequence order) with its sequence.
enum Check { kPrediction, kInvariant, kAtRest, kResidual, kSettled, kProbeSettled, kFastResidual, kChatter, kChecks };
const char* const kCheckNames[] = {"predicted stop", "invariant (rules 1-3)", "not at rest", "residual bound",
                                   "settled() claim", "probe settled", "fast residual", "chatter distance two ways"};
constexpr std::size_t kShown = 8;

struct Failure {
  std::size_t sequence;
  std::string message;
};

// One thread's tallies; merged (sums, maxima, concatenations: independent of the thread count).
struct Tally {
  double worst = 0.0, worst_stop = 0.0, worst_residual = 0.0, worst_fast = 0.0;
  std::size_t held_at_zero = 0, held_moving = 0, predictions = 0, estimates = 0, held_sequences = 0;
  std::size_t broken[4] = {0, 0, 0, 0}, verified_probes = 0, fast_checked = 0;
  std::vector<double> held_residuals;
  std::vector<maneuvers::ChatterDistance> chatter[kPairKinds];  // every chatter action from rest, released
  std::size_t chatter_actions[kPairKinds] = {0, 0, 0, 0}, chatter_from_rest[kPairKinds] = {0, 0, 0, 0};
  std::size_t chatter_rest_to_rest = 0;  // of those, the run's own rest (the copy's result checked against it)
  std::size_t failed[kChecks] = {};
  bool dumped = false;  // INSHAPE_MANEUVERS_DUMP (one thread): the first large violation written
  std::vector<Failure> failures[kChecks];  // the first kShown of each, in this thread's (increasing) order

  void fail(Check c, std::size_t i, const std::string& message) {
    if (failed[c]++ < kShown) failures[c].push_back({i, message});
  }
  void merge(const Tally& t) {
    worst = std::max(worst, t.worst);
    worst_stop = std::max(worst_stop, t.worst_stop);
    worst_residual = std::max(worst_residual, t.worst_residual);
    worst_fast = std::max(worst_fast, t.worst_fast);
    held_at_zero += t.held_at_zero, held_moving += t.held_moving, predictions += t.predictions;
    estimates += t.estimates, held_sequences += t.held_sequences, verified_probes += t.verified_probes;
    fast_checked += t.fast_checked;
    for (int k = 0; k < 4; ++k) broken[k] += t.broken[k];
    held_residuals.insert(held_residuals.end(), t.held_residuals.begin(), t.held_residuals.end());
    for (std::size_t k = 0; k < kPairKinds; ++k) {
      chatter[k].insert(chatter[k].end(), t.chatter[k].begin(), t.chatter[k].end());
      chatter_actions[k] += t.chatter_actions[k];
      chatter_from_rest[k] += t.chatter_from_rest[k];
    }
    chatter_rest_to_rest += t.chatter_rest_to_rest;
    for (std::size_t c = 0; c < kChecks; ++c) {
      failed[c] += t.failed[c];
      failures[c].insert(failures[c].end(), t.failures[c].begin(), t.failures[c].end());
      std::sort(failures[c].begin(), failures[c].end(),
                [](const Failure& a, const Failure& b) { return a.sequence < b.sequence; });
      if (failures[c].size() > kShown) failures[c].resize(kShown);
    }
  }
};

// A thread's buffers, reused from sequence to sequence.
struct Buffers {
  maneuvers::Sequence q;
  std::vector<double> y, x;
  std::vector<unsigned char> settled;
  std::vector<maneuvers::ChatterDistance> rested;                  // the run's own rest-to-rest chatter
  std::vector<std::optional<maneuvers::ChatterDistance>> released;  // per chatter action, released
};

// Every Nth sequence runs its probes' releases the full 2 x capacity + 4 samples (checking that
// nothing moves after the copy reported settled) and its residuals both ways.
constexpr std::size_t kVerifyEvery = 16;

std::string where(std::size_t i, const Case& c) {
  std::ostringstream s;
  s << "sequence " << i << " (" << c.pair->name << ", " << c.pair->mode.frequency_hz() << " Hz, Ts " << c.ts << ")";
  return s.str();
}

void run_sequence(std::size_t i, Tally& t, Buffers& b) {
  inshape_test::Random r(maneuvers::stream_seed(2026, i));
  const std::size_t pair_index = static_cast<std::size_t>(r.integer(0, static_cast<int>(pairs().size()) - 1));
  const std::size_t period_index = static_cast<std::size_t>(r.integer(0, static_cast<int>(kPeriodCount) - 1));
  const Case& c = cases()[pair_index * kPeriodCount + period_index];
  const Pair& p = *c.pair;
  const double ts = c.ts;
  const std::size_t cap = c.capacity;
  OperatorFilter f(c.config);
  maneuvers::Sequence& q = b.q;
  maneuvers::generate(r, ts, 2 * cap + 4, q);
  const std::size_t n = q.u.size();
  std::vector<double>& y = b.y;
  std::vector<double>& x = b.x;
  y.resize(n), x.resize(n), b.settled.resize(n);
  // Release at a few random instants: the copy's rest position is the prediction, to 1e-9.
  const std::size_t probes[3] = {static_cast<std::size_t>(r.integer(0, static_cast<int>(n) - 1)),
                                 static_cast<std::size_t>(r.integer(0, static_cast<int>(n) - 1)),
                                 static_cast<std::size_t>(r.integer(0, static_cast<int>(n) - 1))};
  const bool verify = i % kVerifyEvery == 0;
  b.released.assign(q.chatter.size(), std::nullopt);
  std::size_t next_chatter = 0;
  FilterOutput o;
  bool held = false, claim = false;
  double variation = 0.0, prev = 0.0, claim_command = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    f.update(q.u[k], o);
    y[k] = o.velocity;
    x[k] = o.position;
    b.settled[k] = f.settled();
    variation += std::abs(q.u[k] - prev);
    prev = q.u[k];
    // A chatter action's closing 0 (issue 21 item 2): from rest, released there (a copy).
    for (; next_chatter < q.chatter.size() && q.chatter[next_chatter].end - 1 == k; ++next_chatter)
      if (maneuvers::from_rest(q.chatter[next_chatter], b.settled)) {
        ++t.chatter_from_rest[p.kind];
        b.released[next_chatter] = maneuvers::chatter_released(q, next_chatter, y, x, f, 2 * cap + 4, ts);
        if (b.released[next_chatter]) t.chatter[p.kind].push_back(*b.released[next_chatter]);
      }
    // settled(): the output is exactly the command, and stays so while the command holds (the
    // releases stop there, and the chatter distances are measured there).
    if (claim && q.u[k] != claim_command) claim = false;
    if (f.settled()) claim = true, claim_command = q.u[k];
    if (claim && o.velocity != q.u[k]) {
      std::ostringstream s;
      s << where(i, c) << ": settled, but the output " << o.velocity << " is not the command " << q.u[k]
        << " at sample " << k << "; " << q.log;
      t.fail(kSettled, i, s.str());
      claim = false;
    }
    if (has(o.status, Status::kDirectionHeld)) {
      if (!held) ++(q.u[k] == 0.0 ? t.held_at_zero : t.held_moving);
      if (!held && q.u[k] != 0.0 && t.held_moving == 1 && std::getenv("INSHAPE_MANEUVERS_DUMP")) dump(p, ts, k, q.u);
      if (!held && q.u[k] != 0.0 && t.held_moving <= 6 && std::getenv("INSHAPE_MANEUVERS_HOLDS"))
        std::printf("hold at %zu (u %.4f, ideal %.4f) %s %.4g Hz Ts %g: %s\n", k, q.u[k], o.ideal_velocity,
                    p.name.c_str(), p.mode.frequency_hz(), ts, q.log.c_str());
      held = true;
    }
    if (k == probes[0] || k == probes[1] || k == probes[2]) {
      OperatorFilter released = f;
      const double predicted = released.predicted_stop();
      if (has(released.prediction_status(), Status::kPredictionEstimate)) {
        ++t.estimates;
        continue;
      }
      // The release runs until the copy reports settled (its output 0 from then on, so its
      // position final), at most 2 x capacity + 4 samples.
      FilterOutput z;
      const std::size_t full = 2 * cap + 4;
      std::size_t m = 0;
      do released.update(0.0, z), ++m;  // (the copy's settled() is the original's until it updates)
      while (m < full && !released.settled());
      if (!released.settled()) {
        t.fail(kProbeSettled, i, where(i, c) + ": a release at sample " + std::to_string(k) + " not settled after " +
                                     std::to_string(full) + " samples; " + q.log);
      } else if (verify) {  // the rest of the old fixed length: nothing moves
        const double at_settle = z.position;
        bool moved = false;
        for (; m < full; ++m) released.update(0.0, z), moved = moved || z.velocity != 0.0 || z.position != at_settle;
        ++t.verified_probes;
        if (moved)
          t.fail(kProbeSettled, i, where(i, c) + ": a release at sample " + std::to_string(k) +
                                       " moved after it reported settled; " + q.log);
      }
      const double err = std::abs(z.position - predicted) / std::max(1.0, std::abs(predicted));
      t.worst_stop = std::max(t.worst_stop, err);
      if (err >= 1e-9 && std::getenv("INSHAPE_MANEUVERS_DUMP")) dump(p, ts, k, q.u);
      if (!(err < 1e-9)) {
        std::ostringstream s;
        s << where(i, c) << ", released at sample " << k << ": predicted " << predicted << ", stopped at "
          << z.position << "; " << q.log;
        t.fail(kPrediction, i, s.str());
      }
      ++t.predictions;
    }
  }
  const maneuvers::Violation v = maneuvers::check(q.u, y, x, b.settled, cap, c.rho);
  if (const char* e = std::getenv("INSHAPE_MANEUVERS_TRACE"); e && std::strtoull(e, nullptr, 10) == i) {
    // A debugging aid: the whole sequence (command, output, position) on stdout.
    std::printf("trace %s cap %zu rho %.6g worst %.6g at %zu kind %d\n", where(i, c).c_str(), cap, c.rho, v.worst,
                v.at, v.kind);
    for (std::size_t k = 0; k < n; ++k) std::printf("T %zu %.17g %.17g %.17g\n", k, q.u[k], y[k], x[k]);
  }
  t.worst = std::max(t.worst, v.worst);
  if (v.worst > 1e-9) ++t.broken[v.kind];
  if (v.worst > 1e-9 && v.kind == 3 && std::getenv("INSHAPE_MANEUVERS_RULE3"))
    std::printf("rule 3: %s, %.3g x the top speed at sample %zu; %s\n", where(i, c).c_str(), v.worst, v.at, q.log.c_str());
  if (v.worst > 0.3 && !t.dumped && std::getenv("INSHAPE_MANEUVERS_DUMP")) t.dumped = true, dump(p, ts, v.at, q.u);
  if (v.worst > 1e-9) {
    std::ostringstream s;
    s << where(i, c) << ": rule " << v.kind << " broken by " << v.worst << " x the top speed at sample " << v.at
      << " (u " << q.u[v.at] << ", y " << y[v.at] << "); " << q.log;
    t.fail(kInvariant, i, s.str());
  }
  if (y.back() != 0.0) t.fail(kAtRest, i, where(i, c) + ": not exactly at rest; " + q.log);
  // Deadband chatter's travelled distance (issue 21 item 2): measured, not asserted yet.
  t.chatter_actions[p.kind] += q.chatter.size();
  b.rested.clear();
  maneuvers::chatter_distances(q, y, x, b.settled, ts, b.rested);
  for (const maneuvers::ChatterDistance& d : b.rested) {
    ++t.chatter_rest_to_rest;
    const auto& rel = b.released[d.action];
    if (!rel || rel->fraction != d.fraction || rel->reverse != d.reverse) {
      std::ostringstream s;
      s << where(i, c) << ": chatter action " << d.action << " travelled " << d.fraction << " (reverse " << d.reverse
        << ") to the run's rest, " << (rel ? rel->fraction : std::nan("")) << " (" << (rel ? rel->reverse : std::nan(""))
        << ") released; " << q.log;
      t.fail(kChatter, i, s.str());
    }
  }
  // The fast residual against residual_swing's direct sum, on a subsample.
  const double res = c.residual(y), unshaped = held || verify ? c.residual(q.u) : 0.0;
  if (verify) {
    const double slow = residual_swing(y, p.mode, ts), slow_u = residual_swing(q.u, p.mode, ts);
    const double diff = std::max(std::abs(res - slow), std::abs(unshaped - slow_u)) / std::max(variation, 1e-300);
    t.worst_fast = std::max(t.worst_fast, diff);
    ++t.fast_checked;
    if (!(diff <= c.residual.tolerance(n))) {
      std::ostringstream s;
      s << where(i, c) << ": residual " << res << " (" << unshaped << " unshaped), residual_swing " << slow << " ("
        << slow_u << ")";
      t.fail(kFastResidual, i, s.str());
    }
  }
  // Every part of every change went through a zero-vibration shaper: the residual is at most the
  // digitized shapers' own per unit of what the shapers received. A change delta is split in two
  // parts, x and delta - x, with x within [min(0, delta) - |delta|, max(0, delta) + |delta|] (the
  // guard's distance-neutral pair beyond the split's own range, src/core/step/step_guard.h), so
  // the parts add up to at most 3 |delta|. (A stop's rule-3 pair may go further, up to the move's
  // own acceleration less the fall, src/core/step/step_split.h isf_fall_back; none of the 1e5 needs
  // one.)
  // A held sample is shaped (isf_hold_pulse) only as far as its pulse's later taps stay within pmax
  // x the command: the rest of the hold is unshaped, so held sequences are measured against the
  // unshaped command's own residual instead of the bound.
  if (held) {
    ++t.held_sequences;
    t.held_residuals.push_back(res / std::max(unshaped, 1e-3 * variation));
    return;
  }
  const double bound = 3.0 * c.own * variation;
  t.worst_residual = std::max(t.worst_residual, res / std::max(variation, 1e-12));
  if (!(res <= bound + 1e-12 * variation)) {
    std::ostringstream s;
    s << where(i, c) << ": residual " << res << " > " << bound << "; " << q.log;
    t.fail(kResidual, i, s.str());
  }
}

double percentile(const std::vector<double>& sorted, double p) {
  return sorted[std::min(sorted.size() - 1, static_cast<std::size_t>(p * static_cast<double>(sorted.size())))];
}

}  // namespace

TEST(Maneuvers, TheFastResidualIsResidualSwing) {
  // Two ways to one sum: the blocked phasors (maneuvers::Residual) and the direct exponentials.
  inshape_test::Random r(7);
  double worst = 0.0;  // the largest difference, in units of the tolerance
  for (int trial = 0; trial < 200; ++trial) {
    const Mode m(r.log_uniform(0.05, 5.0), trial % 2 ? r.uniform(0.0, 0.2) : 0.0);
    const double ts = r.uniform(0.001, 0.05);
    std::vector<double> y(static_cast<std::size_t>(r.integer(1, 5000)));
    double v = 0.0, variation = 0.0;
    for (double& s : y) {
      if (r.integer(0, 9) == 0) variation += std::abs(r.uniform(-1, 1) - v), v = r.uniform(-1, 1);
      s = v;
    }
    variation += std::abs(v);
    const maneuvers::Residual fast(m, ts);
    const double slow = residual_swing(y, m, ts);
    EXPECT_LE(std::abs(fast(y) - slow), fast.tolerance(y.size()) * variation)
        << "trial " << trial << ": " << fast(y) << " vs " << slow;
    worst = std::max(worst, std::abs(fast(y) - slow) / (fast.tolerance(y.size()) * variation));
  }
  std::printf("fast residual - residual_swing: worst %.3g x the tolerance\n", worst);
  EXPECT_EQ(maneuvers::Residual(Mode(1.0, 0.0), 0.01)(std::vector<double>(100, 0.0)), 0.0);
}

TEST(Maneuvers, TheInvariantHoldsOnRandomOperatorSequences) {
  const std::size_t count = campaign_size();
  // INSHAPE_MANEUVERS_FIRST: start at that sequence (a debugging aid: one sequence's trace).
  const char* from = std::getenv("INSHAPE_MANEUVERS_FIRST");
  const std::size_t first = from ? std::strtoull(from, nullptr, 10) : 0;
  const std::size_t threads = thread_count(count);
  cases();  // designed once, before the threads start
  std::vector<Tally> tallies(threads);
  std::atomic<std::size_t> next{0};
  constexpr std::size_t kChunk = 64;
  auto work = [&](Tally& t) {
    Buffers b;
    for (std::size_t start; (start = next.fetch_add(kChunk)) < count;)
      for (std::size_t i = start; i < std::min(count, start + kChunk); ++i) run_sequence(first + i, t, b);
  };
  std::vector<std::thread> pool;
  for (std::size_t k = 1; k < threads; ++k) pool.emplace_back(work, std::ref(tallies[k]));
  work(tallies[0]);
  for (std::thread& th : pool) th.join();
  Tally t;
  for (const Tally& part : tallies) t.merge(part);

  for (std::size_t c = 0; c < kChecks; ++c) {
    EXPECT_EQ(t.failed[c], 0u) << kCheckNames[c] << " failed " << t.failed[c] << " times";
    for (const Failure& fl : t.failures[c]) ADD_FAILURE() << kCheckNames[c] << ": " << fl.message;
  }
  std::printf("%zu sequences on %zu threads\n", count, threads);
  std::printf("first hold with the command at 0: %zu, moving: %zu\n", t.held_at_zero, t.held_moving);
  if (!t.held_residuals.empty()) {
    std::sort(t.held_residuals.begin(), t.held_residuals.end());
    std::printf("held sequences' residual / the unshaped command's: median %.3g, 95th %.3g, worst %.3g\n",
                percentile(t.held_residuals, 0.5), percentile(t.held_residuals, 0.95), t.held_residuals.back());
  }
  // Rules 1 and 2 hold on every sequence (the hold is their last resort). Rule 3 (no move ends
  // behind its start) holds by construction: a stop returns what the move's exact account needs
  // (src/core/step/step_split.h, isf_stop_need; the guard keeps it as a floor, and the hold only
  // moves the output towards the move's side).
  EXPECT_EQ(t.broken[1] + t.broken[2], 0u) << "rule 1: " << t.broken[1] << ", rule 2: " << t.broken[2];
  EXPECT_EQ(t.broken[3], 0u) << "rule 3: " << t.broken[3];
  std::printf("rule 3 (a move ends behind its start) broken in %zu of %zu sequences\n", t.broken[3], count);
  std::printf("%zu sequences: worst invariant violation %.3g (<= 0 holds); %zu with the output held (the last "
              "resort); %zu predicted stops exact to %.3g (%zu flagged estimates; %zu releases run past settled); "
              "otherwise residual <= %.3g x the command's total variation (fast residual within %.2g of "
              "residual_swing on %zu sequences)\n",
              count, t.worst, t.held_sequences, t.predictions, t.worst_stop, t.estimates, t.verified_probes,
              t.worst_residual, t.worst_fast, t.fast_checked);
  // Issue 21 item 2 (target: deadband chatter at 2-20 changes/s travels >= 90 % of the commanded
  // distance, with no reverse): printed, not asserted yet.
  std::size_t from_rest = 0, actions = 0;
  for (std::size_t k = 0; k < kPairKinds; ++k) from_rest += t.chatter_from_rest[k], actions += t.chatter_actions[k];
  std::printf("deadband chatter from rest, released at its closing 0 (%zu of %zu chatter actions; %zu of them rest in "
              "the run itself, where the run's distance equals the copy's), travelled / commanded distance (median by "
              "changes/s):\n", from_rest, actions, t.chatter_rest_to_rest);
  for (std::size_t k = 0; k < kPairKinds; ++k) {
    const std::vector<maneuvers::ChatterDistance>& d = t.chatter[k];
    if (d.empty()) continue;
    std::vector<double> all, band[3];
    double reverse = 0.0;
    for (const auto& e : d) {
      all.push_back(e.fraction), reverse = std::max(reverse, e.reverse);
      band[e.rate < 5.0 ? 0 : (e.rate < 10.0 ? 1 : 2)].push_back(e.fraction);
    }
    std::sort(all.begin(), all.end());
    auto median = [](std::vector<double>& v) {
      if (v.empty()) return std::nan("");
      std::sort(v.begin(), v.end());
      return percentile(v, 0.5);
    };
    std::printf("  %-10s %zu actions: worst %.3f, 5th percentile %.3f, median %.3f (2-5/s %.3f, 5-10/s %.3f, "
                "10-20/s %.3f), best %.3f; worst reverse %.3f x the step\n",
                kPairNames[k], d.size(), all.front(),
                percentile(all, 0.05), percentile(all, 0.5), median(band[0]), median(band[1]), median(band[2]),
                all.back(), reverse);
  }
}

namespace {

// One sequence of (command, samples) runs through the campaign's filter for a pair (its name and cable
// length) and sample period, then checked against the invariant; returns the violation and the
// final position (to print).
struct RunResult {
  maneuvers::Violation v;
  double final_position = 0.0;
};
RunResult run_runs(const char* pair, double length, double ts, std::initializer_list<std::pair<double, int>> runs) {
  const Case* found = nullptr;
  for (const Case& c : cases())
    if (c.pair->name == pair && std::abs(c.pair->mode.frequency_hz() - Mode::from_cable_length(length).frequency_hz()) < 1e-12 &&
        c.ts == ts)
      found = &c;
  EXPECT_NE(found, nullptr) << pair << " " << length << " m, Ts " << ts;
  if (!found) return {};
  std::vector<double> u, y, x;
  std::vector<unsigned char> settled;
  for (const auto& [v, n] : runs) u.insert(u.end(), static_cast<std::size_t>(n), v);
  u.insert(u.end(), 2 * found->capacity + 4, 0.0);
  OperatorFilter f(found->config);
  FilterOutput o;
  for (double c : u) f.update(c, o), y.push_back(o.velocity), x.push_back(o.position), settled.push_back(f.settled());
  return {maneuvers::check(u, y, x, settled, found->capacity, found->rho), x.back()};
}

}  // namespace

// Campaign sequence 90317 (zv/si-zo, 20 m, 20 ms: go, E-stop, pause, go, creep chatter), simplified:
// a re-engage into a stop's return, then creep chatter, every change infeasible for the guard. Its
// last resort took the middle of the two binding sides, which sent every fall through the ZO shaper
// and every rise through the standard one (the seed's rule): the acceleration level ratcheted, the
// shaped output reached -1.66 m/s after the stop and the move ended 1.1 m behind its start. The
// middle may now add to the excess only up to dip_return_fraction x the peak.
TEST(Maneuvers, CreepChatterIntoAStopsReturnDoesNotRatchetBehindTheStart) {
  const RunResult r = run_runs("zv/si-zo", 20.0, 0.02,
                         {{0.2, 140}, {0.0, 310}, {0.4, 45}, {0.135, 6}, {0.4, 5}, {0.135, 6}, {0.4, 5}, {0.135, 6},
                          {0.4, 5}, {0.135, 6}, {0.4, 5}, {0.135, 6}, {0.4, 5}, {0.135, 6}, {0.4, 5}, {0.135, 6},
                          {0.4, 5}, {0.135, 6}, {0.4, 5}, {0.135, 6}, {0.4, 5}, {0.135, 6}, {0.4, 5}, {0.135, 130}});
  EXPECT_LE(r.v.worst, 1e-9) << "rule " << r.v.kind << " at sample " << r.v.at << "; rest at " << r.final_position;
  EXPECT_GT(r.final_position, 0.0);
  std::printf("creep chatter into a stop's return: rests at %.4f m (worst violation %.3g, rule %d)\n", r.final_position,
              r.v.worst, r.v.kind);
}

// Campaign sequence 25999 (zvd/zv-zo, 8 m, 20 ms: tap, pause, tap): the second, larger tap resumes
// the move (rule 4: the first tap's rise is still in the acceleration shaper) while the first tap's
// ZO stop is in flight. The final stop's owed lag counted the acceleration pipeline alone, and the
// move ended 1.4 mm behind its start; now it counts the ZO future of the changes up to the resume.
TEST(Maneuvers, ATapResumedDuringTheFirstStopsReturnEndsOnItsSide) {
  for (const double sign : {1.0, -1.0}) {
    const RunResult r = run_runs("zvd/zv-zo", 8.0, 0.02, {{-0.207 * sign, 19}, {0.0, 93}, {-0.24 * sign, 9}});
    EXPECT_LE(r.v.worst, 1e-9) << "rule " << r.v.kind << " at sample " << r.v.at << "; rest at " << r.final_position;
    EXPECT_LT(sign * r.final_position, 0.0);
    std::printf("tap, 1.86 s, larger tap: rests at %.5f m (worst violation %.3g, rule %d)\n", r.final_position,
                r.v.worst, r.v.kind);
  }
}

// Campaign sequence 308757 of 1e6 (zvd/zv-zo, 12 m, 20 ms: tap, 2.6 s at 0, a 60 ms tap): the first
// tap's ZO return has carried the output behind the start when the second tap resumes the move, so
// a stop that lands "no short of here" still ends behind (1.3 mm). The resumed part's changes must
// now travel forward on their own: the move lands no short of where it would have at the resume.
TEST(Maneuvers, ATapResumedAfterTheReturnCarriedTheOutputBackEndsOnItsSide) {
  for (const double sign : {1.0, -1.0}) {
    const RunResult r = run_runs("zvd/zv-zo", 12.0, 0.02, {{-0.1337 * sign, 27}, {0.0, 130}, {-0.1604 * sign, 3}});
    EXPECT_LE(r.v.worst, 1e-9) << "rule " << r.v.kind << " at sample " << r.v.at << "; rest at " << r.final_position;
    EXPECT_LT(sign * r.final_position, 0.0);
    std::printf("tap, 2.6 s, 60 ms tap: rests at %.5f m (worst violation %.3g, rule %d)\n", r.final_position,
                r.v.worst, r.v.kind);
  }
}

// Campaign sequence 984314 of 1e6 (zv/si-zo, 8 m, 20 ms): a 0.28 s tap at 0.73 m/s, a 0.56 s zero
// (the move resumes: rule 4), a 0.27 m/s re-engage for 80 ms and a creep at 0.027 m/s. The move owes
// more acceleration lag than its two falls can return within their own size: the final stop, held
// to its own size (0.027), ended 0.0216 m behind the start (0.03 x the top speed). Rule 3's need
// (src/core/step/step_split.h, isf_stop_need: the move's commands and acceleration, exact) is
// 0.0715, 2.66 x the fall: the stop takes it, the part above the fall as a distance-neutral pair.
TEST(Maneuvers, AStopReturnsWhatRule3NeedsBeyondItsOwnSize) {
  for (const double sign : {1.0, -1.0}) {
    const RunResult r =
        run_runs("zv/si-zo", 8.0, 0.02, {{-0.7249580054737399 * sign, 14}, {0.0, 28}, {-0.26850296499027404 * sign, 4},
                                         {-0.026850296499027402 * sign, 61}});
    EXPECT_LE(r.v.worst, 1e-9) << "rule " << r.v.kind << " at sample " << r.v.at << "; rest at " << r.final_position;
    EXPECT_LT(sign * r.final_position, 0.0);
    std::printf("tap, zero, re-engage, creep: rests %.5f m on its side of the start (worst violation %.3g, rule %d; "
                "was 0.0216 m behind)\n", -sign * r.final_position, r.v.worst, r.v.kind);
  }
}

// The family of 984314, over every pair, cable length and sample period: a tap, a zero short
// enough that the move resumes, a smaller re-engage, a creep, a stop. Its final falls are small
// against the lag the tap left, so rule 3's need often exceeds them. Asserted: the invariant (all
// three rules), and the predicted stop exact (where not flagged an estimate) when released at the
// creep's last sample and at two random instants - the release's split is the stop's
// (isf_fall_back, one function for both), the guard's floor the same.
TEST(Maneuvers, TapReengageCreepSequencesKeepTheInvariantAndAnExactPredictedStop) {
  inshape_test::Random r(984314);
  std::size_t broken = 0, wrong = 0, probes = 0, estimates = 0;
  double worst_stop = 0.0;
#ifdef INSHAPE_UNDER_ASAN
  const int count = 300;
#else
  const int count = 1500;
#endif
  for (int i = 0; i < count; ++i) {
    const Case& c = cases()[static_cast<std::size_t>(r.integer(0, static_cast<int>(cases().size()) - 1))];
    const double ts = c.ts, s = r.integer(0, 1) ? 1.0 : -1.0;
    auto samples = [&](double lo, double hi) { return std::max(1, static_cast<int>(std::lround(r.uniform(lo, hi) / ts))); };
    const double tap = s * r.uniform(0.1, 0.8), again = tap * r.uniform(0.05, 1.0), creep = again * r.uniform(0.02, 0.5);
    std::vector<double> u;
    u.insert(u.end(), static_cast<std::size_t>(samples(0.02, 0.6)), tap);
    u.insert(u.end(), static_cast<std::size_t>(samples(0.02, 2.0)), 0.0);
    u.insert(u.end(), static_cast<std::size_t>(samples(0.02, 0.6)), again);
    u.insert(u.end(), static_cast<std::size_t>(samples(0.02, 3.0)), creep);
    const std::size_t last = u.size() - 1;
    u.insert(u.end(), 2 * c.capacity + 4, 0.0);
    const std::size_t release[3] = {last, static_cast<std::size_t>(r.integer(0, static_cast<int>(last))),
                                    static_cast<std::size_t>(r.integer(0, static_cast<int>(last)))};
    OperatorFilter f(c.config);
    FilterOutput o;
    std::vector<double> y, x;
    std::vector<unsigned char> settled;
    for (std::size_t k = 0; k < u.size(); ++k) {
      f.update(u[k], o), y.push_back(o.velocity), x.push_back(o.position), settled.push_back(f.settled());
      if (k != release[0] && k != release[1] && k != release[2]) continue;
      OperatorFilter g = f;
      const double predicted = g.predicted_stop();
      if (has(g.prediction_status(), Status::kPredictionEstimate)) {
        ++estimates;
        continue;
      }
      FilterOutput z;
      std::size_t m = 0;
      do g.update(0.0, z), ++m;  // (the copy's settled() is the original's until it updates)
      while (m < 2 * c.capacity + 4 && !g.settled());
      EXPECT_TRUE(g.settled()) << where(i, c) << ": released at " << k;
      const double err = std::abs(z.position - predicted) / std::max(1.0, std::abs(predicted));
      worst_stop = std::max(worst_stop, err);
      ++probes;
      if (!(err < 1e-9) && wrong++ < 4)
        ADD_FAILURE() << where(i, c) << ": released at " << k << ", predicted " << predicted << ", stopped at " << z.position;
    }
    const maneuvers::Violation v = maneuvers::check(u, y, x, settled, c.capacity, c.rho);
    if (v.worst > 1e-9 && broken++ < 4)
      ADD_FAILURE() << where(i, c) << ": rule " << v.kind << " broken by " << v.worst << " x the top speed at sample " << v.at;
  }
  EXPECT_EQ(broken, 0u);
  EXPECT_EQ(wrong, 0u);
  EXPECT_GT(probes, static_cast<std::size_t>(count));
  std::printf("tap / re-engage / creep: %d sequences, invariant broken in %zu; %zu predicted stops exact to %.3g (%zu "
              "estimates)\n", count, broken, probes, worst_stop, estimates);
}
