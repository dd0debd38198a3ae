// 06: retune the operator filter while the hook hoists: the cable shortens from 8 m to 3 m during
// the move, so the swing mode rises from 0.176 to 0.288 Hz, and every 0.5 s the planner hands the
// filter shapers for the new length (OperatorFilter::retune). Changes already made finish on their
// old timing, so the shaped command never steps. The shapers are closed forms (ZV; the ZV-ZO of our
// Table I fit, docs/table1.md), cheap enough to redesign every retune. 06_retune_hoisting.py is its
// Python twin (the same numbers).
#include <algorithm>
#include <cstdio>

#include <inshape/families.hpp>
#include <inshape/filter.hpp>

#include "joystick.hpp"

namespace {
// The hook's cable: 8 m until 3 s, hoisted at 0.5 m/s to 3 m (reached at 13 s).
double cable_length(int k) { return std::clamp(8.0 - 0.5 * (k - 300) * example::kSamplePeriod, 3.0, 8.0); }
}  // namespace

int main() {
  using namespace inshape;
  const Mode low = Mode::from_cable_length(cable_length(0));
  FilterConfig config;
  config.sample_period = example::kSamplePeriod;
  config.mode = low;
  config.accel_shaper = zv(low);
  config.decel_shaper = zv_zo(low);
  // The rings must hold the longest shaper of the whole range: the slowest mode's, at 8 m.
  config.max_shaper_duration_s = std::max(config.accel_shaper.duration(), config.decel_shaper->duration());
  OperatorFilter filter(config);
  std::printf("ZV / ZV-ZO (fit) filter, Ts = %.3f s, capacity %.3f s\n", config.sample_period,
              config.max_shaper_duration_s);

  std::printf("%5s %7s %7s %8s %10s %10s %10s %6s\n", "k", "t [s]", "L [m]", "command", "velocity", "position",
              "stop at", "status");
  double tuned_length = cable_length(0);
  FilterOutput out;
  for (int k = 0; k < example::kSamples; ++k) {
    const double length = cable_length(k);
    if (k % 50 == 0 && length != tuned_length) {
      // Off the real-time path in a controller (a planner thread): design and digitize, then hand over.
      const Mode mode = Mode::from_cable_length(length);
      const Status status = filter.retune(filter.prepare(zv(mode), zv_zo(mode), mode));
      std::printf("retune at %.2f s to %.2f m (%.4f Hz): status %u\n", k * example::kSamplePeriod, length,
                  mode.frequency_hz(), static_cast<unsigned>(status));
      tuned_length = length;
    }
    const double u = example::joystick(k);
    filter.update(u, out);
    if (k % 200 == 0 || k == example::kSamples - 1)
      std::printf("%5d %7.2f %7.2f %8.4f %10.6f %10.6f %10.6f %6u\n", k, k * example::kSamplePeriod, length, u,
                  out.velocity, out.position, out.predicted_stop, static_cast<unsigned>(out.status));
  }
  std::printf("at rest at %.6f m\n", out.position);
}
