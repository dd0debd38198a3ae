// Internal helpers shared by the family implementations.
#pragma once

#include <cmath>
#include <complex>
#include <numbers>
#include <string_view>
#include <vector>

#include <Eigen/Dense>

#include "core/detail/vibration.hpp"
#include "inshape/error.hpp"
#include "inshape/mode.hpp"
#include "inshape/shaper.hpp"

namespace inshape::families_detail {

inline constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Evaluate a polynomial c0 + c1 z + c2 z^2 + ... (curve fits in the damping ratio).
inline double poly(std::initializer_list<double> c, double z) {
  double r = 0.0, p = 1.0;
  for (double ci : c) {
    r += ci * p;
    p *= z;
  }
  return r;
}

// Shaper in normalized time (undamped period tau = 1) -> seconds for the mode.
inline Shaper in_seconds(std::vector<Impulse> normalized, const Mode& mode) {
  for (Impulse& p : normalized) p.time *= mode.period();
  return Shaper(std::move(normalized));
}

// Vibration vector of normalized-time impulses at frequency ratio r (omega = 2 pi r), t_ref = t_n.
inline std::complex<double> vector_at(const std::vector<Impulse>& p, double r, double zeta) {
  return detail::vibration_vector(p, kTwoPi * r, zeta, p.back().time);
}
inline double vibration_at(const std::vector<Impulse>& p, double r, double zeta) {
  return std::abs(vector_at(p, r, zeta));
}
// d|Z|^2/dr / 2 = Re(conj(Z) dZ/dr): zero where V has a stationary point.
inline double vibration_slope(const std::vector<Impulse>& p, double r, double zeta) {
  const auto z = vector_at(p, r, zeta);
  const auto dz = kTwoPi * detail::vibration_vector_derivative(p, kTwoPi * r, zeta, p.back().time);
  return std::real(std::conj(z) * dz);
}

// The frequency ratio of the smallest V on a grid over [lo, hi] (start for a zero of V).
inline double minimum_ratio(const std::vector<Impulse>& p, double zeta, double lo, double hi) {
  double best_r = lo, best_v = INFINITY;
  for (int i = 0; i <= 2000; ++i) {
    const double r = lo + (hi - lo) * i / 2000.0;
    const double v = vibration_at(p, r, zeta);
    if (v < best_v) best_v = v, best_r = r;
  }
  return best_r;
}

inline bool times_increasing(const std::vector<Impulse>& p) {
  for (std::size_t i = 1; i < p.size(); ++i)
    if (!(p[i].time > p[i - 1].time)) return false;
  return p.front().time == 0.0;
}

}  // namespace inshape::families_detail
