// Shaper recommendation over a frequency band and damping range.
#include "inshape/recommend.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "inshape/analysis.hpp"
#include "inshape/error.hpp"
#include "inshape/mode.hpp"
#include "inshape/spec.hpp"

namespace inshape {

namespace {

struct Worst {
  double v, f, z;
};

// Largest V over [lo, hi] x [zlo, zhi]: a grid, then golden-section refinement in frequency around
// each damping's grid maximum (V is smooth in w; the grid is fine enough to bracket its peaks).
Worst worst_vibration(const Shaper& s, const RecommendOptions& o) {
  Worst w{-1.0, o.band_lo_hz, o.damping_lo};
  const int nz = o.damping_hi > o.damping_lo ? std::max(o.damping_points, 2) : 1;
  const int nf = o.band_hi_hz > o.band_lo_hz ? std::max(o.frequency_points, 3) : 1;
  const double df = nf > 1 ? (o.band_hi_hz - o.band_lo_hz) / (nf - 1) : 0.0;
  for (int j = 0; j < nz; ++j) {
    const double z = nz > 1 ? o.damping_lo + (o.damping_hi - o.damping_lo) * j / (nz - 1) : o.damping_lo;
    const auto V = [&](double f) { return residual_vibration(s, f, z); };
    int best = 0;
    double vbest = -1;
    for (int i = 0; i < nf; ++i) {
      const double v = V(o.band_lo_hz + i * df);
      if (v > vbest) vbest = v, best = i;
    }
    double fbest = o.band_lo_hz + best * df;
    if (nf > 1) {
      double a = std::max(o.band_lo_hz, fbest - df), b = std::min(o.band_hi_hz, fbest + df);
      const double g = (std::sqrt(5.0) - 1) / 2;
      double c = b - g * (b - a), d = a + g * (b - a), vc = V(c), vd = V(d);
      for (int it = 0; it < 60 && b - a > 1e-12 * fbest; ++it) {
        if (vc > vd) b = d, d = c, vd = vc, c = b - g * (b - a), vc = V(c);
        else a = c, c = d, vc = vd, d = a + g * (b - a), vd = V(d);
      }
      const double fm = (a + b) / 2, vm = V(fm);
      if (vm > vbest) vbest = vm, fbest = fm;
    }
    if (vbest > w.v) w = {vbest, fbest, z};
  }
  return w;
}

std::string trimmed(double x) { return fmt::format("{:.4g}", x); }

// A candidate the band sizes: a row of the shaper table whose `insensitivity` key is required,
// named without keys (si, si-zo, um-si). It is designed at the band's centre with I = (hi - lo) /
// centre, and over the damping range through the row's damping_lo / damping_hi keys (the designer's
// damping-range constraint), so the spec it reports is the spec designed: `inshape design` gives the
// same shaper from it.
bool sized_by_band(const std::string& candidate) {
  if (candidate.empty() || candidate.find(':') != std::string::npos || candidate.front() == '@') return false;
  const ShaperSpecInfo* row = shaper_registry().find(candidate);
  if (row && row->kind == ShaperSpecKind::kAlias) row = shaper_registry().find(row->alias_of);
  if (!row || row->kind != ShaperSpecKind::kShaper) return false;
  for (const ShaperSpecKey& k : row->keys)
    if (k.name == "insensitivity") return !k.default_value;
  return false;
}

}  // namespace

Recommendation recommend(const RecommendOptions& o) {
  const double f = o.frequency_hz;
  if (!(o.band_lo_hz > 0) || !(o.band_lo_hz <= f) || !(f <= o.band_hi_hz) || !std::isfinite(o.band_hi_hz))
    throw InvalidArgument("band", fmt::format("[{}, {}]", o.band_lo_hz, o.band_hi_hz), fmt::format("0 < LO <= frequency {} <= HI [Hz]", f),
                          fmt::format("the band [{}, {}] Hz must satisfy 0 < lo <= frequency {} <= hi", o.band_lo_hz, o.band_hi_hz, f));
  if (!(o.damping_lo >= 0) || !(o.damping_lo <= o.damping) || !(o.damping <= o.damping_hi) || !(o.damping_hi < 1))
    throw InvalidArgument("damping_range", fmt::format("[{}, {}]", o.damping_lo, o.damping_hi),
                          fmt::format("0 <= LO <= damping {} <= HI < 1", o.damping),
                          fmt::format("the damping range [{}, {}] must satisfy 0 <= lo <= damping {} <= hi < 1",
                                      o.damping_lo, o.damping_hi, o.damping));
  if (!(o.vtol > 0 && o.vtol < 1)) throw InvalidArgument("vtol", fmt::format("{}", o.vtol), "a number in (0, 1)");
  if (!std::isnan(o.max_overtravel) && !(o.max_overtravel >= 0))
    throw InvalidArgument("max_overtravel", fmt::format("{}", o.max_overtravel), "a number >= 0 (NaN: no limit)");
  if (o.candidates.empty()) throw InvalidArgument("candidates", "", "a non-empty list of shaper specs", "the list is empty");
  Recommendation rec;
  rec.options = o;
  const double centre = (o.band_lo_hz + o.band_hi_hz) / 2;
  const double ins = (o.band_hi_hz - o.band_lo_hz) / centre;
  for (const std::string& cand : o.candidates) {
    CandidateResult r;
    r.candidate = cand;
    r.spec = cand;
    r.design_frequency_hz = f;
    r.design_damping = o.damping;
    const bool sized = sized_by_band(cand);
    try {
      if (sized) {
        r.design_frequency_hz = centre;
        r.spec = fmt::format("{}:insensitivity={},vtol={}", cand, trimmed(std::max(ins, 1e-3)), trimmed(o.vtol));
        // The damping range as the designer takes it (exact: the spec reproduces the design).
        if (o.damping_hi > o.damping_lo) r.spec += fmt::format(",damping_lo={},damping_hi={}", o.damping_lo, o.damping_hi);
      }
      const Mode mode(r.design_frequency_hz, r.design_damping);
      Shaper s = parse_shaper(r.spec, mode);
      const Worst w = worst_vibration(s, o);
      r.worst_vibration = w.v;
      r.worst_at_hz = w.f;
      r.worst_at_damping = w.z;
      r.duration_s = s.duration();
      r.normalized_overtravel = s.normalized_overtravel(mode.period());
      r.shaper = std::move(s);
    } catch (const std::invalid_argument& e) {
      // A spec that names no shaper or a bad parameter is the user's input, not an unmet design.
      throw InvalidArgument("candidates", cand, "shaper specs", fmt::format("'{}': {}", cand, e.what()));
    } catch (const DesignError& e) {
      r.error = e.what();
    }
    // 0.1 % slack: the designer certifies its bands to its own tolerance, and the refined maximum here
    // can sit a hair above it.
    r.meets_vtol = r.shaper && r.worst_vibration <= o.vtol * (1 + 1e-3);
    r.meets_overtravel = r.shaper && (std::isnan(o.max_overtravel) ||
                                      r.normalized_overtravel <= std::max(o.max_overtravel, 1e-6));
    rec.candidates.push_back(std::move(r));
  }
  for (std::size_t i = 0; i < rec.candidates.size(); ++i) {
    const CandidateResult& c = rec.candidates[i];
    if (!c.meets_vtol || !c.meets_overtravel) continue;
    if (rec.best < 0 || c.duration_s < rec.candidates[static_cast<std::size_t>(rec.best)].duration_s)
      rec.best = static_cast<int>(i);
  }
  if (rec.best >= 0) {
    const CandidateResult& c = rec.candidates[static_cast<std::size_t>(rec.best)];
    const double xbar = std::abs(c.normalized_overtravel) < 1e-6 ? 0.0 : c.normalized_overtravel;
    rec.line = fmt::format("Recommended: {} at {:.4g} Hz, duration {:.3g} s, overtravel {:.3g}, worst V {:.2f} % over "
                           "[{:.4g}, {:.4g}] Hz",
                           c.spec, c.design_frequency_hz, c.duration_s, xbar, 100 * c.worst_vibration, o.band_lo_hz,
                           o.band_hi_hz);
  }
  return rec;
}

RecommendOptions recommend_options_from(const Identification& id, double uncertainty, std::size_t index) {
  if (id.modes.empty())
    throw InvalidArgument("id", "no mode", "an identification with a mode", "recommend: the identification found no mode");
  if (!(uncertainty >= 0 && uncertainty < 1))
    throw InvalidArgument("uncertainty", fmt::format("{}", uncertainty), "a number in [0, 1)");
  std::vector<IdentifiedMode> modes = id.modes;
  std::sort(modes.begin(), modes.end(), [](const IdentifiedMode& a, const IdentifiedMode& b) { return a.frequency_hz < b.frequency_hz; });
  if (index != kStrongestMode && index >= modes.size())
    throw InvalidArgument("mode_index", fmt::format("{}", index + 1), fmt::format("1..{}", modes.size()),
                          fmt::format("{} is not in 1..{}", index + 1, modes.size()));
  if (index == kStrongestMode) {
    // The strongest mode (largest amplitude over every axis), not the lowest: a Z peak 600x weaker
    // than the X peak is not the resonance to shape (issue 24).
    index = 0;
    for (std::size_t i = 1; i < modes.size(); ++i)
      if (modes[i].amplitude > modes[index].amplitude) index = i;
  }
  const IdentifiedMode& m = modes[index];
  RecommendOptions o;
  o.frequency_hz = m.frequency_hz;
  o.band_lo_hz = std::min(m.frequency_ci_lo, m.frequency_hz * (1 - uncertainty));
  o.band_hi_hz = std::max(m.frequency_ci_hi, m.frequency_hz * (1 + uncertainty));
  o.damping = std::clamp(m.damping, 0.0, 0.95);
  o.damping_lo = std::clamp(m.damping_ci_lo, 0.0, o.damping);
  o.damping_hi = std::clamp(m.damping_ci_hi, o.damping, 0.95);
  o.mode_axis = m.axis;
  o.mode_ci_lo_hz = m.frequency_ci_lo;
  o.mode_ci_hi_hz = m.frequency_ci_hi;
  o.spread = uncertainty;
  return o;
}

}  // namespace inshape
