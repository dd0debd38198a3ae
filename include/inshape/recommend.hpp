// inshape/recommend.hpp - which shaper to use for a mode known only within a band.
//
// For each candidate shaper (a spec string: "zv", "ei:vtol=0.03", "si-zo", ...): the worst residual
// vibration V (Singer & Seering 1990, analysis.hpp) over the frequency band and damping range the
// shaper must cover, its duration and its overtravel (seed eq 1-2); the recommendation is the
// shortest candidate whose worst V <= vtol (and, with a bound on overtravel, whose normalized
// overtravel xbar+ (eq 2) is within it: 0 selects the Zero Overtravel ones). "si" and "si-zo"
// without an insensitivity are sized to exactly the band: I = (hi - lo) / centre, designed at the
// centre, and over the damping range with the designer's damping-range constraint.
//
// An umbrella: each concept has its own header, included here.
#pragma once

#include "inshape/band_recommend.hpp"     // recommend, RecommendOptions, recommend_options_from
#include "inshape/klipper_recommend.hpp"  // recommend_psd, klipper_shaper, klipper_scored_psd
