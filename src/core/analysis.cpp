#include "inshape/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "core/detail/check.hpp"
#include "core/detail/vibration.hpp"

namespace inshape {

// Singer & Seering (1990) percentage residual vibration, as a fraction.
double residual_vibration(const Shaper& shaper, double frequency_hz, double zeta) {
  detail::require_positive(frequency_hz, "frequency_hz", "Hz");
  detail::require_range(zeta, "zeta", 0.0, 1.0, false, true);
  // V is measured from the last impulse that acts: a trailing zero-amplitude impulse changes nothing
  // the machine sees, but as t_ref it would shrink V by exp(-zeta w (t_zero - t_last)) on a damped
  // mode (issue 27: an unshaped step reported V = 1e-10 at damping 0.95).
  const std::span<const Impulse> p = shaper.impulses();
  double t_ref = p.front().time;
  for (std::size_t i = p.size(); i-- > 1;)
    if (p[i].amplitude != 0.0) {
      t_ref = p[i].time;
      break;
    }
  return std::abs(detail::vibration_vector(p, 2.0 * std::numbers::pi * frequency_hz, zeta, t_ref));
}

std::vector<double> residual_vibration(const Shaper& shaper, std::span<const double> frequencies_hz,
                                       double zeta) {
  std::vector<double> v;
  v.reserve(frequencies_hz.size());
  for (double f : frequencies_hz) {
    v.push_back(residual_vibration(shaper, f, zeta));
  }
  return v;
}

static std::vector<double> linspace(double lo, double hi, int points) {
  std::vector<double> x(static_cast<std::size_t>(points));
  for (int i = 0; i < points; ++i) x[static_cast<std::size_t>(i)] = lo + (hi - lo) * i / (points - 1);
  return x;
}

SensitivityCurve frequency_sensitivity(const Shaper& shaper, double f_lo, double f_hi, int points,
                                       double zeta) {
  detail::require_positive(f_lo, "f_lo", "Hz");
  detail::require_positive(f_hi, "f_hi", "Hz");
  if (!(f_hi > f_lo))
    detail::invalid("f_hi", detail::value_text(f_hi), fmt::format("> f_lo = {} Hz", f_lo),
                    fmt::format("the highest frequency ({} Hz) must exceed the lowest ({} Hz)", f_hi, f_lo));
  if (points < 2) detail::invalid("points", std::to_string(points), "an integer >= 2");
  SensitivityCurve curve;
  curve.parameter = linspace(f_lo, f_hi, points);
  curve.vibration = residual_vibration(shaper, curve.parameter, zeta);
  return curve;
}

SensitivityCurve damping_sensitivity(const Shaper& shaper, double zeta_lo, double zeta_hi, int points,
                                     double frequency_hz) {
  detail::require_positive(frequency_hz, "frequency_hz", "Hz");
  detail::require_range(zeta_lo, "zeta_lo", 0.0, 1.0, false, true);
  detail::require_range(zeta_hi, "zeta_hi", 0.0, 1.0, false, true);
  if (!(zeta_hi > zeta_lo))
    detail::invalid("zeta_hi", detail::value_text(zeta_hi), fmt::format("> zeta_lo = {}", zeta_lo),
                    fmt::format("the highest damping ({}) must exceed the lowest ({})", zeta_hi, zeta_lo));
  if (points < 2) detail::invalid("points", std::to_string(points), "an integer >= 2");
  SensitivityCurve curve;
  curve.parameter = linspace(zeta_lo, zeta_hi, points);
  for (double z : curve.parameter) curve.vibration.push_back(residual_vibration(shaper, frequency_hz, z));
  return curve;
}

Insensitivity insensitivity(const Shaper& shaper, const Mode& design, double vtol) {
  detail::require_range(vtol, "vtol", 0.0, 1.0, true, true);
  const double f0 = design.frequency_hz();
  const double zeta = design.damping();
  const double limit = vtol * (1.0 + 1e-6);
  auto inside = [&](double r) {
    return residual_vibration(shaper, f0 * r, zeta) <= limit;
  };
  Insensitivity result{vtol, f0, f0, 0.0, false};
  if (!inside(1.0)) return result;

  // Grid step in frequency ratio: sensitivity features are about 1/(duration in periods) wide.
  const double periods = std::max(1.0, shaper.duration() * f0);
  // Floored at 1e-5 so that the scan stays bounded (at most 1e6 evaluations a side) for absurdly
  // long shapers; beyond 2000 periods, features narrower than the step can be missed.
  const double step = std::max(1e-5, std::min(2e-3, 0.02 / periods));
  constexpr double kUpperLimit = 10.0;
  auto refine = [&](double in, double out) {  // bisection: `in` inside, `out` outside
    for (int it = 0; it < 200 && std::abs(out - in) > 1e-12; ++it) {
      const double mid = 0.5 * (in + out);
      (inside(mid) ? in : out) = mid;
    }
    return in;
  };

  double r = 1.0;
  while (r + step <= kUpperLimit && inside(r + step)) r += step;
  double upper = kUpperLimit;
  if (r + step <= kUpperLimit) upper = refine(r, r + step);
  else result.upper_capped = true;

  r = 1.0;
  while (r - step > 0.0 && inside(r - step)) r -= step;
  const double lower = r - step > 0.0 ? refine(r, r - step) : 0.0;

  result.lower_hz = lower * f0;
  result.upper_hz = upper * f0;
  result.width = upper - lower;
  return result;
}

ShaperReport report(const Shaper& shaper, const Mode& design, double vtol) {
  return ShaperReport{
      .shaper = shaper,
      .design = design,
      .duration_s = shaper.duration(),
      .duration_periods = shaper.duration() / design.period(),
      .sum = shaper.sum(),
      .normalized_overtravel = shaper.normalized_overtravel(design.period()),
      .residual_vibration_at_design = residual_vibration(shaper, design),
      .max_partial_sum = shaper.max_partial_sum(),
      .min_partial_sum = shaper.min_partial_sum(),
      .insensitivity_5pct = insensitivity(shaper, design, 0.05),
      .insensitivity = insensitivity(shaper, design, vtol),
  };
}

}  // namespace inshape
