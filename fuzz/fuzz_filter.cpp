// libFuzzer: the real-time operator filter on arbitrary command streams. The first byte picks the
// policy, the mode (cable length) and how the rest is read: raw doubles (NaN, inf, denormals, 1e308:
// the real-time contract) or signed bytes scaled to a joystick's range (jitter, chatter, jogs, reversals).
// Checks: every output finite; after the stream and the shapers' length of zeros (two after a hold of
// the maneuver guard's last resort), the output is exactly 0 and the position stands still; the predicted stop made before the rest equals the rest
// position whenever no clamping is involved.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "inshape/design.hpp"
#include "inshape/families.hpp"
#include "inshape/filter.hpp"

using namespace inshape;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  const std::uint8_t head = data[0];
  const Mode m = Mode::from_cable_length(1.0 + (head >> 4));  // 1..16 m
  FilterConfig c;
  c.sample_period = 0.01;
  c.mode = m;
  c.accel_shaper = zv(m);
  c.decel_shaper = zv_zo(m);
  c.policy = (head & 1) ? ChangePolicy::kPaper : ChangePolicy::kBalanced;
  if (head & 4) c.decel_shaper.reset(), c.estop = true;
  OperatorFilter f(c);
  FilterOutput o;
  std::vector<double> u;
  if (head & 2) {
    for (std::size_t i = 1; i + 8 <= size; i += 8) {
      double v;
      std::memcpy(&v, data + i, 8);
      u.push_back(v);
    }
  } else {
    for (std::size_t i = 1; i < size; ++i) u.push_back(0.01 * static_cast<std::int8_t>(data[i]));
  }
  for (double v : u) {
    f.update(v, o);
    if (!std::isfinite(o.velocity) || !std::isfinite(o.position) || !std::isfinite(o.predicted_stop)) __builtin_trap();
  }
  const double predicted = f.predicted_stop();
  // An estimate (clamping, or the maneuver guard's hold in reach: docs/operator-input.md) is not exact.
  const bool estimate = has(f.prediction_status(), inshape::Status::kPredictionEstimate);
  // At rest a capacity after the last change, or, where the maneuver guard's last resort held the
  // output within its reach, once that hold's shaped pulse has left the acceleration shaper (at
  // most a capacity more: src/core/step/step_guard.h, isf_hold_pulse).
  for (std::size_t k = 0; k < 2 * f.capacity_samples() + 3 && !(k > f.capacity_samples() && f.settled()); ++k)
    f.update(0.0, o);
  if (o.velocity != 0.0 || !f.settled()) __builtin_trap();
  const double rest = o.position;
  f.update(0.0, o);
  if (o.position != rest) __builtin_trap();
  if (!estimate && std::abs(predicted - rest) > 1e-9 * (1.0 + std::abs(rest))) __builtin_trap();
  return 0;
}
