// Fast closed-form ZV-ZO from our Table I fits (docs/table1.md, scripts/fit_zv_zo.cpp).
#include <cmath>

#include <fmt/format.h>

#include "inshape/families.hpp"
#include "inshape/error.hpp"

namespace inshape {

namespace {
#include "core/families/zv_zo_fit_table.inc"

template <std::size_t N>
double horner(const double (&c)[N], double z) {
  double r = 0.0;
  for (std::size_t k = N; k-- > 0;) r = r * z + c[k];
  return r;
}
}  // namespace

Shaper zv_zo(const Mode& mode) {
  const double z = mode.damping();
  if (z > kZvZoMaxDamping)
    throw DesignError(fmt::format("zv-zo: the fitted ZV-ZO (zv-zo:fit) covers damping ratio <= {}, got {}; "
                                  "beyond it use the solver: the spec zv-zo without fit (C++ design_zv_zo())", kZvZoMaxDamping, z));
  const double t2 = horner(kZvZoT2, z), t3 = horner(kZvZoT3, z);
  const double a1 = t2 / t3;  // makes A2 t2 + A3 t3 = t2 - a1 t3 = 0 exactly (seed eq 4)
  const double tau = mode.period();
  return Shaper({{a1, 0.0}, {1.0, t2 * tau}, {-a1, t3 * tau}});
}

}  // namespace inshape
