#include "inshape/crane.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>
#include <boost/numeric/odeint.hpp>
#include <fmt/format.h>

#include "crane_detail.hpp"
#include "core/detail/check.hpp"

namespace inshape {

namespace crane_detail {

std::vector<Event> events_of(const VelocityProfile& command) {
  const auto& p = command.points();
  std::vector<Event> events;
  for (std::size_t i = 0; i < p.size();) {
    std::size_t j = i;
    while (j + 1 < p.size() && p[j + 1].time == p[i].time) ++j;
    const double left = i == 0 ? 0.0 : p[i].velocity;
    const double right = p[j].velocity;
    const double slope = j + 1 < p.size() ? (p[j + 1].velocity - right) / (p[j + 1].time - p[j].time) : 0.0;
    events.push_back({p[i].time, right - left, right, slope});
    i = j + 1;
  }
  return events;
}

}  // namespace crane_detail

void validate(const CraneParameters& c) {
  detail::require_positive(c.cable_length, "cable_length", "m");
  detail::require_positive(c.gravity, "gravity", "m/s^2");
  detail::require_range(c.damping, "damping", 0.0, 1.0, false, true);
  detail::require_positive(c.max_velocity, "max_velocity", "m/s");
  detail::require_positive(c.hook_mass, "hook_mass", "kg");
  detail::require_positive(c.payload_mass, "payload_mass", "kg");
  detail::require_positive(c.rigging_length, "rigging_length", "m");
}

Mode pendulum_mode(const CraneParameters& crane) {
  validate(crane);
  return Mode::from_cable_length(crane.cable_length, crane.damping, crane.gravity);
}

namespace {

// Linearized double pendulum, state [d1, d1', d2, d2'] (hook deflection from the trolley, payload
// deflection from the hook). Horizontal force balance with cable tensions (m1 + m2) g and m2 g:
//   d1'' = -a + k11 d1 + k12 d2 - c1 d1',  k11 = -(m1 + m2) g / (m1 L), k12 = m2 g / (m1 l)
//   d2'' = -(g/l) d2 - (a + d1'') - c2 d2'
// Damping c_i = 2 zeta sqrt(g/L_i) on each swing (an approximation of modal damping).
struct DoubleModel {
  Eigen::Matrix4d a;
  Eigen::Vector4d b;
  Eigen::Matrix2d stiffness;  // d'' = -stiffness d (undamped, no input)
};

DoubleModel double_model(const CraneParameters& c) {
  const double m1 = c.hook_mass, m2 = c.payload_mass, l1 = c.cable_length, l2 = c.rigging_length, g = c.gravity;
  const double k11 = -(m1 + m2) * g / (m1 * l1), k12 = m2 * g / (m1 * l2);
  const double c1 = 2 * c.damping * std::sqrt(g / l1), c2 = 2 * c.damping * std::sqrt(g / l2);
  DoubleModel m;
  m.a << 0, 1, 0, 0,
         k11, -c1, k12, 0,
         0, 0, 0, 1,
         -k11, c1, -g / l2 - k12, -c2;
  m.b << 0, -1, 0, 0;
  m.stiffness << -k11, -k12, k11, g / l2 + k12;
  return m;
}

}  // namespace

std::pair<Mode, Mode> double_pendulum_modes(const CraneParameters& crane) {
  validate(crane);
  const Eigen::Vector2cd ev = Eigen::EigenSolver<Eigen::Matrix2d>(double_model(crane).stiffness).eigenvalues();
  double w2[2] = {ev(0).real(), ev(1).real()};
  std::sort(w2, w2 + 2);
  auto mode = [&](double omega2) { return Mode(std::sqrt(omega2) / (2 * std::numbers::pi), crane.damping); };
  return {mode(w2[0]), mode(w2[1])};
}

namespace {

using crane_detail::Event;

// Exact propagation of s' = A s + B a over h with constant a: [Phi Gamma] from one matrix
// exponential of the augmented matrix [[A, B], [0, 0]] h.
template <int N>
struct Propagator {
  Eigen::Matrix<double, N, N> phi;
  Eigen::Matrix<double, N, 1> gamma;
  Propagator() = default;
  Propagator(const Eigen::Matrix<double, N, N>& a, const Eigen::Matrix<double, N, 1>& b, double h) {
    Eigen::Matrix<double, N + 1, N + 1> m = Eigen::Matrix<double, N + 1, N + 1>::Zero();
    m.template topLeftCorner<N, N>() = a * h;
    m.template topRightCorner<N, 1>() = b * h;
    const Eigen::Matrix<double, N + 1, N + 1> e = m.exp();
    phi = e.template topLeftCorner<N, N>();
    gamma = e.template topRightCorner<N, 1>();
  }
};

template <int N, class Output>
void simulate_linear(const Eigen::Matrix<double, N, N>& a, const Eigen::Matrix<double, N, 1>& b,
                     const VelocityProfile& command, const SimulationOptions& o, Output&& output) {
  const std::vector<Event> events = crane_detail::events_of(command);
  const double dt = o.output_period;
  const Propagator<N> whole(a, b, dt);
  Eigen::Matrix<double, N, 1> s = Eigen::Matrix<double, N, 1>::Zero();
  const double t0 = command.start_time();
  double t = t0, x = 0.0, v = 0.0, accel = 0.0;
  std::size_t next = 0;
  auto advance_to = [&](double target) {  // an odd-sized step: its own matrix exponential
    const double h = target - t;
    if (h <= 0) return;
    const Propagator<N> p(a, b, h);
    s = p.phi * s + p.gamma * accel;
    x += h * v + 0.5 * accel * h * h;
    v += accel * h;
    t = target;
  };
  auto apply_events_through = [&](double time) {
    while (next < events.size() && events[next].time <= time) {
      const Event& e = events[next++];
      advance_to(e.time);
      s += b * e.jump;  // a velocity step is an acceleration impulse
      v = e.velocity, accel = e.slope;
    }
  };
  const auto samples = static_cast<std::size_t>(std::floor((o.end_time - t0) / dt + 1e-9)) + 1;
  apply_events_through(t0);
  output(t0, v, x, s);
  std::size_t k = 0;
  while (k + 1 < samples) {
    const double next_event = next < events.size() ? events[next].time : INFINITY;
    // Whole output steps up to the next event: the precomputed propagator, nothing else.
    while (k + 1 < samples) {
      const double tk = t0 + static_cast<double>(k + 1) * dt;
      if (tk >= next_event) break;
      s = whole.phi * s + whole.gamma * accel;
      x += dt * v + 0.5 * accel * dt * dt;
      v += accel * dt;
      t = tk;
      ++k;
      output(tk, v, x, s);
    }
    if (k + 1 >= samples) break;
    // The next event falls in (t, t_{k+1}]: step to it, apply it, step on to the sample.
    const double tk = t0 + static_cast<double>(k + 1) * dt;
    apply_events_through(tk);
    advance_to(tk);
    ++k;
    output(tk, v, x, s);
  }
}

// Nonlinear pendulum with hoisting: state [theta, theta'].
void simulate_nonlinear(const CraneParameters& c, const VelocityProfile& command, const SimulationOptions& o,
                        const std::function<void(const Sample&)>& observe) {
  using State = std::array<double, 2>;
  namespace odeint = boost::numeric::odeint;
  std::vector<Event> events = crane_detail::events_of(command);
  // Cable length profile breakpoints are events too (L' changes there).
  const std::optional<VelocityProfile>& hoist = o.cable_length_profile;
  std::vector<double> breaks;
  for (const Event& e : events) breaks.push_back(e.time);
  if (hoist)
    for (const VelocityPoint& p : hoist->points()) breaks.push_back(p.time);
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
  auto length = [&](double t) { return hoist ? hoist->velocity(t) : c.cable_length; };

  State s{0.0, 0.0};
  double t = command.start_time();
  double accel = 0.0, dl = 0.0;  // within the current segment
  std::size_t next_event = 0;
  const double dt = o.output_period;
  const double t0 = t;
  const auto samples = static_cast<std::size_t>(std::floor((o.end_time - t0) / dt + 1e-9)) + 1;
  std::size_t k = 0;
  auto rhs = [&](const State& y, State& dy, double time) {
    const double l = length(time);
    const double wn = std::sqrt(c.gravity / l);
    dy[0] = y[1];
    dy[1] = -(c.gravity * std::sin(y[0]) + accel * std::cos(y[0]) + 2 * dl * y[1]) / l - 2 * c.damping * wn * y[1];
  };
  auto emit = [&](double time, const State& y) {
    const double l = length(time);
    const double x = command.position(time) - command.position(t0);
    observe({time, command.velocity(time), x, x + l * std::sin(y[0]), y[0]});
  };
  auto apply_events_at = [&](double time) {
    while (next_event < events.size() && events[next_event].time <= time) {
      const Event& e = events[next_event++];
      s[1] -= e.jump * std::cos(s[0]) / length(time);  // a velocity step: an acceleration impulse
      accel = e.slope;
    }
    if (hoist) {
      const double h = 1e-9 * (1 + std::abs(time));
      dl = (hoist->velocity(time + h) - hoist->velocity(time)) / h;
    }
  };
  apply_events_at(t);
  std::size_t next_break = 0;
  while (next_break < breaks.size() && breaks[next_break] <= t) ++next_break;
  while (k < samples) {
    const double seg_end = std::min(next_break < breaks.size() ? breaks[next_break] : INFINITY,
                                    t0 + static_cast<double>(samples - 1) * dt);
    auto stepper = odeint::make_dense_output(o.absolute_tolerance, o.relative_tolerance, odeint::runge_kutta_dopri5<State>());
    stepper.initialize(s, t, std::min(0.01, std::max(1e-6, seg_end - t)));
    double sample_t = t0 + static_cast<double>(k) * dt;
    if (sample_t <= t + 1e-12 && k < samples) emit(sample_t, s), ++k, sample_t = t0 + static_cast<double>(k) * dt;
    if (seg_end > t) {
      while (true) {
        stepper.do_step(std::ref(rhs));
        const double reached = std::min(stepper.current_time(), seg_end);
        while (k < samples && sample_t <= reached + 1e-12) {
          State y;
          stepper.calc_state(std::min(sample_t, stepper.current_time()), y);
          emit(sample_t, y);
          ++k;
          sample_t = t0 + static_cast<double>(k) * dt;
        }
        if (stepper.current_time() >= seg_end) break;
      }
      stepper.calc_state(seg_end, s);
    }
    t = seg_end;
    apply_events_at(t);
    while (next_break < breaks.size() && breaks[next_break] <= t) ++next_break;
    if (next_break >= breaks.size() && t >= t0 + static_cast<double>(samples - 1) * dt) break;
  }
}

}  // namespace

namespace crane_detail {

void check_output_samples(const VelocityProfile& command, const SimulationOptions& options, bool stored) {
  const double span = options.end_time - command.start_time();
  const double samples = span / options.output_period;
  const double limit = stored ? kMaxStoredSamples : kMaxOutputSamples;
  if (samples > limit)
    detail::invalid("output_period", detail::value_text(options.output_period),
                    fmt::format(">= {:.4g} s for end_time {} s", span / limit, options.end_time), fmt::format(
        "end_time {} s / output_period {:g} s = {:.4g} output samples{}, at most {:g}{}: an output_period "
        ">= {:.4g} s for this end_time, or an end_time <= {:.6g} s for this output_period",
        options.end_time, options.output_period, samples, stored ? " to store" : "", limit,
        stored ? fmt::format(" ({:.2g} GB)", limit * sizeof(Sample) / 1e9) : std::string(),
        span / limit, command.start_time() + limit * options.output_period));
}

}  // namespace crane_detail

void simulate(const CraneParameters& crane, CraneModel model, const VelocityProfile& command,
              const SimulationOptions& options, const std::function<void(const Sample&)>& observe) {
  validate(crane);
  detail::require_positive(options.output_period, "output_period", "s");
  detail::require_finite(options.end_time, "end_time", "s");
  if (!(options.end_time >= command.start_time()))
    detail::invalid("end_time", detail::value_text(options.end_time), fmt::format(">= the command's start, {} s", command.start_time()),
                    fmt::format("the simulation's end time ({} s) is before the command starts ({} s)", options.end_time,
                                command.start_time()));
  crane_detail::check_output_samples(command, options, false);
  if (options.cable_length_profile) {
    if (model != CraneModel::kNonlinear)
      detail::invalid("cable_length_profile", "a profile", "none with a linear model",
                      "hoisting (a cable length profile) needs the nonlinear model");
    for (const VelocityPoint& p : options.cable_length_profile->points())
      detail::require_positive(p.velocity, "cable_length_profile", "m");
  }
  if (model == CraneModel::kNonlinear) {
    detail::require_positive(options.relative_tolerance, "relative_tolerance");
    detail::require_positive(options.absolute_tolerance, "absolute_tolerance");
    simulate_nonlinear(crane, command, options, observe);
    return;
  }
  if (model == CraneModel::kLinear) {
    const double w = std::sqrt(crane.gravity / crane.cable_length);
    Eigen::Matrix2d a;
    a << 0, 1, -w * w, -2 * crane.damping * w;
    const Eigen::Vector2d b(0, -1);
    simulate_linear<2>(a, b, command, options, [&](double t, double v, double x, const Eigen::Vector2d& s) {
      observe({t, v, x, x + s(0), std::asin(std::clamp(s(0) / crane.cable_length, -1.0, 1.0))});
    });
    return;
  }
  const DoubleModel m = double_model(crane);
  simulate_linear<4>(m.a, m.b, command, options, [&](double t, double v, double x, const Eigen::Vector4d& s) {
    observe({t, v, x, x + s(0) + s(2), std::asin(std::clamp(s(0) / crane.cable_length, -1.0, 1.0))});
  });
}

namespace crane_detail {

Extremes scan(const CraneParameters& crane, CraneModel model, const VelocityProfile& command,
              const SimulationOptions& options, double stop_time, double command_end, std::vector<Sample>* trajectory,
              const std::function<void(double)>& progress) {
  Extremes e;
  if (trajectory) {
    detail::require_positive(options.output_period, "output_period", "s");
    check_output_samples(command, options, true);
  }
  // Progress: the fraction of the simulated time, reported at each whole percent (at most ~100
  // calls, so a slow observer cannot slow the simulation down).
  const double t_begin = command.start_time(), span = options.end_time - command.start_time();
  double next_report = 0.0;
  auto note = [&](double t, double x, double payload, double sin_angle) {
    if (progress && span > 0 && (t - t_begin) >= next_report * span) {
      const double fraction = std::min(1.0, (t - t_begin) / span);
      progress(fraction);
      next_report = std::floor(fraction * 100 + 1) / 100;
    }
    if (t >= stop_time) {
      e.after_stop_trolley_max = std::max(e.after_stop_trolley_max, x);
      e.after_stop_payload_max = std::max(e.after_stop_payload_max, payload);
    }
    if (t >= command_end) e.residual_max = std::max(e.residual_max, std::abs(payload - x));
    e.sin_angle_max = std::max(e.sin_angle_max, std::abs(sin_angle));
    e.last_trolley = x, e.last_payload = payload;
  };
  if (trajectory || model == CraneModel::kNonlinear) {
    simulate(crane, model, command, options, [&](const Sample& s) {
      note(s.t, s.trolley_x, s.payload_x, std::sin(s.angle));
      if (trajectory) trajectory->push_back(s);
    });
    return e;
  }
  validate(crane);
  detail::require_positive(options.output_period, "output_period", "s");
  check_output_samples(command, options, false);
  const double inv_l = 1.0 / crane.cable_length;
  if (model == CraneModel::kLinear) {
    const double w = std::sqrt(crane.gravity / crane.cable_length);
    Eigen::Matrix2d a;
    a << 0, 1, -w * w, -2 * crane.damping * w;
    simulate_linear<2>(a, Eigen::Vector2d(0, -1), command, options,
                       [&](double t, double, double x, const Eigen::Vector2d& s) { note(t, x, x + s(0), s(0) * inv_l); });
  } else {
    const DoubleModel m = double_model(crane);
    simulate_linear<4>(m.a, m.b, command, options, [&](double t, double, double x, const Eigen::Vector4d& s) {
      note(t, x, x + s(0) + s(2), s(0) * inv_l);
    });
  }
  return e;
}

}  // namespace crane_detail

std::vector<Sample> simulate(const CraneParameters& crane, CraneModel model, const VelocityProfile& command,
                             const SimulationOptions& options) {
  detail::require_positive(options.output_period, "output_period", "s");
  detail::require_finite(options.end_time, "end_time", "s");
  crane_detail::check_output_samples(command, options, true);  // before any sample is stored
  std::vector<Sample> out;
  simulate(crane, model, command, options, [&](const Sample& s) { out.push_back(s); });
  return out;
}

}  // namespace inshape
