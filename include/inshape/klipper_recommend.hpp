// inshape/klipper_recommend.hpp - a printer's shaper scored over a measured PSD, as Klipper's shaper_calibrate.py does (inshape::identify).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace inshape {

// ---------------------------------------------------------------------------------------------
// Printers: shapers scored over the measured PSD, as Klipper's shaper_calibrate.py does.
//
// Definitions (Klipper's shaper_calibrate.py and shaper_defs.py, reimplemented):
//  - shapers zv, mzv, zvd, ei, 2hump_ei, 3hump_ei (Klipper's formulas, ei's vtol 0.05), designed at a
//    frequency f and a damping ratio (Klipper's damping_ratio_x, default 0.1);
//  - remaining vibration of a shaper over the PSD p (normalized: p / (f + 0.1), 0 below 5 Hz, bins
//    up to 200 Hz): with v(f) the shaper's residual (_estimate_shaper) at test damping zeta and
//    threshold p_max / 20 (SHAPER_VIBRATION_REDUCTION), sum max(v p - thr, 0) / sum max(p - thr, 0),
//    the worst over the test dampings 0.075, 0.1, 0.15;
//  - smoothing (_get_shaper_smoothing) at accel 5000 mm/s^2 and square corner velocity scv 5 mm/s;
//  - max_accel: the acceleration at which the smoothing is 0.12 (find_shaper_max_accel, _bisect);
//  - Klipper's pick (fit_shaper, find_best_shaper): per shaper the frequency of least vibration,
//    then a lower-score one within 1.1x that vibration, score = smoothing (v^1.5 + 0.2 v + 0.01);
//    then across zv, mzv, ei, 2hump_ei, 3hump_ei, a shaper replaces the previous best when its score
//    is 1.2x lower, or 1.05x lower with 1.1x less smoothing.
// inshape's choice: every shaper at every frequency of the grid (and every design damping asked
// for) is a point (vibration, smoothing); of the Pareto front, the points no worse than Klipper's
// pick in both (and within max_smoothing) are eligible, and the one with the lowest score is chosen.
// ---------------------------------------------------------------------------------------------

struct KlipperImpulses {
  std::vector<double> a, t;  // amplitudes (not normalized, as Klipper's), times [s]
};
// The names Klipper knows, with their lowest fitted frequency (shaper_defs.py min_freq).
struct KlipperShaperInfo {
  const char* name;
  double min_freq_hz;
};
const std::vector<KlipperShaperInfo>& klipper_shapers();
// "ei2" and "3hump_ei" style names to Klipper's ("2hump_ei"); "" when Klipper has no such shaper.
std::string klipper_shaper_name(std::string_view name);
KlipperImpulses klipper_shaper(std::string_view name, double frequency_hz, double damping_ratio);
// v(f) of _estimate_shaper at one frequency and test damping.
double klipper_residual(const KlipperImpulses& s, double frequency_hz, double damping_ratio);
double klipper_smoothing(const KlipperImpulses& s, double accel = 5000.0, double scv = 5.0);
double klipper_max_accel(const KlipperImpulses& s, double scv = 5.0);
// Klipper's normalize_to_frequencies on a copy, and the bins up to max_freq kept.
struct ScoredPsd {
  std::vector<double> frequency_hz, psd;
};
ScoredPsd klipper_scored_psd(const std::vector<double>& frequency_hz, const std::vector<double>& psd, bool normalized,
                             double max_freq_hz = 200.0);
double klipper_remaining_vibrations(const KlipperImpulses& s, const ScoredPsd& p,
                                    const std::vector<double>& test_dampings = {0.075, 0.1, 0.15});

struct PsdRecommendOptions {
  // Klipper names or inshape's aliases (ei2 = 2hump_ei, ei3 = 3hump_ei).
  std::vector<std::string> shapers = {"zv", "mzv", "zvd", "ei", "2hump_ei", "3hump_ei"};
  // Klipper's pick (the reference the choice must not be worse than) is over these: AUTOTUNE_SHAPERS
  // by default; the CLI sets it to --candidates when given (as Klipper's --shapers).
  std::vector<std::string> klipper_shapers = {"zv", "mzv", "ei", "2hump_ei", "3hump_ei"};
  std::vector<double> design_dampings = {0.1};     // damping_ratio_x values searched on the whole grid
  // Then around each shaper's best points: frequencies +-refine_hz at 0.1 Hz (what shaper_freq_x
  // is written with) and design dampings 0.05..0.2 at 0.005 (0: no refinement).
  double refine_hz = 1.0;
  std::vector<double> test_dampings = {0.075, 0.1, 0.15};
  double scv = 5.0;
  double max_smoothing = 0.0;                      // 0: no bound (Klipper's --max_smoothing)
  double frequency_step_hz = 0.2, max_shaper_frequency_hz = 150.0, max_frequency_hz = 200.0;
};

struct PsdCandidate {
  std::string shaper;           // Klipper's name
  double frequency_hz = 0, damping_ratio = 0.1;
  double vibration = 0, smoothing = 0, max_accel = 0, score = 0;
};

struct PsdRecommendation {
  ScoredPsd psd;                              // the PSD as scored (normalized psd_xyz or the axes' sum)
  std::vector<PsdCandidate> best_per_shaper;  // inshape: per shaper, its point of the eligible front
                                              // with the lowest score (or its least vibration)
  std::vector<PsdCandidate> klipper_per_shaper;  // Klipper's fit_shaper result per shaper
  PsdCandidate klipper_pick;                  // Klipper's find_best_shaper
  std::vector<PsdCandidate> front;            // Pareto front (vibration, smoothing), by smoothing
  PsdCandidate chosen;
  bool dominates_klipper = false;             // chosen is no worse than klipper_pick in both
  std::vector<std::string> warnings;
  // max over the test dampings of v(f) on psd.frequency_hz, for a candidate (plots).
  std::vector<double> response(const PsdCandidate& c) const;
  std::vector<double> test_dampings;
};

// Throws std::invalid_argument for an empty or non-Klipper shaper list, a PSD with fewer than 8 bins
// or none above 5 Hz, dampings outside (0, 1), a step <= 0.
PsdRecommendation recommend_psd(const ScoredPsd& psd, const PsdRecommendOptions& options = {});

}  // namespace inshape
