// The umbrella inshape::inshape: a spec string naming a numerical design. ZV-ZO: xbar+ = 0.
#include <cmath>
#include <cstdio>

#include <inshape/spec.hpp>
#include <inshape/version.hpp>

int main() {
  const inshape::Shaper s = inshape::parse_shaper("si-zo:insensitivity=0.2", inshape::Mode(2.0));
  const double xbar = s.normalized_overtravel(0.5);
  std::printf("inshape %s: si-zo xbar+ = %.3g, %zu impulses\n", inshape::kVersion, xbar, s.size());
  return std::abs(xbar) < 1e-9 && s.size() >= 3 ? 0 : 1;
}
