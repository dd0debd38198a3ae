// The certified multi-start designer (see design.hpp).
#include <algorithm>
#include <chrono>
#include <utility>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>
#include <random>

#include <fmt/format.h>
#include <Eigen/Core>
#include <nlopt.hpp>

#include "design/maps.hpp"
#include "design/problem.hpp"
#include "detail/check.hpp"
#include "detail/vibration.hpp"
#include "inshape/error.hpp"
#include "inshape/families.hpp"

namespace inshape {

using design_detail::BandSample;
using design_detail::Problem;
using design_detail::ZeroCondition;

VibrationConstraint VibrationConstraint::zero_vibration(const Mode& mode, int derivatives) {
  VibrationConstraint c;
  c.mode = mode;
  c.kind = Kind::kZeroVibration;
  c.derivatives = derivatives;
  return c;
}

VibrationConstraint VibrationConstraint::specified_insensitivity(const Mode& mode, double insensitivity,
                                                                 double vtol) {
  detail::require_range(insensitivity, "insensitivity I", 0.0, 2.0, true, true);
  detail::require_range(vtol, "vibration tolerance", 0.0, 1.0, true, true);
  VibrationConstraint c;
  c.mode = mode;
  c.kind = Kind::kSpecifiedInsensitivity;
  c.vtol = vtol;
  c.band_lo_hz = mode.frequency_hz() * (1.0 - insensitivity / 2);
  c.band_hi_hz = mode.frequency_hz() * (1.0 + insensitivity / 2);
  return c;
}

std::string to_string(AmplitudeClass a) {
  switch (a) {
    case AmplitudeClass::kPositive: return "positive";
    case AmplitudeClass::kBounded: return "bounded";
    case AmplitudeClass::kUnityMagnitude: return "unity";
    case AmplitudeClass::kSpecifiedNegative: return "negative";
  }
  return "?";
}

std::string to_string(OvertravelConstraint o) {
  switch (o) {
    case OvertravelConstraint::kNone: return "none";
    case OvertravelConstraint::kZero: return "zero";
    case OvertravelConstraint::kAtMost: return "at-most";
  }
  return "?";
}

namespace {

constexpr double kZeroTolerance = 1e-9;
constexpr double kBandTolerance = 1e-6;  // relative to vtol
constexpr double kOvertravelTolerance = 1e-9;
constexpr int kBandGrid = 1200;
constexpr int kDampingGrid = 9;
constexpr int kMaxExchangeRounds = 30;

// Deterministic uniform [0, 1) from the raw engine output (std distributions vary by library).
struct Random {
  std::mt19937_64 engine;
  explicit Random(std::uint64_t seed) : engine(seed) {}
  double uniform() { return static_cast<double>(engine() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
};

void validate(const DesignSpec& spec) {
  using detail::invalid;
  if (spec.constraints.empty()) invalid("design: at least one vibration constraint (mode) is needed");
  for (std::size_t i = 0; i < spec.constraints.size(); ++i) {
    const VibrationConstraint& c = spec.constraints[i];
    const std::string where = fmt::format("design: constraint {}", i + 1);
    if (c.derivatives < 0 || c.derivatives > 6)
      invalid(fmt::format("{}: derivatives must be in [0, 6], got {}", where, c.derivatives));
    if (c.kind == VibrationConstraint::Kind::kSpecifiedInsensitivity) {
      detail::require_range(c.vtol, where + ": vtol", 0.0, 1.0, true, true);
      detail::require_positive(c.band_lo_hz, where + ": band low edge [Hz]");
      detail::require_positive(c.band_hi_hz, where + ": band high edge [Hz]");
      if (!(c.band_hi_hz > c.band_lo_hz))
        invalid(fmt::format("{}: band high edge ({} Hz) must exceed the low edge ({} Hz)", where, c.band_hi_hz,
                            c.band_lo_hz));
    }
    if (const auto& r = c.damping_range) {
      detail::require_range(r->lo, where + ": damping range low", 0.0, 1.0, false, true);
      detail::require_range(r->hi, where + ": damping range high", 0.0, 1.0, false, true);
      if (!(r->hi >= r->lo))
        invalid(fmt::format("{}: damping range high ({}) must be >= low ({})", where, r->hi, r->lo));
    }
  }
  if (spec.overtravel == OvertravelConstraint::kAtMost)
    detail::require_finite(spec.max_overtravel, "design: max overtravel");
  if (spec.amplitudes == AmplitudeClass::kSpecifiedNegative)
    detail::require_range(spec.negative_amplitude, "design: negative amplitude N", 0.0, 1.0, true, false);
  if (spec.impulses && (*spec.impulses < 2 || *spec.impulses > 40))
    invalid(fmt::format("design: impulses must be an integer in [2, 40] (unset: automatic), got {}", *spec.impulses));
  if (spec.max_impulses < 2 || spec.max_impulses > 40)
    invalid(fmt::format("design: max impulses must be in [2, 40], got {}", spec.max_impulses));
  detail::require_range(spec.improvement_threshold, "design: improvement threshold", 0.0, 1.0);
  if (spec.objective == DesignObjective::kMinimumOvertravel)
    detail::require_positive(spec.max_duration_s.value_or(0.0), "design: max duration [s] (needed by the minimum-overtravel objective)");
  else if (spec.max_duration_s)
    invalid("design: max duration applies to the minimum-overtravel objective only");
  if (spec.min_spacing_s) detail::require_range(*spec.min_spacing_s, "design: minimum spacing [s]", 0.0, 1e9);
  if (spec.reference_period_s) detail::require_range(*spec.reference_period_s, "design: reference period [s]", 0.0, 1e9, true);
  if (spec.max_partial_sum) detail::require_finite(*spec.max_partial_sum, "design: max partial sum");
  if (spec.min_partial_sum) detail::require_finite(*spec.min_partial_sum, "design: min partial sum");
  if (spec.cluster_window_s) detail::require_range(*spec.cluster_window_s, "design: cluster window [s]", 0.0, 1e9);
  if (spec.starts < 1 || spec.starts > 10000)
    invalid(fmt::format("design: starts must be in [1, 10000], got {}", spec.starts));
  if ((spec.amplitudes == AmplitudeClass::kUnityMagnitude || spec.amplitudes == AmplitudeClass::kSpecifiedNegative) &&
      spec.impulses && *spec.impulses % 2 == 0)
    invalid(fmt::format("design: {} amplitudes alternate and need an odd number of impulses, got impulses {}",
                        to_string(spec.amplitudes), *spec.impulses));
}

// The same mode listed twice adds the same equations twice (SLSQP then sees a rank-deficient
// Jacobian, and the equation count may exceed the unknowns): duplicates are merged before solving.
// Two constraints merge when they are the same kind on the same mode (frequency and damping equal
// to 1e-12 relative) with the same damping range; zero-vibration ones keep the larger derivative
// count (V = 0 with k derivatives implies it with fewer), insensitivity ones must also agree in
// band and vtol. `origin[k]` is the merged index of the caller's constraint k.
struct Merged {
  DesignSpec spec;
  std::vector<std::size_t> origin;
};
// 1e-12 relative as the user wrote the numbers: two decimal inputs each carry up to half an ulp of
// binary rounding, so their difference may exceed 1e-12 of them by an ulp (1 + 1e-12 is
// 1.0000889e-12 away from 1); 4 ulps of slack keep "1e-12 apart" merged.
bool near_equal(double a, double b) {
  const double m = std::max(std::abs(a), std::abs(b));
  return std::abs(a - b) <= 1e-12 * m + 4 * std::numeric_limits<double>::epsilon() * m;
}
bool same_range(const VibrationConstraint& a, const VibrationConstraint& b) {
  return a.damping_range.has_value() == b.damping_range.has_value() &&
         (!a.damping_range || (a.damping_range->lo == b.damping_range->lo && a.damping_range->hi == b.damping_range->hi));
}
std::optional<Merged> merge_duplicates(const DesignSpec& spec) {
  Merged m{spec, {}};
  m.spec.constraints.clear();
  for (const VibrationConstraint& c : spec.constraints) {
    std::size_t k = 0;
    for (; k < m.spec.constraints.size(); ++k) {
      VibrationConstraint& d = m.spec.constraints[k];
      if (d.kind != c.kind || !near_equal(d.mode.frequency_hz(), c.mode.frequency_hz()) || d.mode.damping() != c.mode.damping() ||
          !same_range(c, d))
        continue;
      if (c.kind == VibrationConstraint::Kind::kZeroVibration) {
        d.derivatives = std::max(d.derivatives, c.derivatives);
        break;
      }
      if (d.vtol == c.vtol && near_equal(d.band_lo_hz, c.band_lo_hz) && near_equal(d.band_hi_hz, c.band_hi_hz)) break;
    }
    if (k == m.spec.constraints.size()) m.spec.constraints.push_back(c);
    m.origin.push_back(k);
  }
  if (m.spec.constraints.size() == spec.constraints.size()) return std::nullopt;
  return m;
}
// The merged design's per-constraint figures back in the caller's order (one per constraint given).
DesignResult expand(DesignResult r, const Merged& m, const DesignSpec& original) {
  std::vector<double> v;
  std::vector<BandReport> bands;
  for (std::size_t k = 0; k < m.origin.size(); ++k) {
    // A constraint merged into a near-equal one (frequencies 1e-12 apart) gets V measured at its own
    // mode, not the other's, and a zero there counts in the certificate like any other.
    const VibrationConstraint& given = original.constraints[k];
    const VibrationConstraint& merged = m.spec.constraints[m.origin[k]];
    if (given.mode.frequency_hz() == merged.mode.frequency_hz() && given.mode.damping() == merged.mode.damping()) {
      v.push_back(r.vibration_at_modes.at(m.origin[k]));
    } else {
      v.push_back(residual_vibration(r.shaper, given.mode.frequency_hz(), given.mode.damping()));
      if (given.kind == VibrationConstraint::Kind::kZeroVibration)
        r.max_constraint_violation = std::max(r.max_constraint_violation, v.back() / kZeroTolerance);
    }
    if (original.constraints[k].kind != VibrationConstraint::Kind::kSpecifiedInsensitivity) continue;
    std::size_t band = 0;  // the merged constraint's band: the insensitivity constraints before it
    for (std::size_t j = 0; j < m.origin[k]; ++j)
      band += m.spec.constraints[j].kind == VibrationConstraint::Kind::kSpecifiedInsensitivity;
    bands.push_back(r.bands.at(band));
  }
  r.vibration_at_modes = std::move(v);
  r.bands = std::move(bands);
  return r;
}

// Everything about one spec that does not depend on n.
struct Context {
  const DesignSpec& spec;
  double tau_ref;                // seconds
  double longest_period;         // normalized
  std::vector<BandSample> initial_samples;
};

// Coincident impulses act as one whose amplitude is their sum, which would escape the bounds of
// eq 5 (two impulses of 1 and 0.8 at one instant are one impulse of 1.8). Unless the user sets a
// spacing, classes with negative impulses keep impulses kDefaultSpacing periods apart.
constexpr double kDefaultSpacing = 0.005;
double effective_spacing(const DesignSpec& spec, double tau_ref) {
  if (spec.min_spacing_s) return *spec.min_spacing_s;
  if (spec.amplitudes == AmplitudeClass::kPositive) return 0.0;
  return kDefaultSpacing * tau_ref;
}

// Clusters. Spacing alone does not stop a cluster: two +1 impulses 0.005 tau apart still act as one
// impulse of amplitude ~2 at the mode (|1 + exp(j w d)| = 2 cos(w d / 2)), so a bounded design could
// defeat |A_i| <= 1 (seed eq 5) with +1/+1 pairs. For the classes with amplitude bounds that bind
// (bounded, specified negative), every run of consecutive impulses i..j obeys
//   |A_i + ... + A_j| <= B + (t_j - t_i) / window,
// B the class's amplitude bound (1; 1 + N for specified negative): a run with zero span is one
// impulse within the bound, and the allowance grows linearly with the span until, at one window,
// any two impulses of the class are free again. The window is kClusterWindow x the shortest period
// the spec constrains (1 / the highest mode frequency or band edge): a third of a period, where two
// +1 impulses act on the mode as one of 2 cos(pi / 3) = 1, so a pair at the window's edge is worth
// no more than one impulse within eq 5 (in between, a pair's effect on the mode stays below ~1.3).
// The seed's ZV-ZO (eq 6: 0.8164, 1, -0.8164 at 0, 0.6451, 0.7902 tau) needs window <= 0.79 tau
// for its first pair and is unaffected. Unity-magnitude shapers (+1, -1, ...) satisfy the rule by
// construction; positive amplitudes cannot exceed their sum.
constexpr double kClusterWindow = 1.0 / 3.0;
double cluster_window(const DesignSpec& spec) {
  if (spec.cluster_window_s) return *spec.cluster_window_s;
  if (spec.amplitudes != AmplitudeClass::kBounded && spec.amplitudes != AmplitudeClass::kSpecifiedNegative) return 0.0;
  double f_max = 0.0;
  for (const VibrationConstraint& c : spec.constraints)
    f_max = std::max(f_max, c.kind == VibrationConstraint::Kind::kSpecifiedInsensitivity ? c.band_hi_hz : c.mode.frequency_hz());
  return kClusterWindow / f_max;
}
double cluster_bound(const DesignSpec& spec) {
  return spec.amplitudes == AmplitudeClass::kSpecifiedNegative ? 1.0 + spec.negative_amplitude : 1.0;
}

// A zero-vibration constraint with a damping range holds V = 0 at three damping values: the range's
// ends and the mode's own damping when it lies strictly inside (else the middle), solved and
// certified on the same set. V = 0 cannot hold on a whole range; between the points V is small but
// not zero (a bound over the range is an 'si' constraint). The inner point is the mode's damping so
// that the constraint keeps its promise at the mode itself, and so that the same mode listed again
// without the range, or at either end, adds no condition (make_problem merges equal zeros; a fourth
// zero so close to the others lengthened the shaper, 4 -> 5 impulses). The ends are the range's
// values exactly, for the same reason.
std::vector<double> zero_dampings(const VibrationConstraint& c) {
  if (!c.damping_range) return {c.mode.damping()};
  const double lo = c.damping_range->lo, hi = c.damping_range->hi, zeta = c.mode.damping();
  if (hi == lo) return {lo};
  return {lo, zeta > lo && zeta < hi ? zeta : 0.5 * (lo + hi), hi};
}

std::vector<double> damping_values(const VibrationConstraint& c, int count) {
  if (!c.damping_range) return {c.mode.damping()};
  const auto [lo, hi] = *c.damping_range;
  if (hi == lo) return {lo};
  std::vector<double> z;
  for (int i = 0; i < count; ++i) z.push_back(lo + (hi - lo) * i / (count - 1));
  return z;
}

Problem make_problem(const Context& ctx, int n) {
  const DesignSpec& spec = ctx.spec;
  Problem p;
  p.n = n;
  p.amplitude_variable.assign(static_cast<std::size_t>(n), -1);
  p.fixed_amplitude.assign(static_cast<std::size_t>(n), 0.0);
  for (int i = 0; i < n; ++i) {
    const std::size_t ui = static_cast<std::size_t>(i);
    switch (spec.amplitudes) {
      case AmplitudeClass::kPositive:
      case AmplitudeClass::kBounded:
        p.amplitude_variable[ui] = p.free_amplitudes++;
        p.lower.push_back(spec.amplitudes == AmplitudeClass::kPositive ? 0.0 : -1.0);
        p.upper.push_back(1.0);
        break;
      case AmplitudeClass::kUnityMagnitude:
        p.fixed_amplitude[ui] = i % 2 == 0 ? 1.0 : -1.0;
        break;
      case AmplitudeClass::kSpecifiedNegative:
        if (i % 2 == 1) {
          p.fixed_amplitude[ui] = -spec.negative_amplitude;
        } else {
          p.amplitude_variable[ui] = p.free_amplitudes++;
          p.lower.push_back(0.0);
          p.upper.push_back(1.0 + spec.negative_amplitude);
        }
        break;
    }
  }
  p.sum_constraint = p.free_amplitudes > 0;
  const double spacing = effective_spacing(spec, ctx.tau_ref) / ctx.tau_ref;
  for (int k = 1; k < n; ++k) {
    p.lower.push_back(spacing);
    p.upper.push_back(std::max(10.0 * ctx.longest_period, 4.0 * spacing));
  }
  for (const VibrationConstraint& c : spec.constraints)
    if (c.kind == VibrationConstraint::Kind::kZeroVibration)
      for (double z : zero_dampings(c)) {
        // A zero already asked for (the same mode in two constraints, e.g. once with a damping range
        // that contains its damping) is one condition: repeated equations make the problem
        // degenerate for SLSQP.
        const double omega = 2 * std::numbers::pi * c.mode.frequency_hz() * ctx.tau_ref;
        const auto same = std::find_if(p.zeros.begin(), p.zeros.end(), [&](const ZeroCondition& q) {
          return q.zeta == z && near_equal(q.omega, omega);
        });
        if (same != p.zeros.end()) same->derivatives = std::max(same->derivatives, c.derivatives);
        else p.zeros.push_back({omega, z, c.derivatives});
      }
  p.samples = ctx.initial_samples;
  p.overtravel = spec.overtravel;
  p.max_overtravel = spec.max_overtravel;
  p.objective = spec.objective;
  p.max_duration = spec.max_duration_s.value_or(0.0) / ctx.tau_ref;
  p.max_partial_sum = spec.max_partial_sum.value_or(NAN);
  p.min_partial_sum = spec.min_partial_sum.value_or(NAN);
  p.cluster_window = cluster_window(spec) / ctx.tau_ref;
  p.cluster_bound = cluster_bound(spec);
  return p;
}

struct Certificate {
  double violation = INFINITY;  // max over constraints of (residual / tolerance); <= 1 is certified
  std::string worst;            // which constraint
  std::vector<BandReport> bands;
  std::vector<BandSample> worst_samples;  // band points above vtol, for the exchange
  std::vector<BandSample> peaks;          // every refined local maximum of V over the bands
  std::vector<double> vibration_at_modes;
};

// An impulse the solver drove to (numerically) zero amplitude acts on nothing; the amplitudes are
// O(1) (sum 1, ZO bounds |A| <= 1), so below this they are zero to the printed ten decimals.
constexpr double kZeroAmplitude = 1e-10;

// The time residual vibration is measured from: the last impulse that acts (issue 27). A trailing
// zero-amplitude impulse must not move it: on a damped mode V decays as exp(-zeta w t_ref), so
// zv-zo at damping 0.95 "certified" [1, 0, -0] at [0, 0.0088, 3.845] s (the unshaped step) with
// V = 1.1e-10 only because the zero at 3.845 s measured V 3.8 periods late.
double reference_time(const std::vector<Impulse>& p) {
  for (std::size_t i = p.size(); i-- > 1;)
    if (std::abs(p[i].amplitude) > kZeroAmplitude) return p[i].time;
  return p.front().time;
}

double band_vibration(const std::vector<Impulse>& p, double omega, double zeta) {
  return std::abs(detail::vibration_vector(p, omega, zeta, reference_time(p)));
}

// V at count + 1 evenly spaced frequencies w_lo + k dw, without a sin/cos/exp per sample: each
// impulse's term A_i exp(w q_i), q_i = zeta (t_i - t_n) + j sqrt(1 - zeta^2) t_i (the vibration
// vector of detail/vibration.hpp), is geometric in k with ratio exp(dw q_i), so one complex
// multiply per impulse and sample steps it. The terms are re-seeded by direct evaluation every
// kReseed samples, which keeps the recurrence's rounding growth below ~1e-14 relative.
void band_grid(const std::vector<Impulse>& p, double w_lo, double dw, double zeta, int count, std::vector<double>& v) {
  constexpr int kReseed = 128;
  const Eigen::Index n = static_cast<Eigen::Index>(p.size());
  const double tn = reference_time(p), root = std::sqrt(1 - zeta * zeta);
  Eigen::ArrayXcd q(n), ratio(n), term(n);
  Eigen::ArrayXd amp(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Impulse& imp = p[static_cast<std::size_t>(i)];
    q(i) = {zeta * (imp.time - tn), root * imp.time};
    amp(i) = imp.amplitude;
  }
  ratio = (dw * q).exp();
  v.resize(static_cast<std::size_t>(count) + 1);
  for (int k = 0; k <= count; ++k) {
    if (k % kReseed == 0) term = amp * ((w_lo + dw * k) * q).exp();
    else term *= ratio;
    v[static_cast<std::size_t>(k)] = std::abs(term.sum());
  }
}

// Normalized-time impulses checked against every constraint of the spec.
Certificate certify(const Context& ctx, const std::vector<Impulse>& p) {
  const DesignSpec& spec = ctx.spec;
  Certificate cert;
  cert.violation = 0.0;
  auto note = [&](double v, const std::string& what) {
    if (!(v <= cert.violation)) cert.violation = std::isfinite(v) ? v : INFINITY, cert.worst = what;
  };
  double sum = 0.0, moment = 0.0;
  for (const Impulse& q : p) sum += q.amplitude, moment += q.amplitude * q.time;
  note(std::abs(sum - 1.0) / 1e-12, "sum of amplitudes = 1");
  if (spec.overtravel == OvertravelConstraint::kZero)
    note(std::abs(moment) / kOvertravelTolerance, "zero overtravel (eq 4)");
  if (spec.overtravel == OvertravelConstraint::kAtMost)
    note((moment - spec.max_overtravel) / kOvertravelTolerance, "overtravel bound (eq 3)");
  double partial = 0.0;
  for (const Impulse& q : p) {
    partial += q.amplitude;
    if (spec.max_partial_sum) note((partial - *spec.max_partial_sum) / 1e-9, "max partial sum");
    if (spec.min_partial_sum) note((*spec.min_partial_sum - partial) / 1e-9, "min partial sum");
  }
  if (spec.objective == DesignObjective::kMinimumOvertravel)
    note((p.back().time - spec.max_duration_s.value_or(0.0) / ctx.tau_ref) / (1e-9 * (1 + p.back().time)), "duration bound");
  const double spacing = effective_spacing(spec, ctx.tau_ref) / ctx.tau_ref;
  for (std::size_t i = 1; i < p.size(); ++i)
    if (spacing > 0) note((spacing - (p[i].time - p[i - 1].time)) / (1e-9 * spacing), "minimum spacing");
  if (const double window = cluster_window(spec) / ctx.tau_ref; window > 0) {
    const double bound = cluster_bound(spec);
    for (std::size_t i = 0; i + 1 < p.size(); ++i) {
      double run = p[i].amplitude;
      for (std::size_t j = i + 1; j < p.size(); ++j) {
        run += p[j].amplitude;
        note((std::abs(run) - bound - (p[j].time - p[i].time) / window) / 1e-9, "cluster bound (eq 5 for runs)");
      }
    }
  }
  for (std::size_t c = 0; c < spec.constraints.size(); ++c) {
    const VibrationConstraint& vc = spec.constraints[c];
    const double omega0 = 2 * std::numbers::pi * vc.mode.frequency_hz() * ctx.tau_ref;
    cert.vibration_at_modes.push_back(band_vibration(p, omega0, vc.mode.damping()));
    if (vc.kind == VibrationConstraint::Kind::kZeroVibration) {
      for (double z : zero_dampings(vc)) {
        const double t_ref = reference_time(p);
        for (int k = 0; k <= vc.derivatives; ++k) {
          std::complex<double> w = 0.0;
          const double sigma = z * omega0, wd = omega0 * std::sqrt(1 - z * z);
          for (const Impulse& q : p)
            w += q.amplitude * std::pow(q.time, k) *
                 std::exp(std::complex<double>(sigma * (q.time - t_ref), wd * q.time));
          note(std::abs(w) / kZeroTolerance, fmt::format("zero vibration at mode {} (derivative {})", c + 1, k));
        }
      }
      continue;
    }
    // Dense grid, then golden-section refinement of each local maximum.
    BandReport band{vc.band_lo_hz, vc.band_hi_hz, vc.mode.damping(), vc.mode.damping(), vc.vtol, 0.0};
    const std::vector<double> zetas = damping_values(vc, kDampingGrid);
    band.damping_lo = zetas.front(), band.damping_hi = zetas.back();
    const double w_lo = 2 * std::numbers::pi * vc.band_lo_hz * ctx.tau_ref;
    const double w_hi = 2 * std::numbers::pi * vc.band_hi_hz * ctx.tau_ref;
    std::vector<double> v;
    for (double z : zetas) {
      band_grid(p, w_lo, (w_hi - w_lo) / kBandGrid, z, kBandGrid, v);
      for (int i = 0; i <= kBandGrid; ++i) {
        const std::size_t ui = static_cast<std::size_t>(i);
        const bool peak = (i == 0 || v[ui] >= v[ui - 1]) && (i == kBandGrid || v[ui] >= v[ui + 1]);
        if (!peak) continue;
        double best_w = w_lo + (w_hi - w_lo) * i / kBandGrid, best_v = v[ui];
        if (i > 0 && i < kBandGrid) {  // golden section on the bracketing cells
          double a = w_lo + (w_hi - w_lo) * (i - 1) / kBandGrid, b = w_lo + (w_hi - w_lo) * (i + 1) / kBandGrid;
          const double g = (std::sqrt(5.0) - 1) / 2;
          double x1 = b - g * (b - a), x2 = a + g * (b - a);
          double f1 = band_vibration(p, x1, z), f2 = band_vibration(p, x2, z);
          for (int it = 0; it < 60; ++it) {
            if (f1 > f2) b = x2, x2 = x1, f2 = f1, x1 = b - g * (b - a), f1 = band_vibration(p, x1, z);
            else a = x1, x1 = x2, f1 = f2, x2 = a + g * (b - a), f2 = band_vibration(p, x2, z);
          }
          if (std::max(f1, f2) > best_v) best_v = std::max(f1, f2), best_w = f1 > f2 ? x1 : x2;
        }
        band.max_vibration = std::max(band.max_vibration, best_v);
        cert.peaks.push_back({best_w, z, vc.vtol});
        if (best_v > vc.vtol * (1 + kBandTolerance / 4)) cert.worst_samples.push_back({best_w, z, vc.vtol});
      }
    }
    note((band.max_vibration - vc.vtol) / (kBandTolerance * vc.vtol), fmt::format("band of mode {} (V <= {})", c + 1, vc.vtol));
    cert.bands.push_back(band);
  }
  return cert;
}

struct Attempt {
  bool timed_out = false;         // stopped by run_start's deadline
  std::vector<Impulse> impulses;  // normalized time
  Certificate certificate;
  std::string status;
  int rounds = 0;
  double objective = INFINITY;
};

constexpr const char* kStalled = "stopped: constraint violation no longer falling";

std::string status_name(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return "success";
    case nlopt::STOPVAL_REACHED: return "stopval reached";
    case nlopt::FTOL_REACHED: return "ftol reached";
    case nlopt::XTOL_REACHED: return "xtol reached";
    case nlopt::MAXEVAL_REACHED: return "maxeval reached";
    case nlopt::MAXTIME_REACHED: return "maxtime reached";
    default: return fmt::format("nlopt result {}", static_cast<int>(r));
  }
}

// Did the solver meet the constraints it was given (equalities and the current band samples)?
bool meets_samples(const Problem& problem, const std::vector<double>& x) {
  std::vector<double> eq(static_cast<std::size_t>(problem.equality_count()) + 1),
      in(static_cast<std::size_t>(problem.inequality_count()) + 1);
  problem.equalities(x.data(), eq.data(), nullptr);
  problem.inequalities(x.data(), in.data(), nullptr);
  for (int i = 0; i < problem.equality_count(); ++i)
    if (std::abs(eq[static_cast<std::size_t>(i)]) > 1e-7) return false;
  for (int i = 0; i < problem.inequality_count(); ++i)
    if (in[static_cast<std::size_t>(i)] > 1e-5) return false;
  return true;
}

struct Counters {
  int runs = 0;
  int certified = 0;
  long evaluations = 0;
};

// One SLSQP start with the band exchange loop. The problem's sample set persists across starts.
// Limits of one start: SLSQP evaluations per solve, and exchange rounds. `stall`: stop a solve
// whose constraint violation has stopped falling (Stall below); 0 never stops early.
struct StartLimits {
  int evaluations = 1000;
  int rounds = kMaxExchangeRounds;
  int stall = 0;
};

// A solve that is not getting feasible. Measured on the design-grid bench (docs/performance.md,
// issue 12, fifth pass): most map-path SI-ZO polishes that fail do not stop by themselves. SLSQP
// zigzags next to the constraint set, the zero-overtravel equality (seed eq 4) or the band,
// violated by 1e-6 to 1e-3 for all 250 evaluations, and a third of SI-ZO's evaluations went to
// such polishes. A polish that certifies is feasible to 1e-6 after a median of 10 evaluations.
// Rule: after `window` x 2 evaluations, a solve whose smallest constraint violation so far is
// above kStallViolation and is not below half of what it was `window` evaluations earlier is
// stopped (NLopt's forced stop), as failed.
constexpr double kStallViolation = 1e-6;
struct Stall {
  int window = 0;  // 0: off
  double equality = 0.0, inequality = 0.0;  // the current point's worst rows (NLopt evaluates f, then the constraints)
  bool evaluated = false;
  std::vector<double> best;  // smallest violation up to each evaluated point
  // Called at the start of each objective evaluation: records the previous point; true to stop.
  bool next() {
    if (window <= 0) return false;
    if (evaluated) best.push_back(std::min(best.empty() ? INFINITY : best.back(), std::max(equality, inequality)));
    evaluated = false, equality = 0.0, inequality = 0.0;
    const std::size_t k = best.size();
    return k > 2 * static_cast<std::size_t>(window) && best[k - 1] > kStallViolation &&
           best[k - 1] > 0.5 * best[k - 1 - static_cast<std::size_t>(window)];
  }
};
struct Callback {
  Problem* problem;
  Stall stall;
  std::optional<std::chrono::steady_clock::time_point> deadline;
  bool timed_out = false;
};

// `deadline`: a wall-clock bound of the start (issue 27), unset: none; a start past it ends with
// Attempt::timed_out and no impulses.
Attempt run_start(const Context& ctx, Problem& problem, std::vector<double> x, Counters& counters,
                  StartLimits limits = {}, std::optional<std::chrono::steady_clock::time_point> deadline = {}) {
  Attempt attempt;
  const int dim = problem.dimension();
  for (int round = 0; round <= limits.rounds; ++round) {
    nlopt::opt opt(nlopt::LD_SLSQP, static_cast<unsigned>(dim));
    opt.set_lower_bounds(problem.lower);
    opt.set_upper_bounds(problem.upper);
    Callback callback{&problem, Stall{}, deadline};
    callback.stall.window = limits.stall;
    opt.set_min_objective(
        [](unsigned, const double* xv, double* grad, void* data) {
          Callback* c = static_cast<Callback*>(data);
          if (c->stall.next()) throw nlopt::forced_stop();
          if (c->deadline && std::chrono::steady_clock::now() > *c->deadline) {
            c->timed_out = true;
            throw nlopt::forced_stop();
          }
          return c->problem->objective_value(xv, grad);
        },
        &callback);
    const int me = problem.equality_count(), mi = problem.inequality_count();
    if (me > 0)
      opt.add_equality_mconstraint(
          [](unsigned m, double* result, unsigned, const double* xv, double* grad, void* data) {
            Callback* c = static_cast<Callback*>(data);
            c->problem->equalities(xv, result, grad);
            for (unsigned i = 0; i < m; ++i) c->stall.equality = std::max(c->stall.equality, std::abs(result[i]));
            c->stall.evaluated = true;
          },
          &callback, std::vector<double>(static_cast<std::size_t>(me), 1e-13));
    if (mi > 0)
      opt.add_inequality_mconstraint(
          [](unsigned m, double* result, unsigned, const double* xv, double* grad, void* data) {
            Callback* c = static_cast<Callback*>(data);
            c->problem->inequalities(xv, result, grad);
            for (unsigned i = 0; i < m; ++i) c->stall.inequality = std::max(c->stall.inequality, result[i]);
            c->stall.evaluated = true;
          },
          &callback, std::vector<double>(static_cast<std::size_t>(mi), 1e-12));
    opt.set_xtol_rel(1e-10);
    opt.set_ftol_rel(1e-11);
    opt.set_maxeval(limits.evaluations);
    for (std::size_t j = 0; j < x.size(); ++j) x[j] = std::clamp(x[j], problem.lower[j], problem.upper[j]);
    double f = 0.0;
    nlopt::result r = nlopt::FAILURE;
    try {
      r = opt.optimize(x, f);
      attempt.status = status_name(r);
    } catch (const nlopt::roundoff_limited&) {
      attempt.status = "roundoff limited";
    } catch (const nlopt::forced_stop&) {
      attempt.status = kStalled;
    } catch (const std::exception& e) {
      attempt.status = e.what();
    }
    counters.evaluations += opt.get_numevals();
    ++counters.runs;
    if (callback.timed_out) {
      attempt.timed_out = true;
      attempt.impulses.clear();
      return attempt;
    }
    std::vector<double> a, t;
    problem.decode(x.data(), a, t);
    if (!std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); })) break;
    double s = 0.0;
    for (double ai : a) s += ai;
    if (!(std::abs(s) > 0.5)) break;
    attempt.impulses.clear();
    for (std::size_t i = 0; i < a.size(); ++i)
      attempt.impulses.push_back({problem.sum_constraint ? a[i] / s : a[i], t[i]});
    attempt.certificate = certify(ctx, attempt.impulses);
    // The division by the sum above would hide a solver that stopped short of the sum constraint
    // and push a bounded amplitude past its bound (seed eq 5: |A_i| <= 1), which the certificate's
    // checks on the normalized impulses cannot see: such a start has not met its constraints.
    if (problem.sum_constraint && !(std::abs(s - 1.0) <= 1e-9)) {
      attempt.certificate.violation = std::max(attempt.certificate.violation, std::abs(s - 1.0) / 1e-9);
      attempt.certificate.worst = "sum of amplitudes = 1 (before normalization; eq 5 bounds)";
    }
    attempt.rounds = round;
    attempt.objective = problem.objective_value(x.data(), nullptr);
    if (attempt.certificate.violation <= 1.0) {
      ++counters.certified;
      return attempt;
    }
    // Only band violations between the samples are repaired by the exchange: if the solver did not
    // even meet the constraints it was given, this start has failed.
    if (attempt.certificate.worst.rfind("band", 0) != 0 || attempt.certificate.worst_samples.empty()) break;
    if (!meets_samples(problem, x)) break;
    // Add the (at most two) worst band points not already sampled.
    std::vector<BandSample> worst = attempt.certificate.worst_samples;
    std::sort(worst.begin(), worst.end(), [&](const BandSample& lhs, const BandSample& rhs) {
      return band_vibration(attempt.impulses, lhs.omega, lhs.zeta) / lhs.vtol > band_vibration(attempt.impulses, rhs.omega, rhs.zeta) / rhs.vtol;
    });
    int added = 0;
    for (const BandSample& b : worst) {
      const bool known = std::any_of(problem.samples.begin(), problem.samples.end(), [&](const BandSample& q) {
        return std::abs(q.omega - b.omega) < 1e-9 * b.omega && q.zeta == b.zeta;
      });
      if (known) continue;
      problem.samples.push_back(b);
      if (++added == 2) break;
    }
    if (added == 0) break;
  }
  return attempt;
}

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
  const auto try_family = [&](auto&& make) {
    try {
      from_impulses(make().impulses());
    } catch (const std::exception&) {
    }
  };
  try_family([&] { return zv(m); });
  try_family([&] { return zvd(m); });
  try_family([&] { return ei(m, v); });
  try_family([&] { return mzv(m); });
  try_family([&] { return um_zv(m); });
  try_family([&] { return sna(m, spec.amplitudes == AmplitudeClass::kSpecifiedNegative ? spec.negative_amplitude : 0.5); });
  try_family([&] { return zvdd(m); });
  try_family([&] { return ei2(m); });
  try_family([&] { return um_zvd(m); });
  try_family([&] { return um_ei(m); });
  try_family([&] { return ei3(m); });
  try_family([&] { return zv_dn(m, n - 2); });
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

DesignResult finish(const Context& ctx, const Attempt& a, const Counters& counters, double seconds,
                    std::vector<ImpulseCountRow> table, const char* path) {
  // Zero-amplitude impulses are not reported (issue 27): the shaper is the impulses that act. The
  // first stays (it is t = 0); the sum is restored (what is dropped is below kZeroAmplitude each).
  std::vector<Impulse> p;
  for (std::size_t i = 0; i < a.impulses.size(); ++i)
    if (i == 0 || std::abs(a.impulses[i].amplitude) > kZeroAmplitude) p.push_back(a.impulses[i]);
  if (p.size() < a.impulses.size() && ctx.spec.amplitudes != AmplitudeClass::kUnityMagnitude) {
    double sum = 0.0;
    for (const Impulse& q : p) sum += q.amplitude;
    for (Impulse& q : p) q.amplitude /= sum;
  }
  for (Impulse& q : p) q.time *= ctx.tau_ref;
  p.front().time = 0.0;
  Shaper shaper(std::move(p));
  const VibrationConstraint& first = ctx.spec.constraints.front();
  const double vtol = first.kind == VibrationConstraint::Kind::kSpecifiedInsensitivity ? first.vtol : 0.05;
  return DesignResult{
      .shaper = shaper,
      .impulses = static_cast<int>(shaper.size()),
      .duration_s = shaper.duration(),
      .normalized_overtravel = shaper.normalized_overtravel(ctx.tau_ref),
      .reference_period_s = ctx.tau_ref,
      .sum = shaper.sum(),
      .vibration_at_modes = a.certificate.vibration_at_modes,
      .bands = a.certificate.bands,
      .insensitivity = insensitivity(shaper, first.mode, vtol),
      .max_constraint_violation = a.certificate.violation,
      .solver_status = a.status,
      .algorithm = "NLopt LD_SLSQP",
      .starts_run = counters.runs,
      .certified_starts = counters.certified,
      .exchange_rounds = a.rounds,
      .evaluations = counters.evaluations,
      .solve_time_s = seconds,
      .impulse_table = std::move(table),
      .solver_path = path,
  };
}

Context make_context(const DesignSpec& spec) {
  const double tau_ref = spec.reference_period_s.value_or(spec.constraints.front().mode.period());
  Context ctx{spec, tau_ref, 0.0, {}};
  for (const VibrationConstraint& c : spec.constraints) {
    ctx.longest_period = std::max(ctx.longest_period, c.mode.period() / tau_ref);
    if (c.kind != VibrationConstraint::Kind::kSpecifiedInsensitivity) continue;
    for (double z : damping_values(c, 3))
      for (int i = 0; i <= 10; ++i) {
        const double f = c.band_lo_hz + (c.band_hi_hz - c.band_lo_hz) * i / 10.0;
        ctx.initial_samples.push_back({2 * std::numbers::pi * f * tau_ref, z, c.vtol});
      }
  }
  return ctx;
}

using Clock = std::chrono::steady_clock;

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

// `trusted` is cleared when the certified result is well above what the map predicted (its branch
// was lost in the polish) even after the search of the ring of grid points around the cell.
std::optional<DesignResult> from_map(const Context& ctx, Counters& counters, Clock::time_point start_time, bool& trusted) {
  trusted = true;
  double predicted_shortest = INFINITY;
  namespace maps = design_detail::maps;
  const DesignSpec& spec = ctx.spec;
  if (!map_defaults(spec)) return std::nullopt;
  const VibrationConstraint& c = spec.constraints.front();
  if (c.damping_range) return std::nullopt;
  const double f = c.mode.frequency_hz(), zeta = c.mode.damping();
  if (std::abs(ctx.tau_ref - c.mode.period()) > 1e-12 * c.mode.period()) return std::nullopt;
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - start_time).count(); };
  auto row = [&](int n, const Attempt& a) { return ImpulseCountRow{n, true, a.impulses.back().time * ctx.tau_ref}; };

  // ZV-ZO: our Table I fit (zv_zo_fit.cpp, error ~1e-8) is the map; one polish makes it exact.
  if (c.kind == VibrationConstraint::Kind::kZeroVibration) {
    if (c.derivatives != 0 || spec.overtravel != OvertravelConstraint::kZero ||
        spec.amplitudes != AmplitudeClass::kBounded || spec.impulses.value_or(0) != 3 || zeta > 0.3)
      return std::nullopt;
    Problem problem = make_problem(ctx, 3);
    std::optional<Attempt> a = polish(ctx, problem, zv_zo(Mode(1.0, zeta)).impulses(), counters);
    if (!a) return std::nullopt;
    return finish(ctx, *a, counters, elapsed(), {row(3, *a)}, "map");
  }

  maps::Family family;
  if (spec.overtravel == OvertravelConstraint::kZero && spec.amplitudes == AmplitudeClass::kBounded)
    family = maps::Family::kSiZo;
  else if (spec.overtravel == OvertravelConstraint::kNone && spec.amplitudes == AmplitudeClass::kPositive)
    family = maps::Family::kSi;
  else if (spec.overtravel == OvertravelConstraint::kNone && spec.amplitudes == AmplitudeClass::kUnityMagnitude)
    family = maps::Family::kUmSi;
  else
    return std::nullopt;
  const double width = (c.band_hi_hz - c.band_lo_hz) / f;
  if (c.vtol != maps::kVtol || std::abs(0.5 * (c.band_lo_hz + c.band_hi_hz) - f) > 1e-9 * f) return std::nullopt;
  const double i_hi = maps::insensitivity_at(maps::kInsensitivityCount - 1);
  const double z_hi = maps::damping_at(maps::kDampingCount - 1);
  if (width < maps::kInsensitivityLo - 1e-12 || width > i_hi + 1e-12 || zeta > z_hi + 1e-12) return std::nullopt;

  // The cell and its bilinear weights; corners of (numerically) zero weight are dropped, so on a
  // grid point only that point counts.
  const auto locate = [](double value, double lo, double step, int count, int& cell, double& frac) {
    const double pos = (value - lo) / step;
    cell = std::clamp(static_cast<int>(std::floor(pos)), 0, count - 2);
    frac = std::clamp(pos - cell, 0.0, 1.0);
  };
  int ci = 0, cj = 0;
  double u = 0.0, v = 0.0;
  locate(width, maps::kInsensitivityLo, maps::kInsensitivityStep, maps::kInsensitivityCount, ci, u);
  locate(zeta, maps::kDampingLo, maps::kDampingStep, maps::kDampingCount, cj, v);
  struct Corner {
    maps::Point stored;
    const maps::Point* point;
    double weight;
  };
  std::vector<Corner> corners;
  // An anchor (an extra point the generator solved off the grid, maps.hpp) acts as a grid point.
  std::optional<maps::Point> anchor = maps::anchor_point(family, width, zeta);
  if (anchor) corners.push_back({std::move(*anchor), nullptr, 1.0});
  for (int di = 0; di < 2 && !anchor; ++di)
    for (int dj = 0; dj < 2; ++dj) {
      const double w = (di ? u : 1 - u) * (dj ? v : 1 - v);
      if (w < 1e-9) continue;
      maps::Point p = maps::point(family, ci + di, cj + dj);
      if (!p.solved) return std::nullopt;  // a hole in the map: the multi-start decides
      corners.push_back({std::move(p), nullptr, w});
    }
  std::sort(corners.begin(), corners.end(), [](const Corner& a, const Corner& b) { return a.weight > b.weight; });
  for (Corner& k : corners) k.point = &k.stored;

  // The map's prediction of each count's duration: the weighted mean over the corners that store it
  // (a count missing at a corner, e.g. 2 impulses beyond the ZV's insensitivity, is predicted from
  // the others only).
  std::vector<std::pair<int, double>> predicted;  // ascending n
  for (const Corner& k : corners)
    for (const design_detail::CountSolution& s : k.point->solutions)
      if (s.n <= spec.max_impulses && std::none_of(predicted.begin(), predicted.end(), [&](const auto& q) { return q.first == s.n; }))
        predicted.push_back({s.n, 0.0});
  std::sort(predicted.begin(), predicted.end());
  for (auto& [n, d] : predicted) {
    double w_sum = 0.0;
    for (const Corner& k : corners)
      if (const design_detail::CountSolution* s = k.point->find(n)) w_sum += k.weight, d += k.weight * s->impulses.back().time;
    d /= w_sum;
  }
  if (predicted.empty()) return std::nullopt;
  const int stored_top = predicted.back().first;
  auto predicted_of = [&](int n) -> double {
    for (const auto& [m, d] : predicted)
      if (m == n) return d;
    return INFINITY;
  };

  // One count polished from the map: the corners' interpolated shaper (when every corner stores
  // the count), then the corners' own shapers nearest first, until one lands on the map's branch
  // (within kBranchSlack of the prediction); the shortest certified of them.
  const long evaluations_before = counters.evaluations;
  auto solve_count = [&](int n) -> std::optional<Attempt> {
    Problem problem = make_problem(ctx, n);
    std::vector<std::pair<double, const design_detail::CountSolution*>> have;
    for (const Corner& k : corners)
      if (const design_detail::CountSolution* s = k.point->find(n)) have.push_back({k.weight, s});
    if (have.empty()) return std::nullopt;
    const double expected = predicted_of(n);
    double weights = 0.0;
    for (const auto& [w, s] : have) weights += w;
    std::vector<std::vector<Impulse>> starts;
    if (have.size() == corners.size() && have.size() > 1) {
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
      if (best && counters.evaluations - evaluations_before > kSearchBudget) break;
      bool stalled = false;
      std::optional<Attempt> a = polish(ctx, problem, start, counters, kPolishLimits, &stalled);
      if (stalled) {
        const Certificate c0 = certify(ctx, start);
        const double peak = c0.bands.empty() ? 0.0 : c0.bands.front().max_vibration / c0.bands.front().vtol;
        if (peak < retry_peak) retry_peak = peak, retry = &start;
      }
      if (a && (!best || a->objective < best->objective)) best = std::move(a);
      if (best && best->objective <= expected * (1 + kBranchSlack)) break;  // on the map's branch
    }
    if (!best && retry) {
      StartLimits patient = kPolishLimits;
      patient.stall = 0;
      best = polish(ctx, problem, *retry, counters, patient);
    }
    return best;
  };

  // The count's shapers stored at the 12 grid points around the cell, polished nearest first until
  // one is within `target`: a bounded wider search where the corners' branches fail here.
  auto ring_polish = [&](int n, double target) -> std::optional<Attempt> {
    Problem problem = make_problem(ctx, n);
    std::vector<std::pair<double, std::vector<Impulse>>> ring;  // squared grid distance, shaper
    for (int i = ci - 1; i <= ci + 2; ++i)
      for (int j = cj - 1; j <= cj + 2; ++j) {
        if (i >= ci && i <= ci + 1 && j >= cj && j <= cj + 1) continue;  // the corners
        if (i < 0 || j < 0 || i >= maps::kInsensitivityCount || j >= maps::kDampingCount) continue;
        const maps::Point p = maps::point(family, i, j);
        if (const design_detail::CountSolution* s = p.find(n)) {
          const double du = i - ci - u, dv = j - cj - v;
          ring.push_back({du * du + dv * dv, s->impulses});
        }
      }
    std::sort(ring.begin(), ring.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    std::optional<Attempt> best;
    for (const auto& [distance, start] : ring) {
      if (counters.evaluations - evaluations_before > kSearchBudget) break;
      std::optional<Attempt> a = polish(ctx, problem, start, counters);
      if (a && (!best || a->objective < best->objective)) best = std::move(a);
      if (best && best->objective <= target) break;
    }
    return best;
  };

  std::vector<std::pair<int, Attempt>> solved;
  auto add = [&](int n, std::optional<Attempt> a) {
    if (a) solved.emplace_back(n, std::move(*a));
    std::sort(solved.begin(), solved.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  };
  auto shortest_solved = [&] {
    double d = INFINITY;
    for (const auto& [n, a] : solved) d = std::min(d, a.objective);
    return d;
  };
  if (spec.impulses) {
    if (!std::isfinite(predicted_of(*spec.impulses))) return std::nullopt;
    predicted_shortest = predicted_of(*spec.impulses);
    add(*spec.impulses, solve_count(*spec.impulses));
  } else {
    // Automatic n, predicted from the map (the issue's "predict n from the map instead of trying
    // every n from 3 up"): first the count the map predicts shortest, grown by one impulse while
    // that gains (the map stores counts up to one past the multi-start's choice at its grid points;
    // off the grid one more can pay), then, fewest first, only the smaller counts the map predicts
    // within the improvement threshold of that (plus kCountSlack for the interpolation) and the
    // corners' own choices: the first that certifies within the threshold of the shortest polished
    // duration is the choice, so the counts above it need no polish.
    const auto shortest = std::min_element(predicted.begin(), predicted.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
    const int step = spec.amplitudes == AmplitudeClass::kUnityMagnitude ? 2 : 1;
    // The trust check uses counts every corner has (one missing at a corner may be infeasible
    // there and over-optimistic here).
    for (const auto& [n, d] : predicted) {
      const int count = n;  // clang 14 cannot capture a structured binding in a lambda
      if (std::all_of(corners.begin(), corners.end(), [&](const Corner& k) { return k.point->find(count) != nullptr; }))
        predicted_shortest = std::min(predicted_shortest, d);
    }
    if (!std::isfinite(predicted_shortest)) predicted_shortest = shortest->second;
    add(shortest->first, solve_count(shortest->first));
    // Growing pays only where the counts still gain: the map's top count is more than the threshold
    // shorter than the count below it (else the multi-start's stepwise rule stops below the top,
    // and a grown count can only change the choice by gaining more than the threshold in one step).
    // Measured: without this test the grown polishes were a fifth of SI-ZO's evaluations, and half
    // of its median time (many end on a zero-amplitude impulse appended to the top, certified at
    // the top's duration plus the appended gap); with it, 0 of 306 grid points get longer than the
    // multi-start (docs/performance.md, issue 12, fifth pass).
    const double below_top = predicted_of(stored_top - step);
    const bool growing_pays =
        !std::isfinite(below_top) || (below_top - predicted_of(stored_top)) / below_top > spec.improvement_threshold;
    if (!solved.empty() && shortest->first == stored_top && growing_pays) {
      for (int extra = 0; extra < 2; ++extra) {
        const Attempt& top = solved.back().second;
        const int n = solved.back().first + step;
        if (n > spec.max_impulses || !(top.objective <= shortest_solved())) break;
        Problem problem = make_problem(ctx, n);
        std::optional<Attempt> a = polish(ctx, problem, grown(spec, top.impulses), counters, kGrowLimits);
        if (!a || !(a->objective < top.objective)) break;
        add(n, std::move(a));
      }
    }
    if (solved.empty()) {  // the predicted shortest count did not certify: every stored count
      for (const auto& [n, d] : predicted)
        if (n != shortest->first) add(n, solve_count(n));
    } else {  // fewest first
      for (const auto& [n, d] : predicted) {
        if (n >= shortest->first) break;
        // A corner's own choice is polished whatever its prediction: a count feasible at some
        // corners only (2 impulses beyond the ZV's insensitivity) is mispredicted by the mean.
        const int count = n;  // clang 14 cannot capture a structured binding in a lambda
        const bool corner_choice = std::any_of(corners.begin(), corners.end(), [&](const Corner& k) { return k.point->chosen_n == count; });
        if (!corner_choice && d > shortest_solved() / (1 - spec.improvement_threshold) * (1 + kCountSlack)) continue;
        add(n, solve_count(n));
        // The fewest impulses within the threshold of the shortest: the larger counts cannot be
        // chosen. Measured against the map's prediction too, when the shortest count's polish
        // landed above it (off its branch): then the next counts are polished as well.
        const double reference = std::min(shortest_solved(), shortest->second * (1 + kBranchSlack));
        const auto it = std::find_if(solved.begin(), solved.end(), [&](const auto& s) { return s.first == count; });
        if (it != solved.end() && (it->second.objective - reference) / it->second.objective <= spec.improvement_threshold)
          break;
      }
    }
  }
  if (solved.empty()) {  // nothing certified from the corners: the ring, predicted shortest count first
    std::vector<std::pair<int, double>> order = predicted;
    if (spec.impulses) order = {{*spec.impulses, predicted_of(*spec.impulses)}};
    std::sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
    for (const auto& [n, d] : order) {
      add(n, ring_polish(n, d * (1 + kBranchSlack)));
      if (!solved.empty()) break;
    }
  }
  if (solved.empty()) return std::nullopt;
  // Automatic n over the polished counts: the fewest impulses whose duration is within the
  // improvement threshold of the shortest, (d_n - d_min) / d_n <= threshold. Given the same
  // shaper per count this is never longer than the multi-start's stepwise rule (go to n + 1 while
  // the gain exceeds the threshold): every count below the stepwise choice n_s is longer than
  // d_{n_s} / (1 - threshold) >= d_min / (1 - threshold), so this picks n_s or a shorter shaper.
  double shortest = INFINITY;
  for (const auto& [n, a] : solved) shortest = std::min(shortest, a.objective);
  std::size_t pick = 0;
  while ((solved[pick].second.objective - shortest) / solved[pick].second.objective > spec.improvement_threshold) ++pick;
  std::vector<ImpulseCountRow> table;
  for (const auto& [n, a] : solved) table.push_back(row(n, a));
  const double limit = spec.impulses ? predicted_shortest * (1 + kTrustSlack)
                                         : predicted_shortest / (1 - spec.improvement_threshold) * (1 + kTrustSlack);
  trusted = solved[pick].second.objective <= limit;
  if (!trusted) {
    // Well above the prediction: the branch was lost inside the cell; the grid points around it.
    const int n = solved[pick].first;
    std::optional<Attempt> a = ring_polish(n, limit);
    if (a && a->objective < solved[pick].second.objective) solved[pick].second = std::move(*a), table[pick] = row(n, solved[pick].second);
    trusted = solved[pick].second.objective <= limit;
  }
  return finish(ctx, solved[pick].second, counters, elapsed(), std::move(table), "map");
}

}  // namespace

namespace design_detail {
DesignResult design_multistart(const DesignSpec& spec, std::vector<CountSolution>* per_count) {
  validate(spec);
  if (const auto m = merge_duplicates(spec)) return expand(design_multistart(m->spec, per_count), *m, spec);
  return multistart(spec, per_count, Clock::now(), {});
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
}  // namespace design_detail

namespace {
thread_local std::function<void(const DesignProgress&)> g_progress;  // ScopedDesignProgress
}  // namespace

ScopedDesignProgress::ScopedDesignProgress(std::function<void(const DesignProgress&)> callback)
    : previous_(std::exchange(g_progress, std::move(callback))) {}

ScopedDesignProgress::~ScopedDesignProgress() { g_progress = std::move(previous_); }

DesignResult design(const DesignSpec& spec) {
  if (!spec.progress && g_progress) {
    DesignSpec with = spec;
    with.progress = g_progress;
    return design(with);
  }
  validate(spec);
  if (const auto m = merge_duplicates(spec)) {  // duplicate modes
    DesignResult r = expand(design(m->spec), *m, spec);
    if (r.max_constraint_violation <= 1.0) return r;
    // A near-equal mode that the merged design misses by more than the tolerance: solve them apart.
  }
  const auto start_time = Clock::now();
  Counters counters;
  if (spec.solution_maps) {
    const Context ctx = make_context(spec);
    bool trusted = true;
    // A certified map result is returned even when it stayed above the map's prediction after the
    // ring search (`trusted` false): the multi-start as a check cost 0.3-0.5 s, 10x the goal's worst
    // case, and bench/design_grid.cpp compares the map path with the multi-start over a grid.
    std::optional<DesignResult> r = from_map(ctx, counters, start_time, trusted);
    if (r) return std::move(*r);
  }
  // Outside the maps, or the map start did not certify: the full search (its counters include
  // the map's polish runs, if any).
  return multistart(spec, nullptr, start_time, counters);
}

// ---- Named designs ------------------------------------------------------------------------------

namespace {

// The named designs: one constraint on one mode, an overtravel rule and an amplitude class.
DesignResult named(const VibrationConstraint& constraint, OvertravelConstraint overtravel, AmplitudeClass amplitudes,
                   std::optional<int> impulses, double max_overtravel = 0.0, double negative = 0.5) {
  DesignSpec spec;
  spec.constraints = {constraint};
  spec.overtravel = overtravel;
  spec.max_overtravel = max_overtravel;
  spec.amplitudes = amplitudes;
  spec.negative_amplitude = negative;
  spec.impulses = impulses;
  return design(spec);
}

}  // namespace

// The highest damping at which the 3-impulse ZV-ZO certifies (measured at 0.1-50 Hz: certified at
// 0.92, none at 0.925-0.999). Its second and third impulses shrink as the damping grows (0.69 at
// 0.6, 0.02 at 0.8, 8e-6 at 0.9, 6e-7 at 0.92): the mode's own decay does the work and the shaper
// tends to the unshaped step; past this the solver only found that step (issue 27: [1, 0, -0]
// "certified" at 0.95 by a zero-amplitude impulse 3.8 periods late, now measured from t = 0, V = 1).
constexpr double kZvZoMaxDamping = 0.92;

DesignResult design_zv_zo(const Mode& mode) {
  try {
    return named(VibrationConstraint::zero_vibration(mode), OvertravelConstraint::kZero, AmplitudeClass::kBounded, 3);
  } catch (const DesignError&) {
    if (!(mode.damping() > kZvZoMaxDamping)) throw;
    // The designer's hint ("needs at least 4 impulses") does not apply: zv-zo is 3 impulses.
    throw DesignError(fmt::format(
        "zv-zo: no certified ZV-ZO at damping {}: its second and third impulses shrink to 0 as the damping "
        "grows (8e-6 of the step at 0.9) and the design degenerates to the unshaped step; zv-zo is certified "
        "for damping ratio in [0, {}]",
        mode.damping(), kZvZoMaxDamping));
  }
}

DesignResult design_si_zo(const Mode& mode, double insensitivity_width, double vtol, std::optional<int> impulses) {
  return named(VibrationConstraint::specified_insensitivity(mode, insensitivity_width, vtol), OvertravelConstraint::kZero,
               AmplitudeClass::kBounded, impulses);
}

DesignResult design_reduced_overtravel(const Mode& mode, double max_overtravel, std::optional<int> impulses) {
  detail::require_range(max_overtravel, "reduced overtravel: max xbar+", 0.0, 10.0);
  return named(VibrationConstraint::zero_vibration(mode), OvertravelConstraint::kAtMost, AmplitudeClass::kBounded,
               impulses, max_overtravel);
}

DesignResult design_si(const Mode& mode, double insensitivity_width, double vtol, std::optional<int> impulses) {
  return named(VibrationConstraint::specified_insensitivity(mode, insensitivity_width, vtol), OvertravelConstraint::kNone,
               AmplitudeClass::kPositive, impulses);
}

DesignResult design_um_si(const Mode& mode, double insensitivity_width, double vtol, std::optional<int> impulses) {
  return named(VibrationConstraint::specified_insensitivity(mode, insensitivity_width, vtol), OvertravelConstraint::kNone,
               AmplitudeClass::kUnityMagnitude, impulses);
}

DesignResult design_sna(const Mode& mode, double negative, std::optional<int> impulses) {
  return named(VibrationConstraint::zero_vibration(mode), OvertravelConstraint::kNone, AmplitudeClass::kSpecifiedNegative,
               impulses, 0.0, negative);
}

}  // namespace inshape
