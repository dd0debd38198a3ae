// 01: the shapers of the seed paper for its 5 m industrial bridge crane, with their overtravel
// (seed eq 1-2) and insensitivity. `make demo` runs this; 01_crane_shapers.py is its Python twin
// (the same numbers on stdout; the solve times, which vary, go to stderr).
#include <cstdio>
#include <string>
#include <vector>

#include <inshape/analysis.hpp>
#include <inshape/design.hpp>
#include <inshape/families.hpp>

int main() {
  using namespace inshape;
  const double cable_length = 5.0, v_max = 0.35;  // the paper's crane (Section III)
  const Mode crane = Mode::from_cable_length(cable_length);
  std::printf("Bridge crane, cable %.1f m: f = %.4f Hz, period tau = %.3f s, Vmax = %.2f m/s\n\n",
              cable_length, crane.frequency_hz(), crane.period(), v_max);

  // ZV-ZO from the certified numerical designer (seed eq 6 is its undamped solution).
  const DesignResult zv_zo = design_zv_zo(crane);
  const DesignResult si_zo = design_si_zo(crane, 0.06);
  const std::vector<std::pair<std::string, Shaper>> shapers{
      {"ZV", zv(crane)}, {"ZVD", zvd(crane)}, {"EI", ei(crane)}, {"ZV-ZO", zv_zo.shaper},
      {"SI-ZO I=0.06", si_zo.shaper}};

  std::printf("%-13s %4s %10s %8s %10s %12s %8s\n", "shaper", "n", "duration", "xbar+", "x+ [m]",
              "V at mode", "I(5%)");
  for (const auto& [name, s] : shapers) {
    const ShaperReport r = report(s, crane);
    std::printf("%-13s %4zu %8.3f s %8.4f %10.4f %12.2e %8.4f\n", name.c_str(), s.size(), r.duration_s,
                r.normalized_overtravel, s.overtravel(v_max), r.residual_vibration_at_design,
                r.insensitivity_5pct.width);
  }
  std::printf("\n");
  std::fprintf(stderr, "ZV-ZO solved in %.1f ms (%d SLSQP starts), SI-ZO in %.1f ms (%d starts).\n",
               1e3 * zv_zo.solve_time_s, zv_zo.starts_run, 1e3 * si_zo.solve_time_s, si_zo.starts_run);
  std::printf("x+ is the distance the crane travels beyond an unshaped stop from Vmax (seed eq 1).\n");
  for (const auto& [name, s] : shapers) {
    std::printf("\n%s impulses (amplitude @ time):", name.c_str());
    for (const Impulse& p : s.impulses()) std::printf("  %.4f @ %.3f s", p.amplitude, p.time);
  }
  std::printf("\n");
}
