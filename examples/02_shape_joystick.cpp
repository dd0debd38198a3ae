// 02: shape an operator's joystick trace sample by sample with the real-time OperatorFilter, as a
// crane PLC would (seed Section IV-A): accelerations through ZV, decelerations through ZV-ZO, so
// a stop adds no travel beyond the unshaped command's (the ZO shaper's first moment is 0, seed eq 4).
// Where it comes to rest still differs from the unshaped command by the lag of the speed-ups (ZV's
// first moment, tau/2 per unit of speed, docs/theory.md). 02_shape_joystick.py is its Python twin.
#include <cstdio>

#include <inshape/families.hpp>
#include <inshape/filter.hpp>
#include <inshape/named_designs.hpp>

#include "joystick.hpp"

int main() {
  using namespace inshape;
  const Mode crane = Mode::from_cable_length(5.0);  // the seed's crane (Section III)
  FilterConfig config;
  config.sample_period = example::kSamplePeriod;
  config.mode = crane;
  config.accel_shaper = zv(crane);
  config.decel_shaper = design_zv_zo(crane).shaper;  // ChangePolicy::kBalanced, the default
  OperatorFilter filter(config);
  std::printf("ZV / ZV-ZO filter at %.4f Hz, Ts = %.3f s\n", crane.frequency_hz(), filter.sample_period());

  std::printf("%5s %7s %8s %10s %10s %10s %6s\n", "k", "t [s]", "command", "velocity", "position", "stop at",
              "status");
  double unshaped = 0.0;  // where the unshaped command would be: the same integral, Ts * u
  FilterOutput out;
  for (int k = 0; k < example::kSamples; ++k) {
    const double u = example::joystick(k);
    filter.update(u, out);
    unshaped += example::kSamplePeriod * u;
    if (k % 200 == 0 || k == example::kSamples - 1)
      std::printf("%5d %7.2f %8.4f %10.6f %10.6f %10.6f %6u\n", k, k * example::kSamplePeriod, u, out.velocity,
                  out.position, out.predicted_stop, static_cast<unsigned>(out.status));
  }
  std::printf("at rest: filter output at %.6f m, unshaped command at %.6f m\n", out.position, unshaped);
}
