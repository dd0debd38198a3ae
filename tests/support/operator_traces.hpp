// Realistic operator commands for the dual-mode filter (issue: "the operator filter on real operator
// input"): shared by tests/test_operator_input.cpp and bench/operator_study.cpp, so the unit tests
// assert the study's targets on the same seeded traces the study tabulates.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

namespace inshape::traces {

struct Trace {
  std::string name;
  double ts = 0.01;           // sample period [s]
  std::vector<double> u;      // command samples
  std::size_t hold_begin = 0, hold_end = 0;  // the hold (steady intent) the bias is measured over
  std::size_t stop = 0;       // first sample of the final stop (the operator lets go)
  std::size_t decel_begin = 0;  // where the final deceleration begins (stop, or earlier for a step-down)
  double vmax = 1.0;
};

inline std::string fmt_ramp(const char* what, double ramp) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s over %.1f s", what, ramp);
  return buf;
}

inline std::size_t samples(double seconds, double ts) { return static_cast<std::size_t>(std::llround(seconds / ts)); }

// Ramp 0 -> v over `ramp` s, hold `hold` s with Gaussian jitter sigma (fraction of vmax) on every
// sample, then the operator lets go (a step to 0), then `tail` s of rest (jitter continues when
// at_rest_jitter).
inline Trace jitter(double sigma, double ts, unsigned seed, double v = 0.5, double vmax = 0.5, double hold = 40.0,
                    double tail = 30.0) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma * vmax);
  Trace t;
  t.name = "jitter " + std::to_string(sigma * 100).substr(0, 3) + "% @ " + std::to_string(int(std::lround(1 / ts))) + " Hz";
  t.ts = ts;
  t.vmax = vmax;
  const std::size_t ramp = samples(1.0, ts);
  for (std::size_t i = 0; i < ramp; ++i) t.u.push_back(v * double(i + 1) / double(ramp) + noise(rng));
  t.hold_begin = t.u.size();
  for (std::size_t i = 0; i < samples(hold, ts); ++i) t.u.push_back(v + noise(rng));
  t.hold_end = t.stop = t.u.size();
  if (t.decel_begin == 0) t.decel_begin = t.stop;
  t.u.resize(t.u.size() + samples(tail, ts), 0.0);
  return t;
}

// A quantized joystick with `steps` levels per direction: the operator pushes to a level and holds
// at the edge of it, so the reading chatters between it and the step below (toggles at random,
// ~chatter_hz), then lets go through the steps.
inline Trace quantized(int steps, double ts, unsigned seed, double vmax = 0.5, double lower_level = 0.6,
                       double chatter_hz = 8.0, double hold = 40.0, double tail = 30.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const double q = vmax / steps;
  const double lo = std::floor(lower_level * steps) * q, hi = lo + q;
  Trace t;
  t.name = "joystick " + std::to_string(steps) + " steps, chatter";
  t.ts = ts;
  t.vmax = vmax;
  for (double level = q; level <= hi + 1e-12; level += q)  // the operator pushes through the steps
    for (std::size_t i = 0; i < samples(0.15, ts); ++i) t.u.push_back(level);
  t.hold_begin = t.u.size();
  double cur = hi;  // and holds there; the reading chatters down to the step below
  for (std::size_t i = 0; i < samples(hold, ts); ++i) {
    if (uni(rng) < chatter_hz * ts) cur = cur == lo ? hi : lo;
    t.u.push_back(cur);
  }
  t.hold_end = t.decel_begin = t.u.size();
  for (double level = cur - q; level > 1e-12; level -= q)
    for (std::size_t i = 0; i < samples(0.05, ts); ++i) t.u.push_back(level);
  t.stop = t.u.size();
  if (t.decel_begin == 0) t.decel_begin = t.stop;
  t.u.resize(t.u.size() + samples(tail, ts), 0.0);
  return t;
}

// A jog: a step to v for `length` s, then release.
inline Trace jog(double length, double ts, double v = 0.3, double vmax = 0.5, double tail = 30.0) {
  Trace t;
  t.name = "jog " + std::to_string(length).substr(0, 4) + " s";
  t.ts = ts;
  t.vmax = vmax;
  t.u.assign(samples(length, ts), v);
  t.hold_begin = 0;
  t.hold_end = t.stop = t.u.size();
  if (t.decel_begin == 0) t.decel_begin = t.stop;
  t.u.resize(t.u.size() + samples(tail, ts), 0.0);
  return t;
}

// Inching: repeated microspeed taps (fraction of vmax) of `tap` s with `gap` s between them.
inline Trace inching(double ts, double fraction = 0.05, double tap = 0.4, double gap = 0.6, int taps = 10,
                     double vmax = 0.5, double tail = 30.0) {
  Trace t;
  t.name = "inching " + std::to_string(int(fraction * 100)) + "% taps";
  if (tap != 0.4 || gap != 0.6) {  // a train of taps: name its on / off times
    char buf[64];
    std::snprintf(buf, sizeof buf, " %d x %.1f s on / %.1f s off", taps, tap, gap);
    t.name += buf;
  }
  t.ts = ts;
  t.vmax = vmax;
  for (int i = 0; i < taps; ++i) {
    t.u.resize(t.u.size() + samples(tap, ts), fraction * vmax);
    t.u.resize(t.u.size() + samples(gap, ts), 0.0);
  }
  t.hold_begin = t.hold_end = 0;  // no hold
  t.stop = t.u.size() - samples(gap, ts);
  if (t.decel_begin == 0) t.decel_begin = t.stop;
  t.u.resize(t.u.size() + samples(tail, ts), 0.0);
  return t;
}

// A joystick at its deadband edge: the reading is its first step (vmax / steps) with probability
// `duty` on every sample, else 0 (finding 40), for `hold` s; then the operator lets go.
inline Trace chatter_to_zero(double ts, unsigned seed, double duty = 0.8, int steps = 10, double vmax = 0.5,
                             double hold = 30.0, double tail = 30.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  Trace t;
  t.name = "chatter to 0, " + std::to_string(int(duty * 100)) + "% on";
  t.ts = ts;
  t.vmax = vmax;
  for (std::size_t i = 0; i < samples(hold, ts); ++i) t.u.push_back(uni(rng) < duty ? vmax / steps : 0.0);
  t.hold_begin = 0;
  t.hold_end = t.stop = t.decel_begin = t.u.size();
  t.u.resize(t.u.size() + samples(tail, ts), 0.0);
  return t;
}

// Issue 21's maneuvers. Slow down from v to a creep c and hold it (the approach to every target):
// a step, or a ramp over `ramp` s; the hold is the creep.
inline Trace slow_to_creep(double ts, double v = 0.5, double creep = 0.1, double ramp = 0.0, double tail = 30.0) {
  Trace t;
  t.name = ramp > 0 ? fmt_ramp("slow to creep, ramped", ramp) : std::string("slow to creep, step");
  t.ts = ts;
  t.vmax = v;
  t.u.assign(samples(10.0, ts), v);
  const std::size_t n = samples(ramp, ts);
  for (std::size_t i = 1; i <= n; ++i) t.u.push_back(v + (creep - v) * double(i) / double(n));
  t.hold_begin = t.u.size();
  t.u.resize(t.u.size() + samples(20.0, ts), creep);
  t.hold_end = t.stop = t.decel_begin = t.u.size();
  t.u.resize(t.u.size() + samples(tail, ts), 0.0);
  return t;
}

// Stop, pause, go again the same way: v, stop, `pause` s at 0, v again and hold.
inline Trace stop_and_go(double ts, double v = 0.4, double pause = 1.0, double tail = 30.0) {
  Trace t;
  t.name = "stop and go, " + std::to_string(int(pause * 1000)) + " ms pause";
  t.ts = ts;
  t.vmax = v;
  t.u.assign(samples(10.0, ts), v);
  t.u.resize(t.u.size() + samples(pause, ts), 0.0);
  t.hold_begin = t.u.size();
  t.u.resize(t.u.size() + samples(15.0, ts), v);
  t.hold_end = t.stop = t.decel_begin = t.u.size();
  t.u.resize(t.u.size() + samples(tail, ts), 0.0);
  return t;
}

// Deadband chatter at a human rate: a joystick reading 0 or its first step (vmax / steps), `rate`
// changes per second at random instants (exponential gaps), half the time on.
inline Trace chatter_rate(double ts, double rate, unsigned seed = 3, int steps = 10, double vmax = 0.5,
                          double hold = 30.0, double tail = 30.0) {
  std::mt19937 rng(seed);
  std::exponential_distribution<double> gap(rate);
  Trace t;
  t.name = "chatter to 0 at " + std::to_string(int(rate)) + " changes/s";
  t.ts = ts;
  t.vmax = vmax;
  bool on = true;
  while (t.u.size() < samples(hold, ts)) {
    const std::size_t n = std::max<std::size_t>(1, samples(gap(rng), ts));
    t.u.insert(t.u.end(), n, on ? vmax / steps : 0.0);
    on = !on;
  }
  t.u.resize(samples(hold, ts));
  t.hold_begin = 0;
  t.hold_end = t.stop = t.decel_begin = t.u.size();
  t.u.resize(t.u.size() + samples(tail, ts), 0.0);
  return t;
}

// A reversal: ramp to +v, hold, ramp straight through zero to -v, hold, stop.
inline Trace reversal(double ts, double v = 0.5, double vmax = 0.5, double tail = 30.0) {
  Trace t;
  t.name = "reversal";
  t.ts = ts;
  t.vmax = vmax;
  const std::size_t ramp = samples(1.0, ts);
  for (std::size_t i = 0; i < ramp; ++i) t.u.push_back(v * double(i + 1) / double(ramp));
  t.u.resize(t.u.size() + samples(20.0, ts), v);
  for (std::size_t i = 0; i < 2 * ramp; ++i) t.u.push_back(v - v * double(i + 1) / double(ramp));
  t.hold_begin = t.u.size();
  t.u.resize(t.u.size() + samples(20.0, ts), -v);
  t.hold_end = t.stop = t.u.size();
  if (t.decel_begin == 0) t.decel_begin = t.stop;
  t.u.resize(t.u.size() + samples(tail, ts), 0.0);
  return t;
}

// E-stop in the middle of a ramp: the operator ramps towards v over 4 s and lets go after 2 s.
inline Trace estop_mid_ramp(double ts, double v = 0.5, double vmax = 0.5, double tail = 30.0) {
  Trace t;
  t.name = "stop mid-ramp";
  t.ts = ts;
  t.vmax = vmax;
  const std::size_t ramp = samples(4.0, ts);
  for (std::size_t i = 0; i < ramp / 2; ++i) t.u.push_back(v * double(i + 1) / double(ramp));
  t.hold_begin = t.hold_end = 0;
  t.stop = t.u.size();
  if (t.decel_begin == 0) t.decel_begin = t.stop;
  t.u.resize(t.u.size() + samples(tail, ts), 0.0);
  return t;
}

// The seed's clean trapezoid: ramp, long hold, ramp down.
inline Trace trapezoid(double ts, double ramp_s = 1.0, double v = 0.5, double vmax = 0.5, double hold = 30.0,
                       double tail = 30.0) {
  Trace t;
  t.name = "clean trapezoid";
  t.ts = ts;
  t.vmax = vmax;
  const std::size_t ramp = std::max<std::size_t>(1, samples(ramp_s, ts));
  for (std::size_t i = 0; i < ramp; ++i) t.u.push_back(v * double(i + 1) / double(ramp));
  t.hold_begin = t.u.size();
  t.u.resize(t.u.size() + samples(hold, ts), v);
  t.hold_end = t.stop = t.u.size();
  for (std::size_t i = 0; i < ramp; ++i) t.u.push_back(v - v * double(i + 1) / double(ramp));
  if (t.decel_begin == 0) t.decel_begin = t.stop;
  t.u.resize(t.u.size() + samples(tail, ts), 0.0);
  return t;
}

}  // namespace inshape::traces
