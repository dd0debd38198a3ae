// Positive-impulse families: ZV-D^n, MZV, EI, two- and three-hump EI.
#include <cmath>

#include <fmt/format.h>

#include "core/detail/check.hpp"
#include "core/families/common.hpp"
#include "core/families/ei_type.hpp"
#include "core/families/multi_hump.hpp"
#include "inshape/families.hpp"

namespace inshape {

using namespace families_detail;

Shaper zv(const Mode& mode) { return zv_dn(mode, 0); }

// ZV-D^n (Singer & Seering 1990; docs/theory.md): the ZV shaper convolved with itself n times,
// A_i = C(n+1, i) K^i / (1+K)^(n+1), t_i = i Td / 2. Exact for any damping.
Shaper zv_dn(const Mode& mode, int derivatives) {
  if (derivatives < 0 || derivatives > 40)
    detail::invalid("derivatives", std::to_string(derivatives), "an integer in [0, 40]",
                    fmt::format("zv-dn: the number of zero derivatives must be in [0, 40], got {}", derivatives));
  const double k = mode.decay_per_half_period();
  const int n = derivatives + 1;
  std::vector<Impulse> p;
  double binomial = 1.0;
  const double norm = std::pow(1.0 + k, n);
  for (int i = 0; i <= n; ++i) {
    p.push_back({binomial * std::pow(k, i) / norm, i * mode.damped_period() / 2.0});
    binomial = binomial * (n - i) / (i + 1);
  }
  return Shaper(std::move(p));
}

// MZV (as Klipper's shaper_defs.py; docs/theory.md): impulses at 0, 3/8, 3/4 Td with
// A ~ [1 - 1/sqrt2, (sqrt2 - 1) K', (1 - 1/sqrt2) K'^2], K' = exp(-0.75 zeta pi / sqrt(1 - zeta^2)).
// The vectors close exactly with damping: exp(sigma * 3/8 Td) = 1/K'. (Using K instead of K' is
// a firmware bug, docs/theory.md Pitfalls; tests/test_families.cpp guards it.)
Shaper mzv(const Mode& mode) {
  const double z = mode.damping();
  const double kp = std::exp(-0.75 * z * std::numbers::pi / std::sqrt(1.0 - z * z));
  const double a1 = 1.0 - 1.0 / std::sqrt(2.0);
  const double a2 = (std::sqrt(2.0) - 1.0) * kp;
  const double a3 = a1 * kp * kp;
  const double s = a1 + a2 + a3;
  const double td = mode.damped_period();
  return Shaper({{a1 / s, 0.0}, {a2 / s, 0.375 * td}, {a3 / s, 0.75 * td}});
}

// EI. Undamped closed form (Singhose, Seering & Singer 1994): A = [(1+V)/4, (1-V)/2, (1+V)/4],
// t = [0, tau/2, tau]. Damped: the published fit (times in Td, docs/theory.md) solved to the exact EI
// conditions by Newton (families/ei_type.hpp).
Shaper ei(const Mode& mode, double vtol) {
  detail::require_range(vtol, "vtol", 0.0, 1.0, true, true);
  const double z = mode.damping();
  if (z == 0.0)
    return in_seconds({{(1 + vtol) / 4, 0.0}, {(1 - vtol) / 2, 0.5}, {(1 + vtol) / 4, 1.0}}, mode);
  if (z > 0.3)
    throw DesignError(fmt::format("ei: damped EI is available for damping ratio <= 0.3 (range of the "
                                  "Singhose-Seering-Singer fit it starts from), got {}", z));
  const double v = vtol;
  const double td = 1.0 / std::sqrt(1.0 - z * z);  // damped period in units of tau
  const double t2 = td * (0.499899 + 0.461586 * v * z + 4.26169 * v * z * z + 1.75601 * v * z * z * z +
                          8.57843 * v * v * z - 108.644 * v * v * z * z + 336.989 * v * v * z * z * z);
  const double a1 = 0.249684 + 0.249623 * v + 0.800081 * z + 1.23328 * v * z + 0.495987 * z * z +
                    3.17316 * v * z * z;
  const double a3 = 0.251489 + 0.21474 * v - 0.832493 * z + 1.41498 * v * z + 0.851806 * z * z -
                    4.90094 * v * z * z;
  const Builder build = [](const Eigen::Vector4d& x) {
    return std::vector<Impulse>{{x(0), 0.0}, {1.0 - x(0) - x(1), x(2)}, {x(1), x(3)}};
  };
  auto solved = solve_ei(build, Eigen::Vector4d(a1, a3, t2, td), z, vtol);
  if (!solved)
    throw DesignError(fmt::format("ei: could not solve the EI conditions for damping {} and vtol {} "
                                  "from the published fit", z, vtol));
  for (const Impulse& p : *solved)
    if (p.amplitude <= 0.0)
      throw DesignError(fmt::format("ei: no positive EI shaper for damping {} and vtol {}", z, vtol));
  return in_seconds(std::move(*solved), mode);
}

namespace {

// Damped fits are published only for V = 5 %; undamped closed forms exist for any V.
void check_hump_fit(std::string_view name, const Mode& mode, double vtol, double max_damping) {
  const double z = mode.damping();
  if (z > max_damping)
    throw DesignError(fmt::format("{}: the published damped fit is valid for damping ratio <= {}, got {}",
                                  name, max_damping, z));
  if (z > 0.0 && vtol != 0.05)
    throw DesignError(fmt::format("{}: with damping ({}) only vtol = 0.05 is available (the published "
                                  "fit); got vtol = {}", name, z, vtol));
}

}  // namespace

// Two-hump EI. Undamped closed form (Singhose, Seering & Singer 1994; docs/theory.md):
// X = (V^2 (sqrt(1 - V^2) + 1))^(1/3), A1 = A4 = (3X^2 + 2X + 3V^2)/(16X), A2 = A3 = 1/2 - A1,
// t = [0, 0.5, 1, 1.5] tau. Damped: the V = 5 % fit with times in the UNDAMPED period (scaling
// them by Td is a firmware bug, docs/theory.md Pitfalls).
Shaper ei2_fit(const Mode& mode, double vtol) {
  detail::require_range(vtol, "vtol", 0.0, 1.0, true, true);
  check_hump_fit("ei2", mode, vtol, 0.3);
  const double z = mode.damping();
  if (z == 0.0) {
    const double v = vtol;
    const double x = std::cbrt(v * v * (std::sqrt(1.0 - v * v) + 1.0));
    const double a1 = (3 * x * x + 2 * x + 3 * v * v) / (16 * x);
    return in_seconds({{a1, 0.0}, {0.5 - a1, 0.5}, {0.5 - a1, 1.0}, {a1, 1.5}}, mode);
  }
  const double a1 = poly({0.16054, 0.76699, 2.2656, -1.2275}, z);
  const double a2 = poly({0.33911, 0.45081, -2.5808, 1.7365}, z);
  const double a3 = poly({0.34089, -0.61533, -0.68765, 0.42261}, z);
  return in_seconds({{a1, 0.0},
                     {a2, poly({0.4989, 0.1627, -0.54262, 6.1618}, z)},
                     {a3, poly({0.99748, 0.18382, -1.5827, 8.1712}, z)},
                     {1.0 - a1 - a2 - a3, poly({1.4992, -0.09297, -0.28338, 1.8571}, z)}},
                    mode);
}

// Three-hump EI. Undamped closed form: A1 = A5 = (1 + 3V + 2 sqrt(2(V^2 + V)))/16,
// A2 = A4 = (1 - V)/4, A3 = 1 - 2(A1 + A2), t = [0, .5, 1, 1.5, 2] tau. Damped: the V = 5 % fit,
// times in the undamped period, 0 <= zeta <= 0.2.
Shaper ei3_fit(const Mode& mode, double vtol) {
  detail::require_range(vtol, "vtol", 0.0, 1.0, true, true);
  check_hump_fit("ei3", mode, vtol, 0.2);
  const double z = mode.damping();
  if (z == 0.0) {
    const double v = vtol;
    const double a1 = (1 + 3 * v + 2 * std::sqrt(2 * (v * v + v))) / 16;
    const double a2 = (1 - v) / 4;
    return in_seconds(
        {{a1, 0.0}, {a2, 0.5}, {1 - 2 * (a1 + a2), 1.0}, {a2, 1.5}, {a1, 2.0}}, mode);
  }
  const double a1 = poly({0.11275, 0.76632, 3.29160, -1.44380}, z);
  const double a2 = poly({0.23698, 0.61164, -2.57850, 4.85220}, z);
  const double a3 = poly({0.30008, -0.19062, -2.14560, 0.13744}, z);
  const double a4 = poly({0.23775, -0.73297, 0.46885, -2.08650}, z);
  const double a5 = poly({0.11244, -0.45439, 0.96382, -1.46000}, z);
  // The published amplitudes sum to 1 only to fit accuracy; normalize so the gain is exact.
  const double s = a1 + a2 + a3 + a4 + a5;
  return in_seconds({{a1 / s, 0.0},
                     {a2 / s, poly({0.49974, 0.23834, 0.44559, 12.4720}, z)},
                     {a3 / s, poly({0.99849, 0.29808, -2.36460, 23.3990}, z)},
                     {a4 / s, poly({1.49870, 0.10306, -2.01390, 17.0320}, z)},
                     {a5 / s, poly({1.99960, -0.28231, 0.61536, 5.40450}, z)}},
                    mode);
}

namespace {

// Exact damped multi-hump EI: the undamped closed form continued in zeta (families/multi_hump.hpp).
Shaper multi_hump(std::string_view name, const Mode& mode, double vtol, int humps, double max_damping) {
  detail::require_range(vtol, "vtol", 0.0, 1.0, true, true);
  const double z = mode.damping();
  const Shaper undamped = humps == 2 ? ei2_fit(Mode(1.0), vtol) : ei3_fit(Mode(1.0), vtol);
  if (z == 0.0) return undamped.time_scaled(mode.period());
  if (z > max_damping)
    throw DesignError(fmt::format("{}: available for damping ratio <= {}, got {}", name, max_damping, z));
  auto solved = solve_multi_hump(undamped.impulses(), z, vtol, humps);
  if (!solved)
    throw DesignError(fmt::format("{}: could not solve the {}-hump EI conditions for damping {} and vtol {}",
                                  name, humps, z, vtol));
  return in_seconds(std::move(*solved), mode);
}

}  // namespace

Shaper ei2(const Mode& mode, double vtol) { return multi_hump("ei2", mode, vtol, 2, 0.3); }
Shaper ei3(const Mode& mode, double vtol) { return multi_hump("ei3", mode, vtol, 3, 0.2); }

}  // namespace inshape
