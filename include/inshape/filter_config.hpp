// inshape/filter_config.hpp - what an OperatorFilter is built from (off the real-time path).
#pragma once

#include <limits>
#include <optional>

#include "inshape/mode.hpp"
#include "inshape/shaper.hpp"

namespace inshape {

struct DriveLimits {
  double max_velocity = std::numeric_limits<double>::infinity();
  double max_acceleration = std::numeric_limits<double>::infinity();
  // Clamp the output to the limits. The internal (ideal) shaped command is unchanged, so the output
  // rejoins it once it is within limits again; while clamped, the command no longer cancels the
  // vibration and the position falls behind the ideal one (predicted_stop is then flagged
  // Status::kPredictionEstimate).
  bool clamp = false;
};

// How the dual-mode filter decides which shaper a change of the command goes through
// (docs/operator-input.md has the study behind the default).
enum class ChangePolicy {
  // Seed Section IV-A, literally: every change that makes |v| grow goes through the acceleration
  // shaper, every change that makes it shrink through the deceleration (ZO) shaper. Exact on clean
  // trapezoids, unsafe on real operator input: each up-and-down of sensor jitter leaves a lag of
  // dv (M1_acc - M1_dec) behind, which adds up into a velocity bias, and a jog shorter than
  // M1_acc - M1_dec ends behind its start.
  kPaper,
  // The default. Growing changes go through the acceleration shaper as in the paper. A shrinking
  // change goes back through the acceleration shaper as far as (a) the acceleration changes of the
  // last `jitter_window_s` have not yet been returned (jitter and chatter: an up and its down form a
  // pulse through one shaper, which keeps position and adds no lag), and at least as far as (b) the
  // lag the pipelines still owe (the move's acceleration is still in flight: a short jog). The rest
  // goes through the deceleration shaper. Once an acceleration is older than the window and has
  // finished, a stop is the paper's: pure ZO, overtravel = the unshaped command's.
  kBalanced,
};

struct FilterConfig {
  double sample_period = 0.001;  // Ts [s]
  Mode mode{1.0};                // the design mode, for digitizing
  Shaper accel_shaper = Shaper({{1.0, 0.0}});
  // Dual mode when set: this shaper for the decelerating changes. Unset: single mode, the
  // acceleration shaper shapes every change.
  std::optional<Shaper> decel_shaper;
  bool estop = false;                  // dual mode with an unshaped deceleration (E-stop)
  ChangePolicy policy = ChangePolicy::kBalanced;
  // kBalanced: how long an acceleration counts as "just made", so that a decrease returns it through
  // the acceleration shaper [s]. Covers sensor jitter and joystick chatter (tens of ms to a few
  // hundred ms); 0 leaves only rule (b). At most the capacity.
  double jitter_window_s = 0.25;
  // kBalanced: a rise that undoes a dip of the last window goes back through the deceleration shaper,
  // up to this fraction of the move's peak speed (the ZO shaper overshoots by ~0.82 x what it takes
  // of a rise, so this bounds that overshoot to ~0.82 x fraction x peak). 0: rises always accelerate.
  double dip_return_fraction = 0.25;
  // kBalanced: the maneuver invariant (docs/operator-input.md): each change's split between the two
  // shapers is moved, where needed, so that the output committed by the changes so far never takes
  // the sign opposite to a held command, and returns after a stop by at most (max partial sum of the
  // ZO shaper - 1) x the speed the fall started from. Off only to measure what it costs.
  bool guard = true;
  // The guard, on a slow-down: the output the changes commit to stays above this fraction of the new
  // command (0: only on its side). A reserve keeps later, deeper slow-downs feasible: without one a
  // ramp down to creep can commit the ZO shaper's overshoot so close to 0 that the next step down
  // has no split left (docs/operator-input.md measures the choice).
  double guard_reserve = 0.0;
  // update() fills FilterOutput::predicted_stop. While changes are in flight the prediction asks
  // the guard how a release would split: O(capacity) per sample. false: update() leaves it NaN
  // and predicted_stop() answers on demand (what a controller that reads it rarely wants).
  bool predict = true;
  double max_shaper_duration_s = 0.0;  // capacity for retuning; 0: the given shapers' duration
  // Commands with |u| above this are rejected (Status::kCommandOutOfRange, previous command held):
  // far beyond any machine, and it keeps the accumulated levels and prefix sums finite.
  double max_command = 1e12;
  DriveLimits limits;
};

}  // namespace inshape
