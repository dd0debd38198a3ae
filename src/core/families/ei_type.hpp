// Internal: the Extra-Insensitive conditions as a square Newton system (Singhose, Seering &
// Singer 1994): V = 0 at two frequencies r_lo < 1 < r_hi (the two zeros of the sensitivity
// curve) and, at the design frequency r = 1, V = vtol with dV/dr = 0 (a hump of height vtol).
// Four free shaper parameters + r_lo + r_hi = six unknowns for six equations.
#pragma once

#include <functional>
#include <optional>

#include "core/detail/newton.hpp"
#include "core/families/common.hpp"

namespace inshape::families_detail {

using Builder = std::function<std::vector<Impulse>(const Eigen::Vector4d&)>;

// Returns the solved normalized-time impulses, or nothing if Newton did not converge to a valid
// EI shaper (times increasing, zeros on both sides of the mode).
inline std::optional<std::vector<Impulse>> solve_ei(const Builder& build, Eigen::Vector4d start,
                                                    double zeta, double vtol) {
  const std::vector<Impulse> first = build(start);
  Eigen::VectorXd x(6);
  x << start, minimum_ratio(first, zeta, 0.3, 0.999), minimum_ratio(first, zeta, 1.001, 1.9);
  auto equations = [&](const Eigen::VectorXd& y) {
    const std::vector<Impulse> p = build(y.head<4>());
    Eigen::VectorXd e(6);
    const auto lo = vector_at(p, y(4), zeta), hi = vector_at(p, y(5), zeta);
    e << lo.real(), lo.imag(), hi.real(), hi.imag(), vibration_at(p, 1.0, zeta) - vtol,
        vibration_slope(p, 1.0, zeta);
    return e;
  };
  if (!detail::newton_solve(equations, x, 1e-13)) return std::nullopt;
  std::vector<Impulse> p = build(x.head<4>());
  if (!times_increasing(p) || !(x(4) < 1.0 && x(5) > 1.0)) return std::nullopt;
  return p;
}

}  // namespace inshape::families_detail
