// Property tests over seeded random cases (issue 7): random modes, every family and design,
// digitizing, streaming against batch, random operator traces with reversals and retuning.
#include <cmath>
#include <complex>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "inshape/analysis.hpp"
#include "inshape/command.hpp"
#include "inshape/design.hpp"
#include "inshape/error.hpp"
#include "inshape/families.hpp"
#include "support/random.hpp"
#include "inshape/filter.hpp"

using namespace inshape;

namespace {

using inshape_test::Random;

Mode random_mode(Random& r) { return Mode(r.log_uniform(0.01, 100.0), r.uniform(0.0, 0.3)); }

std::complex<double> mode_vector(const Shaper& s, const Mode& m) {
  std::complex<double> z = 0.0;
  for (const Impulse& p : s.impulses())
    z += p.amplitude * std::exp(std::complex<double>(m.damping() * m.omega(), m.damped_omega()) * p.time);
  return z;
}

double expected_v(std::string_view family) {
  return family == "ei" || family == "um-ei" || family == "ei3" ? 0.05 : 0.0;
}

}  // namespace

TEST(Properties, EveryFamilyOnRandomModes) {
  Random r(20261213);
  for (int c = 0; c < 60; ++c) {
    const Mode m = random_mode(r);
    for (const FamilyInfo& f : families()) {
      if (m.damping() > f.max_damping) {
        EXPECT_THROW(design_family(f.name, m), DesignError);
        continue;
      }
      const Shaper s = design_family(f.name, m);
      EXPECT_NEAR(s.sum(), 1.0, 1e-12) << f.name;
      EXPECT_NEAR(residual_vibration(s, m), expected_v(f.name), 1e-9) << f.name << " " << m.frequency_hz() << " Hz zeta " << m.damping();
      // Times scale with the period at fixed damping.
      const Shaper unit = design_family(f.name, Mode(1.0, m.damping()));
      ASSERT_EQ(unit.size(), s.size());
      for (std::size_t i = 0; i < s.size(); ++i) {
        EXPECT_NEAR(s[i].time, unit[i].time / m.frequency_hz(), 1e-9 * s.duration()) << f.name;
        EXPECT_NEAR(s[i].amplitude, unit[i].amplitude, 1e-9) << f.name;
      }
    }
  }
}

TEST(Properties, ZeroOvertravelDesignsOnRandomModes) {
  Random r(7);
  for (int c = 0; c < 25; ++c) {
    const Mode m = random_mode(r);
    const DesignResult d = design_zv_zo(m);
    EXPECT_NEAR(d.normalized_overtravel, 0.0, 1e-12);
    EXPECT_LT(residual_vibration(d.shaper, m), 1e-9);
    const Shaper fit = zv_zo(m);
    EXPECT_NEAR(fit.normalized_overtravel(m.period()), 0.0, 1e-14);
    EXPECT_LT(residual_vibration(fit, m), 1e-7);
    // Scaling: the design at f is the 1 Hz design with times / f.
    const Shaper unit = design_zv_zo(Mode(1.0, m.damping())).shaper;
    for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(d.shaper[i].time * m.frequency_hz(), unit[i].time, 1e-9);
  }
  for (int c = 0; c < 3; ++c) {
    const Mode m = random_mode(r);
    const double width = r.uniform(0.05, 0.3);
    const DesignResult d = design_si_zo(m, width);
    EXPECT_NEAR(d.normalized_overtravel, 0.0, 1e-9);
    double peak = 0.0;
    for (int i = 0; i <= 20000; ++i) {
      const double f = m.frequency_hz() * (1 - width / 2 + width * i / 20000.0);
      peak = std::max(peak, residual_vibration(d.shaper, f, m.damping()));
    }
    EXPECT_LE(peak, 0.05 * (1 + 1e-6)) << m.frequency_hz() << " Hz, I " << width;
  }
}

TEST(Properties, DigitizingKeepsSumMomentAndVibration) {
  Random r(11);
  for (int c = 0; c < 200; ++c) {
    const Mode m = random_mode(r);
    const auto& f = families()[static_cast<std::size_t>(r.integer(0, static_cast<int>(families().size()) - 1))];
    if (m.damping() > f.max_damping) continue;
    const Shaper s = design_family(f.name, m);
    const double ts = std::min(m.damped_period() / 4, r.log_uniform(1e-5, 0.1));
    if (s.duration() / ts > 1e6) continue;
    const Shaper d = s.digitized(ts, m);
    EXPECT_NEAR(d.sum(), 1.0, 1e-12);
    EXPECT_NEAR(d.first_moment(), s.first_moment(), 1e-10 * (1 + s.duration()));
    // A positive family stays positive (partial sums <= 1); where the correction would have made a
    // tap negative the plain split is kept, whose vibration is only O((w Ts)^2).
    bool positive = true;
    for (const Impulse& p : s.impulses()) positive = positive && p.amplitude >= 0.0;
    if (positive) {
      EXPECT_LE(d.max_partial_sum(), 1.0 + 1e-12) << f.name << " " << m.frequency_hz() << " Hz, Ts " << ts;
      if (d == s.digitized(ts, m, DigitizeMethod::kSplit)) continue;
    }
    EXPECT_NEAR(std::abs(mode_vector(d, m) - mode_vector(s, m)), 0.0, 1e-8 * std::abs(mode_vector(s, m)) + 1e-9)
        << f.name << " " << m.frequency_hz() << " Hz, Ts " << ts;
  }
}

TEST(Properties, StreamingEqualsBatchAndDualLeavesNoVibration) {
  Random r(13);
  for (int c = 0; c < 12; ++c) {
    const Mode m(r.log_uniform(0.05, 5.0), r.uniform(0.0, 0.3));
    const double ts = std::min(m.damped_period() / 8, r.log_uniform(1e-4, 0.1));
    if (m.period() / ts > 2e4) continue;
    // Random operator trace: levels, ramps, reversals, sudden stops.
    std::vector<double> u;
    double v = 0.0;
    const double t_total = 20 * m.period();
    while (static_cast<double>(u.size()) * ts < t_total) {
      const double target = r.integer(0, 3) == 0 ? 0.0 : r.uniform(-1.0, 1.0);
      const int ramp = r.integer(0, 50);
      for (int i = 1; i <= ramp; ++i) u.push_back(v + (target - v) * i / ramp);
      v = target;
      const int hold = r.integer(1, static_cast<int>(m.period() / ts));
      for (int i = 0; i < hold; ++i) u.push_back(v);
    }
    u.resize(u.size() + static_cast<std::size_t>(4 * m.period() / ts), 0.0);
    const Shaper accel = zv(m), decel = zv_zo(m), accel2 = zvd(m), decel2 = design_zv_zo(m).shaper;
    for (ChangePolicy policy : {ChangePolicy::kPaper, ChangePolicy::kBalanced}) {
    FilterConfig cfg;
    cfg.sample_period = ts;
    cfg.mode = m;
    cfg.accel_shaper = accel;
    cfg.decel_shaper = decel;
    cfg.max_shaper_duration_s = 2 * m.damped_period();
    cfg.policy = policy;
    OperatorFilter f(cfg), twin(cfg);
    const std::size_t retune_at = u.size() / 3;
    std::vector<double> y;
    FilterOutput o, o2;
    bool held = false;  // the maneuver guard's last resort (unshaped): then no residual bound
    for (std::size_t k = 0; k < u.size(); ++k) {
      if (k == retune_at) {
        f.retune(f.prepare(accel2, decel2, m));
        twin.retune(twin.prepare(accel2, decel2, m));
      }
      f.update(u[k], o);
      twin.update(u[k], o2);
      held = held || has(o.status, Status::kDirectionHeld);
      ASSERT_EQ(o.velocity, o2.velocity);  // deterministic, bit for bit
      ASSERT_TRUE(std::isfinite(o.velocity) && std::isfinite(o.predicted_stop));
      y.push_back(o.velocity);
    }
    // Every shaper involved cancels the mode, so the whole command leaves no swing.
    const std::complex<double> s(m.damping() * m.omega(), m.damped_omega());
    std::complex<double> z = 0.0, z_raw = 0.0;
    double prev = 0.0, prev_raw = 0.0;
    const double t_end = ts * static_cast<double>(y.size());
    for (std::size_t k = 0; k < y.size(); ++k) {
      const auto e = std::exp(s * (ts * static_cast<double>(k) - t_end));
      z += (y[k] - prev) * e, z_raw += (u[k] - prev_raw) * e;
      prev = y[k], prev_raw = u[k];
    }
    // Digitizing keeps each shaper's vibration exactly, except where a positive shaper would get a
    // negative tap (second tester's finding 27): there the plain split is kept, whose residual is
    // O((w Ts)^2). So the bound: every velocity change of the command leaves at most the largest
    // digitized shaper's residual V (|e| <= 1 on the damped mode), plus the round-off allowance.
    double v_digital = 0.0, variation = 0.0;
    for (const Shaper* sh : {&accel, &decel, &accel2, &decel2})
      v_digital = std::max(v_digital, residual_vibration(sh->digitized(ts, m), m));
    for (std::size_t k = 1; k < u.size(); ++k) variation += std::abs(u[k] - u[k - 1]);
    variation += std::abs(u.front());
    // (Where the guard held the output, it was not shaped: tests/test_maneuvers.cpp measures that.)
    if (!held) {
      EXPECT_LT(std::abs(z), 1e-6 * (1 + std::abs(z_raw)) + v_digital * variation) << m.frequency_hz() << " Hz, Ts " << ts;
    }
    // Before the retune, the seed's rule streams exactly the batch dual convolution.
    if (policy == ChangePolicy::kPaper) {
      const std::vector<double> head(u.begin(), u.begin() + static_cast<std::ptrdiff_t>(retune_at));
      const std::vector<double> batch = convolve_samples_dual(head, accel.digitized(ts, m), decel.digitized(ts, m), ts);
      for (std::size_t k = 0; k < head.size(); ++k) ASSERT_NEAR(y[k], batch[k], 1e-12);
    }
    }
  }
}

TEST(Properties, NumericalEdgesNeverGiveNaN) {
  for (double f : {1e-3, 1e-2, 1.0, 1e2, 1e3})
    for (double zeta : {0.0, 1e-12, 1e-6, 0.3}) {
      const Mode m(f, zeta);
      for (const FamilyInfo& fam : families()) {
        if (zeta > fam.max_damping) continue;
        const Shaper s = design_family(fam.name, m);
        const ShaperReport rep = report(s, m);
        EXPECT_TRUE(std::isfinite(rep.residual_vibration_at_design) && std::isfinite(rep.insensitivity_5pct.width))
            << fam.name << " " << f << " Hz zeta " << zeta;
        EXPECT_LE(rep.residual_vibration_at_design, 0.05 + 1e-9) << fam.name << " " << f << " Hz zeta " << zeta;
      }
    }
  // Coincident impulses: analysis, digitizing and the filter all stay finite.
  const Shaper twin({{0.25, 0.0}, {0.25, 0.0}, {0.25, 0.5}, {0.25, 0.5}});
  const Mode m(1.0);
  EXPECT_LT(residual_vibration(twin, m), 1e-15);
  EXPECT_EQ(twin.merged(0.0).size(), 2u);
  const Shaper d = twin.digitized(0.01, m);
  EXPECT_NEAR(d.sum(), 1.0, 1e-15);
  for (double ts : {1e-5, 1e-3, 0.1}) {
    FilterConfig cfg;
    cfg.sample_period = ts;
    cfg.mode = Mode(0.5);
    cfg.accel_shaper = twin.time_scaled(2.0);
    OperatorFilter filter(cfg);
    FilterOutput o;
    for (int k = 0; k < 1000; ++k) filter.update(k < 500 ? 1.0 : 0.0, o);
    EXPECT_TRUE(std::isfinite(o.position));
  }
}
