// What the operator-input study measures on one trace through one filter (shared by the unit tests
// and bench/operator_study.cpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

#include "inshape/filter.hpp"
#include "inshape/mode.hpp"
#include "operator_traces.hpp"

namespace inshape::traces {

struct Metrics {
  double hold_bias = 0.0;       // mean(y - u) over the hold, after the acceleration transient [fraction of vmax]
  double hold_reverse = 0.0;    // worst velocity against the direction of motion during the hold [m/s]
  double stop_reverse = 0.0;    // worst velocity against the direction of motion after the stop [m/s]
  double stop_speed = 0.0;      // |command| where the final deceleration begins (seed eq 1's V_stop) [m/s]
  double stop_error = 0.0;      // final - (position at the stop + the unshaped command's travel from there) [m]
  double final_position = 0.0;  // where the output came to rest [m]
  double commanded = 0.0;       // the unshaped command's travel [m]
  double residual = 0.0;        // residual swing amplitude of the output / of the unshaped command
  double stop_duration = 0.0;   // from the stop until the output is at rest for good [s]
  double motion_sign = 0.0;     // direction of the command's net travel
};

// Residual swing of the mode after a zero-order-hold velocity sequence: the trolley acceleration is
// the impulse train sum (y_k - y_{k-1}) delta(t - k Ts), so the residual (in units of m/s / w) is
// |sum dy_k e^{s (t_k - t_end)}|, s = zeta w + i w_d (the free response's phasor).
inline double residual_swing(const std::vector<double>& y, const Mode& m, double ts) {
  const std::complex<double> s(m.damping() * m.omega(), m.damped_omega());
  std::complex<double> z = 0.0;
  double prev = 0.0;
  const double t_end = ts * static_cast<double>(y.size());
  for (std::size_t k = 0; k < y.size(); ++k) {
    z += (y[k] - prev) * std::exp(s * (ts * static_cast<double>(k) - t_end));
    prev = y[k];
  }
  return std::abs(z);
}

struct FilterRun {
  std::vector<double> y, x;
};

inline FilterRun run_filter(OperatorFilter& f, const std::vector<double>& u) {
  FilterRun r;
  FilterOutput o;
  for (double c : u) {
    f.update(c, o);
    r.y.push_back(o.velocity);
    r.x.push_back(o.position);
  }
  return r;
}

// settle_s: how long after the hold begins the shapers' transients last (the longer shaper's
// duration): the hold bias is measured after it.
inline Metrics measure(const Trace& t, const FilterRun& r, const Mode& mode, double settle_s) {
  Metrics m;
  const double ts = t.ts;
  double area = 0.0;
  for (double c : t.u) area += ts * c;
  m.commanded = area;
  m.motion_sign = area > 0 ? 1.0 : (area < 0 ? -1.0 : 0.0);
  const std::size_t settle = static_cast<std::size_t>(std::ceil(settle_s / ts)) + 1;
  if (t.hold_end > t.hold_begin + settle) {
    double bias = 0.0, s = 0.0;
    for (std::size_t k = t.hold_begin; k < t.hold_end; ++k) s += t.u[k];
    s = s > 0 ? 1.0 : -1.0;
    double worst = 0.0;
    for (std::size_t k = t.hold_begin + settle; k < t.hold_end; ++k) {
      bias += r.y[k] - t.u[k];
      worst = std::max(worst, -s * r.y[k]);
    }
    m.hold_bias = s * bias / double(t.hold_end - t.hold_begin - settle) / t.vmax;
    m.hold_reverse = worst;
  }
  // Seed eq 1's V_stop: the speed where the deceleration begins (mean over the last 0.5 s, so that
  // jitter on the last sample does not count).
  double v_stop = 0.0;
  {
    const std::size_t n = std::min<std::size_t>(t.decel_begin, std::max<std::size_t>(1, samples(0.5, ts)));
    for (std::size_t k = t.decel_begin - n; k < t.decel_begin; ++k) v_stop += t.u[k] / double(n);
    if (t.decel_begin > 0 && t.hold_end <= t.hold_begin) v_stop = t.u[t.decel_begin - 1];  // jogs, ramps: the last value
  }
  m.stop_speed = std::abs(v_stop);
  const double sv = v_stop > 0 ? 1.0 : -1.0;
  double unshaped_after = 0.0;
  for (std::size_t k = t.stop; k < t.u.size(); ++k) unshaped_after += ts * t.u[k];
  for (std::size_t k = t.decel_begin; k < t.u.size(); ++k) m.stop_reverse = std::max(m.stop_reverse, -sv * r.y[k]);
  const double at_stop = t.stop > 0 ? r.x[t.stop - 1] : 0.0;
  m.final_position = r.x.back();
  m.stop_error = m.final_position - (at_stop + unshaped_after);
  std::size_t last_moving = 0;
  for (std::size_t k = 0; k < r.y.size(); ++k)
    if (std::abs(r.y[k]) > 1e-9) last_moving = k;
  m.stop_duration = ts * (double(last_moving + 1) - double(t.stop));
  m.residual = residual_swing(r.y, mode, ts) / std::max(1e-300, residual_swing(t.u, mode, ts));
  return m;
}

}  // namespace inshape::traces
