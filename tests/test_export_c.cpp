// `inshape export --format c` against the C++ OperatorFilter: the generated C (built with gcc
// -std=c99 -Wall -Wextra -Werror -pedantic -O2 by tests/CMakeLists.txt from the CLI's output) runs on
// 1e6 samples of random operator input -- holds with sensor jitter and quantization, jogs,
// reversals, releases long enough to settle (re-anchoring), NaN and out-of-range commands -- and
// must give the C++ filter's velocity, position and predicted stop to 1e-12 (relative to max(1, |x|)).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "inshape/filter_export.hpp"
#include "inshape/filter.hpp"
#include "inshape/spec.hpp"

extern "C" {
#include "exp_clamp.h"
#include "exp_ei_single.h"
#include "exp_hoist.h"
#include "exp_hoist_estop.h"
#include "exp_hoist_paper.h"
#include "exp_hoist_single.h"
#include "exp_paper.h"
#include "exp_window.h"
#include "exp_zv_zvzo.h"
#include "exp_zvd_estop.h"
}

namespace {

using namespace inshape;

// The generated filter behind one interface.
struct Generated {
  std::shared_ptr<void> state;
  void (*init)(void*);
  double (*step)(void*, double);
  double (*position)(const void*);
  double (*predicted_stop)(void*);  // it may flag an estimate in the status
  uint32_t (*status)(const void*);
  uint32_t (*retune)(void*, double) = nullptr;  // hoisting: NAME_set_cable_length / NAME_set_frequency
  std::size_t capacity = 0;                      // hoisting: NAME_CAPACITY
};

#define INSHAPE_GENERATED(N)                                                                              \
  Generated{std::shared_ptr<void>(new N##_state, [](void* p) { delete static_cast<N##_state*>(p); }),    \
            [](void* s) { N##_init(static_cast<N##_state*>(s)); },                                       \
            [](void* s, double u) { return N##_step(static_cast<N##_state*>(s), u); },                   \
            [](const void* s) { return N##_position(static_cast<const N##_state*>(s)); },                \
            [](void* s) { return N##_predicted_stop(static_cast<N##_state*>(s)); },                      \
            [](const void* s) { return N##_status(static_cast<const N##_state*>(s)); }, nullptr, 0}

#define INSHAPE_GENERATED_HOIST(N, SET)                                                                   \
  [] {                                                                                                    \
    Generated g = INSHAPE_GENERATED(N);                                                                   \
    g.retune = [](void* s, double value) { return N##_##SET(static_cast<N##_state*>(s), value); };                \
    g.capacity = N##_CAPACITY;                                                                            \
    return g;                                                                                             \
  }()

// A crane operator: joystick steps quantized to 1 % of full speed, held for 0.05..4 s, with sensor
// jitter (+-1 count) on some holds, jogs (20..300 ms), reversals, releases that settle, and rare
// invalid samples.
std::vector<double> operator_input(std::size_t n, double ts, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::vector<double> u;
  u.reserve(n);
  double level = 0.0;
  while (u.size() < n) {
    const double r = uni(rng);
    double hold = 0.05 + 4.0 * uni(rng);
    bool jitter = false;
    if (r < 0.25) level = 0.0, hold += 3.0 * uni(rng);                       // release (often settles)
    else if (r < 0.45) level = -level;                                        // reversal
    else if (r < 0.65) level = std::round(200 * uni(rng) - 100) / 100.0;      // new speed
    else if (r < 0.85) jitter = true;                                         // hold with jitter
    else {                                                                    // jog
      level = (uni(rng) < 0.5 ? -1 : 1) * std::round(30 * uni(rng)) / 100.0;
      hold = 0.02 + 0.28 * uni(rng);
    }
    const auto samples = static_cast<std::size_t>(hold / ts) + 1;
    for (std::size_t i = 0; i < samples && u.size() < n; ++i) {
      double v = level;
      if (jitter && uni(rng) < 0.3) v += (uni(rng) < 0.5 ? -0.01 : 0.01);
      if (uni(rng) < 1e-5) v = std::nan("");
      if (uni(rng) < 1e-5) v = 1e13;  // above max_command
      u.push_back(v);
    }
  }
  return u;
}

struct Case {
  const char* name;
  Generated gen;
  FilterConfig config;  // hoisting: as hoisting_config() makes it
  std::optional<HoistRange> range;
};

HoistRange hoist(bool by_length, double lo, double hi) {
  HoistRange r;
  r.by_cable_length = by_length;
  r.min = lo;
  r.max = hi;
  return r;
}

FilterConfig config(const char* accel, const char* decel, bool estop, const Mode& mode, double ts,
                    ChangePolicy policy = ChangePolicy::kBalanced) {
  FilterConfig c;
  c.sample_period = ts;
  c.mode = mode;
  c.accel_shaper = parse_shaper(accel, mode);
  if (decel) c.decel_shaper = parse_shaper(decel, mode);
  c.estop = estop;
  c.policy = policy;
  return c;
}

// Keep in sync with the inshape_export_case() lines of tests/CMakeLists.txt.
std::vector<Case> cases() {
  std::vector<Case> v;
  v.push_back({"exp_zv_zvzo", INSHAPE_GENERATED(exp_zv_zvzo), config("zv", "zv-zo", false, Mode(0.5, 0.02), 0.002), std::nullopt});
  v.push_back({"exp_ei_single", INSHAPE_GENERATED(exp_ei_single), config("ei", nullptr, false, Mode(0.8), 0.004), std::nullopt});
  v.push_back({"exp_zvd_estop", INSHAPE_GENERATED(exp_zvd_estop),
               config("zvd", nullptr, true, Mode::from_cable_length(5.0), 0.005), std::nullopt});
  v.push_back({"exp_paper", INSHAPE_GENERATED(exp_paper),
               config("zv", "zv-zo", false, Mode(1.2), 0.001, ChangePolicy::kPaper), std::nullopt});
  FilterConfig w = config("zvd", "zv-zo", false, Mode(0.3, 0.1), 0.01);
  w.jitter_window_s = 0.5;
  w.dip_return_fraction = 0.4;
  v.push_back({"exp_window", INSHAPE_GENERATED(exp_window), w, std::nullopt});
  FilterConfig cl = config("zv", "zv-zo", false, Mode(0.5), 0.004);
  cl.limits.max_velocity = 0.8;
  cl.limits.max_acceleration = 0.6;
  cl.limits.clamp = true;
  // max_command left 0: the command limit is the max velocity in the native filter and the export alike
  v.push_back({"exp_clamp", INSHAPE_GENERATED(exp_clamp), cl, std::nullopt});
  const HoistRange h1 = hoist(true, 2, 12), h2 = hoist(false, 0.25, 0.7), h3 = hoist(true, 1.5, 8),
                   h4 = hoist(false, 0.3, 1.0);
  v.push_back({"exp_hoist", INSHAPE_GENERATED_HOIST(exp_hoist, set_cable_length),
               hoisting_config(config("zv", "zv-zo", false, Mode::from_cable_length(5.0), 0.004), h1), h1});
  FilterConfig he = config("zvd", nullptr, true, Mode(0.4, 0.05), 0.005);
  he.limits.max_velocity = 0.9;
  he.limits.max_acceleration = 0.8;
  he.limits.clamp = true;
  v.push_back({"exp_hoist_estop", INSHAPE_GENERATED_HOIST(exp_hoist_estop, set_frequency), hoisting_config(he, h2), h2});
  v.push_back({"exp_hoist_single", INSHAPE_GENERATED_HOIST(exp_hoist_single, set_cable_length),
               hoisting_config(config("ei", nullptr, false, Mode::from_cable_length(3.0, 0.02), 0.01), h3), h3});
  v.push_back({"exp_hoist_paper", INSHAPE_GENERATED_HOIST(exp_hoist_paper, set_frequency),
               hoisting_config(config("zvd", "zv-zo", false, Mode(0.5, 0.1), 0.002, ChangePolicy::kPaper), h4), h4});
  return v;
}

double rel(double a, double b) { return std::abs(a - b) / std::max(1.0, std::abs(b)); }

class ExportC : public testing::TestWithParam<int> {};

TEST_P(ExportC, MatchesTheCppFilterOnAMillionOperatorSamples) {
  Case c = cases()[static_cast<std::size_t>(GetParam())];
  OperatorFilter filter(c.config);
  c.gen.init(c.gen.state.get());
  const std::size_t n = 1000000;
  const auto u = operator_input(n, c.config.sample_period, 1234u + static_cast<unsigned>(GetParam()));
  double dv = 0, dx = 0, ds = 0, max_x = 0;
  std::size_t settled_holds = 0, bad = 0, retunes = 0, held = 0, rejected = 0, clamped = 0;
  FilterOutput out;
  // Hoisting: a new cable length (frequency) every 0.2..4 s, uniform in the range; 1 in 10 is out of
  // range (or NaN) and must be rejected by the generated code, leaving the tuning unchanged.
  std::mt19937_64 rng(99u + static_cast<unsigned>(GetParam()));
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  auto next_gap = [&] { return static_cast<std::size_t>((0.2 + 3.8 * uni(rng)) / c.config.sample_period); };
  std::size_t next_retune = c.range ? next_gap() : n;
  if (c.range) {
    ASSERT_EQ(filter.capacity_samples(), c.gen.capacity) << c.name;
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (k == next_retune) {
      next_retune += next_gap();
      const HoistRange& r = *c.range;
      const double pick = uni(rng);
      if (pick < 0.1) {
        const double bad_value = pick < 0.03 ? std::nan("") : (pick < 0.06 ? r.min * (1 - 1e-9) : r.max * (1 + 1e-9) + 1e3 * uni(rng));
        ASSERT_EQ(c.gen.retune(c.gen.state.get(), bad_value), static_cast<uint32_t>(Status::kRetuneRejected))
            << c.name << " value " << bad_value;
        ++rejected;
      } else {
        const double value = r.min + (r.max - r.min) * uni(rng);
        // The export retunes to the nearest point of its grid (precomputed tables).
        const std::vector<double> grid = hoist_grid(r);
        const double point = grid[hoist_grid_index(grid, value)];
        const Status want = filter.retune(hoisting_prepare(filter, c.config, r.frequency_of(point)));
        ASSERT_EQ(c.gen.retune(c.gen.state.get(), value), static_cast<uint32_t>(want)) << c.name << " sample " << k;
        ++retunes;
        if (want == Status::kRetunePending) ++held;
        // The prediction counts the retune before the next step.
        ds = std::max(ds, rel(c.gen.predicted_stop(c.gen.state.get()), filter.predicted_stop()));
      }
    }
    const Status s = filter.update(u[k], out);
    if (has(s, Status::kVelocityLimit) || has(s, Status::kAccelerationLimit)) ++clamped;
    const double y = c.gen.step(c.gen.state.get(), u[k]);
    dv = std::max(dv, rel(y, out.velocity));
    dx = std::max(dx, rel(c.gen.position(c.gen.state.get()), out.position));
    ds = std::max(ds, rel(c.gen.predicted_stop(c.gen.state.get()), out.predicted_stop));
    max_x = std::max(max_x, std::abs(out.position));
    ASSERT_EQ(c.gen.status(c.gen.state.get()), static_cast<uint32_t>(s)) << c.name << " sample " << k;
    if (s != Status::kOk) ++bad;
    if (k > 0 && u[k] == 0.0 && out.velocity == 0.0 && u[k - 1] == 0.0) ++settled_holds;
    if (dv > 1e-12 || dx > 1e-12 || ds > 1e-12) {
      ADD_FAILURE() << c.name << " differs at sample " << k << ": dv " << dv << " dx " << dx << " ds " << ds;
      return;
    }
  }
  std::printf("%s: max relative difference velocity %.3g, position %.3g, predicted stop %.3g (|x| up to %.3g, "
              "%zu flagged samples, %zu at a drive limit, %zu retunes of which %zu held, %zu rejected)\n",
              c.name, dv, dx, ds, max_x, bad, clamped, retunes, held, rejected);
#if defined(__x86_64__) && !defined(INSHAPE_GENERATED_BY_CLANG)
  // x86-64 (SSE2 doubles, no FMA contraction in ISO C / C++ modes) gives the same operations the same
  // results: the generated C built by gcc is bitwise the library, retunes (digitizer) included. This
  // is what catches a small drift (a constant changed by 1e-12 moves the outputs by ~1e-14 only).
  // Built by clang, one hoisting case's predicted stop differs by 1 ulp (1.1e-16): 1e-12 there.
  EXPECT_EQ(dv, 0.0) << c.name;
  EXPECT_EQ(dx, 0.0) << c.name;
  EXPECT_EQ(ds, 0.0) << c.name;
#endif
  EXPECT_GT(bad, 0u);             // the invalid samples were exercised
  EXPECT_GT(settled_holds, 1000u);  // and the re-anchoring
  if (c.config.limits.clamp) {
    EXPECT_GT(clamped, 1000u);  // the limits were hit
  }
  if (c.range) {
    EXPECT_GT(retunes, 200u);
    EXPECT_GT(held, 0u);  // a retune during a switch in flight (latest wins)
    EXPECT_GT(rejected, 10u);
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, ExportC, testing::Range(0, 10),
                         [](const testing::TestParamInfo<int>& i) { return std::string(cases()[static_cast<std::size_t>(i.param)].name); });

// The generated C after the C++ reset semantics: init restarts at rest, position 0.
TEST(ExportCInit, RestartsAtRest) {
  exp_zv_zvzo_state s;
  exp_zv_zvzo_init(&s);
  for (int k = 0; k < 5000; ++k) exp_zv_zvzo_step(&s, 0.7);
  EXPECT_NEAR(exp_zv_zvzo_step(&s, 0.7), 0.7, 1e-12);
  EXPECT_GT(exp_zv_zvzo_position(&s), 1.0);
  exp_zv_zvzo_init(&s);
  EXPECT_EQ(exp_zv_zvzo_step(&s, 0.0), 0.0);
  EXPECT_EQ(exp_zv_zvzo_position(&s), 0.0);
  EXPECT_EQ(exp_zv_zvzo_predicted_stop(&s), 0.0);
}

// Out-of-range lengths give a status and leave the tuning alone; the buffers are sized for the
// slowest mode, so the longest cable of the range still fits.
TEST(ExportCHoist, RejectsOutOfRangeAndKeepsTheTuning) {
  static exp_hoist_state s;
  exp_hoist_init(&s);
  const double f0 = exp_hoist_frequency(&s);
  EXPECT_NEAR(f0, Mode::from_cable_length(5.0).frequency_hz(), 1e-15);
  for (double bad : {0.0, -1.0, 1.999999, 12.000001, 1e300, std::nan(""), HUGE_VAL}) {
    EXPECT_EQ(exp_hoist_set_cable_length(&s, bad), exp_hoist_STATUS_RETUNE_REJECTED) << bad;
    EXPECT_EQ(exp_hoist_frequency(&s), f0);
  }
  EXPECT_EQ(exp_hoist_set_frequency(&s, 10.0), exp_hoist_STATUS_RETUNE_REJECTED);
  // Both ends are accepted; the longest cable's shapers fit the capacity.
  EXPECT_EQ(exp_hoist_set_cable_length(&s, 12.0), exp_hoist_STATUS_OK);
  EXPECT_EQ(exp_hoist_set_cable_length(&s, 2.0), exp_hoist_STATUS_OK);
  EXPECT_EQ(exp_hoist_set_cable_length(&s, 12.0), exp_hoist_STATUS_OK);
  for (int k = 0; k < 20000; ++k) exp_hoist_step(&s, 0.5);
  EXPECT_EQ(exp_hoist_step(&s, 0.5), 0.5);
  EXPECT_NEAR(exp_hoist_frequency(&s), Mode::from_cable_length(12.0).frequency_hz(), 1e-15);
}

// Issue 22: retunes every 0.1..1.5 s keep a switch in flight or pending nearly all the time (a switch
// lasts the longest delay of both tunings, up to 5.5 s here). A held command must settle all the same:
// the switch in flight ends (its frozen value is the held level) and the pipelines re-anchor. Before,
// they were re-anchored only with no switch in flight, so their levels wandered (to +-7 at command 0
// on exp_hoist) and the rest's output was their rounding (1e-16..1e-15 on 84 % of the rest samples).
// At every sample of a rest (the command 0 for longer than the capacity, and no sample held by the
// guard within the capacity: a held sample's pulse goes through the acceleration shaper, isf_hold_pulse):
// the output exactly 0, both levels within the largest |command| given, and a retune is applied at
// once (nothing in flight to wait for).
template <class State>
void rests_through_retunes(const char* name, void (*init)(State*), double (*step)(State*, double),
                           std::uint32_t (*retune)(State*, double), std::size_t capacity, const HoistRange& r, double ts,
                           unsigned seed) {
  auto s = std::make_unique<State>();
  init(s.get());
  const std::size_t n = 300000;
  const std::vector<double> u = operator_input(n, ts, seed);
  std::mt19937_64 rng(seed + 1u);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const auto gap = [&] { return static_cast<std::size_t>((0.1 + 1.4 * uni(rng)) / ts); };
  const std::uint32_t held_bit = static_cast<std::uint32_t>(Status::kDirectionHeld);
  std::size_t last_held = 0;
  std::size_t next_retune = gap(), zero_run = 0, rests = 0, not_zero = 0, outside = 0, retunes = 0, pending = 0,
              at_rest = 0, at_rest_pending = 0;
  double max_u = 0, max_level = 0, max_level_rest = 0;
  for (std::size_t k = 0; k < n; ++k) {
    // The command 0 for longer than every delay (settled), and one more sample: a retune pending when
    // it settled starts (and ends) at the next sample.
    const bool resting = zero_run > capacity + 2 && k > last_held + capacity + 1;
    if (k == next_retune) {
      next_retune += gap();
      const std::uint32_t st = retune(s.get(), r.min + (r.max - r.min) * uni(rng));
      ASSERT_NE(st, static_cast<std::uint32_t>(Status::kRetuneRejected)) << name << " sample " << k;
      ++retunes;
      pending += st == static_cast<std::uint32_t>(Status::kRetunePending);
      at_rest += resting;
      at_rest_pending += resting && st == static_cast<std::uint32_t>(Status::kRetunePending);
    }
    const double y = step(s.get(), u[k]);
    if (std::isfinite(u[k]) && std::abs(u[k]) < 1e12) max_u = std::max(max_u, std::abs(u[k]));
    const double level = std::max(std::abs(s->accel.level), std::abs(s->decel.level));
    max_level = std::max(max_level, level);
    zero_run = u[k] == 0.0 ? zero_run + 1 : 0;
    if (s->status & held_bit) last_held = k;
    if (zero_run > capacity + 1 && k > last_held + capacity) {
      ++rests;
      not_zero += y != 0.0;
      outside += level > max_u;
      max_level_rest = std::max(max_level_rest, level);
    }
  }
  std::printf("%s: %zu rest samples (%zu not 0, %zu with a level above max |u| %.3g: largest %.3g; %.3g moving), "
              "%zu retunes (%zu pending; %zu at rest, %zu of them pending)\n",
              name, rests, not_zero, outside, max_u, max_level_rest, max_level, retunes, pending, at_rest,
              at_rest_pending);
  EXPECT_GT(rests, 10000u) << name;
  EXPECT_GT(pending, retunes / 3) << name;  // a switch was in flight for many retunes
  EXPECT_GT(at_rest, 20u) << name;
  EXPECT_EQ(not_zero, 0u) << name;
  EXPECT_EQ(outside, 0u) << name;
  EXPECT_EQ(at_rest_pending, 0u) << name;
}

TEST(ExportCHoist, RestsSettleThroughRetunesInFlight) {
  rests_through_retunes<exp_hoist_state>("exp_hoist", exp_hoist_init, exp_hoist_step, exp_hoist_set_cable_length,
                                         exp_hoist_CAPACITY, hoist(true, 2, 12), 0.004, 11u);
  rests_through_retunes<exp_hoist_estop_state>("exp_hoist_estop", exp_hoist_estop_init, exp_hoist_estop_step,
                                               exp_hoist_estop_set_frequency, exp_hoist_estop_CAPACITY,
                                               hoist(false, 0.25, 0.7), 0.005, 12u);
  rests_through_retunes<exp_hoist_single_state>("exp_hoist_single", exp_hoist_single_init, exp_hoist_single_step,
                                                exp_hoist_single_set_cable_length, exp_hoist_single_CAPACITY,
                                                hoist(true, 1.5, 8), 0.01, 13u);
  rests_through_retunes<exp_hoist_paper_state>("exp_hoist_paper", exp_hoist_paper_init, exp_hoist_paper_step,
                                               exp_hoist_paper_set_frequency, exp_hoist_paper_CAPACITY,
                                               hoist(false, 0.3, 1.0), 0.002, 14u);
}

// What "times scale with 1 / f" is exact for: the designs whose impulse times are a fixed multiple of
// the damped period and whose amplitudes depend on the damping only (ZV, ZVD, EI; the ZV-ZO fit of
// seed Table I is in periods too). A design retuned by scaling equals the design made at the new
// frequency.
TEST(ExportCHoist, ScalingTheTimesIsTheDesignAtTheNewFrequency) {
  for (const char* name : {"zv", "zvd", "ei", "zv-zo"})
    for (double zeta : {0.0, 0.05, 0.1}) {
      const Mode m0(0.5, zeta), m1(0.27, zeta);
      const Shaper scaled = parse_shaper(name, m0).retuned(0.5, 0.27);
      const Shaper direct = parse_shaper(name, m1);
      ASSERT_EQ(scaled.size(), direct.size()) << name;
      for (std::size_t i = 0; i < direct.size(); ++i) {
        EXPECT_NEAR(scaled[i].amplitude, direct[i].amplitude, 1e-12) << name << " zeta " << zeta;
        EXPECT_NEAR(scaled[i].time, direct[i].time, 1e-12 * direct.duration()) << name << " zeta " << zeta;
      }
    }
}

}  // namespace
