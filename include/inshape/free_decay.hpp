// inshape/free_decay.hpp - modes from a free decay: damped sinusoids fitted by nonlinear least squares (inshape::identify).
#pragma once

#include <limits>
#include <vector>

#include "inshape/identification.hpp"

namespace inshape {

struct FreeDecayOptions {
  int modes = 1;                        // how many damped sinusoids to fit (1..8)
  double band_lo_hz = 0.0;              // only modes inside [lo, hi] (hi 0: up to Nyquist)
  double band_hi_hz = 0.0;
  // Fit from this time on [s]; NaN: from the largest deviation of the detrended signal (the
  // moment the free decay starts, e.g. just after the stop or the impulse).
  double start_time = std::numeric_limits<double>::quiet_NaN();
};

// Fits x(t) = c0 + c1 (t - t0) + sum_k exp(-zeta_k w_k (t - t0)) (a_k cos(w_dk (t - t0)) +
// b_k sin(w_dk (t - t0))), w_dk = w_k sqrt(1 - zeta_k^2), to every column of every trace (records
// fitted separately, estimates combined by inverse-variance weighting per mode and axis, the
// standard errors scaled by the Birge ratio when the records scatter more than they allow).
// Throws std::invalid_argument for bad options; a fit that finds no mode in the band throws
// std::runtime_error with the reason.
Identification identify_free_decay(const std::vector<Trace>& traces, const FreeDecayOptions& options = {});
// The same on arrays (one record, one signal).
Identification identify_free_decay(const std::vector<double>& t, const std::vector<double>& x,
                                   const FreeDecayOptions& options = {});

}  // namespace inshape
