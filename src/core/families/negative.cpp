// Negative-impulse families: unity-magnitude ZV / ZVD / EI and specified-negative-amplitude ZV.
//
// With damping, the published curve fits (Singhose, Singer & Seering 1997; docs/theory.md) are only
// approximations; each is used as the start of a Newton solve of the family's exact conditions,
// so the delivered shaper meets them to 1e-13 rather than to fit accuracy.
#include <cmath>

#include <fmt/format.h>

#include "core/detail/check.hpp"
#include "core/detail/newton.hpp"
#include "core/families/common.hpp"
#include "core/families/ei_type.hpp"
#include "inshape/families.hpp"

namespace inshape {

using namespace families_detail;

namespace {

constexpr double kUnityMagnitudeMaxDamping = 0.3;

void check_damping(std::string_view name, const Mode& mode, double max_damping) {
  if (mode.damping() > max_damping)
    throw DesignError(fmt::format("{}: available for damping ratio <= {} (range of the published fit it "
                                  "starts from), got {}", name, max_damping, mode.damping()));
}

std::vector<Impulse> alternating(const Eigen::VectorXd& later_times) {
  std::vector<Impulse> p{{1.0, 0.0}};
  double sign = -1.0;
  for (double t : later_times) p.push_back({sign, t}), sign = -sign;
  return p;
}

// Solve for the impulse times of an alternating +-1 shaper so that the vibration vector (and, with
// `derivative`, its frequency derivative) vanish at the mode.
std::vector<Impulse> solve_unity_magnitude(std::string_view name, Eigen::VectorXd times, double zeta,
                                           bool derivative) {
  auto equations = [&](const Eigen::VectorXd& t) {
    const std::vector<Impulse> p = alternating(t);
    const auto z = detail::vibration_vector(p, kTwoPi, zeta, 0.0);
    Eigen::VectorXd e(derivative ? 4 : 2);
    e(0) = z.real(), e(1) = z.imag();
    if (derivative) {
      const auto dz = detail::vibration_vector_derivative(p, kTwoPi, zeta, 0.0);
      e(2) = dz.real(), e(3) = dz.imag();
    }
    return e;
  };
  if (!detail::newton_solve(equations, times, 1e-13) || !times_increasing(alternating(times)))
    throw DesignError(fmt::format("{}: could not solve the zero-vibration conditions for damping {}",
                                  name, zeta));
  return alternating(times);
}

}  // namespace

// UM-ZV: A = [1, -1, 1]; undamped t = [0, 1/6, 1/3] tau (Singhose, Singer & Seering 1997).
// Damped fit (times in tau, docs/theory.md): t2 = 0.16658 + 0.29277 z + 0.075438 z^2 + 0.21335 z^3,
// t3 = 0.33323 + 0.0053322 z + 0.17914 z^2 + 0.20125 z^3.
Shaper um_zv(const Mode& mode) {
  check_damping("um-zv", mode, kUnityMagnitudeMaxDamping);
  const double z = mode.damping();
  if (z == 0.0) return in_seconds({{1.0, 0.0}, {-1.0, 1.0 / 6.0}, {1.0, 1.0 / 3.0}}, mode);
  Eigen::VectorXd t(2);
  t << poly({0.16658, 0.29277, 0.075438, 0.21335}, z), poly({0.33323, 0.0053322, 0.17914, 0.20125}, z);
  return in_seconds(solve_unity_magnitude("um-zv", t, z, false), mode);
}

// UM-ZVD: A = [1, -1, 1, -1, 1], fit times in tau (docs/theory.md), solved for V = 0 and dV/dw = 0.
Shaper um_zvd(const Mode& mode) {
  check_damping("um-zvd", mode, kUnityMagnitudeMaxDamping);
  const double z = mode.damping();
  Eigen::VectorXd t(4);
  t << poly({0.08945, 0.28411, 0.23013, 0.16401}, z), poly({0.36613, -0.08833, 0.24048, 0.17001}, z),
      poly({0.64277, 0.29103, 0.23262, 0.43784}, z), poly({0.73228, 0.00992, 0.49385, 0.38633}, z);
  return in_seconds(solve_unity_magnitude("um-zvd", t, z, true), mode);
}

// UM-EI: A = [1, -1, 1, -1, 1]; fit for V = 5 % (docs/theory.md), solved to the exact EI conditions
// (families/ei_type.hpp). Other tolerances are reached by continuation in vtol from 5 %.
Shaper um_ei(const Mode& mode, double vtol) {
  detail::require_range(vtol, "vtol", 0.0, 1.0, true, true);
  check_damping("um-ei", mode, kUnityMagnitudeMaxDamping);
  const double z = mode.damping();
  Eigen::Vector4d t(poly({0.09374, 0.31903, 0.13582, 0.65274}, z),
                    poly({0.36798, -0.05894, 0.13641, 0.63266}, z),
                    poly({0.64256, 0.28595, 0.26334, 0.24999}, z),
                    poly({0.73664, 0.00162, 0.52749, 0.19208}, z));
  const Builder build = [](const Eigen::Vector4d& x) { return alternating(Eigen::VectorXd(x)); };
  const int steps = static_cast<int>(std::ceil(std::abs(vtol - 0.05) / 0.005));
  std::optional<std::vector<Impulse>> solved;
  for (int k = steps == 0 ? 0 : 1; k <= steps; ++k) {
    const double v = steps == 0 ? vtol : 0.05 + (vtol - 0.05) * k / steps;
    solved = solve_ei(build, t, z, v);
    if (!solved) break;
    for (int i = 0; i < 4; ++i) t(i) = (*solved)[static_cast<std::size_t>(i) + 1].time;
  }
  if (!solved)
    throw DesignError(fmt::format("um-ei: could not solve the unity-magnitude EI conditions for damping "
                                  "{} and vtol {}", z, vtol));
  return in_seconds(std::move(*solved), mode);
}

// SNA ZV-type (Singhose, Biediger, Chen & Mills 2004; docs/theory.md): A = [(1+N)/2, -N, (1+N)/2],
// t = [0, theta, 2 theta]/w_n, theta = acos(N/(1+N)) undamped. Damped: amplitudes [A1, -N, A3]
// with A1 + A3 = 1 + N; the imaginary part of the vibration vector fixes A3 for given (t2, t3),
// the real part leaves one equation F(t2, t3) = 0, and the shortest shaper on that curve has
// dF/dt2 = 0. Newton on (F, dF/dt2) from the undamped solution.
Shaper sna(const Mode& mode, double negative) {
  detail::require_range(negative, "negative", 0.0, 1.0, true, false);
  const double n = negative;
  const double z = mode.damping();
  const double theta = std::acos(n / (1.0 + n));
  if (z == 0.0) {
    return in_seconds({{(1 + n) / 2, 0.0}, {-n, theta / kTwoPi}, {(1 + n) / 2, 2 * theta / kTwoPi}},
                      mode);
  }
  check_damping("sna", mode, 0.3);
  const double sigma = kTwoPi * z, wd = kTwoPi * std::sqrt(1 - z * z);
  auto a3_of = [&](double t2, double t3) {
    return n * std::exp(sigma * t2) * std::sin(wd * t2) / (std::exp(sigma * t3) * std::sin(wd * t3));
  };
  auto equations = [&](const Eigen::VectorXd& x) {
    const double t2 = x(0), t3 = x(1);
    const double e2 = std::exp(sigma * t2), e3 = std::exp(sigma * t3);
    const double g = n * e2 * std::sin(wd * t2), h = n * e2 * std::cos(wd * t2);
    const double q = (e3 * std::cos(wd * t3) - 1.0) / (e3 * std::sin(wd * t3));
    const double dg = n * e2 * (sigma * std::sin(wd * t2) + wd * std::cos(wd * t2));
    const double dh = n * e2 * (sigma * std::cos(wd * t2) - wd * std::sin(wd * t2));
    Eigen::VectorXd e(2);
    e << 1.0 + n - h + g * q, -dh + dg * q;
    return e;
  };
  Eigen::VectorXd x(2);
  x << theta / wd, 2 * theta / wd;
  if (!detail::newton_solve(equations, x, 1e-13))
    throw DesignError(fmt::format("sna: could not solve for damping {} and N = {}", z, n));
  const double a3 = a3_of(x(0), x(1));
  std::vector<Impulse> p{{1.0 + n - a3, 0.0}, {-n, x(0)}, {a3, x(1)}};
  if (!times_increasing(p) || p[0].amplitude <= 0 || a3 <= 0)
    throw DesignError(fmt::format("sna: no valid shaper for damping {} and N = {}", z, n));
  return in_seconds(std::move(p), mode);
}

}  // namespace inshape
