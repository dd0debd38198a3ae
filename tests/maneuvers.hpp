// tests/maneuvers.hpp - random sequences of what a crane operator does (issue 21's vocabulary:
// accelerate, hold, slow to creep, creep, stop, pause, re-engage, reverse, tap, chatter, E-stop), and
// the maneuver invariant checked on a filter's output (docs/operator-input.md, "The invariant").
// Shared by the CI campaign (tests/test_maneuvers.cpp, 1e5 sequences) and `make soak` (1e7).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "inshape/filter.hpp"
#include "support/operator_metrics.hpp"
#include "support/random.hpp"

namespace maneuvers {

using inshape::FilterOutput;
using inshape::OperatorFilter;

struct Sequence {
  std::vector<double> u;
  std::string log;  // the actions, for a failure message
};

// One sequence at sample period ts: 4-12 actions from rest, then rest for `tail` samples.
inline Sequence generate(inshape_test::Random& r, double ts, std::size_t tail) {
  Sequence q;
  const double vmax = r.uniform(0.1, 1.0);
  double dir = r.integer(0, 1) ? 1.0 : -1.0;
  const double quantum = r.integer(0, 2) == 0 ? vmax / r.integer(4, 64) : 0.0;  // a stepped joystick
  double v = 0.0;
  auto q_of = [&](double x) { return quantum > 0 ? std::round(x / quantum) * quantum : x; };
  auto hold = [&](double seconds) {
    const std::size_t n = std::max<std::size_t>(1, static_cast<std::size_t>(seconds / ts));
    q.u.insert(q.u.end(), n, v);
  };
  auto go = [&](double to, double ramp_s) {  // step (ramp 0) or linear ramp to `to`
    to = q_of(to);
    const std::size_t n = static_cast<std::size_t>(ramp_s / ts);
    const double from = v;
    for (std::size_t i = 1; i <= n; ++i) q.u.push_back(q_of(from + (to - from) * static_cast<double>(i) / static_cast<double>(n)));
    v = to;
    q.u.push_back(v);
  };
  auto ramp = [&] { return r.integer(0, 2) == 0 ? r.uniform(0.1, 2.0) : 0.0; };
  const int actions = r.integer(4, 12);
  for (int a = 0; a < actions; ++a) {
    const int pick = r.integer(0, 9);
    if (v == 0.0) {
      if (pick <= 3) {  // accelerate / re-engage (same direction)
        q.log += "go ";
        go(dir * vmax * r.uniform(0.3, 1.0), ramp());
      } else if (pick <= 4) {  // reverse from rest
        q.log += "reverse-go ";
        dir = -dir;
        go(dir * vmax * r.uniform(0.3, 1.0), ramp());
      } else if (pick <= 6) {  // a tap
        q.log += "tap ";
        go(dir * vmax * r.uniform(0.05, 1.0), 0.0);
        hold(r.uniform(0.03, 0.6));
        go(0.0, 0.0);
      } else if (pick <= 7) {  // deadband chatter: 0 or a small step, 2-20 changes/s
        q.log += "chatter ";
        const double level = dir * std::max(q_of(vmax * r.uniform(0.02, 0.4)), quantum > 0 ? quantum : 1e-3);
        const double rate = r.uniform(2.0, 20.0), duty = r.uniform(0.3, 0.8);
        const double until = ts * static_cast<double>(q.u.size()) + r.uniform(0.5, 4.0);
        while (ts * static_cast<double>(q.u.size()) < until) {
          go(r.uniform(0, 1) < duty ? level : 0.0, 0.0);
          hold(r.uniform(0.5, 1.5) / rate);
        }
        go(0.0, 0.0);
      } else {
        q.log += "pause ";
      }
      hold(r.uniform(0.05, 3.0));
    } else {
      if (pick <= 2) {  // slow to creep, creep
        q.log += "creep ";
        go(v * r.uniform(0.03, 0.45), ramp());
      } else if (pick <= 3) {  // speed up again
        q.log += "faster ";
        go(dir * vmax * r.uniform(0.5, 1.0), ramp());
      } else if (pick <= 5) {  // stop (E-stop: a step to 0)
        q.log += pick == 5 ? "estop " : "stop ";
        go(0.0, pick == 5 ? 0.0 : ramp());
      } else if (pick <= 6) {  // reverse while moving
        q.log += "reverse ";
        dir = -dir;
        go(dir * vmax * r.uniform(0.3, 1.0), ramp());
      } else if (pick <= 7) {  // chatter between the speed and a creep
        q.log += "creep-chatter ";
        const double hi = v, lo = q_of(v * r.uniform(0.05, 0.5));
        const double rate = r.uniform(2.0, 20.0);
        const double until = ts * static_cast<double>(q.u.size()) + r.uniform(0.5, 3.0);
        while (ts * static_cast<double>(q.u.size()) < until) {
          go(r.uniform(0, 1) < 0.5 ? hi : lo, 0.0);
          hold(r.uniform(0.5, 1.5) / rate);
        }
      } else {
        q.log += "hold ";
      }
      hold(r.uniform(0.05, 4.0));
    }
  }
  v = 0.0;
  q.u.push_back(0.0);
  q.u.insert(q.u.end(), tail, 0.0);
  return q;
}

// The invariant on one run (docs/operator-input.md, "The invariant"), for a filter with `capacity`
// samples and ZO return factor rho (max partial sum - 1 of the digitized ZO shaper):
//  (1) while the command holds sign s, s y >= 0, except for `capacity` samples after the command
//      reversed, directly or through 0 (the old direction's motion still being brought to rest);
//  (2) while the command is 0 after a move in direction s, s y >= -rho x (the |command| where the
//      current run of falls started: a rise or a reversal starts a run at the new |command| -- a
//      re-engage within a capacity of a stop keeps the larger of the two, that stop's return may
//      still be in flight --, a fall after a hold longer than the capacity starts one at the held
//      |command|);
//  (3) a move (rest to rest, no reversal) never ends behind its start.
// Returns the worst violation relative to the sequence's largest |command| (<= 0: holds).
struct Violation {
  double worst = 0.0;
  std::size_t at = 0;
  int kind = 0;
};
inline Violation check(const std::vector<double>& u, const std::vector<double>& y, const std::vector<double>& x,
                       std::size_t capacity, double rho) {
  Violation out;
  double scale = 0.0;
  for (double c : u) scale = std::max(scale, std::abs(c));
  if (scale == 0.0) return out;
  auto note = [&](double v, std::size_t k, int kind) {
    v /= scale;
    if (v > out.worst) out.worst = v, out.at = k, out.kind = kind;
  };
  double prev = 0.0, side = 0.0, fall_from = 0.0, move_start = 0.0, last_sign = 0.0;
  std::int64_t reversed = -(std::int64_t(1) << 40), zero_at = -(std::int64_t(1) << 40), steady = 0, rest = 0;
  bool reversed_in_move = false;
  for (std::size_t k = 0; k < u.size(); ++k) {
    const double c = u[k];
    const double pos_before = k ? x[k - 1] : 0.0;
    // A reversal: the command's sign differs from the last nonzero one (directly or through 0).
    if (c * last_sign < 0.0) reversed = static_cast<std::int64_t>(k), reversed_in_move = true;
    if (prev * c < 0.0 || c * last_sign < 0.0) fall_from = std::abs(c);
    else if (std::abs(c) > std::abs(prev))  // a re-engage within a capacity of a stop keeps its bound
      fall_from = prev == 0.0 && static_cast<std::int64_t>(k) - zero_at <= static_cast<std::int64_t>(capacity)
                      ? std::max(fall_from, std::abs(c)) : std::abs(c);
    else if (std::abs(c) < std::abs(prev) && steady > static_cast<std::int64_t>(capacity)) fall_from = std::abs(prev);
    steady = c == prev ? steady + 1 : 0;
    if (c != 0.0) last_sign = c > 0 ? 1.0 : -1.0;
    else if (prev != 0.0) zero_at = static_cast<std::int64_t>(k);
    if (c != 0.0) {
      if (rest > static_cast<std::int64_t>(capacity)) move_start = pos_before, reversed_in_move = false;
      rest = 0;
      side = c > 0 ? 1.0 : -1.0;
      if (static_cast<std::int64_t>(k) - reversed > static_cast<std::int64_t>(capacity)) note(-side * y[k], k, 1);
    } else {
      ++rest;
      if (side != 0.0 && static_cast<std::int64_t>(k) - reversed > static_cast<std::int64_t>(capacity))
        note(-side * y[k] - rho * fall_from, k, 2);
      // The move has ended (the output rested a capacity): it must not end behind its start.
      if (rest == static_cast<std::int64_t>(capacity) + 1 && side != 0.0 && !reversed_in_move)
        note(-side * (x[k] - move_start), k, 3);
    }
    prev = c;
  }
  return out;
}

}  // namespace maneuvers
