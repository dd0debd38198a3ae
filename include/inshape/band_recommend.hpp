// inshape/band_recommend.hpp - which shaper to use for a mode known only within a band (inshape::identify).
#pragma once

#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "inshape/identification.hpp"
#include "inshape/shaper.hpp"

namespace inshape {

// For each candidate shaper (a spec string: "zv", "ei:vtol=0.03", "si-zo", ...): the worst residual
// vibration V (Singer & Seering 1990, analysis.hpp) over the frequency band and damping range the
// shaper must cover, its duration and its overtravel (seed eq 1-2); the recommendation is the
// shortest candidate whose worst V <= vtol (and, with a bound on overtravel, whose normalized
// overtravel xbar+ (eq 2) is within it: 0 selects the Zero Overtravel ones). "si" and "si-zo"
// without an insensitivity are sized to exactly the band: I = (hi - lo) / centre, designed at the
// centre, and over the damping range with the designer's damping-range constraint.

struct RecommendOptions {
  double frequency_hz = 0.0;                 // nominal (design) frequency of the classic families
  double band_lo_hz = 0.0, band_hi_hz = 0.0; // the band V is bounded over (lo <= f <= hi)
  double damping = 0.0;                      // nominal damping
  double damping_lo = 0.0, damping_hi = 0.0; // damping range V is bounded over
  double vtol = 0.05;
  // xbar+ <= this (NaN: no bound); 0 asks for a Zero Overtravel shaper (|xbar+| <= 1e-6).
  double max_overtravel = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::string> candidates = default_candidates();
  int frequency_points = 241;                // grid of the worst-V search (then refined)
  int damping_points = 5;
  // Set by recommend_options_from: the mode the band was built around and its own 95 % interval.
  std::string mode_axis;
  double mode_ci_lo_hz = std::numeric_limits<double>::quiet_NaN(), mode_ci_hi_hz = std::numeric_limits<double>::quiet_NaN();
  double spread = 0.0;                       // the relative spread the band was widened to

  static std::vector<std::string> default_candidates() {
    return {"zv", "mzv", "zvd", "zvdd", "ei", "ei2", "ei3", "zv-zo", "si", "si-zo"};
  }
};

struct CandidateResult {
  std::string candidate;                 // as asked, e.g. "si-zo"
  std::string spec;                      // as designed, e.g. "si-zo:insensitivity=0.18"
  std::optional<Shaper> shaper;          // empty when the design failed
  std::string error;                     // why it failed
  double design_frequency_hz = 0.0, design_damping = 0.0;
  double worst_vibration = 0.0;          // max V over band x damping range (fraction)
  double worst_at_hz = 0.0, worst_at_damping = 0.0;
  double duration_s = 0.0;
  double normalized_overtravel = 0.0;    // seed eq 2 with the design period
  bool meets_vtol = false;
  bool meets_overtravel = false;
};

struct Recommendation {
  RecommendOptions options;
  std::vector<CandidateResult> candidates;  // in the order asked
  int best = -1;                            // index into candidates; -1: none qualifies
  std::string line;                         // "Recommended: si-zo:insensitivity=0.18 at 0.301 Hz, duration 3.9 s, overtravel 0"
};

// Throws std::invalid_argument for a bad band (0 < lo <= f <= hi), damping range (0 <= lo <= z
// <= hi < 1), vtol (0, 1), an empty candidate list or a candidate spec that names no shaper (or a
// bad parameter). A candidate whose design cannot be met (DesignError) is kept with its error.
Recommendation recommend(const RecommendOptions& options);

// The band from an identification: the confidence interval of its strongest mode (the largest
// amplitude: peak PSD or initial amplitude, over every axis; or the mode `index` counted from the
// lowest frequency, 0-based), widened to at least +-`uncertainty` (relative) around the estimate:
// the spread a real machine shows beyond the record's noise (kDefaultSpread for the CLI's --input).
constexpr std::size_t kStrongestMode = static_cast<std::size_t>(-1);
constexpr double kDefaultSpread = 0.05;
RecommendOptions recommend_options_from(const Identification& id, double uncertainty = 0.0,
                                        std::size_t index = kStrongestMode);

}  // namespace inshape
