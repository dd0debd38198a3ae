// inshape::design: the seed's eq 6 from the solver.
#include <cmath>
#include <cstdio>

#include <inshape/named_designs.hpp>

int main() {
  const inshape::DesignResult r = inshape::design_zv_zo(inshape::Mode(1.0));
  std::printf("design: zv-zo A1 = %.4f, t3 = %.4f\n", r.shaper[0].amplitude, r.shaper[2].time);
  return std::abs(r.shaper[0].amplitude - 0.8164) < 5e-5 && std::abs(r.shaper[2].time - 0.7902) < 5e-5 ? 0 : 1;
}
