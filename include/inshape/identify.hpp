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
#pragma once

#include <cstddef>
#include <iosfwd>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace inshape {

// ---------------------------------------------------------------------------------------------
// Recorded traces
// ---------------------------------------------------------------------------------------------

// One record: a time column and one or more signal columns, all the same length.
struct Trace {
  std::string source;                        // file name (for messages)
  std::vector<double> time;                  // [s], strictly increasing
  std::vector<std::string> names;            // signal column names, e.g. "accel_x"
  std::vector<std::vector<double>> columns;  // columns[c][i] is signal c at time[i]
  std::size_t skipped_rows = 0;              // bad rows dropped under skip_bad_rows
  bool klipper = false;                      // header was Klipper's "#time,accel_x,accel_y,accel_z" (or
                                             // its 2020-21 form, "##drops=0,..." lines before it)
};

struct TraceReadOptions {
  // Drop rows that are not numbers (NaN, text, missing fields) and rows whose time does not
  // increase, counting them in Trace::skipped_rows, instead of failing on the first one.
  bool skip_bad_rows = false;
};

// A data row that is not all numbers (text, NaN, a missing field) or whose time does not increase:
// the rows TraceReadOptions::skip_bad_rows drops. Its own type so that each front end can say how
// to drop them in its own terms (the CLI's --skip-bad-rows, Python's skip_bad_rows=True); the
// library names no option.
struct BadTraceRowError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// CSV with a header; '##' lines before it (Klipper's 2020-21 raw files start "##drops=0,overflows=0,..."
// before "#time,...") are skipped. Klipper's processed files (a "freq,psd_x,..."
// header) are refused with a message naming that format (read them with read_klipper_psd). The
// first column is time ("t", "time", or Klipper's "#time"), the others are
// signals. Comment lines starting with '#' after the header and blank lines are ignored. Throws
// std::invalid_argument naming `source`, the line number and the problem for a bad header, a row
// that is not all numbers, a NaN, or a time that does not increase (a repeated timestamp), unless
// skip_bad_rows (BadTraceRowError); a header naming a column twice; and when fewer than 16 rows
// remain.
Trace read_trace_csv(std::istream& in, const std::string& source, const TraceReadOptions& options = {});
Trace read_trace_file(const std::string& path, const TraceReadOptions& options = {});

// ---------------------------------------------------------------------------------------------
// Klipper's processed files: resonances_<axis>_*.csv (TEST_RESONANCES) and
// calibration_data_<axis>_*.csv (SHAPER_CALIBRATE, Klipper's scripts/calibrate_shaper.py --csv), written by
// Klipper's shaper_calibrate.py save_calibration_data: "freq,psd_x,psd_y,psd_z,psd_xyz" and, when
// shapers were fitted, their response columns "zv(61.6),mzv(55.2),..." (older versions put a
// "shapers:" marker column before them). The PSD is of the accelerometer's acceleration.
// ---------------------------------------------------------------------------------------------

struct KlipperPsd {
  std::string source;
  std::string format;                          // "resonances" (no shaper columns) or "calibration_data"
  std::vector<double> frequency_hz, psd_x, psd_y, psd_z, psd_xyz;
  std::vector<std::string> shaper_names;       // "zv", ...: the shaper columns, in order
  std::vector<double> shaper_frequencies_hz;   // the frequency each was fitted at
  std::vector<std::vector<double>> shaper_response;  // [shaper][bin]
  // Klipper's normalize_to_frequencies already applied (psd / (f + 0.1), 0 below 5 Hz): every PSD
  // value below 5 Hz is exactly 0 (SHAPER_CALIBRATE's files); TEST_RESONANCES' are raw.
  bool normalized = false;
};

// True for a header line "freq,psd_x,..." (case-insensitive, spaces allowed).
bool is_klipper_psd_header(std::string_view line);
// The first line that is not blank and not a '##' preamble line (the header), or "" if none.
std::string first_header_line(std::istream& in);
// Throws std::invalid_argument naming `source`, the format, the line and the problem (a field that
// is not a number, a wrong number of fields, a frequency that does not increase, a negative PSD,
// fewer than 8 rows).
KlipperPsd read_klipper_psd(std::istream& in, const std::string& source);
KlipperPsd read_klipper_psd_file(const std::string& path);

// Klipper's PSD of raw accelerometer records, as shaper_calibrate.py calc_freq_response computes it:
// rate N / T, window 2^ceil(log2(rate / 2)) samples (about 0.5 s), Kaiser (beta 6), 50 % overlap,
// each window's mean removed, one-sided density. Columns go to psd_x / psd_y / psd_z by their name's
// last letter (accel_x ...), psd_xyz is their sum; several records are averaged (Klipper's join,
// interpolated to the first record's bins). Bins below 200 Hz (Klipper's MAX_FREQ) are kept.
KlipperPsd klipper_psd(const std::vector<Trace>& traces);

// Sampling of a time column: its rate and how uneven it is.
struct Sampling {
  double sample_rate_hz;     // uniform: 1 / the least-squares slope of time vs index; else count / span
  double max_deviation;      // max |dt - median| / median
  bool uniform;              // max_deviation <= 1 %
};
Sampling sampling(const std::vector<double>& time);

// The signal on a uniform grid t0 + k/rate covering [time.front(), time.back()] (linear
// interpolation). Used when the sampling is uneven; the fit itself runs on the recorded times.
std::vector<double> resample_uniform(const std::vector<double>& time, const std::vector<double>& x,
                                     double rate_hz);

// ---------------------------------------------------------------------------------------------
// Identification
// ---------------------------------------------------------------------------------------------

// How a record was excited, as told from the data (method auto): a resonance sweep (the dominant
// frequency climbs through the record: Klipper's TEST_RESONANCES), a pluck or tap (short bursts that
// die out: a belt plucked for its tension), a free decay after a stop, or a steady shake (neither).
enum class Excitation { kUnknown, kSweep, kPluck, kFreeDecay, kShake };
const char* excitation_name(Excitation e);

// Method auto's reading of a Klipper accelerometer record (windows of ~0.25 s: energy and dominant
// frequency): a sweep when the dominant frequency climbs (rank correlation >= 0.7, across a factor 2),
// else plucks when the energy comes in bursts (the largest window >= 30x the median), else a shake.
struct ExcitationReading {
  Excitation excitation = Excitation::kUnknown;
  double sweep_correlation = 0, burstiness = 0;
  // Plucks: the strongest burst, from its window to the next burst (or the end) [s, record's times].
  double pluck_start = 0, pluck_end = 0;
  std::string why;
};
ExcitationReading classify_excitation(const Trace& trace);

struct IdentifiedMode {
  double frequency_hz;                  // undamped natural frequency
  double damping;                       // zeta
  double frequency_ci_lo, frequency_ci_hi;  // 95 % confidence interval [Hz]
  double damping_ci_lo, damping_ci_hi;      // 95 % confidence interval
  double amplitude;                     // free decay: initial amplitude; spectrum: peak PSD
  std::string axis;                     // signal column name
};

struct Identification {
  std::vector<IdentifiedMode> modes;
  std::string method;                   // "free-decay" or "spectrum"
  std::size_t samples = 0;              // samples fitted, summed over the records and axes (a free
                                        // decay's from its start on): 2 axes of 400 rows, up to 800
  std::size_t rows = 0;                 // data rows read, summed over the records (each row holds every axis)
  double sample_rate_hz = 0.0;          // median of the records
  std::vector<std::string> warnings;    // uneven sampling, unresolved peaks, poor fits, ...
  std::string details;                  // how it was computed (window, overlap, fit), one line
  Excitation excitation = Excitation::kUnknown;  // method auto's reading of the record
  bool klipper = false;                 // the records were Klipper accelerometer files

  // For plots: the data analysed and what the method made of it (first record/axis for free
  // decay; every axis for the spectrum).
  struct Curve {
    std::string axis;
    std::vector<double> x, data, model;  // free decay: t, signal, fit; spectrum: f, PSD, (empty)
  };
  std::vector<Curve> curves;
};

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

enum class IdentifyMethod { kAuto, kFreeDecay, kSpectrum };
struct IdentifyOptions {
  IdentifyMethod method = IdentifyMethod::kAuto;
  int modes = 1;
  double band_lo_hz = 0.0, band_hi_hz = 0.0;
  double start_time = std::numeric_limits<double>::quiet_NaN();
  std::size_t segment = 0;
  double input_exponent = std::numeric_limits<double>::quiet_NaN();
};
// kAuto: the spectrum for Klipper accelerometer files and for signals that do not decay (from the
// fit start, RMS of the last quarter >= 0.89 of the first quarter's) unless their envelope follows
// an exponential (a steady free sway), free decay otherwise. The choice is in
// `warnings`.
Identification identify(const std::vector<Trace>& traces, const IdentifyOptions& options = {});

// "free-decay", "spectrum", "auto".
IdentifyMethod parse_identify_method(std::string_view name);

}  // namespace inshape
