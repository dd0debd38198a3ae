#include "inshape/command.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/detail/check.hpp"

namespace inshape {

VelocityProfile::VelocityProfile(std::vector<VelocityPoint> points) : points_(std::move(points)) {
  if (points_.empty()) detail::invalid("points", "none", "at least one point", "a velocity profile needs at least one point");
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const VelocityPoint& p = points_[i];
    if (!std::isfinite(p.time) || !std::isfinite(p.velocity))
      detail::invalid("points", fmt::format("t = {}, v = {}", p.time, p.velocity), "finite times and velocities",
                      fmt::format("velocity profile point {} (t = {}, v = {}) must be finite", i + 1, p.time, p.velocity));
    if (i > 0 && p.time < points_[i - 1].time)
      detail::invalid("points", fmt::format("t = {}", p.time), "non-decreasing times",
                      fmt::format("velocity profile times must be non-decreasing, point {} (t = {}) comes "
                                  "before point {} (t = {})", i + 1, p.time, i, points_[i - 1].time));
  }
}

VelocityProfile VelocityProfile::step(double t0, double velocity) {
  return VelocityProfile({{t0, 0.0}, {t0, velocity}});
}

VelocityProfile VelocityProfile::trapezoid(double t0, double velocity, double ramp_time, double stop_time) {
  detail::require_finite(t0, "t0", "s");
  detail::require_finite(velocity, "velocity");
  detail::require_range(ramp_time, "ramp_time", 0.0, 1e9, false, false, "s");
  if (!(stop_time >= t0 + ramp_time))
    detail::invalid("stop_time", detail::value_text(stop_time), fmt::format(">= t0 + ramp_time = {} s", t0 + ramp_time),
                    fmt::format("the trapezoid's stop time ({} s) must come after the start ramp ends ({} s)",
                                stop_time, t0 + ramp_time));
  return VelocityProfile({{t0, 0.0}, {t0 + ramp_time, velocity}, {stop_time, velocity}, {stop_time + ramp_time, 0.0}});
}

VelocityProfile VelocityProfile::trapezoid_accel(double t0, double velocity, double max_accel, double stop_time) {
  detail::require_positive(max_accel, "max_accel");
  return trapezoid(t0, velocity, std::abs(velocity) / max_accel, stop_time);
}

namespace {

// Breakpoints of shifted profiles are evaluated at (t_k + t_i) - t_i, which rounding can move off
// t_k by an ulp; times this close to a breakpoint count as on it.
double snap_tolerance(double t) { return 1e-11 * (1.0 + std::abs(t)); }

// Value just before t (left limit): 0 at or before the first point.
double left_value(const std::vector<VelocityPoint>& p, double t) {
  const double eps = snap_tolerance(t);
  const auto it = std::lower_bound(p.begin(), p.end(), t - eps, [](const VelocityPoint& q, double x) { return q.time < x; });
  if (it == p.begin()) return 0.0;
  if (it == p.end()) return p.back().velocity;
  const VelocityPoint& b = *it;
  const VelocityPoint& a = *(it - 1);
  if (b.time <= t + eps || b.time == a.time) return b.velocity;
  return a.velocity + (b.velocity - a.velocity) * (t - a.time) / (b.time - a.time);
}

// Value at t (right-continuous).
double right_value(const std::vector<VelocityPoint>& p, double t) {
  const auto it = std::upper_bound(p.begin(), p.end(), t + snap_tolerance(t), [](double x, const VelocityPoint& q) { return x < q.time; });
  if (it == p.begin()) return 0.0;
  const VelocityPoint& a = *(it - 1);
  if (it == p.end()) return a.velocity;
  const VelocityPoint& b = *it;
  return a.velocity + (b.velocity - a.velocity) * std::max(0.0, t - a.time) / (b.time - a.time);
}

struct Term {
  const VelocityProfile* profile;
  double amplitude, delay;
};

// sum_k A_k v_k(t - delay_k), exactly, as a profile (jumps kept as pairs of points).
VelocityProfile sum_of(const std::vector<Term>& terms) {
  std::vector<double> times;
  for (const Term& term : terms)
    for (const VelocityPoint& q : term.profile->points()) times.push_back(q.time + term.delay);
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  std::vector<VelocityPoint> out;
  for (double t : times) {
    double left = 0.0, right = 0.0;
    for (const Term& term : terms) {
      left += term.amplitude * left_value(term.profile->points(), t - term.delay);
      right += term.amplitude * right_value(term.profile->points(), t - term.delay);
    }
    if (left != right || out.empty()) out.push_back({t, left});
    out.push_back({t, right});
  }
  return VelocityProfile(std::move(out));
}

}  // namespace

double VelocityProfile::velocity(double t) const { return right_value(points_, t); }

double VelocityProfile::position(double t) const {
  double x = 0.0;
  for (std::size_t i = 1; i < points_.size() && points_[i - 1].time < t; ++i) {
    const VelocityPoint& a = points_[i - 1];
    const VelocityPoint& b = points_[i];
    const double end = std::min(t, b.time);
    if (end <= a.time) continue;
    const double v_end = a.velocity + (b.velocity - a.velocity) * (end - a.time) / (b.time - a.time);
    x += 0.5 * (a.velocity + v_end) * (end - a.time);
  }
  if (t > points_.back().time) x += points_.back().velocity * (t - points_.back().time);
  return x;
}

std::vector<double> VelocityProfile::sample(double t0, double sample_period, std::size_t count) const {
  detail::require_positive(sample_period, "sample_period", "s");
  std::vector<double> u(count);
  for (std::size_t k = 0; k < count; ++k) u[k] = velocity(t0 + static_cast<double>(k) * sample_period);
  return u;
}

VelocityProfile shape(const VelocityProfile& command, const Shaper& shaper) {
  std::vector<Term> terms;
  for (const Impulse& p : shaper.impulses()) terms.push_back({&command, p.amplitude, p.time});
  return sum_of(terms);
}

VelocityProfile shape_dual(const VelocityProfile& command, const Shaper& accel, const Shaper& decel) {
  // Split the command into its accumulated accelerating and decelerating changes, A(t) + D(t) = v(t).
  std::vector<VelocityPoint> a_pts, d_pts;
  double a = 0.0, d = 0.0, v = 0.0, t = command.start_time();
  a_pts.push_back({t, 0.0});
  d_pts.push_back({t, 0.0});
  auto piece = [&](double t_end, double v_end) {  // v -> v_end over [t, t_end], no zero crossing
    const bool accelerating = std::abs(v_end) >= std::abs(v);
    (accelerating ? a : d) += v_end - v;
    a_pts.push_back({t_end, a});
    d_pts.push_back({t_end, d});
    t = t_end, v = v_end;
  };
  for (const VelocityPoint& q : command.points()) {
    if (v * q.velocity < 0.0) {  // crosses zero: decelerate to 0, then accelerate
      const double tz = t + (q.time - t) * v / (v - q.velocity);
      piece(tz, 0.0);
    }
    piece(q.time, q.velocity);
  }
  const VelocityProfile accel_part(std::move(a_pts)), decel_part(std::move(d_pts));
  std::vector<Term> terms;
  for (const Impulse& p : accel.impulses()) terms.push_back({&accel_part, p.amplitude, p.time});
  for (const Impulse& p : decel.impulses()) terms.push_back({&decel_part, p.amplitude, p.time});
  return sum_of(terms);
}

namespace {

std::vector<std::pair<std::size_t, double>> taps_of(const Shaper& s, double ts) {
  detail::require_positive(ts, "sample_period", "s");
  std::vector<std::pair<std::size_t, double>> taps;
  for (const Impulse& p : s.impulses()) {
    const double k = std::round(p.time / ts);
    if (std::abs(p.time / ts - k) > 1e-6)
      detail::invalid("shaper", fmt::format("an impulse at {} s", p.time), fmt::format("impulses on the {} s sample grid", ts),
                      fmt::format("impulse at {} s is not on the {} s sample grid; digitize it first", p.time, ts));
    taps.push_back({static_cast<std::size_t>(k), p.amplitude});
  }
  return taps;
}

std::vector<double> convolve(std::span<const double> u, const std::vector<std::pair<std::size_t, double>>& taps) {
  std::vector<double> y(u.size(), 0.0);
  for (std::size_t k = 0; k < u.size(); ++k)
    for (const auto& [delay, amp] : taps)
      if (k >= delay) y[k] += amp * u[k - delay];
  return y;
}

}  // namespace

std::vector<double> convolve_samples(std::span<const double> command, const Shaper& digitized, double sample_period) {
  return convolve(command, taps_of(digitized, sample_period));
}

std::vector<double> convolve_samples_dual(std::span<const double> command, const Shaper& accel_digitized,
                                          const Shaper& decel_digitized, double sample_period) {
  std::vector<double> ua(command.size()), ud(command.size());
  double a = 0.0, d = 0.0, prev = 0.0;
  for (std::size_t k = 0; k < command.size(); ++k) {
    const double c = command[k];
    if (prev * c < 0.0) {
      d -= prev;
      a += c;
    } else if (std::abs(c) >= std::abs(prev)) {
      a += c - prev;
    } else {
      d += c - prev;
    }
    ua[k] = a, ud[k] = d, prev = c;
  }
  std::vector<double> y = convolve(ua, taps_of(accel_digitized, sample_period));
  const std::vector<double> yd = convolve(ud, taps_of(decel_digitized, sample_period));
  for (std::size_t k = 0; k < y.size(); ++k) y[k] += yd[k];
  return y;
}

}  // namespace inshape
