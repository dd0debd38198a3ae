// Internal pieces shared by the identification sources.
#pragma once

#include <complex>
#include <cstddef>
#include <vector>

namespace inshape::identify_detail {

// |DFT|^2 of x (real) zero-padded to n_fft, bins 0..n_fft/2, through FFTW (plans made with
// FFTW_ESTIMATE; FFTW's planner is not thread-safe, so calls are serialized by a mutex).
std::vector<double> power_spectrum(const std::vector<double>& x, std::size_t n_fft);

// One FFTW plan reused for many transforms of length n (Welch segments).
class PowerSpectrum {
 public:
  explicit PowerSpectrum(std::size_t n);
  ~PowerSpectrum();
  PowerSpectrum(const PowerSpectrum&) = delete;
  PowerSpectrum& operator=(const PowerSpectrum&) = delete;
  // |DFT|^2 of x (size n), bins 0..n/2, into p.
  void operator()(const std::vector<double>& x, std::vector<double>& p);

 private:
  std::size_t n_;
  double* in_;
  void* out_;  // fftw_complex*
  void* plan_; // fftw_plan
};

// x minus its least-squares line over t.
std::vector<double> detrended(const std::vector<double>& t, const std::vector<double>& x);

// The periodic Hann window of length n (scipy.signal.get_window('hann', n)).
std::vector<double> hann(std::size_t n);

// Indices of local maxima of p in [lo, hi] whose prominence ratio (peak over the higher of the two
// minima down to the next higher bin on each side) is >= min_ratio, highest first.
std::vector<std::size_t> peaks(const std::vector<double>& p, std::size_t lo, std::size_t hi, double min_ratio);

}  // namespace inshape::identify_detail
