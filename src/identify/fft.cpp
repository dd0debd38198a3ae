// FFT helpers (FFTW 3) and small signal utilities shared by the estimators.
#include <algorithm>
#include <cmath>
#include <mutex>
#include <numbers>
#include <stdexcept>

#include <fftw3.h>

#include "detail.hpp"

namespace inshape::identify_detail {

namespace {
std::mutex planner;  // FFTW's planner is not thread-safe; execution is
}  // namespace

PowerSpectrum::PowerSpectrum(std::size_t n) : n_(n) {
  in_ = fftw_alloc_real(n);
  fftw_complex* out = fftw_alloc_complex(n / 2 + 1);
  out_ = out;
  std::lock_guard<std::mutex> lock(planner);
  plan_ = fftw_plan_dft_r2c_1d(static_cast<int>(n), in_, out, FFTW_ESTIMATE);
}

PowerSpectrum::~PowerSpectrum() {
  {
    std::lock_guard<std::mutex> lock(planner);
    fftw_destroy_plan(static_cast<fftw_plan>(plan_));
  }
  fftw_free(in_);
  fftw_free(out_);
}

void PowerSpectrum::operator()(const std::vector<double>& x, std::vector<double>& p) {
  if (x.size() != n_) throw std::logic_error("PowerSpectrum: wrong length");
  std::copy(x.begin(), x.end(), in_);
  fftw_execute(static_cast<fftw_plan>(plan_));
  const auto* out = static_cast<const fftw_complex*>(out_);
  p.resize(n_ / 2 + 1);
  for (std::size_t k = 0; k < p.size(); ++k) p[k] = out[k][0] * out[k][0] + out[k][1] * out[k][1];
}

std::vector<double> power_spectrum(const std::vector<double>& x, std::size_t n_fft) {
  if (n_fft < x.size()) throw std::logic_error("power_spectrum: n_fft shorter than the signal");
  const std::size_t bins = n_fft / 2 + 1;
  double* in = fftw_alloc_real(n_fft);
  fftw_complex* out = fftw_alloc_complex(bins);
  fftw_plan plan;
  {
    std::lock_guard<std::mutex> lock(planner);
    plan = fftw_plan_dft_r2c_1d(static_cast<int>(n_fft), in, out, FFTW_ESTIMATE);
  }
  std::fill(in, in + n_fft, 0.0);
  std::copy(x.begin(), x.end(), in);
  fftw_execute(plan);
  std::vector<double> p(bins);
  for (std::size_t k = 0; k < bins; ++k) p[k] = out[k][0] * out[k][0] + out[k][1] * out[k][1];
  {
    std::lock_guard<std::mutex> lock(planner);
    fftw_destroy_plan(plan);
  }
  fftw_free(in);
  fftw_free(out);
  return p;
}

std::vector<double> detrended(const std::vector<double>& t, const std::vector<double>& x) {
  const double n = static_cast<double>(t.size());
  double mt = 0, mx = 0;
  for (std::size_t i = 0; i < t.size(); ++i) mt += t[i], mx += x[i];
  mt /= n;
  mx /= n;
  double stt = 0, stx = 0;
  for (std::size_t i = 0; i < t.size(); ++i) stt += (t[i] - mt) * (t[i] - mt), stx += (t[i] - mt) * (x[i] - mx);
  const double slope = stt > 0 ? stx / stt : 0.0;
  std::vector<double> y(x.size());
  for (std::size_t i = 0; i < t.size(); ++i) y[i] = x[i] - mx - slope * (t[i] - mt);
  return y;
}

std::vector<double> hann(std::size_t n) {
  std::vector<double> w(n);
  for (std::size_t i = 0; i < n; ++i)
    w[i] = 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n));
  return w;
}

std::vector<std::size_t> peaks(const std::vector<double>& p, std::size_t lo, std::size_t hi, double min_ratio) {
  std::vector<std::size_t> out;
  lo = std::max<std::size_t>(lo, 1);
  hi = std::min(hi, p.size() - 2);
  for (std::size_t k = lo; k <= hi; ++k) {
    if (!(p[k] > p[k - 1] && p[k] >= p[k + 1])) continue;
    double left = p[k], right = p[k];
    for (std::size_t j = k; j-- > 0;) {
      if (p[j] > p[k]) break;
      left = std::min(left, p[j]);
    }
    for (std::size_t j = k + 1; j < p.size(); ++j) {
      if (p[j] > p[k]) break;
      right = std::min(right, p[j]);
    }
    if (p[k] >= min_ratio * std::max(left, right)) out.push_back(k);
  }
  std::sort(out.begin(), out.end(), [&p](std::size_t a, std::size_t b) { return p[a] > p[b]; });
  return out;
}

}  // namespace inshape::identify_detail
