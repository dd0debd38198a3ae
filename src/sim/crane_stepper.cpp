#include "inshape/crane_stepper.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>
#include <fmt/format.h>

#include "core/detail/check.hpp"

namespace inshape::sim {


namespace {
void check_options(const CraneStepper::Options& o) {
  detail::require_positive(o.max_step, "max_step", "s");
  detail::require_positive(o.min_cable_length, "min_cable_length", "m");
  detail::require_finite(o.max_cable_length, "max_cable_length", "m");
  if (!(o.max_cable_length >= o.min_cable_length))
    detail::invalid("max_cable_length", detail::value_text(o.max_cable_length),
                    fmt::format(">= min_cable_length = {} m", o.min_cable_length),
                    fmt::format("the crane stepper's max cable length ({} m) is below the min ({} m)", o.max_cable_length,
                                o.min_cable_length));
}
}  // namespace

CraneStepper::CraneStepper(const CraneParameters& crane) : CraneStepper(crane, Options{}) {}

CraneStepper::CraneStepper(const CraneParameters& crane, const Options& options) : crane_(crane), options_(options) {
  detail::require_positive(crane.cable_length, "cable_length", "m");
  detail::require_positive(crane.gravity, "gravity", "m/s^2");
  detail::require_range(crane.damping, "damping", 0.0, 1.0, false, true);
  check_options(options);
  if (crane.cable_length < options.min_cable_length || crane.cable_length > options.max_cable_length)
    detail::require_range(crane.cable_length, "cable_length", options.min_cable_length, options.max_cable_length, false,
                          false, "m");
  reset();
}

void CraneStepper::reset() {
  state_ = CraneState{};
  state_.cable_length = crane_.cable_length;
  refresh();
}

void CraneStepper::refresh() {
  state_.payload_x = state_.trolley_x + state_.cable_length * std::sin(state_.angle);
  state_.payload_y = -state_.cable_length * std::cos(state_.angle);
}

void CraneStepper::set_hoist_rate(double rate) {
  detail::require_finite(rate, "rate", "m/s");
  state_.hoist_rate = rate;
}

void CraneStepper::set_cable_length(double length) {
  detail::require_range(length, "length", options_.min_cable_length, options_.max_cable_length, false, false, "m");
  state_.cable_length = length;
  refresh();
}

const CraneState& CraneStepper::step(double trolley_velocity, double dt) {
  detail::require_finite(trolley_velocity, "trolley_velocity", "m/s");
  detail::require_range(dt, "dt", 0.0, 10.0, true, false, "s");
  // State [th, th', L]; the trolley's velocity step at the start of the tick is an acceleration
  // impulse (src/sim/crane.cpp applies the same jump at a step of the command).
  using State = std::array<double, 3>;
  State y{state_.angle, state_.angular_velocity, state_.cable_length};
  y[1] -= (trolley_velocity - state_.trolley_v) * std::cos(y[0]) / y[2];
  const double g = crane_.gravity, zeta = crane_.damping;
  double rate = 0.0;
  // The kNonlinear right-hand side of src/sim/crane.cpp with a = 0 inside the tick (constant velocity).
  auto rhs = [&](const State& s, State& ds, double) {
    const double l = s[2];
    ds[0] = s[1];
    ds[1] = -(g * std::sin(s[0]) + 2 * rate * s[1]) / l - 2 * zeta * std::sqrt(g / l) * s[1];
    ds[2] = rate;
  };
  boost::numeric::odeint::runge_kutta4<State> rk4;
  const auto n = static_cast<long>(std::ceil(dt / options_.max_step - 1e-9));
  const double h = dt / static_cast<double>(std::max(n, 1L));
  double t = 0.0;
  for (long i = 0; i < std::max(n, 1L); ++i) {
    // Hoisting stops at the limits: the rate of this sub-step is what reaches the limit exactly.
    rate = std::clamp(state_.hoist_rate, (options_.min_cable_length - y[2]) / h, (options_.max_cable_length - y[2]) / h);
    rk4.do_step(rhs, y, t, h);
    y[2] = std::clamp(y[2], options_.min_cable_length, options_.max_cable_length);
    t += h;
  }
  state_.t += dt;
  state_.trolley_x += trolley_velocity * dt;
  state_.trolley_v = trolley_velocity;
  state_.angle = y[0];
  state_.angular_velocity = y[1];
  state_.cable_length = y[2];
  refresh();
  return state_;
}

}  // namespace inshape::sim
