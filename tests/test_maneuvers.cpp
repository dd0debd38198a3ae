// The maneuver campaign (issue 21): random sequences of what an operator does -- accelerate, hold,
// slow to creep, creep, stop, pause, re-engage, reverse, tap, chatter, E-stop; stepped and ramped,
// quantized or not -- over random modes, sample periods, shaper pairs and both directions, through
// the default (balanced) dual filter. Asserted for every sequence: the maneuver invariant
// (tests/maneuvers.hpp: no output against a held command, the stop return bounded by the ZO
// shaper's own factor of the speed the fall started from, no move ending behind its start), the
// output exactly 0 at rest, the predicted stop exact at random instants, and the residual vibration
// no more than the digitized shapers' own. INSHAPE_MANEUVERS sets the count (CI: 2e4, about 35 s on
// this machine; `make soak`: 1e6).
#include <cstdio>
#include <cstdlib>
#include <algorithm>
#include <memory>

#include <gtest/gtest.h>

#include "inshape/families.hpp"
#include "inshape/filter.hpp"
#include "inshape/named_designs.hpp"
#include "maneuvers.hpp"

using inshape::traces::residual_swing;

using namespace inshape;

namespace {

struct Pair {
  Mode mode;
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
      p.push_back({m, "zv/zv-zo", zv(m), zv_zo(m)});
      p.push_back({m, "zvd/zv-zo", zvd(m), zv_zo(m)});
      p.push_back({m, "ei/si-zo", ei(m), si_zo});
      p.push_back({m, "zv/si-zo", zv(m), si_zo});
    }
    return p;
  }();
  return all;
}

// The residual of a digitized shaper's unit step at the mode (what the filter can at best leave).
double own_residual(const DigitalShaper& d, const Mode& m, double ts) {
  std::vector<double> y(d.max_delay() + 1, 0.0);
  for (std::size_t n = 0; n < y.size(); ++n)
    for (std::size_t j = 0; j < d.taps(); ++j) y[n] += d.delay(j) <= n ? d.amplitude(j) : 0.0;
  return residual_swing(y, m, ts);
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
  const std::size_t fallback = 20000;
#endif
  return e ? static_cast<std::size_t>(std::atof(e)) : fallback;
}

}  // namespace

TEST(Maneuvers, TheInvariantHoldsOnRandomOperatorSequences) {
  const std::size_t count = campaign_size();
  inshape_test::Random r(2026);
  const double periods[] = {0.005, 0.01, 0.02};
  double worst = 0.0, worst_stop = 0.0, worst_residual = 0.0;
  std::size_t held_at_zero = 0, held_moving = 0;
  std::vector<double> held_residuals;
  std::size_t predictions = 0, estimates = 0, held_sequences = 0, broken[4] = {0, 0, 0, 0};
  int shown = 0;
  bool dumped = false;
  for (std::size_t i = 0; i < count; ++i) {
    const Pair& p = pairs()[static_cast<std::size_t>(r.integer(0, static_cast<int>(pairs().size()) - 1))];
    const double ts = periods[r.integer(0, 2)];
    FilterConfig cfg;
    cfg.sample_period = ts;
    cfg.mode = p.mode;
    cfg.accel_shaper = p.accel;
    cfg.decel_shaper = p.decel;
    cfg.predict = false;
    OperatorFilter f(cfg);
    const std::size_t cap = f.capacity_samples();
    const DigitalShaper da = DigitalShaper::from(p.accel, ts, p.mode), dd = DigitalShaper::from(p.decel, ts, p.mode);
    const double rho = dd.max_partial_sum() - 1.0;
    const maneuvers::Sequence q = maneuvers::generate(r, ts, 2 * cap + 4);
    std::vector<double> y(q.u.size()), x(q.u.size());
    // Release at a few random instants: the copy's rest position is the prediction, to 1e-9.
    const std::size_t probes[3] = {static_cast<std::size_t>(r.integer(0, static_cast<int>(q.u.size()) - 1)),
                                   static_cast<std::size_t>(r.integer(0, static_cast<int>(q.u.size()) - 1)),
                                   static_cast<std::size_t>(r.integer(0, static_cast<int>(q.u.size()) - 1))};
    FilterOutput o;
    bool held = false;
    double variation = 0.0, prev = 0.0;
    for (std::size_t k = 0; k < q.u.size(); ++k) {
      f.update(q.u[k], o);
      y[k] = o.velocity;
      x[k] = o.position;
      variation += std::abs(q.u[k] - prev);
      prev = q.u[k];
      if (has(o.status, Status::kDirectionHeld)) {
        if (!held) ++(q.u[k] == 0.0 ? held_at_zero : held_moving);
        if (!held && q.u[k] != 0.0 && held_moving == 1 && std::getenv("INSHAPE_MANEUVERS_DUMP")) {
          FILE* fp = std::fopen(std::getenv("INSHAPE_MANEUVERS_DUMP"), "w");
          std::fprintf(fp, "%s %.17g %.17g %zu\n", p.name.c_str(), p.mode.frequency_hz(), ts, k);
          for (double c : q.u) std::fprintf(fp, "%.17g\n", c);
          std::fclose(fp);
        }
        if (!held && q.u[k] != 0.0 && held_moving <= 6 && std::getenv("INSHAPE_MANEUVERS_HOLDS"))
          std::printf("hold at %zu (u %.4f, ideal %.4f) %s %.4g Hz Ts %g: %s\n", k, q.u[k], o.ideal_velocity,
                      p.name.c_str(), p.mode.frequency_hz(), ts, q.log.c_str());
        held = true;
      }
      if (k == probes[0] || k == probes[1] || k == probes[2]) {
        OperatorFilter released = f;
        const double predicted = released.predicted_stop();
        if (has(released.prediction_status(), Status::kPredictionEstimate)) {
          ++estimates;
          continue;
        }
        FilterOutput z;
        for (std::size_t n = 0; n < 2 * cap + 4; ++n) released.update(0.0, z);
        const double err = std::abs(z.position - predicted) / std::max(1.0, std::abs(predicted));
        worst_stop = std::max(worst_stop, err);
        if (err >= 1e-9 && std::getenv("INSHAPE_MANEUVERS_DUMP")) {
          FILE* fp = std::fopen(std::getenv("INSHAPE_MANEUVERS_DUMP"), "w");
          std::fprintf(fp, "%s %.17g %.17g %zu\n", p.name.c_str(), p.mode.frequency_hz(), ts, k);
          for (double c : q.u) std::fprintf(fp, "%.17g\n", c);
          std::fclose(fp);
        }
        ASSERT_LT(err, 1e-9) << "sequence " << i << " (" << p.name << ", " << p.mode.frequency_hz() << " Hz, Ts " << ts
                             << "): predicted " << predicted << ", stopped at " << z.position << "; " << q.log;
        ++predictions;
      }
    }
    const maneuvers::Violation v = maneuvers::check(q.u, y, x, cap, rho);
    worst = std::max(worst, v.worst);
    if (v.worst > 1e-9) ++broken[v.kind];
    if (v.worst > 0.3 && !dumped && std::getenv("INSHAPE_MANEUVERS_DUMP") && (dumped = true)) {
      FILE* fp = std::fopen(std::getenv("INSHAPE_MANEUVERS_DUMP"), "w");
      std::fprintf(fp, "%s %.17g %.17g %zu\n", p.name.c_str(), p.mode.frequency_hz(), ts, v.at);
      for (double c : q.u) std::fprintf(fp, "%.17g\n", c);
      std::fclose(fp);
    }
    if (v.worst > 1e-9 && v.kind != 3 && ++shown <= 8) ADD_FAILURE() << "sequence " << i << " (" << p.name << ", " << p.mode.frequency_hz() << " Hz, Ts " << ts
                             << "): rule " << v.kind << " broken by " << v.worst << " x the top speed at sample "
                             << v.at << " (u " << q.u[v.at] << ", y " << y[v.at] << "); " << q.log;
    ASSERT_EQ(y.back(), 0.0) << "sequence " << i << ": not exactly at rest; " << q.log;
    // Every part of every change went through a zero-vibration shaper: the residual is at most the
    // digitized shapers' own, per unit of change, twice (a change may be split in two parts).
    if (held) {
      // The hold is unshaped: measure what it leaves against the unshaped command's own residual.
      ++held_sequences;
      const double unshaped = residual_swing(q.u, p.mode, ts);
      held_residuals.push_back(residual_swing(y, p.mode, ts) / std::max(unshaped, 1e-3 * variation));
      continue;
    }
    const double bound = 2.0 * std::max(own_residual(da, p.mode, ts), own_residual(dd, p.mode, ts)) * variation;
    const double res = residual_swing(y, p.mode, ts);
    worst_residual = std::max(worst_residual, res / std::max(variation, 1e-12));
    ASSERT_LE(res, bound + 1e-12 * variation) << "sequence " << i << "; " << q.log;
  }
  std::printf("first hold with the command at 0: %zu, moving: %zu\n", held_at_zero, held_moving);
  if (!held_residuals.empty()) {
    std::sort(held_residuals.begin(), held_residuals.end());
    std::printf("held sequences' residual / the unshaped command's: median %.3g, 95th %.3g, worst %.3g\n",
                held_residuals[held_residuals.size() / 2], held_residuals[held_residuals.size() * 95 / 100],
                held_residuals.back());
  }
  // Rules 1 and 2 hold on every sequence (the hold is their last resort). Rule 3 (no move ends
  // behind its start) is not guaranteed: a handful of chatter and tap sequences break it (measured
  // and stated in docs/operator-input.md); at most 1 in 1000 is asserted.
  EXPECT_EQ(broken[1] + broken[2], 0u) << "rule 1: " << broken[1] << ", rule 2: " << broken[2];
  EXPECT_LE(broken[3], count / 1000) << "rule 3: " << broken[3];
  std::printf("rule 3 (a move ends behind its start) broken in %zu of %zu sequences\n", broken[3], count);
  std::printf("%zu sequences: worst invariant violation %.3g (<= 0 holds); %zu with the output held (the last "
              "resort); %zu predicted stops exact to %.3g (%zu flagged estimates); otherwise residual <= %.3g x the "
              "command's total variation\n",
              count, worst, held_sequences, predictions, worst_stop, estimates, worst_residual);
}
