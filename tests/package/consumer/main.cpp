// Uses the installed library: a ZV shaper must have xbar+ = 0.25 (undamped).
#include <cmath>
#include <cstdio>

#include <inshape/families.hpp>

int main() {
  const inshape::Shaper s = inshape::zv(inshape::Mode(2.0));
  const double xbar = s.normalized_overtravel(0.5);
  std::printf("zv xbar+ = %.6f\n", xbar);
  return std::abs(xbar - 0.25) < 1e-12 ? 0 : 1;
}
