// inshape::sim: the stop-now scenario; a ZV-shaped stop overtravels by V tau / 4 more (seed eq 1).
#include <cmath>
#include <cstdio>

#include <inshape/families.hpp>
#include <inshape/metrics.hpp>

int main() {
  inshape::Scenario sc;
  sc.ramp_time = 0.0;
  sc.settle_time = 20.0;
  const inshape::Mode mode = inshape::pendulum_mode(sc.crane);
  sc.accel = sc.decel = inshape::zv(mode);
  const double x = inshape::run_scenario(sc).trolley_overtravel_final;
  const double expected = sc.crane.max_velocity * mode.period() / 4;
  std::printf("sim: overtravel %.6f m (expected %.6f)\n", x, expected);
  return std::abs(x - expected) < 1e-9 ? 0 : 1;
}
