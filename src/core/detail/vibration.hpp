// Internal: the complex vibration vector of a set of impulses on a second-order mode.
//
// For a mode (w, zeta) with s = w (zeta + j sqrt(1 - zeta^2)), the residual oscillation after the
// last impulse is proportional to exp(-zeta w t) |sum A_i exp(s t_i)|. We evaluate the sum with
// the exponent shifted by a reference time t_ref (exp(zeta w (t_i - t_ref))) so that long shapers
// on well-damped modes cannot overflow. With t_ref = t_n, |vector| is the Singer-Seering V.
#pragma once

#include <cmath>
#include <complex>
#include <span>

#include "inshape/shaper.hpp"

namespace inshape::detail {

inline std::complex<double> vibration_vector(std::span<const Impulse> impulses, double omega,
                                             double zeta, double t_ref) {
  const double sigma = zeta * omega;
  const double wd = omega * std::sqrt(1.0 - zeta * zeta);
  double re = 0.0, im = 0.0;
  for (const Impulse& p : impulses) {
    const double g = p.amplitude * std::exp(sigma * (p.time - t_ref));
    re += g * std::cos(wd * p.time);
    im += g * std::sin(wd * p.time);
  }
  return {re, im};
}

// d/d(omega) of vibration_vector at fixed zeta (t_ref held fixed):
// sum A_i (zeta (t_i - t_ref) + j sqrt(1-zeta^2) t_i) exp(...).
inline std::complex<double> vibration_vector_derivative(std::span<const Impulse> impulses,
                                                        double omega, double zeta, double t_ref) {
  const double sigma = zeta * omega;
  const double root = std::sqrt(1.0 - zeta * zeta);
  const double wd = omega * root;
  std::complex<double> sum = 0.0;
  for (const Impulse& p : impulses) {
    const double g = p.amplitude * std::exp(sigma * (p.time - t_ref));
    const std::complex<double> factor(zeta * (p.time - t_ref), root * p.time);
    sum += factor * std::complex<double>(g * std::cos(wd * p.time), g * std::sin(wd * p.time));
  }
  return sum;
}

}  // namespace inshape::detail
