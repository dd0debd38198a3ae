// tests/float_compare.hpp - the float C export (`inshape export --format c --precision float`) run
// against the C++ OperatorFilter (double) on random operator maneuvers: shared by the test
// (tests/test_export_float.cpp, 2e5 samples per case) and the drift measurement
// (tests/float_drift.cpp, `make float-drift`: 1e9 samples).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <vector>

#include "inshape/filter.hpp"
#include "inshape/filter_export.hpp"

namespace inshape_float {

// A generated float filter behind one interface (the export's API: float in and out, position and
// predicted stop double).
struct FloatFilter {
  std::shared_ptr<void> state;
  void (*init)(void*);
  float (*step)(void*, float);
  double (*position)(const void*);
  double (*predicted_stop)(void*);
  std::uint32_t (*status)(const void*);
  std::uint32_t (*retune)(void*, float) = nullptr;  // hoisting: NAME_set_cable_length / NAME_set_frequency
};

#define INSHAPE_FLOAT_FILTER(N)                                                                        \
  inshape_float::FloatFilter{                                                                          \
      std::shared_ptr<void>(new N##_state, [](void* p) { delete static_cast<N##_state*>(p); }),        \
      [](void* s) { N##_init(static_cast<N##_state*>(s)); },                                           \
      [](void* s, float u) { return N##_step(static_cast<N##_state*>(s), u); },                        \
      [](const void* s) { return N##_position(static_cast<const N##_state*>(s)); },                    \
      [](void* s) { return N##_predicted_stop(static_cast<N##_state*>(s)); },                          \
      [](const void* s) { return N##_status(static_cast<const N##_state*>(s)); }, nullptr}

#define INSHAPE_FLOAT_FILTER_HOIST(N, SET)                                                             \
  [] {                                                                                                 \
    inshape_float::FloatFilter g = INSHAPE_FLOAT_FILTER(N);                                            \
    g.retune = [](void* s, float value) { return N##_##SET(static_cast<N##_state*>(s), value); };      \
    return g;                                                                                          \
  }()

// A crane operator, streamed (1e9 samples do not fit in memory): joystick steps quantized to 1 % of
// full speed held 0.05..4 s, releases that settle, reversals, holds with +-1 count of sensor jitter,
// jogs of 20..300 ms, and rare NaN / out-of-range samples. The commands are floats (what a float
// filter is given); the double filter gets the same values.
class Maneuvers {
 public:
  Maneuvers(double ts, unsigned seed) : ts_(ts), rng_(seed) {}
  float next() {
    if (left_ == 0) plan();
    --left_;
    double v = level_;
    if (jitter_ && uni_(rng_) < 0.3) v += uni_(rng_) < 0.5 ? -0.01 : 0.01;
    const double r = uni_(rng_);
    if (r < 1e-5) return std::numeric_limits<float>::quiet_NaN();
    if (r < 2e-5) return 1e13f;  // above max_command
    return static_cast<float>(v);
  }

 private:
  void plan() {
    const double r = uni_(rng_);
    double hold = 0.05 + 4.0 * uni_(rng_);
    jitter_ = false;
    if (r < 0.25) {
      level_ = 0.0, hold += 3.0 * uni_(rng_);  // release (often settles)
    } else if (r < 0.45) {
      level_ = -level_;  // reversal
    } else if (r < 0.65) {
      level_ = std::round(200 * uni_(rng_) - 100) / 100.0;  // new speed
    } else if (r < 0.85) {
      jitter_ = true;  // hold with jitter
    } else {  // jog
      level_ = (uni_(rng_) < 0.5 ? -1 : 1) * std::round(30 * uni_(rng_)) / 100.0;
      hold = 0.02 + 0.28 * uni_(rng_);
    }
    left_ = static_cast<std::size_t>(hold / ts_) + 1;
  }
  double ts_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uni_{0.0, 1.0};
  double level_ = 0.0;
  bool jitter_ = false;
  std::size_t left_ = 0;
};

// What the comparison found.
struct Drift {
  std::size_t samples = 0;
  double dv = 0;          // max |v_float - v_double| / max(1, |v_double|)
  double dx = 0;          // max |x_float - x_double| (position)
  double ds = 0;          // max |stop_float - stop_double| (predicted stop)
  double dx_end = 0;      // x_float - x_double after the last sample
  double max_x = 0;       // max |x_double|
  std::size_t status_differs = 0;  // samples whose status bits differ
  std::size_t rest_not_zero = 0;   // float output not exactly 0 at a settled rest
  std::size_t at_rest = 0;         // samples at a settled rest: the command 0 for more than the capacity,
                                   // no sample held by either filter's guard within the capacity (a held
                                   // sample's pulse goes through the acceleration shaper), and the double
                                   // output 0 (a clamped ramp may still be in flight)
  std::size_t rest_double_not_zero = 0;  // the same samples but for the last condition, where the double
                                         // output is not 0 (a clamped ramp)
  std::size_t retunes = 0, rejected = 0, retune_differs = 0;
  std::size_t flagged = 0;         // samples with a status bit
  std::optional<std::size_t> first_status_diff;
  std::optional<std::size_t> first_rest_not_zero;
  // The float filter against itself (no double filter): its position against an independent sum of
  // Ts x its own float outputs (long double, compensated), and its predicted stop at a release
  // against where it then came to rest.
  double dx_own = 0;        // max |NAME_position - sum Ts y|
  double stop_own = 0;      // max |predicted stop after a release - the position at rest|
  std::size_t releases = 0; // releases that came to rest (the command 0 until settled)
  double rest_float = 0, rest_double = 0;  // the outputs there
};

// Runs n samples of `m` through both filters; the predicted stop every `stop_every` samples.
// Hoisting (range set): a retune every 0.2..4 s, 1 in 10 out of range (rejected by both).
inline Drift compare(const inshape::FilterConfig& config, const std::optional<inshape::HoistRange>& range,
                     FloatFilter& g, std::size_t n, unsigned seed, std::size_t stop_every = 1) {
  using namespace inshape;
  OperatorFilter filter(config);
  g.init(g.state.get());
  Maneuvers m(config.sample_period, seed);
  Drift d;
  FilterOutput out;
  std::mt19937_64 rng(seed + 7u);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const auto gap = [&] { return static_cast<std::size_t>((0.2 + 3.8 * uni(rng)) / config.sample_period); };
  std::size_t next_retune = range ? gap() : n;
  std::vector<double> grid;
  if (range) grid = hoist_grid(*range);
  std::size_t zero_run = 0;  // samples the command has been 0
  std::size_t last_held = 0;  // the last sample either filter's guard held
  long double own = 0, own_c = 0;  // Neumaier sum of Ts y
  double release_stop = 0;
  bool released = false;
  for (std::size_t k = 0; k < n; ++k) {
    if (k == next_retune) {
      next_retune += gap();
      const HoistRange& r = *range;
      const double pick = uni(rng);
      if (pick < 0.1) {
        const float bad = pick < 0.03 ? std::numeric_limits<float>::quiet_NaN()
                                      : static_cast<float>(pick < 0.06 ? r.min * 0.99 : r.max * 1.01);
        if (g.retune(g.state.get(), bad) != static_cast<std::uint32_t>(Status::kRetuneRejected)) ++d.retune_differs;
        ++d.rejected;
      } else {
        const float value = static_cast<float>(r.min + (r.max - r.min) * uni(rng));
        const double point = grid[hoist_grid_index(grid, static_cast<double>(value))];
        const Status want = filter.retune(hoisting_prepare(filter, config, r.frequency_of(point)));
        if (g.retune(g.state.get(), value) != static_cast<std::uint32_t>(want)) ++d.retune_differs;
        ++d.retunes;
      }
    }
    const float u = m.next();
    const Status s = filter.update(static_cast<double>(u), out);
    const float y = g.step(g.state.get(), u);
    const std::uint32_t gs = g.status(g.state.get()) & ~static_cast<std::uint32_t>(Status::kPredictionEstimate);
    const std::uint32_t ws = static_cast<std::uint32_t>(s) & ~static_cast<std::uint32_t>(Status::kPredictionEstimate);
    // (the estimate flag is compared where the stop is, below: both set it in the prediction)
    if (gs != ws) {
      ++d.status_differs;
      if (!d.first_status_diff) d.first_status_diff = k;
    }
    if (s != Status::kOk) ++d.flagged;
    if (has(s, Status::kDirectionHeld) || (gs & static_cast<std::uint32_t>(Status::kDirectionHeld)) != 0) last_held = k;
    d.dv = std::max(d.dv, std::abs(static_cast<double>(y) - out.velocity) / std::max(1.0, std::abs(out.velocity)));
    const double x = g.position(g.state.get());
    {
      const long double step = static_cast<long double>(config.sample_period) * y, sum = own + step;
      own_c += std::abs(own) >= std::abs(step) ? (own - sum) + step : (step - sum) + own;
      own = sum;
      d.dx_own = std::max(d.dx_own, std::abs(static_cast<double>(x - (own + own_c))));
    }
    d.dx = std::max(d.dx, std::abs(x - out.position));
    d.dx_end = x - out.position;
    d.max_x = std::max(d.max_x, std::abs(out.position));
    // At rest (the command 0 for longer than every delay and no held sample's pulse in reach: both
    // filters re-anchor, seed eq 1-4's shaped step complete, a retune's switch in flight ended) the
    // output is 0 exactly; before, float and double may differ by rounding.
    zero_run = u == 0.0f ? zero_run + 1 : 0;
    if (zero_run == 1 && !range) {
      // A release: where the float filter says it will come to rest (no retunes in between).
      release_stop = g.predicted_stop(g.state.get());
      released = (g.status(g.state.get()) & static_cast<std::uint32_t>(Status::kPredictionEstimate)) == 0;
    }
    if (zero_run == 0) released = false;
    if (released && zero_run > filter.capacity_samples() + 1 && y == 0.0f) {
      d.stop_own = std::max(d.stop_own, std::abs(release_stop - x));
      ++d.releases;
      released = false;
    }
    const bool quiet = zero_run > filter.capacity_samples() + 1 && k > last_held + filter.capacity_samples();
    if (quiet && out.velocity != 0.0) ++d.rest_double_not_zero;
    if (quiet && out.velocity == 0.0) {
      ++d.at_rest;
      if (y != 0.0f) {
        if (!d.rest_not_zero) d.first_rest_not_zero = k, d.rest_float = y, d.rest_double = out.velocity;
        ++d.rest_not_zero;
      }
    }
    if (stop_every && k % stop_every == 0) {
      const double stop = g.predicted_stop(g.state.get());
      const double want = filter.predicted_stop();
      if (std::isfinite(want)) d.ds = std::max(d.ds, std::abs(stop - want));
    }
    ++d.samples;
  }
  return d;
}

}  // namespace inshape_float
