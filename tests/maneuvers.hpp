// tests/maneuvers.hpp - random sequences of what a crane operator does (issue 21's vocabulary:
// accelerate, hold, slow to creep, creep, stop, pause, re-engage, reverse, tap, chatter, E-stop), and
// the maneuver invariant checked on a filter's output (docs/operator-input.md, "The invariant").
// Shared by the CI campaign (tests/test_maneuvers.cpp, 1e5 sequences) and `make soak` (1e7).
#pragma once

#include <algorithm>
#include <cmath>
#include <complex>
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

// One deadband-chatter action from rest (0 or a small step, issue 21 item 2): samples [begin, end),
// end one past the action's closing 0.
struct Chatter {
  std::size_t begin = 0, end = 0;
  double level = 0.0;  // the signed step the joystick reads when not 0
  double rate = 0.0;   // changes per second (the mean)
};

struct Sequence {
  std::vector<double> u;
  std::string log;  // the actions, for a failure message
  std::vector<Chatter> chatter;
};

// One sequence at sample period ts: 4-12 actions from rest, then rest for `tail` samples. Written
// into q (its buffers reused: the campaign generates millions).
inline void generate(inshape_test::Random& r, double ts, std::size_t tail, Sequence& q) {
  q.u.clear();
  q.log.clear();
  q.chatter.clear();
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
        const std::size_t begin = q.u.size();
        const double until = ts * static_cast<double>(q.u.size()) + r.uniform(0.5, 4.0);
        while (ts * static_cast<double>(q.u.size()) < until) {
          go(r.uniform(0, 1) < duty ? level : 0.0, 0.0);
          hold(r.uniform(0.5, 1.5) / rate);
        }
        go(0.0, 0.0);
        q.chatter.push_back({begin, q.u.size(), level, rate});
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
}

inline Sequence generate(inshape_test::Random& r, double ts, std::size_t tail) {
  Sequence q;
  generate(r, ts, tail, q);
  return q;
}

// The random stream of sequence i of a campaign seeded `seed`: a function of (seed, i) alone
// (splitmix64 of both), so a campaign run on any number of threads draws the same sequences.
inline std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t i) {
  auto mix = [](std::uint64_t z) {
    z += 0x9E3779B97F4A7C15ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  };
  return mix(mix(seed) ^ i);
}

// inshape::traces::residual_swing (tests/support/operator_metrics.hpp) at campaign scale: the same
// sum |sum dy_k e^{s (t_k - t_end)}|, s = zeta w + i w_d, with e^{s (t_k - t_end)} the product of
// an anchor e^{s (t_b - t_end)} computed directly every kBlock samples and a table e^{s Ts j},
// j < kBlock (each entry computed directly too). Every term so carries a few roundings, as in
// residual_swing, and no error accumulates along the sequence (a recurrence z <- z e^{s Ts} would
// gather one rounding per sample, ~1e-12 relative over 1e4 samples: the size of the slack of the
// residual bound the campaign asserts). Samples without a change are skipped. One exp per block
// instead of one per sample; the campaign checks it against residual_swing on a subsample.
class Residual {
 public:
  static constexpr std::size_t kBlock = 64;
  Residual(const inshape::Mode& m, double ts) : s_(m.damping() * m.omega(), m.damped_omega()), ts_(ts) {
    for (std::size_t j = 0; j < kBlock; ++j) table_[j] = std::exp(s_ * (ts * static_cast<double>(j)));
  }
  double operator()(const std::vector<double>& y) const {
    std::complex<double> z = 0.0;
    double prev = 0.0;
    const double t_end = ts_ * static_cast<double>(y.size());
    for (std::size_t b = 0; b < y.size(); b += kBlock) {
      const std::size_t e = std::min(y.size(), b + kBlock);
      std::complex<double> anchor;
      bool anchored = false;
      for (std::size_t k = b; k < e; ++k) {
        const double d = y[k] - prev;
        prev = y[k];
        if (d == 0.0) continue;
        if (!anchored) anchor = std::exp(s_ * (ts_ * static_cast<double>(b) - t_end)), anchored = true;
        z += d * (anchor * table_[k - b]);
      }
    }
    return std::abs(z);
  }
  // How far operator() and residual_swing may differ per unit of the sequence's total variation:
  // both round each phase s (t_k - t_end) to ~eps |s| t_end (a few roundings each).
  double tolerance(std::size_t samples) const {
    return 4.0 * 0x1.0p-52 * (1.0 + std::abs(s_) * ts_ * static_cast<double>(samples));
  }

 private:
  std::complex<double> s_;
  double ts_;
  std::complex<double> table_[kBlock];
};

// Issue 21 item 2, measured: how far a deadband-chatter action travels, for the actions that start
// from rest (the filter settled on the sample before, or the sequence's start): the output's travel
// from the action's first sample until the filter settled with the command at 0 after the action's
// closing 0, over the command's travel during the action; and the worst output against the action's
// direction over that time, over |level|. Two ways: the run's own rest, where the command stays 0
// until the filter settles (chatter_distances), and a copy of the filter released at the closing 0
// (chatter_released: every action from rest, whatever follows it). Where both exist they must agree
// exactly (the copy runs the same updates). settled[k]: the filter's settled() after sample k;
// x[k]: FilterOutput::position after sample k.
struct ChatterDistance {
  std::size_t action = 0;  // index into Sequence::chatter
  double fraction = 0.0;   // travelled / commanded
  double reverse = 0.0;    // worst -sign(level) y / |level| (0: never against the command), the
                           // closing stop's return included (rule 2 allows rho there)
  double rate = 0.0;       // changes per second
};

inline bool from_rest(const Chatter& c, const std::vector<unsigned char>& settled) {
  return c.begin == 0 || settled[c.begin - 1];
}

inline double commanded(const Sequence& q, const Chatter& c, double ts) {
  double d = 0.0;
  for (std::size_t k = c.begin; k < c.end; ++k) d += ts * q.u[k];
  return d;
}

// The run's own rest-to-rest chatter actions into out; returns how many actions started from rest.
inline std::size_t chatter_distances(const Sequence& q, const std::vector<double>& y, const std::vector<double>& x,
                                     const std::vector<unsigned char>& settled, double ts,
                                     std::vector<ChatterDistance>& out) {
  std::size_t rested = 0;
  for (std::size_t j = 0; j < q.chatter.size(); ++j) {
    const Chatter& c = q.chatter[j];
    if (!from_rest(c, settled)) continue;  // the previous action still in flight
    ++rested;
    const double d = commanded(q, c, ts);
    if (d == 0.0) continue;        // the joystick never left 0
    std::size_t k = c.end - 1;     // the closing 0: wait while the command stays 0
    while (k < q.u.size() && q.u[k] == 0.0 && !settled[k]) ++k;
    if (k == q.u.size() || q.u[k] != 0.0) continue;  // the next action began before rest
    const double s = c.level > 0 ? 1.0 : -1.0, x0 = c.begin ? x[c.begin - 1] : 0.0;
    double reverse = 0.0;
    for (std::size_t i = c.begin; i <= k; ++i) reverse = std::max(reverse, -s * y[i] / std::abs(c.level));
    out.push_back({j, (x[k] - x0) / d, reverse, c.rate});
  }
  return rested;
}

// Action j from rest, released: `released` is a copy of the filter right after the action's closing
// 0 (sample end - 1; y and x filled through it), run with the command 0 until it settles (at most
// max_samples). Nothing when the joystick never left 0 or the copy did not settle.
inline std::optional<ChatterDistance> chatter_released(const Sequence& q, std::size_t j, const std::vector<double>& y,
                                                       const std::vector<double>& x, OperatorFilter released,
                                                       std::size_t max_samples, double ts) {
  const Chatter& c = q.chatter[j];
  const double d = commanded(q, c, ts);
  if (d == 0.0) return std::nullopt;
  const double s = c.level > 0 ? 1.0 : -1.0, x0 = c.begin ? x[c.begin - 1] : 0.0;
  double reverse = 0.0;
  for (std::size_t i = c.begin; i < c.end; ++i) reverse = std::max(reverse, -s * y[i] / std::abs(c.level));
  double position = x[c.end - 1];
  FilterOutput z;
  for (std::size_t n = 0; n < max_samples && !released.settled(); ++n) {
    released.update(0.0, z);
    position = z.position;
    reverse = std::max(reverse, -s * z.velocity / std::abs(c.level));
  }
  if (!released.settled()) return std::nullopt;
  return ChatterDistance{j, (position - x0) / d, reverse, c.rate};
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
//  (3) a move (rest to rest, no reversal) never ends behind its start. Rest is the filter's own
//      settled() at 0 (`settled`, after each sample; the campaign checks the claim: the output is
//      the command and stays so): a capacity at 0 is not enough since the hold is shaped (a held
//      sample's pulse, src/core/step/step_guard.h isf_hold_pulse, still moves the output up to the
//      acceleration shaper's duration later). Before the first command the filter is at rest. A
//      move is checked where the filter first settles at 0 after it (its position is final), or at
//      the end of the run if it never does.
// Returns the worst violation relative to the sequence's largest |command| (<= 0: holds).
struct Violation {
  double worst = 0.0;
  std::size_t at = 0;
  int kind = 0;
};
inline Violation check(const std::vector<double>& u, const std::vector<double>& y, const std::vector<double>& x,
                       const std::vector<unsigned char>& settled, std::size_t capacity, double rho) {
  Violation out;
  double scale = 0.0;
  for (double c : u) scale = std::max(scale, std::abs(c));
  if (scale == 0.0) return out;
  auto note = [&](double v, std::size_t k, int kind) {
    v /= scale;
    if (v > out.worst) out.worst = v, out.at = k, out.kind = kind;
  };
  double prev = 0.0, side = 0.0, fall_from = 0.0, move_start = 0.0, last_sign = 0.0;
  std::int64_t reversed = -(std::int64_t(1) << 40), zero_at = -(std::int64_t(1) << 40), steady = 0;
  bool reversed_in_move = false, resting = true, open = false;  // resting: at rest before sample k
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
      if (resting) move_start = pos_before, reversed_in_move = false;
      open = true;
      side = c > 0 ? 1.0 : -1.0;
      if (static_cast<std::int64_t>(k) - reversed > static_cast<std::int64_t>(capacity)) note(-side * y[k], k, 1);
    } else {
      if (side != 0.0 && static_cast<std::int64_t>(k) - reversed > static_cast<std::int64_t>(capacity))
        note(-side * y[k] - rho * fall_from, k, 2);
      // The move has ended (the filter settled at 0): it must not end behind its start.
      if (open && settled[k]) {
        if (!reversed_in_move) note(-side * (x[k] - move_start), k, 3);
        open = false;
      }
    }
    resting = c == 0.0 && (settled[k] || (resting && side == 0.0));
    prev = c;
  }
  if (open && !reversed_in_move) note(-side * (x.back() - move_start), u.size() - 1, 3);
  return out;
}

}  // namespace maneuvers
