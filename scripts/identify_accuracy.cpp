// Accuracy of `identify` on synthetic data with known truth: many noise seeds per case, errors and
// the rate at which the 95 % intervals cover the truth. Prints the markdown table of
// docs/identify.md (`build/bin/inshape_identify_accuracy`).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "../tests/identify_signals.hpp"
#include "inshape/identify.hpp"

namespace {

struct Stats {
  double max_f = 0, max_z = 0, sum_f = 0, sum_z = 0;
  int f_in = 0, z_in = 0, runs = 0;
  void add(const inshape::IdentifiedMode& m, double f, double z) {
    const double ef = std::abs(m.frequency_hz / f - 1), ez = std::abs(m.damping / z - 1);
    max_f = std::max(max_f, ef), max_z = std::max(max_z, ez), sum_f += ef, sum_z += ez;
    f_in += m.frequency_ci_lo <= f && f <= m.frequency_ci_hi;
    z_in += m.damping_ci_lo <= z && z <= m.damping_ci_hi;
    ++runs;
  }
  void print(const std::string& name) const {
    std::printf("| %s | %d | %.3f | %.3f | %.1f | %.1f | %.0f | %.0f |\n", name.c_str(), runs, 100 * sum_f / runs, 100 * max_f,
                100 * sum_z / runs, 100 * max_z, 100.0 * f_in / runs, 100.0 * z_in / runs);
  }
};

}  // namespace

int main() {
  std::printf("| case | runs | mean freq error %% | max freq error %% | mean damping error %% | max damping error %% | "
              "freq CI coverage %% | damping CI coverage %% |\n|---|---|---|---|---|---|---|---|\n");
  {  // crane swing: 0.25 Hz, zeta 0.02, 50 Hz, 60 s, noise 2 % of the amplitude, offset + drift
    Stats s;
    const auto t = inshape_test::uniform_times(50.0, 60.0);
    for (unsigned seed = 0; seed < 100; ++seed) {
      const auto x = inshape_test::free_decay(t, {{0.25, 0.02, 1.0, 0.1 * seed}}, 0.3, 0.01, 0.02, seed);
      inshape::FreeDecayOptions o;
      o.start_time = 0;
      s.add(inshape::identify_free_decay(t, x, o).modes.at(0), 0.25, 0.02);
    }
    s.print("free decay, 1 mode 0.25 Hz z 0.02, SNR 50, offset + drift");
  }
  {  // low SNR
    Stats s;
    const auto t = inshape_test::uniform_times(20.0, 40.0);
    for (unsigned seed = 0; seed < 100; ++seed) {
      const auto x = inshape_test::free_decay(t, {{0.4, 0.03, 1.0, 0.1 * seed}}, 0.0, 0.0, 0.2, 1000 + seed);
      inshape::FreeDecayOptions o;
      o.start_time = 0;
      s.add(inshape::identify_free_decay(t, x, o).modes.at(0), 0.4, 0.03);
    }
    s.print("free decay, 1 mode 0.4 Hz z 0.03, SNR 5");
  }
  {  // two modes (double pendulum like)
    Stats s1, s2;
    const auto t = inshape_test::uniform_times(40.0, 40.0);
    for (unsigned seed = 0; seed < 100; ++seed) {
      const auto x = inshape_test::free_decay(t, {{0.22, 0.01, 1.0, 0.2}, {0.93, 0.03, 0.4, 0.1 * seed}}, -0.1, 0.004, 0.02, 2000 + seed);
      inshape::FreeDecayOptions o;
      o.modes = 2;
      o.start_time = 0;
      const auto id = inshape::identify_free_decay(t, x, o);
      s1.add(id.modes.at(0), 0.22, 0.01);
      s2.add(id.modes.at(1), 0.93, 0.03);
    }
    s1.print("free decay, 2 modes: 0.22 Hz z 0.01");
    s2.print("free decay, 2 modes: 0.93 Hz z 0.03 (0.4 x amplitude)");
  }
  {  // Klipper sweeps over a grid of modes
    for (const double zeta : {0.03, 0.05, 0.1, 0.15, 0.2}) {
      Stats s;
      for (const double fn : {30.0, 45.0, 60.0, 80.0, 100.0}) {
        const auto a = inshape_test::klipper_sweep(3200, 5, 133, 1.0, fn, zeta, 75.0, 100.0, static_cast<unsigned>(fn));
        std::vector<double> t(a.size());
        for (std::size_t i = 0; i < t.size(); ++i) t[i] = static_cast<double>(i) / 3200.0;
        inshape::Trace tr{"sweep", t, {"accel_x"}, {a}, 0, true};
        s.add(inshape::identify_spectrum({tr}).modes.at(0), fn, zeta);
      }
      char name[128];
      std::snprintf(name, sizeof name, "Klipper sweep 5-133 Hz at 1 Hz/s, 3200 Hz, z %.2f, fn 30..100 Hz", zeta);
      s.print(name);
    }
  }
  {  // the same sweeps read with the wrong excitation model (flat input PSD): the model error shows
    for (const double zeta : {0.05, 0.1, 0.2}) {
      Stats s;
      for (const double fn : {30.0, 45.0, 60.0, 80.0, 100.0}) {
        const auto a = inshape_test::klipper_sweep(3200, 5, 133, 1.0, fn, zeta, 75.0, 100.0, static_cast<unsigned>(fn));
        std::vector<double> t(a.size());
        for (std::size_t i = 0; i < t.size(); ++i) t[i] = static_cast<double>(i) / 3200.0;
        inshape::SpectrumOptions o;
        o.input_exponent = 0.0;
        s.add(inshape::identify_spectrum({inshape::Trace{"sweep", t, {"accel_x"}, {a}, 0, true}}, o).modes.at(0), fn, zeta);
      }
      char name[128];
      std::snprintf(name, sizeof name, "same sweeps, z %.2f, read with --input-exponent 0 (wrong: flat input)", zeta);
      s.print(name);
    }
  }
  return 0;
}
