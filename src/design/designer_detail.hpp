// Internal: the pieces of the certified multi-start designer (designer.hpp), one concept a file:
//   spec_checks.cpp    the DesignSpec's checks, duplicate modes merged and expanded back
//   problem_setup.cpp  what a spec asks, as the NLopt problem (spacing, clusters, damping points)
//   certify.cpp        the certificate of a candidate (seed eqs 3-5, V = 0, the bands) and the result
//   slsqp.cpp          one SLSQP run from one start, with the band exchange loop
//   starts.cpp         where the starts come from (closed-form families, the count before, random)
//   multistart.cpp     the search over starts and impulse counts
//   map_starts.cpp     the shipped solution maps as starts (design_maps.inc)
//   designer.cpp       design(): the map path first, the multi-start when it does not certify
//   named_designs.cpp  ZV-ZO, SI-ZO, ... as DesignSpecs (named_designs.hpp)
#pragma once

#include <chrono>
#include <cmath>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "design/maps.hpp"
#include "design/problem.hpp"
#include "inshape/designer.hpp"

namespace inshape::design_detail {

// Certification tolerances (designer.hpp, design()).
constexpr double kZeroTolerance = 1e-9;
constexpr double kBandTolerance = 1e-6;  // relative to vtol
constexpr double kOvertravelTolerance = 1e-9;
constexpr int kBandGrid = 1200;
constexpr int kDampingGrid = 9;
constexpr int kMaxExchangeRounds = 30;

// An impulse the solver drove to (numerically) zero amplitude acts on nothing; the amplitudes are
// O(1) (sum 1, ZO bounds |A| <= 1), so below this they are zero to the printed ten decimals.
constexpr double kZeroAmplitude = 1e-10;

using Clock = std::chrono::steady_clock;

// Deterministic uniform [0, 1) from the raw engine output (std distributions vary by library).
struct Random {
  std::mt19937_64 engine;
  explicit Random(std::uint64_t seed) : engine(seed) {}
  double uniform() { return static_cast<double>(engine() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
};

// ---- spec_checks.cpp ----
// Throws std::invalid_argument naming the field and its allowed range.
void validate(const DesignSpec& spec);
// A spec with duplicate modes merged; `origin[k]` is the merged index of the caller's constraint k.
struct Merged {
  DesignSpec spec;
  std::vector<std::size_t> origin;
};
std::optional<Merged> merge_duplicates(const DesignSpec& spec);
// Equal to 1e-12 relative, as the user wrote the numbers (spec_checks.cpp says why the slack).
bool near_equal(double a, double b);
// The merged design's per-constraint figures back in the caller's order (one per constraint given).
DesignResult expand(DesignResult r, const Merged& m, const DesignSpec& original);

// ---- problem_setup.cpp ----
// Everything about one spec that does not depend on n.
struct Context {
  const DesignSpec& spec;
  double tau_ref;                // seconds
  double longest_period;         // normalized
  std::vector<BandSample> initial_samples;
};
Context make_context(const DesignSpec& spec);
Problem make_problem(const Context& ctx, int n);
// The smallest impulse spacing [s], the cluster rule's window [s] (0: off) and amplitude bound.
double effective_spacing(const DesignSpec& spec, double tau_ref);
double cluster_window(const DesignSpec& spec);
double cluster_bound(const DesignSpec& spec);
// The damping values V = 0 is asked at (a zero-vibration constraint), and the `count` values a
// band is sampled at: the mode's damping, or points over the constraint's damping range.
std::vector<double> zero_dampings(const VibrationConstraint& c);
std::vector<double> damping_values(const VibrationConstraint& c, int count);

// ---- certify.cpp ----
struct Certificate {
  double violation = INFINITY;  // max over constraints of (residual / tolerance); <= 1 is certified
  std::string worst;            // which constraint
  std::vector<BandReport> bands;
  std::vector<BandSample> worst_samples;  // band points above vtol, for the exchange
  std::vector<BandSample> peaks;          // every refined local maximum of V over the bands
  std::vector<double> vibration_at_modes;
};
double band_vibration(const std::vector<Impulse>& p, double omega, double zeta);
// Normalized-time impulses checked against every constraint of the spec.
Certificate certify(const Context& ctx, const std::vector<Impulse>& p);

// ---- slsqp.cpp ----
struct Attempt {
  bool timed_out = false;         // stopped by run_start's deadline
  std::vector<Impulse> impulses;  // normalized time
  Certificate certificate;
  std::string status;
  int rounds = 0;
  double objective = INFINITY;
};
inline constexpr const char* kStalled = "stopped: constraint violation no longer falling";
struct Counters {
  int runs = 0;
  int certified = 0;
  long evaluations = 0;
};
// Limits of one start: SLSQP evaluations per solve, and exchange rounds. `stall`: stop a solve
// whose constraint violation has stopped falling (slsqp.cpp, Stall); 0 never stops early.
struct StartLimits {
  int evaluations = 1000;
  int rounds = kMaxExchangeRounds;
  int stall = 0;
};
// One SLSQP start with the band exchange loop. The problem's sample set persists across starts.
// `deadline`: a wall-clock bound of the start (issue 27), unset: none; a start past it ends with
// Attempt::timed_out and no impulses.
Attempt run_start(const Context& ctx, Problem& problem, std::vector<double> x, Counters& counters,
                  StartLimits limits = {}, std::optional<Clock::time_point> deadline = {});

// ---- certify.cpp ----
// The certified attempt as the DesignResult (times in seconds, zero-amplitude impulses dropped).
DesignResult finish(const Context& ctx, const Attempt& a, const Counters& counters, double seconds,
                    std::vector<ImpulseCountRow> table, const char* path);

// ---- starts.cpp ----
// The best shaper of one count as a start for the next: a zero impulse appended (a -N, +N pair for
// the alternating classes).
std::vector<Impulse> grown(const DesignSpec& spec, std::vector<Impulse> p);
// Start points of one count: closed-form families of the same size, the previous n's best, random.
std::vector<std::vector<double>> starting_points(const Context& ctx, const Problem& problem,
                                                 const std::vector<Impulse>* previous, Random& random);

// ---- multistart.cpp ----
DesignResult multistart(const DesignSpec& spec, std::vector<CountSolution>* per_count, Clock::time_point start_time,
                        Counters counters);

// ---- map_starts.cpp ----
// A certified design from the solution maps, or nothing (outside the maps, or no polish certified).
// `trusted` is cleared when the certified result is well above what the map predicted (its branch
// was lost in the polish) even after the search of the ring of grid points around the cell.
std::optional<DesignResult> from_map(const Context& ctx, Counters& counters, Clock::time_point start_time, bool& trusted);

}  // namespace inshape::design_detail
