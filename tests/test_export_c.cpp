// `inshape export --format c` against the C++ OperatorFilter: the generated C (built with gcc
// -std=c99 -Wall -Wextra -Werror -pedantic -O2 by tests/CMakeLists.txt from the CLI's output) runs on
// 1e6 samples of random operator input -- holds with sensor jitter and quantization, jogs,
// reversals, releases long enough to settle (re-anchoring), NaN and out-of-range commands -- and
// must give the C++ filter's velocity, position and predicted stop to 1e-12 (relative to max(1, |x|)).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "inshape/filter_export.hpp"
#include "inshape/filter.hpp"

extern "C" {
#include "exp_ei_single.h"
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
  double (*predicted_stop)(const void*);
  uint32_t (*status)(const void*);
};

#define INSHAPE_GENERATED(N)                                                                              \
  Generated{std::shared_ptr<void>(new N##_state, [](void* p) { delete static_cast<N##_state*>(p); }),    \
            [](void* s) { N##_init(static_cast<N##_state*>(s)); },                                       \
            [](void* s, double u) { return N##_step(static_cast<N##_state*>(s), u); },                   \
            [](const void* s) { return N##_position(static_cast<const N##_state*>(s)); },                \
            [](const void* s) { return N##_predicted_stop(static_cast<const N##_state*>(s)); },          \
            [](const void* s) { return N##_status(static_cast<const N##_state*>(s)); }}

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
  FilterConfig config;
};

FilterConfig config(const char* accel, const char* decel, bool estop, const Mode& mode, double ts,
                    ChangePolicy policy = ChangePolicy::kBalanced) {
  FilterConfig c;
  c.sample_period = ts;
  c.mode = mode;
  c.accel_shaper = shaper_from_name(accel, mode);
  if (decel) c.decel_shaper = shaper_from_name(decel, mode);
  c.estop = estop;
  c.policy = policy;
  return c;
}

// Keep in sync with the inshape_export_case() lines of tests/CMakeLists.txt.
std::vector<Case> cases() {
  std::vector<Case> v;
  v.push_back({"exp_zv_zvzo", INSHAPE_GENERATED(exp_zv_zvzo), config("zv", "zv-zo", false, Mode(0.5, 0.02), 0.002)});
  v.push_back({"exp_ei_single", INSHAPE_GENERATED(exp_ei_single), config("ei", nullptr, false, Mode(0.8), 0.004)});
  v.push_back({"exp_zvd_estop", INSHAPE_GENERATED(exp_zvd_estop),
               config("zvd", nullptr, true, Mode::from_cable_length(5.0), 0.005)});
  v.push_back({"exp_paper", INSHAPE_GENERATED(exp_paper),
               config("zv", "zv-zo", false, Mode(1.2), 0.001, ChangePolicy::kPaper)});
  FilterConfig w = config("zvd", "zv-zo", false, Mode(0.3, 0.1), 0.01);
  w.jitter_window_s = 0.5;
  w.dip_return_fraction = 0.4;
  v.push_back({"exp_window", INSHAPE_GENERATED(exp_window), w});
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
  std::size_t settled_holds = 0, bad = 0;
  FilterOutput out;
  for (std::size_t k = 0; k < n; ++k) {
    const Status s = filter.update(u[k], out);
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
              "%zu flagged samples)\n",
              c.name, dv, dx, ds, max_x, bad);
  EXPECT_GT(bad, 0u);             // the invalid samples were exercised
  EXPECT_GT(settled_holds, 1000u);  // and the re-anchoring
}

INSTANTIATE_TEST_SUITE_P(Cases, ExportC, testing::Range(0, 5),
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

}  // namespace
