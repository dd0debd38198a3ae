// Klipper's resonance analysis reimplemented for the tests from its documented definitions
// (Klipper's shaper_calibrate.py and shaper_defs.py): its PSD of raw accelerometer data, its shapers,
// the remaining-vibration metric, smoothing, max_accel, fit_shaper and find_best_shaper. Written
// independently of src/identify/klipper.cpp and klipper_psd.cpp (direct sums, a plain DFT, no shared code) so that the
// tests check the library two ways. Plus a simulated printer under Klipper's TEST_RESONANCES, and
// Klipper's file formats (raw, resonances_*, calibration_data_*).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace klipper_ref {

constexpr double kPi = std::numbers::pi;

struct Shaper {
  std::vector<double> a, t;
};

// shaper_defs.py: get_zv_shaper ... get_3hump_ei_shaper (v_tol = 1 / SHAPER_VIBRATION_REDUCTION = 0.05).
inline Shaper shaper(const std::string& name, double f, double zeta) {
  const double v_tol = 0.05, df = std::sqrt(1 - zeta * zeta), K = std::exp(-zeta * kPi / df), t_d = 1 / (f * df);
  if (name == "zv") return {{1, K}, {0, 0.5 * t_d}};
  if (name == "zvd") return {{1, 2 * K, K * K}, {0, 0.5 * t_d, t_d}};
  if (name == "mzv") {
    const double k = std::exp(-0.75 * zeta * kPi / df), a1 = 1 - 1 / std::sqrt(2.0);
    return {{a1, (std::sqrt(2.0) - 1) * k, a1 * k * k}, {0, 0.375 * t_d, 0.75 * t_d}};
  }
  if (name == "ei") {
    const double a1 = 0.25 * (1 + v_tol);
    return {{a1, 0.5 * (1 - v_tol) * K, a1 * K * K}, {0, 0.5 * t_d, t_d}};
  }
  if (name == "2hump_ei") {
    const double V2 = v_tol * v_tol, X = std::pow(V2 * (std::sqrt(1 - V2) + 1), 1.0 / 3);
    const double a1 = (3 * X * X + 2 * X + 3 * V2) / (16 * X), a2 = (0.5 - a1) * K;
    return {{a1, a2, a2 * K, a1 * K * K * K}, {0, 0.5 * t_d, t_d, 1.5 * t_d}};
  }
  // 3hump_ei
  const double K2 = K * K, a1 = 0.0625 * (1 + 3 * v_tol + 2 * std::sqrt(2 * (v_tol + 1) * v_tol)), a2 = 0.25 * (1 - v_tol) * K;
  return {{a1, a2, (0.5 * (1 + v_tol) - 2 * a1) * K2, a2 * K2, a1 * K2 * K2}, {0, 0.5 * t_d, t_d, 1.5 * t_d, 2 * t_d}};
}

inline double min_freq(const std::string& name) {
  if (name == "zv") return 21;
  if (name == "mzv") return 23;
  if (name == "zvd" || name == "ei") return 29;
  if (name == "2hump_ei") return 39;
  return 48;
}

// _estimate_shaper at one frequency.
inline double estimate_shaper(const Shaper& s, double zeta, double f) {
  double D = 0;
  for (double a : s.a) D += a;
  const double omega = 2 * kPi * f, damping = zeta * omega, omega_d = omega * std::sqrt(1 - zeta * zeta);
  double S = 0, C = 0;
  for (std::size_t i = 0; i < s.a.size(); ++i) {
    const double W = s.a[i] * std::exp(-damping * (s.t.back() - s.t[i]));
    S += W * std::sin(omega_d * s.t[i]);
    C += W * std::cos(omega_d * s.t[i]);
  }
  return std::sqrt(S * S + C * C) / D;
}

// _estimate_remaining_vibrations, the worst over TEST_DAMPING_RATIOS (fit_shaper's pessimization).
inline double vibrations(const Shaper& s, const std::vector<double>& f, const std::vector<double>& psd) {
  const double thr = *std::max_element(psd.begin(), psd.end()) / 20.0;
  double all = 0;
  for (double p : psd) all += std::max(p - thr, 0.0);
  all = std::max(all, 1e-10);
  double worst = 0;
  for (double z : {0.075, 0.1, 0.15}) {
    double rem = 0;
    for (std::size_t k = 0; k < f.size(); ++k) rem += std::max(estimate_shaper(s, z, f[k]) * psd[k] - thr, 0.0);
    worst = std::max(worst, rem / all);
  }
  return worst;
}

// _get_shaper_smoothing.
inline double smoothing(const Shaper& s, double accel = 5000, double scv = 5) {
  const double half_accel = accel * 0.5;
  double D = 0, ts = 0;
  for (std::size_t i = 0; i < s.a.size(); ++i) D += s.a[i], ts += s.a[i] * s.t[i];
  ts /= D;
  double o90 = 0, o180 = 0;
  for (std::size_t i = 0; i < s.a.size(); ++i) {
    if (s.t[i] >= ts) o90 += s.a[i] * (scv + half_accel * (s.t[i] - ts)) * (s.t[i] - ts);
    o180 += s.a[i] * half_accel * (s.t[i] - ts) * (s.t[i] - ts);
  }
  return std::max(o90 * std::sqrt(2.0) / D, o180 / D);
}

struct Result {
  std::string name;
  double freq = 0, vibrs = 0, smoothing = 0, score = 0;
};

// fit_shaper: test_freqs = arange(min_freq, 150, 0.2), from the top down; with max_smoothing > 0
// it returns the best so far at the first frequency that smooths more.
inline Result fit_shaper(const std::string& name, const std::vector<double>& f, const std::vector<double>& psd,
                         double max_smoothing = 0) {
  std::vector<double> test;
  for (int i = 0;; ++i) {
    const double x = min_freq(name) + 0.2 * i;
    if (x >= 150 - 1e-9) break;
    test.push_back(x);
  }
  std::vector<Result> results;
  Result best;
  bool have = false;
  for (auto it = test.rbegin(); it != test.rend(); ++it) {
    const Shaper s = shaper(name, *it, 0.1);  // DEFAULT_DAMPING_RATIO
    Result r{name, *it, vibrations(s, f, psd), smoothing(s), 0};
    if (max_smoothing > 0 && r.smoothing > max_smoothing && have) return best;
    r.score = r.smoothing * (std::pow(r.vibrs, 1.5) + r.vibrs * 0.2 + 0.01);
    results.push_back(r);
    if (!have || best.vibrs > r.vibrs) best = r, have = true;
  }
  Result selected = best;
  for (auto it = results.rbegin(); it != results.rend(); ++it)
    if (it->vibrs < best.vibrs * 1.1 && it->score < selected.score) selected = *it;
  return selected;
}

// find_best_shaper over AUTOTUNE_SHAPERS.
inline Result find_best_shaper(const std::vector<double>& f, const std::vector<double>& psd, double max_smoothing = 0) {
  Result best;
  bool have = false;
  for (const char* n : {"zv", "mzv", "ei", "2hump_ei", "3hump_ei"}) {
    const Result s = fit_shaper(n, f, psd, max_smoothing);
    if (!have || s.score * 1.2 < best.score || (s.score * 1.05 < best.score && s.smoothing * 1.1 < best.smoothing)) best = s, have = true;
  }
  return best;
}

// calc_freq_response + _psd: numpy.kaiser(M, 6), 50 % overlap, per-window mean removed, one-sided,
// SAMPLING_FREQ = N / T, M = 1 << int(fs * 0.5 - 1).bit_length(); a plain DFT over the bins below
// 200 Hz (only those are written or scored).
struct Psd {
  std::vector<double> f, x, y, z, sum;
};
inline Psd calc_freq_response(const std::vector<double>& t, const std::vector<std::vector<double>>& xyz) {
  const double N = static_cast<double>(t.size()), fs = N / (t.back() - t.front());
  long m0 = static_cast<long>(fs * 0.5 - 1);
  std::size_t M = 1;
  while (static_cast<long>(M) <= m0) M <<= 1;
  std::vector<double> w(M);
  for (std::size_t n = 0; n < M; ++n) {
    const double r = 2.0 * static_cast<double>(n) / static_cast<double>(M - 1) - 1;
    w[n] = std::cyl_bessel_i(0.0, 6.0 * std::sqrt(std::max(0.0, 1 - r * r))) / std::cyl_bessel_i(0.0, 6.0);
  }
  double scale = 0;
  for (double v : w) scale += v * v;
  scale = 1 / scale;
  std::size_t bins = 0;
  const double Md = static_cast<double>(M);
  while (bins <= M / 2 && static_cast<double>(bins) * fs / Md < 200.0) ++bins;
  std::vector<double> cs(bins * M), sn(bins * M);
  for (std::size_t k = 0; k < bins; ++k)
    for (std::size_t n = 0; n < M; ++n) {
      const double ph = 2 * kPi * static_cast<double>((k * n) % M) / Md;
      cs[k * M + n] = std::cos(ph), sn[k * M + n] = std::sin(ph);
    }
  const std::size_t overlap = M / 2, step = M - overlap, windows = (t.size() - overlap) / step;
  Psd out;
  for (std::size_t k = 0; k < bins; ++k) out.f.push_back(static_cast<double>(k) * fs / Md);
  std::vector<double>* dst[3] = {&out.x, &out.y, &out.z};
  std::vector<double> seg(M);
  for (int a = 0; a < 3; ++a) {
    dst[a]->assign(bins, 0.0);
    for (std::size_t j = 0; j < windows; ++j) {
      double mean = 0;
      for (std::size_t n = 0; n < M; ++n) mean += xyz[a][j * step + n];
      mean /= Md;
      for (std::size_t n = 0; n < M; ++n) seg[n] = w[n] * (xyz[a][j * step + n] - mean);
      for (std::size_t k = 0; k < bins; ++k) {
        double re = 0, im = 0;
        for (std::size_t n = 0; n < M; ++n) re += seg[n] * cs[k * M + n], im -= seg[n] * sn[k * M + n];
        (*dst[a])[k] += (re * re + im * im) * scale / fs * (k == 0 || k == M / 2 ? 1.0 : 2.0) / static_cast<double>(windows);
      }
    }
  }
  out.sum.resize(bins);
  for (std::size_t k = 0; k < bins; ++k) out.sum[k] = out.x[k] + out.y[k] + out.z[k];
  return out;
}

// normalize_to_frequencies.
inline std::vector<double> normalized(const std::vector<double>& f, std::vector<double> p) {
  for (std::size_t k = 0; k < p.size(); ++k) p[k] = f[k] < 5.0 ? 0.0 : p[k] / (f[k] + 0.1);
  return p;
}

// ---------------------------------------------------------------------------------------------
// A simulated printer: the toolhead's measured acceleration under Klipper's TEST_RESONANCES
// (back-and-forth moves at the sweep frequency f(t) with acceleration +-accel_per_hz f: a square
// wave), through 1..3 base-excited modes with participation g_i, a = a_b (1 - sum g) +
// sum g_i (-2 zeta_i w_i y_i' - w_i^2 y_i), y_i'' + 2 zeta_i w_i y_i' + w_i^2 y_i = -a_b, by RK4 at
// 8x. The Y and Z channels see the modes through cross-coupling factors. Noise N(0, sigma^2).
// ---------------------------------------------------------------------------------------------
struct Mode {
  double f, zeta, g;
};
struct Record {
  std::vector<double> t;
  std::vector<std::vector<double>> xyz;
};

// excitation: 0 sweep (f0..f1 at hz_per_s), 1 plucks (impulses every `period` s), 2 shake (white noise).
inline Record simulate(double rate, double f0, double f1, double hz_per_s, const std::vector<Mode>& modes, double coupling_y,
                       double coupling_z, double noise, unsigned seed, int excitation = 0, double duration = 0,
                       double jitter = 0) {
  const double T = excitation == 0 ? (f1 - f0) / hz_per_s : duration;
  const int sub = 8;
  const double h = 1.0 / (rate * sub);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  const std::size_t n = static_cast<std::size_t>(T * rate);
  std::vector<double> y(modes.size(), 0.0), v(modes.size(), 0.0);
  Record r;
  r.xyz.assign(3, {});
  double shake = 0;
  const auto base = [&](double t) {
    if (excitation == 0) {
      const double f = f0 + hz_per_s * t, phase = 2 * kPi * (f0 * t + 0.5 * hz_per_s * t * t);
      return (std::sin(phase) >= 0 ? 1.0 : -1.0) * 75.0 * f;
    }
    if (excitation == 1) {  // a pluck: a 1 ms pulse every `f1` seconds (f1 reused as the period)
      const double u = std::fmod(t, f1);
      return u < 1e-3 ? 2e4 : 0.0;
    }
    return shake;
  };
  double sum_g = 0;
  for (const Mode& m : modes) sum_g += m.g;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / rate;
    for (int s = 0; s < sub; ++s) {
      const double tt = t + s * h;
      if (excitation == 2) shake = 3000.0 * n01(rng);
      for (std::size_t k = 0; k < modes.size(); ++k) {
        const double w = 2 * kPi * modes[k].f, z = modes[k].zeta;
        const auto acc = [&](double tq, double yq, double vq) { return -base(tq) - 2 * z * w * vq - w * w * yq; };
        const double k1y = v[k], k1v = acc(tt, y[k], v[k]);
        const double k2y = v[k] + 0.5 * h * k1v, k2v = acc(tt + 0.5 * h, y[k] + 0.5 * h * k1y, v[k] + 0.5 * h * k1v);
        const double k3y = v[k] + 0.5 * h * k2v, k3v = acc(tt + 0.5 * h, y[k] + 0.5 * h * k2y, v[k] + 0.5 * h * k2v);
        const double k4y = v[k] + h * k3v, k4v = acc(tt + h, y[k] + h * k3y, v[k] + h * k3v);
        y[k] += h / 6 * (k1y + 2 * k2y + 2 * k3y + k4y);
        v[k] += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
      }
    }
    const double tn = t + 1.0 / rate;
    double a = base(tn) * (1 - sum_g);
    for (std::size_t k = 0; k < modes.size(); ++k) {
      const double w = 2 * kPi * modes[k].f;
      a += modes[k].g * (-2 * modes[k].zeta * w * v[k] - w * w * y[k]);
    }
    const double stamp = tn + jitter * (n01(rng) * 0.1) / rate;
    r.t.push_back(stamp);
    r.xyz[0].push_back(a + noise * n01(rng));
    r.xyz[1].push_back(coupling_y * a + noise * n01(rng));
    r.xyz[2].push_back(coupling_z * a + noise * n01(rng));
  }
  return r;
}

// Klipper's raw format ("%.6f,%.6f,%.6f,%.6f" under "#time,accel_x,accel_y,accel_z"; 2020-21 files
// start with a "##drops=..." line).
inline std::string raw_text(const Record& r, bool old_header) {
  std::string out;
  out.reserve(r.t.size() * 48);
  if (old_header) out += "##drops=0,overflows=0,limit_errors=0\n";
  out += "#time,accel_x,accel_y,accel_z\n";
  char line[160];
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    std::snprintf(line, sizeof line, "%.6f,%.6f,%.6f,%.6f\n", 1000.0 + r.t[i], r.xyz[0][i], r.xyz[1][i], r.xyz[2][i]);
    out += line;
  }
  return out;
}

// save_calibration_data: "freq,psd_x,psd_y,psd_z,psd_xyz" [",shapers:"] [",name(%.1f)"...], rows
// "%.1f,%.3e,%.3e,%.3e,%.3e" [","] [",%.3f"...], bins below 200 Hz.
inline std::string psd_text(const Psd& p, const std::vector<std::pair<std::string, double>>& shapers, int marker) {
  std::string out = "freq,psd_x,psd_y,psd_z,psd_xyz";
  if (marker) out += ",shapers:";
  for (const auto& s : shapers) {
    char b[64];
    std::snprintf(b, sizeof b, ",%s(%.1f)", s.first.c_str(), s.second);
    out += b;
  }
  out += "\n";
  std::vector<Shaper> sh;
  for (const auto& s : shapers) sh.push_back(shaper(s.first, s.second, 0.1));
  for (std::size_t k = 0; k < p.f.size() && p.f[k] < 200; ++k) {
    char b[200];
    std::snprintf(b, sizeof b, "%.1f,%.3e,%.3e,%.3e,%.3e", p.f[k], p.x[k], p.y[k], p.z[k], p.sum[k]);
    out += b;
    if (marker == 1) out += ",";  // a row field under the marker (marker 2: none, one field fewer)
    for (const Shaper& s : sh) {
      double v = 0;
      for (double z : {0.075, 0.1, 0.15}) v = std::max(v, estimate_shaper(s, z, p.f[k]));
      std::snprintf(b, sizeof b, ",%.3f", v);
      out += b;
    }
    out += "\n";
  }
  return out;
}

}  // namespace klipper_ref
