// What a DesignSpec asks, as the NLopt problem of problem.hpp: the reference period, impulse
// spacing, the cluster rule, the damping points of V = 0 and of the bands (designer_detail.hpp).

#include <algorithm>
#include <cmath>
#include <numbers>

#include "design/designer_detail.hpp"

namespace inshape::design_detail {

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

}  // namespace inshape::design_detail
