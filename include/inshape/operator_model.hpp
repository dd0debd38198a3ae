// inshape/operator_model.hpp - virtual crane operators for the study of issue 23 (study.hpp).
//
// The seed's claim is about people: a Zero Overtravel shaper reduces the overshoot of a
// human-operated crane because "the operator stops the command when the load reaches the target",
// and a ZO stop ends where the unshaped command would (seed Section I and IV-A). These models make
// that operator, and three others, explicit, so the claim can be measured with the library's own
// filter (filter.hpp) and nonlinear crane (crane_stepper.hpp).
//
// Every model sees the trolley and payload positions through the same perception: delayed by the
// operator's reaction time (a pure delay, the "effective time delay" of the human-operator models
// of McRuer & Jex, "A review of quasi-linear pilot models", IEEE Trans. Human Factors in
// Electronics HFE-8(3), 1967) and blurred by perception noise (an Ornstein-Uhlenbeck process: a
// misjudgement that drifts over about 0.1 s rather than white noise at the sample rate). It moves a
// joystick: a velocity command in [-speed, speed] once per filter sample.
//
// The models (docs/study.md has the ranges and the reasoning):
//  - kRelease:   full speed toward the target; releases (command 0) when the seen trolley or payload
//                (each operator watches one) reaches the target. The seed's operator.
//  - kCreep:     full speed; at a distance slows to a creep speed; releases at the target.
//  - kCorrector: a release, then taps toward the target: waits until the trolley is seen to stop and
//                the sway to settle (or until its patience runs out), judges the error, and presses for the time an unshaped crane
//                would need to cover it (the mental model of a crane without shaping), until within
//                tolerance or out of taps.
//  - kCrossover: McRuer's crossover model (McRuer & Jex 1967; McRuer, Graham, Krendel, "Manual
//                control of single-loop systems", J. Franklin Institute 283(1), 1967): near the
//                crossover frequency the operator and the controlled element together behave as
//                w_c e^{-tau s} / s. The trolley is velocity-driven (an integrator from joystick to
//                position), so the operator is a gain w_c on the delayed seen payload error,
//                saturated at the operator's speed, with a dead band: it lets go inside half the
//                tolerance and acts again outside the tolerance.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "inshape/export.hpp"

namespace inshape::study {

enum class OperatorKind { kRelease, kCreep, kCorrector, kCrossover };

// "release", "creep", "corrector", "crossover".
INSHAPE_API std::string_view operator_kind_name(OperatorKind kind);
// The inverse; std::invalid_argument naming the allowed names.
INSHAPE_API OperatorKind operator_kind_from_name(std::string_view name);

// One virtual operator. random_operator() draws these within the documented ranges.
struct OperatorTraits {
  OperatorKind kind = OperatorKind::kRelease;
  double reaction_time_s = 0.25;  // perception delay [s], 0.15-0.4
  double noise_m = 0.01;          // standard deviation of the perception error [m]
  double noise_time_s = 0.1;      // its correlation time [s]
  double speed_mps = 0.35;        // full joystick speed [m/s]
  bool watches_payload = true;    // kRelease / kCreep / kCorrector's release: payload or trolley
  double creep_distance_m = 0.6;  // kCreep: where it slows down [m]
  double creep_speed_mps = 0.07;  // kCreep: the creep speed [m/s]
  double patience_s = 3.0;        // kCorrector: the longest wait for the sway to settle [s]
  int max_taps = 12;              // kCorrector: gives up after this many taps
  double crossover_rad_s = 0.5;   // kCrossover: w_c [rad/s]
  std::uint64_t noise_seed = 1;   // the perception noise's stream
};

// A reproducible draw for operator `index` of `kind` (the same seed, kind and index give the same
// operator on every platform: Random below, not the standard's implementation-defined distributions). max_speed: the crane's Vmax [m/s].
// Ranges: reaction 0.15-0.4 s, noise 0-0.02 m, speed 0.6-1.0 Vmax, payload watched with p = 1/2,
// creep distance 0.3-0.8 m at 0.2-0.4 of the speed, patience 1.5-4 s, w_c 0.3-0.8 rad/s.
INSHAPE_API OperatorTraits random_operator(OperatorKind kind, std::uint64_t seed, std::uint64_t index, double max_speed);

// The generator behind the draws and the perception noise: xoshiro256** seeded by splitmix64,
// with its own uniform and Box-Muller normal transforms (a fixed sequence on every platform).
class INSHAPE_API Random {
 public:
  explicit Random(std::uint64_t seed);
  double uniform();                       // [0, 1)
  double uniform(double lo, double hi);   // [lo, hi)
  double normal();                        // standard normal (Box-Muller)
 private:
  std::uint64_t state_[4];
  std::uint64_t next();
};

// An operator at work on one trial: update() once per filter sample with the true positions at
// that sample; it returns the joystick command for the next sample. Memory is allocated in the
// constructor only (the delay line).
class INSHAPE_API VirtualOperator {
 public:
  // start / target: positions along the rail [m]; tolerance, settle_sway: the trial's (study.hpp).
  VirtualOperator(const OperatorTraits& traits, double start, double target, double sample_time, double tolerance,
                  double settle_sway);
  double update(double trolley, double payload);
  // The operator has pressed "done": the command is 0 from now on.
  bool done() const { return done_; }

 private:
  enum class Phase { kDrive, kCreep, kWait, kTap, kTrack, kDone };
  OperatorTraits t_;
  double target_, ts_, tol_, sway_;
  double dir_;
  std::vector<double> seen_x_, seen_p_;  // delay line (ring)
  std::size_t head_ = 0;
  Random rng_;
  double last_seen_x_ = 0, still_for_ = 0;
  double nx_ = 0, np_ = 0, noise_a_ = 0, noise_b_ = 0;
  Phase phase_ = Phase::kDrive;
  double phase_time_ = 0;
  double tap_left_ = 0, tap_dir_ = 0;
  int taps_ = 0;
  bool acting_ = true;
  double settled_for_ = 0;
  bool done_ = false;
};

}  // namespace inshape::study
