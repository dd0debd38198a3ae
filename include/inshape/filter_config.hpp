// inshape/filter_config.hpp - what an OperatorFilter is built from (off the real-time path), and
// its schema: every field with its library name, kind, range and default (filter_config_keys()),
// checked in one place (validate_filter_config, which OperatorFilter's constructor runs). Every front
// end (CLI, Python, C API, web) builds a FilterConfig and names the fields through its own one
// table; a bad field throws InvalidArgument (error.hpp) carrying the library name of the field.
#pragma once

#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "inshape/export.hpp"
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
  // lag the move's own acceleration still owes (still in flight: a short jog); a move that stops
  // within `jitter_window_s` of its start (a tap) returns all of it. The rest goes through the
  // deceleration shaper. Once an acceleration is older than the window and has finished, a stop is
  // the paper's: pure ZO, overtravel = the unshaped command's. The rules in full, with the maneuver
  // guard on top: docs/operator-input.md.
  kBalanced,
};

struct FilterConfig {
  double sample_period = 0.001;  // Ts [s]
  // The design mode, for digitizing (DigitizeMethod::kSplitKeepMode keeps the shapers' zero vibration
  // at this mode). Required: no default, so a filter is never silently tuned to a made-up 1 Hz.
  std::optional<Mode> mode;
  Shaper accel_shaper = Shaper({{1.0, 0.0}});
  // Dual mode when set: this shaper for the decelerating changes. Unset: single mode, the
  // acceleration shaper shapes every change.
  std::optional<Shaper> decel_shaper;
  bool estop = false;                  // dual mode with an unshaped deceleration (E-stop)
  ChangePolicy policy = ChangePolicy::kBalanced;
  // kBalanced: how long an acceleration counts as "just made", so that a decrease returns it through
  // the acceleration shaper [s]. Covers sensor jitter and joystick chatter (tens of ms to a few
  // hundred ms), and the longest move that counts as a tap; 0 leaves only rule (b). At most the
  // capacity.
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
  // Commands with |u| above this are rejected (Status::kCommandOutOfRange, previous command held).
  // 0 (the default): the drive's limits.max_velocity when it is finite (a command beyond the drive's
  // speed is an operator or wiring error, not a speed to shape: issue 22), else kCommandBound.
  // command_limit() resolves it; every front end and export reads it through that function.
  double max_command = 0;
  DriveLimits limits;
};

// The numeric bound on |command| when neither max_command nor a max velocity is given: far beyond
// any machine, and it keeps the accumulated levels and prefix sums of the step finite.
inline constexpr double kCommandBound = 1e12;

// The command limit the filter applies: max_command if set (> 0), else limits.max_velocity when it
// is finite and positive (at most kCommandBound), else kCommandBound.
INSHAPE_API double command_limit(const FilterConfig& config);

// ---- the schema ------------------------------------------------------------------------------------

enum class FilterFieldKind { kNumber, kFlag, kMode, kShaper, kPolicy };

// One field of FilterConfig. `name` is the library's name (the member; DriveLimits' members by their
// own names: max_velocity, max_acceleration, clamp), the name InvalidArgument::field carries.
// Numbers lie in [min, max] (an end strict when *_open; an infinite end is unbounded, and
// allowed itself only for the drive limits, where infinity means "no limit").
struct FilterConfigKey {
  std::string_view name;
  FilterFieldKind kind;
  double min = 0, max = 0;
  bool min_open = false, max_open = false;
  double default_value = std::numeric_limits<double>::quiet_NaN();  // numbers and flags (0 / 1)
  bool required = false;                                            // no default (mode, accel_shaper)
};

// Every field, in the order of FilterConfig.
INSHAPE_API std::span<const FilterConfigKey> filter_config_keys();
// The row of `name`; throws InvalidArgument (field "filter_config_key") for an unknown name.
INSHAPE_API const FilterConfigKey& filter_config_key(std::string_view name);
// "a finite number > 0", "a number in [0, 1]", "true or false", ...: what the field allows.
INSHAPE_API std::string allowed_values(const FilterConfigKey& key);
// A number or flag field by name (flags as 0 / 1): what front ends that take fields by name use,
// so that a new field is one row in the table. Throws InvalidArgument for a field of another kind.
INSHAPE_API double filter_field(const FilterConfig& config, std::string_view name);
INSHAPE_API void set_filter_field(FilterConfig& config, std::string_view name, double value);

// The policy by name ("balanced", "paper") and back: the one parser of the name. Throws
// InvalidArgument (field "policy").
INSHAPE_API ChangePolicy change_policy_from_name(std::string_view name);
INSHAPE_API std::string_view change_policy_name(ChangePolicy policy);

// Every check of the configuration that needs no digitizing: each field's range, a mode given, the
// combinations (estop with a decel shaper, clamp without a limit). Throws InvalidArgument naming the
// field. OperatorFilter's constructor runs it, then digitizes each shaper once (a shaper that does
// not digitize, or a ring too large for the sample period, is also an InvalidArgument naming
// accel_shaper, decel_shaper or sample_period).
INSHAPE_API void validate_filter_config(const FilterConfig& config);

}  // namespace inshape
