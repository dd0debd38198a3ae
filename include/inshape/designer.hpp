// inshape/designer.hpp - the certified numerical shaper designer: DesignSpec -> DesignResult.
//
// A design is a constrained minimum-duration problem in the impulse amplitudes and times, solved
// with NLopt's SLSQP and analytic gradients from many deterministic starts (random, the nearest
// closed-form families, the best design with one impulse fewer). Specified-insensitivity bands are
// enforced on sample frequencies; an exchange loop adds the worst frequency of a dense check to the
// samples and re-solves until the whole band holds. Only certified shapers are returned; otherwise
// DesignError says what was asked, what was achieved and how to get there.
//
// Seed paper: overtravel constraint eq 3 (xbar+ <= x_des) and eq 4 (xbar+ = 0); ZV-ZO amplitudes
// bounded by eq 5 (-1 <= A_i <= 1, signs free) with sum A_i = 1.
#pragma once

#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "inshape/analysis.hpp"
#include "inshape/export.hpp"
#include "inshape/mode.hpp"
#include "inshape/shaper.hpp"

namespace inshape {


// What the shaper must do to one mode.
struct VibrationConstraint {
  enum class Kind {
    kZeroVibration,            // V = 0 at the mode (and `derivatives` zero derivatives in w)
    kSpecifiedInsensitivity,   // V <= vtol over [band_lo_hz, band_hi_hz] (and the damping range)
  };
  Mode mode{1.0};
  Kind kind = Kind::kZeroVibration;
  int derivatives = 0;
  double vtol = 0.05;
  double band_lo_hz = 0.0, band_hi_hz = 0.0;  // kSpecifiedInsensitivity
  struct DampingRange {
    double lo, hi;
  };
  // The constraint must hold for every damping ratio in [lo, hi]; unset: at the mode's damping.
  // kZeroVibration: V = 0 at lo, the mode's damping (or (lo + hi) / 2 when it is not strictly inside)
  // and hi (V = 0 cannot hold on a whole range).
  std::optional<DampingRange> damping_range;

  INSHAPE_API static VibrationConstraint zero_vibration(const Mode& mode, int derivatives = 0);
  // V <= vtol over a band of relative width `insensitivity` centred on the mode.
  INSHAPE_API static VibrationConstraint specified_insensitivity(const Mode& mode, double insensitivity, double vtol = 0.05);
};

enum class AmplitudeClass {
  kPositive,           // 0 <= A_i <= 1
  kBounded,            // -1 <= A_i <= 1, signs free (the seed's ZO convention, eq 5)
  kUnityMagnitude,     // A = +1, -1, +1, ... (odd number of impulses)
  kSpecifiedNegative,  // A = a1, -N, a3, -N, ..., positive ones free in [0, 1 + N]
};

enum class OvertravelConstraint { kNone, kZero, kAtMost };

// Where a design is, for a progress display: the multi-start at `impulses` impulses has run
// `starts_done` of its `starts` SLSQP starts.
struct DesignProgress {
  int impulses;
  int starts_done;
  int starts;
};
enum class DesignObjective { kMinimumDuration, kMinimumOvertravel };

struct DesignSpec {
  std::vector<VibrationConstraint> constraints;
  OvertravelConstraint overtravel = OvertravelConstraint::kNone;
  double max_overtravel = 0.0;            // kAtMost: xbar+ <= this (seed eq 3)
  AmplitudeClass amplitudes = AmplitudeClass::kPositive;
  double negative_amplitude = 0.5;        // kSpecifiedNegative: N
  // The impulse count, in [2, 40] (unity-magnitude and specified-negative: odd). Unset: automatic,
  // the fewest impulses (up to max_impulses) within improvement_threshold of the shortest found.
  std::optional<int> impulses;
  int max_impulses = 15;                  // automatic search limit
  // Automatic n: go on while the duration drops by more than this (relative). Signed classes can
  // always shorten a little more with clusters of impulses that mimic larger amplitudes, so the
  // default asks for a 5 % gain per extra impulse.
  double improvement_threshold = 0.05;
  // Optional bounds on the partial sums sum_{i<=k} A_i (how far a shaped step exceeds or reverses
  // the unshaped command); unset: no bound.
  std::optional<double> max_partial_sum;
  std::optional<double> min_partial_sum;
  DesignObjective objective = DesignObjective::kMinimumDuration;
  std::optional<double> max_duration_s;   // kMinimumOvertravel (required there, only there): t_n <= this
  // t_{i+1} - t_i >= this. Unset: none for positive amplitudes, 0.005 tau_ref for the classes with
  // negative impulses (coincident impulses would act as one outside the amplitude bounds).
  std::optional<double> min_spacing_s;
  // Clusters of impulses act as one impulse: for bounded and specified-negative amplitudes every
  // run of consecutive impulses i..j keeps |A_i + ... + A_j| <= B + (t_j - t_i) / window (B = 1,
  // or 1 + N), so +1/+1 pairs cannot mimic an impulse of 2 and escape seed eq 5. Unset: window =
  // 1/3 of the shortest period constrained (the highest mode frequency or band edge); 0: off.
  std::optional<double> cluster_window_s;
  std::optional<double> reference_period_s;  // tau of eq 2; unset: the first constraint's mode period
  int starts = 24;                        // multi-start count per impulse count
  unsigned seed = 1;                      // deterministic starts
  // Start from the shipped solution maps (src/design/design_maps.inc, `make maps`) when the spec
  // is one they cover: SI-ZO, SI or UM-SI at vtol 0.05, 0.02 <= I <= 0.8, 0 <= zeta <= 0.2, and
  // ZV-ZO with 3 impulses (from the Table I fit). The map start is polished by SLSQP with the band
  // exchange and certified like any other start; outside the maps, or when no polish certifies,
  // the full multi-start runs. false: always the multi-start. DesignResult::solver_path says which.
  bool solution_maps = true;
  // Optional: called from the designing thread after each multi-start start (a few per
  // millisecond at most; not on the solution-map path, which takes milliseconds). For a progress
  // display; it must not throw. Unset: not called.
  std::function<void(const DesignProgress&)> progress;
};

struct BandReport {
  double frequency_lo_hz, frequency_hi_hz;
  double damping_lo, damping_hi;
  double vtol;
  double max_vibration;  // certified: largest V over the band (dense grid + local refinement)
};

struct ImpulseCountRow {
  int impulses;
  bool feasible;
  double duration_s;  // NaN when infeasible
};

struct DesignResult {
  Shaper shaper;
  int impulses;
  double duration_s;
  double normalized_overtravel;  // seed eq 2 with the reference period
  double reference_period_s;
  double sum;
  std::vector<double> vibration_at_modes;  // V at each constraint's mode
  std::vector<BandReport> bands;           // one per specified-insensitivity constraint
  Insensitivity insensitivity;             // of the first mode, at the first constraint's vtol
  double max_constraint_violation;         // certified figure (<= the tolerances below)
  std::string solver_status;               // NLopt result of the winning start
  std::string algorithm;                   // "NLopt LD_SLSQP"
  int starts_run;                          // SLSQP runs, all impulse counts
  int certified_starts;                    // of which delivered a certified shaper
  int exchange_rounds;                     // band re-solves of the winning start
  long evaluations;                        // objective evaluations, all runs
  double solve_time_s;
  std::vector<ImpulseCountRow> impulse_table;  // automatic n: duration against n
  std::string solver_path;                 // "map" (a shipped solution map, polished) or "multistart"
};

// Certification tolerances: V <= 1e-9 where V = 0 is asked (derivatives: 1e-9 relative),
// V <= vtol (1 + 1e-6) over bands, |xbar+| <= 1e-9 (ZO) or xbar+ <= max + 1e-9, |sum - 1| <= 1e-12.
INSHAPE_API DesignResult design(const DesignSpec& spec);

// Progress of the designs run on this thread while the object lives, for designs whose DesignSpec
// the caller does not build (a shaper spec string, a named design): design() uses it when the
// spec's own `progress` is unset. Nests (the previous callback comes back at destruction).
class INSHAPE_API ScopedDesignProgress {
 public:
  explicit ScopedDesignProgress(std::function<void(const DesignProgress&)> callback);
  ~ScopedDesignProgress();
  ScopedDesignProgress(const ScopedDesignProgress&) = delete;
  ScopedDesignProgress& operator=(const ScopedDesignProgress&) = delete;

 private:
  std::function<void(const DesignProgress&)> previous_;
};

INSHAPE_API std::string to_string(AmplitudeClass amplitudes);
INSHAPE_API std::string to_string(OvertravelConstraint overtravel);

}  // namespace inshape
