// The designer's spec checks (designer.hpp): the constraint builders, validate(), and duplicate
// modes merged before solving and expanded back after (designer_detail.hpp).

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "design/designer_detail.hpp"
#include "core/detail/check.hpp"

namespace inshape {

VibrationConstraint VibrationConstraint::zero_vibration(const Mode& mode, int derivatives) {
  VibrationConstraint c;
  c.mode = mode;
  c.kind = Kind::kZeroVibration;
  c.derivatives = derivatives;
  return c;
}

VibrationConstraint VibrationConstraint::specified_insensitivity(const Mode& mode, double insensitivity,
                                                                 double vtol) {
  detail::require_range(insensitivity, "insensitivity", 0.0, 2.0, true, true);
  detail::require_range(vtol, "vtol", 0.0, 1.0, true, true);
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

namespace design_detail {

// The fields are DesignSpec's members (constraints[i].vtol: VibrationConstraint's).
void validate(const DesignSpec& spec) {
  using detail::invalid;
  if (spec.constraints.empty())
    invalid("constraints", "none", "at least one vibration constraint (mode)",
            "a design needs at least one vibration constraint (mode)");
  for (std::size_t i = 0; i < spec.constraints.size(); ++i) {
    const VibrationConstraint& c = spec.constraints[i];
    const std::string where = fmt::format("constraints[{}].", i);
    if (c.derivatives < 0 || c.derivatives > 6)
      invalid(where + "derivatives", std::to_string(c.derivatives), "an integer in [0, 6]");
    if (c.kind == VibrationConstraint::Kind::kSpecifiedInsensitivity) {
      detail::require_range(c.vtol, where + "vtol", 0.0, 1.0, true, true);
      detail::require_positive(c.band_lo_hz, where + "band_lo_hz", "Hz");
      detail::require_positive(c.band_hi_hz, where + "band_hi_hz", "Hz");
      if (!(c.band_hi_hz > c.band_lo_hz))
        invalid(where + "band_hi_hz", detail::value_text(c.band_hi_hz), fmt::format("> band_lo_hz = {} Hz", c.band_lo_hz),
                fmt::format("the band's high edge ({} Hz) must exceed the low edge ({} Hz)", c.band_hi_hz, c.band_lo_hz));
    }
    if (const auto& r = c.damping_range) {
      detail::require_range(r->lo, where + "damping_range.lo", 0.0, 1.0, false, true);
      detail::require_range(r->hi, where + "damping_range.hi", 0.0, 1.0, false, true);
      if (!(r->hi >= r->lo))
        invalid(where + "damping_range.hi", detail::value_text(r->hi), fmt::format(">= lo = {}", r->lo),
                fmt::format("the damping range's high end ({}) must be >= its low end ({})", r->hi, r->lo));
    }
  }
  if (spec.overtravel == OvertravelConstraint::kAtMost)
    detail::require_finite(spec.max_overtravel, "max_overtravel");
  if (spec.amplitudes == AmplitudeClass::kSpecifiedNegative)
    detail::require_range(spec.negative_amplitude, "negative_amplitude", 0.0, 1.0, true, false);
  if (spec.impulses && (*spec.impulses < 2 || *spec.impulses > 40))
    invalid("impulses", std::to_string(*spec.impulses), "an integer in [2, 40] (unset: automatic)");
  if (spec.max_impulses < 2 || spec.max_impulses > 40)
    invalid("max_impulses", std::to_string(spec.max_impulses), "an integer in [2, 40]");
  detail::require_range(spec.improvement_threshold, "improvement_threshold", 0.0, 1.0);
  if (spec.objective == DesignObjective::kMinimumOvertravel) {
    if (!(spec.max_duration_s.value_or(0.0) > 0.0) || !std::isfinite(*spec.max_duration_s))
      invalid("max_duration_s", spec.max_duration_s ? detail::value_text(*spec.max_duration_s) : "unset",
              "a finite number > 0 [s] (needed by the minimum-overtravel objective)");
  } else if (spec.max_duration_s) {
    invalid("max_duration_s", detail::value_text(*spec.max_duration_s), "unset unless the objective is minimum overtravel",
            "max duration applies to the minimum-overtravel objective only");
  }
  if (spec.min_spacing_s) detail::require_range(*spec.min_spacing_s, "min_spacing_s", 0.0, 1e9, false, false, "s");
  if (spec.reference_period_s) detail::require_range(*spec.reference_period_s, "reference_period_s", 0.0, 1e9, true, false, "s");
  if (spec.max_partial_sum) detail::require_finite(*spec.max_partial_sum, "max_partial_sum");
  if (spec.min_partial_sum) detail::require_finite(*spec.min_partial_sum, "min_partial_sum");
  if (spec.cluster_window_s) detail::require_range(*spec.cluster_window_s, "cluster_window_s", 0.0, 1e9, false, false, "s");
  if (spec.starts < 1 || spec.starts > 10000)
    invalid("starts", std::to_string(spec.starts), "an integer in [1, 10000]");
  if ((spec.amplitudes == AmplitudeClass::kUnityMagnitude || spec.amplitudes == AmplitudeClass::kSpecifiedNegative) &&
      spec.impulses && *spec.impulses % 2 == 0)
    invalid("impulses", std::to_string(*spec.impulses), "an odd number",
            fmt::format("{} amplitudes alternate and need an odd number of impulses, got {}",
                        to_string(spec.amplitudes), *spec.impulses));
}

// The same mode listed twice adds the same equations twice (SLSQP then sees a rank-deficient
// Jacobian, and the equation count may exceed the unknowns): duplicates are merged before solving.
// Two constraints merge when they are the same kind on the same mode (frequency and damping equal
// to 1e-12 relative) with the same damping range; zero-vibration ones keep the larger derivative
// count (V = 0 with k derivatives implies it with fewer), insensitivity ones must also agree in
// band and vtol. `origin[k]` is the merged index of the caller's constraint k.
// 1e-12 relative as the user wrote the numbers: two decimal inputs each carry up to half an ulp of
// binary rounding, so their difference may exceed 1e-12 of them by an ulp (1 + 1e-12 is
// 1.0000889e-12 away from 1); 4 ulps of slack keep "1e-12 apart" merged.
bool near_equal(double a, double b) {
  const double m = std::max(std::abs(a), std::abs(b));
  return std::abs(a - b) <= 1e-12 * m + 4 * std::numeric_limits<double>::epsilon() * m;
}
namespace {
bool same_range(const VibrationConstraint& a, const VibrationConstraint& b) {
  return a.damping_range.has_value() == b.damping_range.has_value() &&
         (!a.damping_range || (a.damping_range->lo == b.damping_range->lo && a.damping_range->hi == b.damping_range->hi));
}
}  // namespace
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

}  // namespace design_detail

}  // namespace inshape
