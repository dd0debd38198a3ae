// float_drift [SAMPLES [CONFIG...]]: the float C export (`--precision float`, built by gcc -O2) against
// the C++ OperatorFilter (double) on SAMPLES (default 1e9) of random operator maneuvers
// (tests/float_compare.hpp), per configuration: the largest velocity difference, the largest and the
// final position difference, the largest predicted-stop difference (every 100 samples), and the status
// samples that differ. `make float-drift` runs it; docs/deploy.md ("Float") has the figures.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "float_compare.hpp"
#include "inshape/spec.hpp"

extern "C" {
#include "flt_all.h"
}

int main(int argc, char** argv) {
  using namespace inshape;
  const std::size_t n = argc > 1 ? static_cast<std::size_t>(std::strtod(argv[1], nullptr)) : 1000000000u;
  const auto wanted = [&](const char* name) {
    if (argc <= 2) return true;
    for (int i = 2; i < argc; ++i)
      if (std::strcmp(argv[i], name) == 0) return true;
    return false;
  };
  const auto config = [](const char* accel, const char* decel, bool estop, double ts) {
    FilterConfig c;
    c.sample_period = ts;
    c.mode = Mode::from_cable_length(5.0);
    c.accel_shaper = parse_shaper(accel, *c.mode);
    if (decel) c.decel_shaper = parse_shaper(decel, *c.mode);
    c.estop = estop;
    return c;
  };
  struct Run {
    const char* name;
    inshape_float::FloatFilter gen;
    FilterConfig config;
    std::optional<HoistRange> range;
  };
  FilterConfig clamp = config("zv", "zv-zo", false, 0.01);
  // The limits as the float export holds them (0.8 -> 0.8f): a command of 0.8f is then in range
  // for both filters (with 0.8 it is 1.2e-8 above it for the double one and held).
  clamp.limits.max_velocity = static_cast<double>(0.8f);
  clamp.limits.max_acceleration = static_cast<double>(0.6f);
  clamp.limits.clamp = true;
  clamp.max_command = static_cast<double>(0.8f);
  HoistRange h;
  h.by_cable_length = true;
  h.min = 2;
  h.max = 12;
  Run runs[] = {
      {"zvzo-1ms", INSHAPE_FLOAT_FILTER(flt_zvzo_gcc_O2), config("zv", "zv-zo", false, 0.001), std::nullopt},
      {"estop-10ms", INSHAPE_FLOAT_FILTER(flt_estop_gcc_O2), config("zv", nullptr, true, 0.01), std::nullopt},
      {"clamp-10ms", INSHAPE_FLOAT_FILTER(flt_clamp_gcc_O2), clamp, std::nullopt},
      {"hoist-4ms", INSHAPE_FLOAT_FILTER_HOIST(flt_hoist_gcc_O2, set_cable_length),
       hoisting_config(config("zv", "zv-zo", false, 0.004), h), h},
  };
  for (Run& r : runs) {
    if (!wanted(r.name)) continue;
    const inshape_float::Drift d = inshape_float::compare(r.config, r.range, r.gen, n, 2026u, 100);
    std::printf("%s: %zu samples (%.3g h at Ts %g s): velocity %.3g (of max(1, |v|)), position max %.3g final %.3g "
                "(|x| up to %.3g), predicted stop %.3g; status differs on %zu samples, %zu rest samples not 0 "
                "(of %zu; %zu more where the double output is not 0), retunes %zu (%zu rejected, %zu differ)\n",
                r.name, d.samples, static_cast<double>(d.samples) * r.config.sample_period / 3600.0,
                r.config.sample_period, d.dv, d.dx, d.dx_end, d.max_x, d.ds, d.status_differs, d.rest_not_zero,
                d.at_rest, d.rest_double_not_zero, d.retunes, d.rejected, d.retune_differs);
    std::printf("  the float filter on its own: position against sum Ts y %.3g; predicted stop at %zu releases against "
                "the rest reached %.3g\n",
                d.dx_own, d.releases, d.stop_own);
    if (d.first_status_diff) std::printf("  first status difference at sample %zu\n", *d.first_status_diff);
    if (d.first_rest_not_zero)
      std::printf("  first rest sample not 0 at sample %zu (float %.3g, double %.3g)\n", *d.first_rest_not_zero,
                  d.rest_float, d.rest_double);
    std::fflush(stdout);
  }
  return 0;
}
