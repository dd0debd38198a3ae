// inshape/spectrum.hpp - modes from a forced response: Welch PSD, peaks and half-power damping (inshape::identify).
#pragma once

#include <cstddef>
#include <limits>
#include <vector>

#include "inshape/identification.hpp"

namespace inshape {

struct SpectrumOptions {
  int modes = 1;                        // peaks reported per axis (1..8)
  // Peaks searched in [lo, hi]; 0, 0: 2 bins (Klipper files: 1 % of Nyquist) to 95 % of Nyquist. The
  // PSD's maximum outside the default band, or a peak below 4 bins, gives no mode (docs/identify.md).
  double band_lo_hz = 0.0;
  double band_hi_hz = 0.0;
  // Welch segment length in samples; 0: Klipper files the largest power of two <= the sample rate
  // (about 1 Hz resolution), at most a quarter of the record; other records 16 bins for the
  // strongest component of the whole record's periodogram, at most the record. Hann, 50 % overlap.
  std::size_t segment = 0;
  // The excitation's PSD grows as f^input_exponent; peaks are read off PSD / f^input_exponent.
  // Klipper's resonance test moves at acceleration accel_per_hz * f sweeping at a constant Hz/s, so
  // its input PSD grows as f^2. NaN: 2 for Klipper accelerometer files, 0 (flat) otherwise.
  double input_exponent = std::numeric_limits<double>::quiet_NaN();
};

// Welch PSD of every column of every trace (records of the same axis are averaged segment by
// segment), peaks and half-power damping per axis. Each column is one axis.
Identification identify_spectrum(const std::vector<Trace>& traces, const SpectrumOptions& options = {});
Identification identify_spectrum(const std::vector<double>& t, const std::vector<double>& x,
                                 const SpectrumOptions& options = {});

// Welch PSD (one-sided, density [unit^2/Hz]) of a uniformly sampled signal: Hann window, 50 %
// overlap, each segment's mean removed (scipy.signal.welch's defaults).
struct Psd {
  std::vector<double> frequency_hz, density;
  std::size_t segments = 0, segment = 0;
};
Psd welch_psd(const std::vector<double>& x, double rate_hz, std::size_t segment);

}  // namespace inshape
