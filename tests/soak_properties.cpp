// Reliability campaign (issue 11): the property tests of test_properties.cpp at scale.
//
// Part 1, closed forms: N random modes (frequency log-uniform 0.01..100 Hz, damping uniform
// 0..0.3) x every family of families.hpp (random vtol / derivatives / negative where the family
// takes one) and the Table I ZV-ZO fit; the iteratively solved EI families (ei, ei2, ei3, um-ei,
// ms each) on every K-th mode (--solved-every, default 100). Each shaper is checked against its defining properties with
// code independent of the library's analysis:
//   - sum A_i = 1;
//   - V at the mode from the Singer & Seering sum written out here (docs/theory.md) equals the
//     family's design value (0, or vtol at the mode for EI, UM-EI, 3-hump EI);
//   - ZV-D^n families: the first n derivatives of the vibration vector vanish at the mode;
//   - overtravel: seed eq 2 (xbar+ = sum_{i>=2} A_i t_i / tau) written out here agrees with
//     Shaper::normalized_overtravel, and seed eq 1 agrees with the distance the exactly shaped stop
//     (shape_dual, continuous time) travels beyond the unshaped stop;
//   - on every 100th mode, the library's Insensitivity band against a dense scan (V <= vtol on a
//     grid of 4001 points over 0.2..3x the mode): the edges agree to the scan's step.
// Part 2, named designs (solver-based, ms each): M random modes for each of zv-zo, si-zo, si, um-si,
// ro and sna, checked against their constraints: V at the mode (ZV-ZO, RO, SNA), zero overtravel
// (ZV-ZO, SI-ZO), xbar+ <= bound (RO), |A_i| <= 1 (seed eq 5), A_i >= 0 (SI), |A_i| = 1 (UM-SI),
// A_i >= -N (SNA), sum 1, and V <= vtol over the specified band on a dense independent grid of 20001
// points (SI-ZO, SI, UM-SI). A design the library rejects (DesignError) inside the advertised
// ranges counts as a failure too.
// A printed tally per family / design; exit 1 on any failure or when the wall time exceeds the bound.
//   inshape_soak_properties [--modes N] [--designs M] [--seconds S] [--solved-every K] [--seed K]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "inshape/analysis.hpp"
#include "inshape/command.hpp"
#include "inshape/error.hpp"
#include "inshape/families.hpp"
#include "inshape/named_designs.hpp"
#include "support/random.hpp"

using namespace inshape;

namespace {

using Clock = std::chrono::steady_clock;

using inshape_test::Random;

// Singer & Seering residual vibration (docs/theory.md), written out independently of
// analysis.cpp: V = exp(-zeta w t_n) |sum A_i exp(zeta w t_i) exp(j w_d t_i)|, at frequency f [Hz].
// Exponents are taken relative to t_n so that nothing overflows at high frequency x duration.
double vibration(const Shaper& s, double f_hz, double zeta) {
  const double w = 2 * std::numbers::pi * f_hz, wd = w * std::sqrt(1 - zeta * zeta), tn = s.duration();
  double c = 0, si = 0;
  for (const Impulse& p : s.impulses()) {
    const double e = p.amplitude * std::exp(zeta * w * (p.time - tn));
    c += e * std::cos(wd * p.time), si += e * std::sin(wd * p.time);
  }
  return std::hypot(c, si);
}

// |d^k/dw^k| of the vibration vector, relative: |sum A_i t_i^k e^{s t_i}| / sum |A_i| t_i^k e^{...}.
double derivative_ratio(const Shaper& s, const Mode& m, int k) {
  const std::complex<double> sc(m.damping() * m.omega(), m.damped_omega());
  std::complex<double> z = 0;
  double scale = 0;
  const double tn = s.duration();
  for (const Impulse& p : s.impulses()) {
    const std::complex<double> e = std::exp(sc * p.time - sc.real() * tn);
    const double tk = std::pow(p.time / tn, k);
    z += p.amplitude * tk * e, scale += std::abs(p.amplitude) * tk * std::abs(e);
  }
  return std::abs(z) / scale;
}

// Seed eq 2, written out: xbar+ = (1/tau) sum_{i>=2} A_i t_i.
double eq2(const Shaper& s, double tau) {
  double m = 0;
  for (std::size_t i = 1; i < s.size(); ++i) m += s[i].amplitude * s[i].time;
  return m / tau;
}

double max_abs_amplitude(const Shaper& s) {
  double a = 0;
  for (const Impulse& p : s.impulses()) a = std::max(a, std::abs(p.amplitude));
  return a;
}

double expected_v(const std::string& family, double vtol) {
  return family == "ei" || family == "um-ei" || family == "ei3" ? vtol : 0.0;
}

struct Tally {
  long checked = 0, failed = 0, rejected = 0;  // rejected: DesignError outside the family's range (expected)
  long evaluations = 0;                        // checks made under this name
  double worst = 0;                            // the largest normalized error seen (1 = at the tolerance)
  double seconds = 0;                          // time spent designing and checking
  std::string first_failure;
};

struct Campaign {
  std::map<std::string, Tally> tally;
  long failures = 0;
  // Records one check: `error` / `tolerance` > 1 fails.
  void check(const std::string& name, double error, double tolerance, const std::string& where) {
    Tally& t = tally[name];
    ++t.evaluations;
    const double r = std::isfinite(error) ? error / tolerance : INFINITY;
    t.worst = std::max(t.worst, r);
    if (r > 1) {
      if (t.first_failure.empty()) t.first_failure = where;
      ++t.failed, ++failures;
    }
  }
};

std::string full(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}

std::string where(const Mode& m, const std::string& extra = "") {
  char b[160];
  std::snprintf(b, sizeof b, "f = %.17g Hz, zeta = %.17g%s", m.frequency_hz(), m.damping(), extra.c_str());
  return b;
}

// Dense independent check of the insensitivity band: the contiguous run of grid points with
// V <= vtol around the mode, compared with the library's edges to within one grid step.
void check_insensitivity(Campaign& c, const std::string& name, const Shaper& s, const Mode& m, double vtol) {
  const Insensitivity lib = insensitivity(s, m, vtol);
  const int n = 4001;
  const double lo = 0.2, hi = 3.0, step = (hi - lo) / (n - 1);
  const double f0 = m.frequency_hz();
  const auto inside = [&](double r) { return vibration(s, r * f0, m.damping()) <= vtol * (1 + 1e-6); };
  if (!inside(1.0)) {
    c.check(name + " insensitivity", lib.width, 1e-9, where(m, " (V > vtol at the mode)"));
    return;
  }
  int k0 = static_cast<int>(std::lround((1.0 - lo) / step));
  int a = k0, b = k0;
  while (a > 0 && inside(lo + (a - 1) * step)) --a;
  while (b < n - 1 && inside(lo + (b + 1) * step)) ++b;
  if (lib.upper_capped || b == n - 1 || a == 0) return;  // the band leaves the scan: nothing to compare
  // The true lower edge lies in (lo + (a-1) step, lo + a step], the upper in [lo + b step, lo + (b+1) step).
  const double lower = lib.lower_hz / f0, upper = lib.upper_hz / f0;
  const double e_lo = std::max(0.0, std::max(lo + (a - 1) * step - lower, lower - (lo + a * step)));
  const double e_hi = std::max(0.0, std::max(lo + b * step - upper, upper - (lo + (b + 1) * step)));
  c.check(name + " insensitivity", std::max(e_lo, e_hi), 1e-6, where(m));
}

// Families whose closed form only starts an iterative solve of the exact EI conditions (about 1-15 ms
// each, against 10-100 us for the others; measured, docs/reliability.md): checked on every
// `solved_every`-th mode.
bool iterative_family(const std::string& name) { return name == "ei" || name == "ei2" || name == "ei3" || name == "um-ei"; }

void closed_forms(Campaign& c, Random& r, long modes, long solved_every) {
  const Shaper kUnit({Impulse{1.0, 0.0}});
  for (long k = 0; k < modes; ++k) {
    const Mode m(r.log_uniform(0.01, 100.0), r.uniform(0.0, 0.3));
    const bool dense = k % 100 == 0;
    for (const FamilyInfo& f : families()) {
      const std::string name(f.name);
      if (iterative_family(name) && k % solved_every != 0) continue;
      const auto t_family = Clock::now();
      struct Timer {
        double& total;
        Clock::time_point t0;
        ~Timer() { total += std::chrono::duration<double>(Clock::now() - t0).count(); }
      } timer{c.tally[name].seconds, t_family};
      FamilyOptions o;
      if (f.uses_vtol) o.vtol = r.uniform(0.01, 0.15);
      if (f.uses_n) o.n = r.integer(0, 6);
      if (f.uses_negative) o.negative = r.uniform(0.01, 1.0);
      // The fitted families (ei2/ei3 fits, UM) are published for V = 5 %: keep their own vtol.
      if (name == "ei2" || name == "ei3" || name == "um-ei") o.vtol = 0.05;
      if (m.damping() > f.max_damping) {
        try {
          design_family(name, m, o);
          c.check(name + " range", 1, 0.5, where(m, " (accepted outside its damping range)"));
        } catch (const DesignError&) {
          ++c.tally[name].rejected;
        }
        continue;
      }
      Shaper s({Impulse{1.0, 0.0}});
      try {
        s = design_family(name, m, o);
      } catch (const std::exception& e) {
        c.check(name + " designed", 1, 0.5, where(m, std::string(" threw: ") + e.what()));
        continue;
      }
      ++c.tally[name].checked;
      c.check(name + " sum", std::abs(s.sum() - 1), 1e-12, where(m));
      c.check(name + " V at mode", std::abs(vibration(s, m.frequency_hz(), m.damping()) - expected_v(name, o.vtol)), 1e-9,
              where(m));
      if (name == "zvd" || name == "zvdd" || name == "zvdn") {
        const int n = name == "zvd" ? 1 : name == "zvdd" ? 2 : o.n;
        for (int d = 1; d <= n; ++d) c.check(name + " derivatives", derivative_ratio(s, m, d), 1e-9, where(m));
      }
      const double xbar = eq2(s, m.period());
      c.check(name + " eq 2", std::abs(s.normalized_overtravel(m.period()) - xbar), 1e-12 * (1 + std::abs(xbar)), where(m));
      // Seed eq 1 against the exactly shaped stop: ramp-free step down from v at t = 1 s.
      const double v = r.uniform(0.1, 2.0), t_stop = 1.0;
      const VelocityProfile cmd({{0.0, v}, {t_stop, v}, {t_stop, 0.0}});
      const VelocityProfile shaped = shape_dual(cmd, kUnit, s);
      const double end = t_stop + s.duration() + 1.0;
      const double extra = shaped.position(end) - cmd.position(end);
      c.check(name + " eq 1", std::abs(extra - s.overtravel(v)), 1e-9 * (1 + v * s.duration()), where(m));
      if (dense) check_insensitivity(c, name, s, m, f.uses_vtol ? o.vtol : 0.05);
    }
    // The Table I ZV-ZO fit (a closed form): zero overtravel exactly, V at the mode within the fit's accuracy.
    const Shaper fit = zv_zo(m);
    ++c.tally["zv-zo:fit"].checked;
    c.check("zv-zo:fit sum", std::abs(fit.sum() - 1), 1e-12, where(m));
    c.check("zv-zo:fit eq 2", std::abs(eq2(fit, m.period())), 1e-12, where(m));
    c.check("zv-zo:fit V at mode", vibration(fit, m.frequency_hz(), m.damping()), 1e-7, where(m));
    c.check("zv-zo:fit eq 5", max_abs_amplitude(fit) - 1, 1e-12, where(m));
  }
}

// The largest V over [f (1 - I/2), f (1 + I/2)] on 20001 points.
double band_peak(const Shaper& s, const Mode& m, double width) {
  double peak = 0;
  for (int i = 0; i <= 20000; ++i)
    peak = std::max(peak, vibration(s, m.frequency_hz() * (1 - width / 2 + width * i / 20000.0), m.damping()));
  return peak;
}

struct DesignKind {
  std::string name;
  std::function<void(const Mode&)> run;
};

void named_designs(Campaign& c, Random& r, long per_kind, double seconds, Clock::time_point start,
                   std::map<std::string, long>& ran) {
  const auto one = [&](const std::string& name, const Mode& m, const std::string& extra, auto&& design, auto&& check) {
    try {
      const DesignResult d = design();
      ++c.tally[name].checked;
      c.check(name + " sum", std::abs(d.shaper.sum() - 1), 1e-9, where(m, extra));
      check(d.shaper);
    } catch (const DesignError& e) {
      c.check(name + " designed", 1, 0.5, where(m, extra + " DesignError: " + e.what()));
    }
  };
  const std::vector<DesignKind> kinds = {
      {"zv-zo", [&](const Mode& m) {
         one("zv-zo", m, "", [&] { return design_zv_zo(m); }, [&](const Shaper& s) {
           c.check("zv-zo V at mode", vibration(s, m.frequency_hz(), m.damping()), 1e-9, where(m));
           c.check("zv-zo eq 2", std::abs(eq2(s, m.period())), 1e-9, where(m));
           c.check("zv-zo eq 5", max_abs_amplitude(s) - 1, 1e-9, where(m));
         });
       }},
      {"si-zo", [&](const Mode& m) {
         const double w = r.uniform(0.05, 0.4);
         const std::string x = " I = " + full(w);
         one("si-zo", m, x, [&] { return design_si_zo(m, w); }, [&](const Shaper& s) {
           c.check("si-zo band V", band_peak(s, m, w) - 0.05, 0.05 * 1e-6, where(m, x));
           c.check("si-zo eq 2", std::abs(eq2(s, m.period())), 1e-9, where(m, x));
           c.check("si-zo eq 5", max_abs_amplitude(s) - 1, 1e-9, where(m, x));
         });
       }},
      {"si", [&](const Mode& m) {
         const double w = r.uniform(0.05, 0.4);
         const std::string x = " I = " + full(w);
         one("si", m, x, [&] { return design_si(m, w); }, [&](const Shaper& s) {
           c.check("si band V", band_peak(s, m, w) - 0.05, 0.05 * 1e-6, where(m, x));
           double neg = 0;
           for (const Impulse& p : s.impulses()) neg = std::max(neg, -p.amplitude);
           c.check("si positive", neg, 1e-9, where(m, x));
         });
       }},
      {"um-si", [&](const Mode& m) {
         const double w = r.uniform(0.05, 0.4);
         const std::string x = " I = " + full(w);
         one("um-si", m, x, [&] { return design_um_si(m, w); }, [&](const Shaper& s) {
           c.check("um-si band V", band_peak(s, m, w) - 0.05, 0.05 * 1e-6, where(m, x));
           double off = 0;
           for (const Impulse& p : s.impulses()) off = std::max(off, std::abs(std::abs(p.amplitude) - 1));
           c.check("um-si unity", off, 1e-9, where(m, x));
         });
       }},
      {"ro", [&](const Mode& m) {
         const double bound = r.uniform(0.0, 0.25);
         const std::string x = " max_overtravel = " + full(bound);
         one("ro", m, x, [&] { return design_reduced_overtravel(m, bound); }, [&](const Shaper& s) {
           c.check("ro V at mode", vibration(s, m.frequency_hz(), m.damping()), 1e-9, where(m, x));
           c.check("ro eq 2", std::max(0.0, eq2(s, m.period()) - bound), 1e-9, where(m, x));
           c.check("ro eq 5", max_abs_amplitude(s) - 1, 1e-9, where(m, x));
         });
       }},
      {"sna", [&](const Mode& m) {
         const double neg = r.uniform(0.05, 1.0);
         const std::string x = " negative = " + full(neg);
         one("sna", m, x, [&] { return design_sna(m, neg); }, [&](const Shaper& s) {
           c.check("sna V at mode", vibration(s, m.frequency_hz(), m.damping()), 1e-9, where(m, x));
           double lowest = 0;
           for (const Impulse& p : s.impulses()) lowest = std::min(lowest, p.amplitude);
           c.check("sna negative", std::max(0.0, -lowest - neg), 1e-9, where(m, x));
         });
       }},
  };
  // Round robin, so a time bound cuts every kind to about the same count.
  for (long k = 0; k < per_kind; ++k) {
    if (std::chrono::duration<double>(Clock::now() - start).count() > seconds) break;
    for (const DesignKind& kind : kinds) {
      const Mode m(r.log_uniform(0.01, 100.0), r.uniform(0.0, 0.3));
      kind.run(m);
      ++ran[kind.name];
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  double modes = 1e6, designs = 200, seconds = 1800, solved_every = 100;
  unsigned seed = 1;
  for (int i = 1; i < argc; i += 2) {
    const std::string a = argv[i];
    if (i + 1 >= argc) {
      std::fprintf(stderr, "inshape_soak_properties: %s needs a value\n", a.c_str());
      return 2;
    }
    if (a == "--modes") modes = std::atof(argv[i + 1]);
    else if (a == "--designs") designs = std::atof(argv[i + 1]);
    else if (a == "--seconds") seconds = std::atof(argv[i + 1]);
    else if (a == "--solved-every") solved_every = std::atof(argv[i + 1]);
    else if (a == "--seed") seed = unsigned(std::atoi(argv[i + 1]));
    else {
      std::fprintf(stderr, "inshape_soak_properties: unknown option '%s' (allowed: --modes N, --designs M, "
                           "--seconds S, --solved-every K, --seed K)\n", a.c_str());
      return 2;
    }
  }
  if (!(modes >= 0 && modes <= 1e10) || !(designs >= 0 && designs <= 1e8) || !(seconds > 0) ||
      !(solved_every >= 1 && solved_every <= 1e10)) {
    std::fprintf(stderr, "inshape_soak_properties: --modes in [0, 1e10], --designs in [0, 1e8], --seconds > 0, "
                         "--solved-every in [1, 1e10]\n");
    return 2;
  }
  Campaign c;
  Random r(seed);
  const auto start = Clock::now();
  closed_forms(c, r, static_cast<long>(modes), static_cast<long>(solved_every));
  const double t_closed = std::chrono::duration<double>(Clock::now() - start).count();
  std::map<std::string, long> ran;
  // The named designs get what is left of the time bound (they stop starting new rounds after it).
  named_designs(c, r, static_cast<long>(designs), seconds, start, ran);
  const double t_all = std::chrono::duration<double>(Clock::now() - start).count();

  std::printf("inshape_soak_properties: seed %u, %.0f random modes x %zu families + the ZV-ZO fit (ei, ei2, ei3, "
              "um-ei on every %.0fth mode) (%.1f s); named designs (%.1f s):",
              seed, modes, families().size(), solved_every, t_closed, t_all - t_closed);
  for (const auto& [name, n] : ran) std::printf(" %s %ld", name.c_str(), n);
  std::printf("\n%-24s %10s %11s %8s %9s %12s %9s\n", "check", "shapers", "checks", "failed", "rejected", "worst/tol",
              "time [s]");
  for (const auto& [name, t] : c.tally) {
    std::printf("%-24s %10ld %11ld %8ld %9ld %12.3g", name.c_str(), t.checked, t.evaluations, t.failed, t.rejected, t.worst);
    if (t.seconds > 0) std::printf(" %9.2f", t.seconds);
    std::printf("\n");
    if (!t.first_failure.empty()) std::printf("    first failure: %s\n", t.first_failure.c_str());
  }
  const bool late = t_all > seconds;
  if (late) std::printf("TIME BOUND EXCEEDED: %.1f s > %.1f s\n", t_all, seconds);
  const bool short_designs = std::any_of(ran.begin(), ran.end(), [&](const auto& p) { return static_cast<double>(p.second) < designs; });
  if (short_designs) std::printf("note: the time bound cut the named designs short of %.0f each\n", designs);
  std::printf("%s: %ld failed checks in %.1f s\n", c.failures == 0 && !late ? "PASS" : "FAIL", c.failures, t_all);
  return c.failures == 0 && !late ? 0 : 1;
}
