// Internal: exact damped multi-hump EI shapers (Singhose, Seering & Singer 1994 define them by their
// sensitivity curve; the published damped forms are curve fits for V = 5 % only).
//
// Two humps: V = 0 at the mode and at two outer frequencies, V = vtol with zero slope at the two
// humps between them. Three humps: V = 0 at four frequencies, V = vtol with zero slope at the mode
// and at the two side humps. Impulse amplitudes (all but the last, which closes the sum) and times,
// plus the unknown zero and hump frequencies, make a square system, solved by Newton from the
// undamped closed form and continued in the damping ratio.
#pragma once

#include <algorithm>
#include <optional>
#include <vector>

#include "core/detail/newton.hpp"
#include "core/families/common.hpp"

namespace inshape::families_detail {

inline std::optional<std::vector<Impulse>> solve_multi_hump(const std::vector<Impulse>& undamped, double zeta,
                                                             double vtol, int humps) {
  const int n = static_cast<int>(undamped.size());
  const int free_zeros = humps == 2 ? 2 : 4;  // two humps: the zero at the mode is fixed
  const int free_humps = 2;                   // three humps: the middle one is at the mode
  auto build = [&](const Eigen::VectorXd& x) {
    std::vector<Impulse> p(static_cast<std::size_t>(n));
    double sum = 0.0;
    for (int i = 0; i < n - 1; ++i) p[static_cast<std::size_t>(i)].amplitude = x(i), sum += x(i);
    p.back().amplitude = 1.0 - sum;
    p[0].time = 0.0;
    for (int i = 1; i < n; ++i) p[static_cast<std::size_t>(i)].time = x(n - 2 + i);
    return p;
  };
  // Frequencies of the zeros and humps of a shaper's curve, from a grid scan.
  auto features = [&](const std::vector<Impulse>& p, double z, std::vector<double>& zeros, std::vector<double>& tops) {
    std::vector<double> r, v;
    for (int i = 0; i <= 6000; ++i) r.push_back(0.2 + 1.6 * i / 6000.0), v.push_back(vibration_at(p, r.back(), z));
    zeros.clear(), tops.clear();
    for (std::size_t i = 1; i + 1 < v.size(); ++i) {
      if (v[i] <= v[i - 1] && v[i] <= v[i + 1] && v[i] < 0.5 * vtol) zeros.push_back(r[i]);
      if (v[i] >= v[i - 1] && v[i] >= v[i + 1] && v[i] > 0.5 * vtol && v[i] < 2 * vtol) tops.push_back(r[i]);
    }
  };
  Eigen::VectorXd x(2 * n - 2 + free_zeros + free_humps);
  {
    for (int i = 0; i < n - 1; ++i) x(i) = undamped[static_cast<std::size_t>(i)].amplitude;
    for (int i = 1; i < n; ++i) x(n - 2 + i) = undamped[static_cast<std::size_t>(i)].time;
    std::vector<double> zeros, tops;
    features(undamped, 0.0, zeros, tops);
    if (humps == 2) {  // zeros lo, 1, hi; tops a, b
      if (zeros.size() != 3 || tops.size() != 2) return std::nullopt;
      x.tail(4) << zeros[0], zeros[2], tops[0], tops[1];
    } else {  // zeros z1..z4; tops h1, 1, h2
      if (zeros.size() != 4 || tops.size() != 3) return std::nullopt;
      x.tail(6) << zeros[0], zeros[1], zeros[2], zeros[3], tops[0], tops[2];
    }
  }
  const int m = static_cast<int>(x.size());
  auto equations = [&](const Eigen::VectorXd& y, double z) {
    const std::vector<Impulse> p = build(y);
    Eigen::VectorXd e(m);
    int k = 0;
    auto zero = [&](double r) {
      const auto w = vector_at(p, r, z);
      e(k++) = w.real(), e(k++) = w.imag();
    };
    auto hump = [&](double r) {
      e(k++) = vibration_at(p, r, z) - vtol;
      e(k++) = vibration_slope(p, r, z);
    };
    const int f0 = 2 * n - 2;
    if (humps == 2) {
      zero(y(f0)), zero(1.0), zero(y(f0 + 1)), hump(y(f0 + 2)), hump(y(f0 + 3));
    } else {
      for (int j = 0; j < 4; ++j) zero(y(f0 + j));
      hump(1.0), hump(y(f0 + 4)), hump(y(f0 + 5));
    }
    return e;
  };
  // Continuation in zeta from the undamped solution.
  const int steps = std::max(1, static_cast<int>(std::ceil(zeta / 0.02)));
  for (int s = zeta == 0.0 ? 0 : 1; s <= steps; ++s) {
    const double z = zeta == 0.0 ? 0.0 : zeta * s / steps;
    if (!detail::newton_solve([&](const Eigen::VectorXd& y) { return equations(y, z); }, x, 1e-13, 80)) return std::nullopt;
  }
  std::vector<Impulse> p = build(x);
  if (!times_increasing(p)) return std::nullopt;
  for (const Impulse& q : p)
    if (q.amplitude <= 0.0) return std::nullopt;
  // The humps found must be the curve's maxima between its outer zeros.
  std::vector<double> zeros, tops;
  features(p, zeta, zeros, tops);
  if (zeros.empty()) return std::nullopt;
  for (int i = 0; i <= 4000; ++i) {
    const double r = zeros.front() + (zeros.back() - zeros.front()) * i / 4000.0;
    if (vibration_at(p, r, zeta) > vtol * (1 + 1e-7)) return std::nullopt;
  }
  return p;
}

}  // namespace inshape::families_detail
