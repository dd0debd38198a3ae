// inshape/analysis.hpp - residual vibration, sensitivity, insensitivity, and a shaper report.
//
// Residual vibration is the Singer & Seering (1990) percentage vibration, as a fraction of the
// vibration a single unit impulse would leave (1.0 = 100 %):
//   V(w, zeta) = exp(-zeta w t_n) sqrt(C^2 + S^2),
//   C = sum A_i exp(zeta w t_i) cos(w_d t_i),  S = sum A_i exp(zeta w t_i) sin(w_d t_i),
//   w_d = w sqrt(1 - zeta^2).
#pragma once

#include <span>
#include <vector>

#include "inshape/export.hpp"
#include "inshape/mode.hpp"
#include "inshape/shaper.hpp"

namespace inshape {

// V of the shaper on a mode of natural frequency `frequency_hz` [Hz] (the unit of every overload,
// the C API and Python) and damping `zeta`.
INSHAPE_API double residual_vibration(const Shaper& shaper, double frequency_hz, double zeta);
inline double residual_vibration(const Shaper& shaper, const Mode& mode) {
  return residual_vibration(shaper, mode.frequency_hz(), mode.damping());
}
// Vectorized over frequencies [Hz] at one damping.
INSHAPE_API std::vector<double> residual_vibration(const Shaper& shaper, std::span<const double> frequencies_hz,
                                       double zeta);

struct SensitivityCurve {
  std::vector<double> parameter;  // frequency [Hz] or damping ratio, evenly spaced
  std::vector<double> vibration;  // V at each parameter value (fraction)
};
// V over `points` >= 2 evenly spaced frequencies in [f_lo, f_hi] Hz, 0 < f_lo < f_hi, at damping zeta.
INSHAPE_API SensitivityCurve frequency_sensitivity(const Shaper& shaper, double f_lo, double f_hi, int points,
                                       double zeta);
// V over `points` >= 2 damping ratios in [zeta_lo, zeta_hi] (0 <= lo < hi < 1) at one frequency.
// The same order as frequency_sensitivity: the swept range, the points, then the fixed parameter.
INSHAPE_API SensitivityCurve damping_sensitivity(const Shaper& shaper, double zeta_lo, double zeta_hi, int points,
                                                 double frequency_hz);

struct Insensitivity {
  double vtol;
  double lower_hz;   // band edges: V <= vtol on [lower_hz, upper_hz], which contains the mode
  double upper_hz;
  double width;      // (upper - lower) / design frequency: the Insensitivity I(vtol)
  bool upper_capped; // true when V stayed below vtol up to the search limit (10x the mode)
};
// The contiguous frequency band around the design mode (at its damping) in which V <= vtol.
// Edges are bracketed on a grid fine enough for the shaper's duration (step 0.02 / duration in
// periods, at most 2e-3 and at least 1e-5 of the mode frequency), then refined by bisection
// to 1e-9 relative. V equal to vtol at the mode (EI shapers) counts as inside: the band test uses
// V <= vtol * (1 + 1e-6). If V at the mode exceeds that, the width is 0 and both edges are the mode.
// Throws std::invalid_argument unless 0 < vtol < 1.
INSHAPE_API Insensitivity insensitivity(const Shaper& shaper, const Mode& design, double vtol = 0.05);

struct ShaperReport {
  Shaper shaper;
  Mode design;
  double duration_s;
  double duration_periods;       // t_n / tau
  double sum;
  double normalized_overtravel;  // seed eq 2
  double residual_vibration_at_design;
  double max_partial_sum;
  double min_partial_sum;
  Insensitivity insensitivity_5pct;  // I(5 %)
  Insensitivity insensitivity;       // I at the requested vtol
};
INSHAPE_API ShaperReport report(const Shaper& shaper, const Mode& design, double vtol = 0.05);

}  // namespace inshape
