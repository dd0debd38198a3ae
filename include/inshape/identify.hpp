// inshape/identify.hpp - modes (frequency, damping) identified from recorded data.
//
// Two estimators, both returning the Mode convention (frequency_hz is the undamped natural
// frequency w_n / 2 pi, damping the ratio zeta):
//  - free decay: a sum of damped sinusoids plus offset and linear drift, fitted by nonlinear least
//    squares (Levenberg-Marquardt, Eigen) started from a matrix-pencil estimate (Hua & Sarkar 1990,
//    "Matrix pencil method for estimating parameters of exponentially damped/undamped sinusoids in
//    noise", IEEE Trans. ASSP 38(5)); 95 % confidence intervals from the fit's covariance;
//  - forced response (a resonance sweep, e.g. Klipper's TEST_RESONANCES): Welch PSD (Welch 1967),
//    peaks, damping from the half-power bandwidth with the window's resolution taken out.
//
// An umbrella: each concept has its own header, included here.
#pragma once

#include "inshape/recorded_trace.hpp"     // Trace, read_trace_csv/file, sampling, resample_uniform
#include "inshape/klipper_psd.hpp"        // KlipperPsd, read_klipper_psd, klipper_psd
#include "inshape/identification.hpp"     // Identification, IdentifiedMode, Excitation
#include "inshape/free_decay.hpp"         // identify_free_decay
#include "inshape/spectrum.hpp"           // identify_spectrum, welch_psd
#include "inshape/identify_method.hpp"    // identify, IdentifyOptions, parse_identify_method
