// inshape::core alone: a family from a spec string and the real-time filter.
#include <cmath>
#include <cstdio>

#include <inshape/families.hpp>
#include <inshape/filter.hpp>
#include <inshape/registry.hpp>

int main() {
  const inshape::Mode mode(2.0);
  const inshape::Shaper s = inshape::family_registry().parse("zv", mode);
  inshape::FilterConfig config;
  config.sample_period = 0.001;
  config.mode = mode;
  config.accel_shaper = s;
  config.decel_shaper = inshape::family_registry().parse("zv-zo:fit", mode);
  inshape::OperatorFilter filter(config);
  inshape::FilterOutput out;
  for (int k = 0; k < 2000; ++k) filter.update(1.0, out);
  std::printf("core: zv xbar+ = %.6f, filter velocity %.6f\n", s.normalized_overtravel(0.5), out.velocity);
  return std::abs(s.normalized_overtravel(0.5) - 0.25) < 1e-12 && std::abs(out.velocity - 1.0) < 1e-12 ? 0 : 1;
}
