// inshape/study.hpp - the placement study of issue 23: does a Zero Overtravel deceleration shaper
// help an operator place a load? Trials on the library's real-time filter (filter.hpp, dual mode)
// and nonlinear crane (crane_stepper.hpp), the placement metrics, the virtual-operator study
// (operator_model.hpp) and paired statistics (Wilcoxon signed-rank, rank-biserial correlation).
//
// One trial: a joystick command u[i] (m/s, one per filter sample, from t = 0) goes through the
// OperatorFilter; the shaped velocity drives a CraneStepper for one sample period. After the last
// recorded command the trial runs on for kTailSeconds of zero command (not stored). Sample k =
// 0..M-1 is taken at the filter's sample instant k after stepping: u[k] through the filter, the
// crane stepped, then x_k = trolley and p_k = payload position along the rail, at t_k = k Ts; M =
// commands + round(kTailSeconds / Ts) and u[k] = 0 for k >= commands. s = sign(target - start) (+1
// when they are equal). The metrics (docs/study.md; the web page's experiment mode computes the same):
//  - time_to_place_s: the first t_k with |p_j - target| <= tolerance, |x_j - target| <= tolerance,
//    |p_j - x_j| <= settle_sway and |u[j]| <= 1e-9 for every j from k to M-1; none if there is none.
//  - overshoot_trolley_m: max(0, max_k s (x_k - target)); overshoot_payload_m: the same with p.
//  - corrections: moves - 1 (0 for at most one move); a move starts where |u| > 1e-9 after a zero
//    (or at the start) and ends where u returns to 0.
//  - residual_sway_m: max |p_k - x_k| over the samples k >= M - round(2 / Ts) (the last 2 s).
//  - distance_driven_m: sum over k of |x_{k+1} - x_k|.
//  - final_error_m: s (p_{M-1} - target).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "inshape/crane.hpp"
#include "inshape/crane_stepper.hpp"
#include "inshape/export.hpp"
#include "inshape/filter.hpp"
#include "inshape/operator_model.hpp"

namespace inshape::study {

inline constexpr double kTailSeconds = 10.0;

// A shaper case as the experiment file names it: accel is a spec string or "none" (unshaped);
// decel is a spec string (dual mode: that shaper on the decelerating changes), "same" (single
// mode: the acceleration shaper shapes every change) or "none" (an unshaped deceleration: E-stop
// mode; with accel "none" the whole filter is unshaped).
struct ShaperCase {
  std::string label;
  std::string accel = "none";
  std::string decel = "same";
  ChangePolicy policy = ChangePolicy::kBalanced;
};

// The study's default cases: unshaped, ZV, ZVD, EI, ZV/ZV-ZO and EI/SI-ZO with the balanced
// policy, and ZV/ZV-ZO and EI/SI-ZO with the seed's policy (labels "... paper").
INSHAPE_API std::vector<ShaperCase> default_shaper_cases();
// "LABEL" of the defaults (case-insensitive), or ACCEL[/DECEL][@paper|@balanced] with spec
// strings (e.g. "zv/zv-zo@paper", "ei/si-zo:insensitivity=0.4"); std::invalid_argument otherwise.
INSHAPE_API ShaperCase shaper_case_from_text(const std::string& text);

struct TrialSetup {
  CraneParameters crane;          // cable_length, damping, max_velocity are used
  double sample_time = 0.001;     // Ts [s]
  ShaperCase shaper;
  double start = 0.0, target = 4.0;  // [m]
  double tolerance = 0.05, settle_sway = 0.05;  // [m]
};

struct TrialMetrics {
  std::optional<double> time_to_place_s;
  double overshoot_trolley_m = 0, overshoot_payload_m = 0;
  double corrections = 0;  // a count (a person's summary: the median count over the trials)
  double residual_sway_m = 0, distance_driven_m = 0, final_error_m = 0;
};

// The metrics' names in the experiment file and the JSON, in this order.
INSHAPE_API const std::vector<std::string>& metric_names();
// A metric by name (time_to_place_s: +infinity when never placed; corrections as a double).
INSHAPE_API double metric_value(const TrialMetrics& m, std::string_view name);

// The filter of a trial: the shapers designed for Mode::from_cable_length(L, damping). Throws
// std::invalid_argument naming the spec for a bad one.
INSHAPE_API FilterConfig trial_filter_config(const TrialSetup& setup);

// The metrics from a sampled trial: command u[0..n-1], x and p at t_k = k Ts for k = 0..M-1
// (M >= n samples). Hand-made traces go here; trial_metrics() simulates them.
INSHAPE_API TrialMetrics metrics_from_samples(std::span<const double> command, std::span<const double> trolley,
                                              std::span<const double> payload, double sample_time, double start,
                                              double target, double tolerance, double settle_sway);

// The filter and the crane of one trial, stepped together once per sample; positions are along
// the rail (start + the stepper's displacement).
class INSHAPE_API TrialSimulator {
 public:
  explicit TrialSimulator(const TrialSetup& setup);
  TrialSimulator(const TrialSetup& setup, const FilterConfig& config);  // config: trial_filter_config()
  // One sample: u through the filter, the crane one Ts on with the shaped velocity.
  void step(double command);
  double trolley() const { return start_ + crane_.state().trolley_x; }
  double payload() const { return start_ + crane_.state().payload_x; }

 private:
  OperatorFilter filter_;
  sim::CraneStepper crane_;
  double ts_, start_;
  FilterOutput out_;
};

// Re-simulates a recorded command (plus the tail) and returns its metrics.
INSHAPE_API TrialMetrics trial_metrics(const TrialSetup& setup, std::span<const double> command);
INSHAPE_API TrialMetrics trial_metrics(const TrialSetup& setup, const FilterConfig& config,
                                       std::span<const double> command);

// A virtual operator drives one trial until it presses "done" (or max_time_s); the recorded
// command (without the tail) and the metrics.
struct VirtualTrial {
  std::vector<double> command;
  TrialMetrics metrics;
};
INSHAPE_API VirtualTrial run_virtual_trial(const TrialSetup& setup, const FilterConfig& config,
                                           const OperatorTraits& op, double max_time_s = 120.0);

// ---- statistics ----

// Median and a distribution-free 95 % interval for it from order statistics: [x_(l), x_(n+1-l)]
// with l the largest rank such that P(Binomial(n, 1/2) < l) <= 0.025, so coverage >= 95 %
// (Conover, Practical Nonparametric Statistics, 3rd ed., Section 3.2). n < 6 has no such
// interval: lo and hi are NaN. Values may be +infinity (never placed).
struct MedianInterval {
  double median = 0, lo = 0, hi = 0;
  std::size_t n = 0;
};
INSHAPE_API MedianInterval median_interval(std::vector<double> values);

// Wilcoxon signed-rank test of paired samples a, b (differences d = a - b; zero differences
// dropped, Wilcoxon's method, as scipy.stats.wilcoxon's default; tied |d| get average ranks).
// statistic = min(W+, W-); two-sided p: exact (the null distribution of W+ counted over 2^n sign
// patterns) for n <= 50 without ties, otherwise the normal approximation with the tie correction and
// no continuity correction (scipy's defaults). Effect size: the matched-pairs rank-biserial
// correlation r = (W+ - W-) / (W+ + W-) (Kerby, "The simple difference formula", Comprehensive
// Psychology 3, 2014): +1 when every a > b. Infinite differences rank above all finite ones;
// both infinite counts as zero.
struct WilcoxonResult {
  std::size_t n = 0;       // nonzero differences
  double w_plus = 0, w_minus = 0, statistic = 0, p_value = 1, rank_biserial = 0;
  double median_difference = 0;  // median of a - b over all pairs
  bool exact = false;
};
INSHAPE_API WilcoxonResult wilcoxon_signed_rank(std::span<const double> a, std::span<const double> b);

// ---- the virtual study ----

struct StudyConfig {
  int operators = 50;  // per operator kind: 4 kinds x 50 = 200 operators per shaper case
  int targets = 1;      // per operator
  std::vector<OperatorKind> kinds = {OperatorKind::kRelease, OperatorKind::kCreep, OperatorKind::kCorrector,
                                     OperatorKind::kCrossover};
  std::vector<ShaperCase> shapers = default_shaper_cases();
  std::vector<double> cable_lengths = {5.0};
  double damping = 0.0;
  double max_speed = 0.35;  // Vmax [m/s], the seed's crane
  double sample_time = 0.001;
  double tolerance = 0.05, settle_sway = 0.05;
  double min_distance = 2.0, max_distance = 8.0;  // target distance per operator and target [m]
  double max_time_s = 60.0;  // a trial's longest command (then "done"; the tail follows)
  std::uint64_t seed = 1;
  unsigned threads = 0;  // 0: std::thread::hardware_concurrency()
};

struct StudyRun {
  OperatorKind kind;
  int op = 0, target_index = 0;
  std::size_t cable = 0, shaper = 0;
  double distance = 0;
  TrialMetrics metrics;
};

struct StudySummary {  // one kind x cable x shaper
  OperatorKind kind;
  std::size_t cable = 0, shaper = 0;
  std::map<std::string, MedianInterval> metrics;  // by metric_names()
  double placed_fraction = 0;
};

struct StudyComparison {  // a vs b, paired by operator and target, one kind x cable x metric
  OperatorKind kind;
  std::size_t cable = 0, a = 0, b = 0;
  std::string metric;
  WilcoxonResult test;
};

struct StudyResult {
  StudyConfig config;
  bool human = false;  // runs from experiment files: op is a person, kind is not used
  std::vector<StudyRun> runs;
  std::vector<StudySummary> summaries;
  std::vector<StudyComparison> comparisons;
};

// Runs the study on config.threads threads; progress(done, total) from the calling thread.
// Deterministic for a seed (the thread count does not change the result). Throws
// std::invalid_argument naming the field for a bad config.
INSHAPE_API StudyResult run_study(const StudyConfig& config,
                                  const std::function<void(std::size_t, std::size_t)>& progress = {});

// Summaries and paired comparisons of runs (the virtual study's or the human study's, where kind
// and op are a person's): comparisons of every case with the first, and of each dual-mode case
// with its acceleration shaper alone and its paper-policy twin, for every metric.
INSHAPE_API void summarize(StudyResult& result, std::size_t n_cables, const std::vector<ShaperCase>& shapers);

// ---- JSON: the study's report, and the human experiment files ----

// The report `inshape study --json` prints (docs/study.md has the schema): config, summaries per
// model x cable x shaper (median and interval per metric, the placed fraction) and comparisons.
INSHAPE_API std::string study_json(const StudyResult& result, double elapsed_s);

// One trial of an experiment file (format "inshape-experiment", version 1; docs/study.md).
struct ExperimentTrial {
  int trial = 0;
  bool practice = false;
  ShaperCase shaper;
  double start = 0, target = 0;
  std::vector<double> command;
  TrialMetrics metrics;  // as the page computed them
};
struct ExperimentFile {
  std::string name;  // where it came from, for messages
  std::string person, created;
  TrialSetup setup;  // crane, sample time, tolerances; policy in setup.shaper.policy
  std::vector<ExperimentTrial> trials;
};
// Parses and checks one file; std::invalid_argument "NAME: trial N: FIELD: ..." naming what is wrong.
INSHAPE_API ExperimentFile parse_experiment(std::string_view text, const std::string& name);
// The file's JSON (what the web page writes; for tests and tools).
INSHAPE_API std::string experiment_json(const ExperimentFile& file);

struct MetricMismatch {
  std::string file;
  int trial = 0;
  std::string metric;
  std::optional<double> page, recomputed;  // none: null (never placed)
};
struct HumanStudy {
  StudyResult result;  // runs: one per person x shaper (medians over that person's trials), human = true
  std::vector<ShaperCase> shapers;  // by label, in order of first appearance
  std::vector<std::string> people;
  std::vector<MetricMismatch> mismatches;  // |page - recomputed| > 1e-6 max(|page|, |recomputed|) + 1e-12
  std::size_t trials = 0, practice_trials = 0;
};
// Re-simulates every trial (practice ones too, for the check) with the library, compares with the
// page's metrics and summarizes the non-practice trials: per person and shaper the median of each
// metric, then the same summaries and paired comparisons (across people) as the virtual study.
INSHAPE_API HumanStudy analyze_experiments(const std::vector<ExperimentFile>& files);

}  // namespace inshape::study
