// Synthetic signals with known modes for the identification tests (free decay, base-excited
// sweeps like Klipper's TEST_RESONANCES).
#pragma once

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace inshape_test {

struct TrueMode {
  double f, zeta, amplitude, phase;
};

// x(t) = offset + drift t + sum A exp(-zeta w t) cos(w_d t + phase) + N(0, noise^2).
inline std::vector<double> free_decay(const std::vector<double>& t, const std::vector<TrueMode>& modes, double offset,
                                      double drift, double noise, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<double> x(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    double v = offset + drift * t[i];
    for (const TrueMode& m : modes) {
      const double w = 2 * std::numbers::pi * m.f, wd = w * std::sqrt(1 - m.zeta * m.zeta);
      v += m.amplitude * std::exp(-m.zeta * w * t[i]) * std::cos(wd * t[i] + m.phase);
    }
    x[i] = v + noise * n(rng);
  }
  return x;
}

inline std::vector<double> uniform_times(double rate, double duration) {
  std::vector<double> t(static_cast<std::size_t>(rate * duration));
  for (std::size_t i = 0; i < t.size(); ++i) t[i] = static_cast<double>(i) / rate;
  return t;
}

// Absolute acceleration of a base-excited mode, a = -2 zeta w y' - w^2 y with
// y'' + 2 zeta w y' + w^2 y = -a_base(t), under Klipper's resonance test: back-and-forth moves at
// the sweep frequency f(t) = f0 + rate t with acceleration +-accel_per_hz f (a square wave),
// integrated by RK4 at 8x the sample rate. Accelerometer noise N(0, noise^2) is added.
inline std::vector<double> klipper_sweep(double sample_rate, double f0, double f1, double hz_per_s, double fn,
                                         double zeta, double accel_per_hz, double noise, unsigned seed) {
  const double w = 2 * std::numbers::pi * fn;
  const double duration = (f1 - f0) / hz_per_s;
  const int sub = 8;
  const double h = 1.0 / (sample_rate * sub);
  const auto base = [&](double t) {
    const double f = f0 + hz_per_s * t;
    const double phase = 2 * std::numbers::pi * (f0 * t + 0.5 * hz_per_s * t * t);
    return (std::sin(phase) >= 0 ? 1.0 : -1.0) * accel_per_hz * f;
  };
  const auto rhs = [&](double t, double y, double v, double& dy, double& dv) {
    dy = v;
    dv = -base(t) - 2 * zeta * w * v - w * w * y;
  };
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<double> out;
  double y = 0, v = 0, t = 0;
  const auto count = static_cast<std::size_t>(duration * sample_rate);
  for (std::size_t i = 0; i < count; ++i) {
    out.push_back(-2 * zeta * w * v - w * w * y + noise * n(rng));
    for (int s = 0; s < sub; ++s) {
      double k1y, k1v, k2y, k2v, k3y, k3v, k4y, k4v;
      rhs(t, y, v, k1y, k1v);
      rhs(t + h / 2, y + h / 2 * k1y, v + h / 2 * k1v, k2y, k2v);
      rhs(t + h / 2, y + h / 2 * k2y, v + h / 2 * k2v, k3y, k3v);
      rhs(t + h, y + h * k3y, v + h * k3v, k4y, k4v);
      y += h / 6 * (k1y + 2 * k2y + 2 * k3y + k4y);
      v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
      t += h;
    }
  }
  return out;
}

}  // namespace inshape_test
