// inshape export --format c: NAME.h / NAME.c, C99, fixed-size arrays, no allocation, no library.
//
// One printer for both variants. The step is src/filter.cpp's OperatorFilter::update with its drive
// limits; the predicted stop is its stop_from(). Each expression keeps the C++ operation order (and
// std::max / std::min / std::clamp are written as their libstdc++ definitions), so the results are
// the same doubles. Without a hoisting range the filter is never retuned (no switch is ever in
// flight: Pipeline::switching is always false), and the tap tables are constants. With one
// (d.hoisting) the same header and source get their optional sections: the rest of src/filter.cpp
// (each pipeline's active and retiring shapers, the switch in flight in shaped / future_sum, the
// held retune, next_view for the predicted stop) and a digitizer: Shaper::retuned (times x f0 / f)
// and Shaper::digitized(kSplitKeepMode) + DigitalShaper::from for the new mode, in the same
// operations and order as src/shaper.cpp (its minimum-norm correction is written with explicit
// Gram-Schmidt loops for this reason), so a retuned exported filter gives the C++ filter's numbers
// bit for bit. Any change to the algorithm in src/filter.cpp must be mirrored here and in
// print_st.cpp; tests/test_export_c.cpp catches a mismatch on 1e6 random samples.
#include <cmath>
#include <string>

#include <fmt/format.h>

#include "export/printers.hpp"
#include "export/text.hpp"

namespace inshape::detail {

namespace {

std::string c_doubles(const std::vector<double>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) {
    s += i ? ", " : "";
    s += c_real(v[i]);
  }
  return s;
}

std::string c_delays(const std::vector<std::uint32_t>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += fmt::format("{}{}u", i ? ", " : "", v[i]);
  return s;
}

std::string tables(const FilterDescription& d, const char* which, const TapTable& t, bool moment = true) {
  return subst(std::string(R"(#define @N@_@W@_TAPS @T@
static const double @N@_@w@_amplitude[@T@] = {@A@};
static const uint32_t @N@_@w@_delay[@T@] = {@D@};
)") + (moment ? "static const double @N@_@w@_moment = @M@; /* sum amplitude * delay [samples] */\n" : ""),
               {{"@N@", d.name},
                {"@W@", upper(which)},
                {"@w@", which},
                {"@T@", std::to_string(t.amplitude.size())},
                {"@A@", c_doubles(t.amplitude)},
                {"@D@", c_delays(t.delay)},
                {"@M@", c_real(t.moment)}});
}

// A limit as a C constant: HUGE_VAL (math.h) when unset.
std::string c_limit(double v) { return std::isfinite(v) ? c_real(v) : std::string("HUGE_VAL"); }


std::string c_impulses(const FilterDescription& d, const char* which, const Shaper& sh) {
  std::string a, t;
  for (std::size_t i = 0; i < sh.size(); ++i) {
    if (i) a += ", ", t += ", ";  // (not `", " + std::string`: a GCC 12 -Wrestrict false positive)
    a += c_real(sh[i].amplitude);
    t += c_real(sh[i].time);
  }
  return subst("#define @N@_@W@_IMPULSES @n@\nstatic const double @N@_@w@_a0[@n@] = {@A@};\n"
               "static const double @N@_@w@_t0[@n@] = {@T@}; /* [s] at f0 */\n",
               {{"@W@", upper(which)}, {"@w@", which}, {"@n@", std::to_string(sh.size())}, {"@A@", a}, {"@T@", t},
                {"@N@", d.name}});
}

}  // namespace

// src/filter.cpp update(): the drive limits after `y = ideal`, and update_prediction_status(). `gain`
// is the C expression of max(sum |A|) over the pipelines' active shapers.
static std::string c_limits(const FilterDescription& d, const std::string& gain) {
  const DriveLimits& l = d.limits;
  std::string s;
  if (std::isfinite(l.max_acceleration)) {
    s += "  if (fabs(y - s->last_output) > (@N@_max_acceleration * @N@_ts) * (1 + 1e-12)) {\n"
         "    status |= @N@_STATUS_ACCELERATION_LIMIT;\n";
    if (l.clamp) s += "    y = s->last_output + copysign(@N@_max_acceleration * @N@_ts, y - s->last_output);\n";
    s += "  }\n";
  }
  if (std::isfinite(l.max_velocity)) {
    s += "  if (fabs(y) > @N@_max_velocity * (1 + 1e-12)) {\n    status |= @N@_STATUS_VELOCITY_LIMIT;\n";
    if (l.clamp) s += "    y = copysign(@N@_max_velocity, y);\n";
    s += "  }\n";
  }
  if (!l.clamp) return s;
  s += "  if (y != ideal) s->last_clamp = s->k;\n";
  s += "  /* src/filter.cpp update_prediction_status: the predicted stop is an estimate when something clamped\n"
       "     within the shapers' reach or the release itself could clamp. */\n  {\n";
  s += "    const double gain = " + gain + ";\n";
  s += "    const int recent = s->k - s->last_clamp <= (int64_t)@N@_CAPACITY + 1;\n"
       "    const int release_may_clamp = fabs(command) * gain > @N@_max_acceleration * @N@_ts ||\n"
       "                                  fabs(ideal) + fabs(command) * gain > @N@_max_velocity;\n"
       "    s->prediction_status = (recent || release_may_clamp) ? @N@_STATUS_PREDICTION_ESTIMATE : 0u;\n  }\n"
       "  status |= s->prediction_status;\n";
  return s;
}

// Only the constants c_limits() uses (C warns about unused static constants).
static std::string c_limit_constants(const FilterDescription& d) {
  std::string s;
  if (std::isfinite(d.limits.max_velocity) || d.limits.clamp)
    s += "static const double @N@_max_velocity = " + c_limit(d.limits.max_velocity) + ";\n";
  if (std::isfinite(d.limits.max_acceleration) || d.limits.clamp)
    s += "static const double @N@_max_acceleration = " + c_limit(d.limits.max_acceleration) + "; /* per s */\n";
  return s;
}

// The status bits (the C++ inshape::Status values) and what they mean here.
static std::string c_status_bits(const FilterDescription& d) {
  std::string s = "#define @N@_STATUS_OK 0u\n";
  if (std::isfinite(d.limits.max_velocity))
    s += d.limits.clamp ? "#define @N@_STATUS_VELOCITY_LIMIT 1u /* |velocity| was above the limit: clamped */\n"
                        : "#define @N@_STATUS_VELOCITY_LIMIT 1u /* |velocity| is above the limit (not clamped) */\n";
  if (std::isfinite(d.limits.max_acceleration))
    s += d.limits.clamp ? "#define @N@_STATUS_ACCELERATION_LIMIT 2u /* the change was above max acceleration x Ts: clamped */\n"
                        : "#define @N@_STATUS_ACCELERATION_LIMIT 2u /* the change is above max acceleration x Ts (not clamped) */\n";
  s += "#define @N@_STATUS_INVALID_COMMAND 4u     /* NaN/inf command: the previous command was held */\n";
  if (d.hoisting) {
    s += "#define @N@_STATUS_RETUNE_PENDING 8u  /* a retune waits for the switch in flight to finish */\n"
         "#define @N@_STATUS_RETUNE_REJECTED 16u /* set_*: outside the range or not digitizable; tuning unchanged */\n";
  }
  s += fmt::format("#define @N@_STATUS_COMMAND_OUT_OF_RANGE 64u /* |command| > {:g}: the previous command was held */\n",
                   d.max_command);
  if (d.limits.clamp)
    s += "#define @N@_STATUS_PREDICTION_ESTIMATE 128u /* the predicted stop is an estimate (clamping) */\n";
  return s;
}

std::string print_c_header(const FilterDescription& d) {
  const bool h = d.hoisting;
  const HoistRange& r = d.hoist;
  std::string api;
  if (h && r.by_cable_length)
    api += fmt::format("/* Retune for a cable length [m] in [{:.17g}, {:.17g}] (the hoist moved): re-digitizes the shapers\n"
                       " * for f = sqrt(g/L) / (2 pi). Returns @N@_STATUS_OK, @N@_STATUS_RETUNE_PENDING (applied once the\n"
                       " * switch in flight ends) or @N@_STATUS_RETUNE_REJECTED (outside the range or NaN: the tuning is\n"
                       " * unchanged). Allocation-free, bounded time; same caller as @N@_step. */\n"
                       "uint32_t @N@_set_cable_length(@N@_state *s, double length_m);\n",
                       r.min, r.max);
  if (h)
    api += fmt::format("/* The same for a frequency [Hz] in [{:.17g}, {:.17g}]. */\n"
                     "uint32_t @N@_set_frequency(@N@_state *s, double frequency_hz);\n"
                     "/* The frequency [Hz] of the last accepted retune (the export's at init). */\n"
                     "double @N@_frequency(const @N@_state *s);\n",
                     r.frequency_min(), r.frequency_max());
  return subst(R"(/* @N@.h - generated by `inshape export --format c`: an operator filter (input shaper)@KIND@, self-contained C99 (no allocation, no library).
@DESC@ *
 * Call @N@_init once, then @N@_step every Ts with the operator's velocity command; it returns
 * the shaped velocity command for the drive.@USAGE@ Not thread-safe: one state per axis, one caller.
 */
#ifndef @N@_H_INCLUDED
#define @N@_H_INCLUDED

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define @N@_RING @R@ /* ring buffer length (a power of two >= capacity + 2) */
@CAPDEF@#define @N@_SAMPLE_PERIOD @TS@ /* Ts [s] */
@MAXTAPS@
/* Status bits (the C++ inshape::Status values). */
@STATUS@
@SHAPER_T@typedef struct @N@_pipeline {
@PIPE_SWITCH@  double level;         /* accumulated changes U[k] */
  int64_t anchor_index; /* U[i] = anchor_level for i < anchor_index (re-anchoring when settled) */
  double anchor_level;
  double u[@N@_RING];   /* ring: U */
  double p[@N@_RING];   /* ring: prefix sums of U */
} @N@_pipeline;

typedef struct @N@_state {
@PIPES@  int64_t k;      /* sample index */
  int64_t steady; /* samples since the command last changed */
  double last_command, last_output;
  double position, position_comp; /* Neumaier-compensated position */
  double peak, excess;            /* balanced policy */
  double zero_sign;               /* balanced: direction of the move that last reached 0 */
  int64_t zero_since;             /* balanced: the sample it reached 0 */
  int64_t last_clamp;             /* sample of the last clamping (drive limits) */
@PRED_PENDING@  uint32_t status;                /* of the last step */
} @N@_state;

void @N@_init(@N@_state *s);
/* One sample: the shaped velocity. */
double @N@_step(@N@_state *s, double command);
/* Integral of the shaped velocity since init [command unit x s]. */
double @N@_position(const @N@_state *s);
/* Where the position comes to rest if the command is 0 from the next sample on@STOP_NOTE@. */
double @N@_predicted_stop(const @N@_state *s);
uint32_t @N@_status(const @N@_state *s);
@API@
#ifdef __cplusplus
}
#endif

#endif /* @N@_H_INCLUDED */
)",
               {{"@KIND@", h ? " with\n * run-time retuning for hoisting" : " for one\n * configuration"},
                {"@USAGE@", h ? " When the cable length changes, call\n"
                                " * @N@_set_cable_length (or @N@_set_frequency) before the next step: changes already made finish\n"
                                " * on their old timing, new ones use the new shapers (bumpless, as inshape's OperatorFilter::retune).\n *"
                              : ""},
                {"@CAPDEF@", h ? "#define @N@_CAPACITY @CAP@ /* samples: the longest delay at the slowest mode of the range */\n" : ""},
                {"@MAXTAPS@", h ? "#define @N@_MAX_TAPS 64\n" : ""},
                {"@SHAPER_T@", h ? R"(typedef struct @N@_shaper { /* a shaper on the sample grid (inshape::DigitalShaper) */
  int taps;
  double amplitude[@N@_MAX_TAPS];
  uint32_t delay[@N@_MAX_TAPS];
  double moment, abs_sum; /* sum A d [samples], sum |A| */
  uint32_t max_delay;
} @N@_shaper;

)" : ""},
                {"@PIPE_SWITCH@", h ? R"(  @N@_shaper active, retiring; /* retiring: finishes the changes made before a switch */
  int switching;
  int64_t switch_index;
  double u_at_switch, p_at_switch;
)" : ""},
                {"@PIPES@", h ? "  @N@_pipeline accel, decel;\n" : d.dual ? "  @N@_pipeline accel;\n  @N@_pipeline decel;\n" : "  @N@_pipeline accel;\n"},
                {"@PRED_PENDING@", h ? R"(  uint32_t prediction_status;
  int pending, busy;              /* a retune waits; a switch is in flight or pending */
  @N@_shaper pending_accel, pending_decel;
  double frequency;
)" : "  uint32_t prediction_status;     /* @N@_STATUS_PREDICTION_ESTIMATE or 0, of the last step */\n"},
                {"@STOP_NOTE@", h ? " (counting a retune\n * set since the last step)" : ""},
                {"@API@", api},
                {"@STATUS@", c_status_bits(d)},
                {"@DESC@", describe_text(d, " * ")},
                {"@R@", std::to_string(d.ring_size)},
                {"@CAP@", std::to_string(d.capacity)},
                {"@TS@", c_real(d.sample_period)},
                {"@N@", d.name}});
}

// src/filter.cpp split_balanced (both C variants; @N@_owed_back and @N@_u_at come before it).
static const char* const kSplitBalanced = R"(/* src/filter.cpp split_balanced */
static void @N@_split(@N@_state *st, double prev, double command, double shrink, double grow, double *d_accel,
                      double *d_decel) {
  *d_accel = *d_decel = 0.0;
  if (shrink != 0.0) {
    const double s = @N@_sign(prev);
    const double back = @N@_clamp(@N@_max(st->excess, @N@_owed_back(st, s)), 0.0, fabs(shrink));
    st->excess = @N@_max(0.0, st->excess - back);
    *d_accel -= s * back;
    *d_decel += shrink + s * back;
  }
  int resume = 0; /* a move back from 0 within the jitter window, the same way, resumes */
  if (prev * command < 0.0) {
    st->excess = st->peak = st->zero_sign = 0.0;
  } else if (command == 0.0) {
    if (prev != 0.0) st->zero_since = st->k, st->zero_sign = @N@_sign(prev);
  } else if (prev == 0.0) {
    resume = @N@_sign(command) == st->zero_sign && st->k - st->zero_since <= @N@_JITTER_WINDOW;
    if (!resume) st->excess = st->peak = 0.0;
    st->zero_sign = 0.0;
  }
  if (grow != 0.0) {
    const double s = @N@_sign(command);
    const double from = fabs(command) - fabs(grow);
    const double above = @N@_max(0.0, fabs(command) - @N@_max(from, st->peak));
    const double below = fabs(grow) - above;
    double back = 0.0;
    if (below > 0.0) {
      if (!resume) {
        const double young_dip = s * (@N@_u_at(&st->decel, st->k - @N@_JITTER_WINDOW) - st->decel.level);
        const double dip = st->excess + st->peak - from;
        back = @N@_clamp(@N@_min(@N@_min(young_dip, dip), @N@_dip_return_fraction * st->peak), 0.0, below);
      }
      st->excess += below - back;
    }
    *d_accel += s * (fabs(grow) - back);
    *d_decel += s * back;
  }
  st->peak = @N@_max(st->peak, fabs(command));
}
)";

// src/filter.cpp update(): how a change splits between the pipelines (d_accel, d_decel).
static std::string c_split(const FilterDescription& d) {
  const bool balanced = d.dual && d.policy == ChangePolicy::kBalanced;
  if (!d.dual) return "  d_accel = command - prev;\n";
  std::string split = R"(  {
    double shrink = 0.0, grow = 0.0; /* the part of the change towards 0, and the part away from it */
    if (prev * command < 0.0) shrink = -prev, grow = command;
    else if (fabs(command) >= fabs(prev)) grow = command - prev;
    else shrink = command - prev;
    d_accel = grow;
)";
  split += balanced ? "    @N@_split(s, prev, command, shrink, grow, &d_accel, &d_decel);\n" : "    d_decel = shrink;\n";
  return split + "  }\n";
}

// NAME_step (src/filter.cpp update()), NAME_position and NAME_status: one template; with hoisting
// the switch bookkeeping before the split, the settling test waits for the switches to end, and
// the deceleration pipeline always exists (the identity tap in single mode).
static std::string c_step(const FilterDescription& d) {
  const bool h = d.hoisting, decel = d.dual || h;
  std::string settle = "    s->accel.level = command;\n    s->accel.anchor_index = s->k + 1;\n    s->accel.anchor_level = s->accel.level;\n";
  if (decel) settle += "    s->decel.level = 0.0;\n    s->decel.anchor_index = s->k + 1;\n    s->decel.anchor_level = s->decel.level;\n";
  std::string advance;
  if (d.estop) {
    // src/filter.cpp update(): an E-stop fall drops the acceleration in flight.
    const std::string shaped_accel = h ? "@N@_shaped(&s->accel, s->k)"
                                       : "@N@_shaped(&s->accel, @N@_accel_amplitude, @N@_accel_delay, @N@_ACCEL_TAPS, s->k)";
    advance += "    if (prev * command < 0.0 || fabs(command) < fabs(prev)) { /* E-stop: drop the acceleration in flight */\n"
               "      double a, sg, held, to;\n"
               "      @N@_pipeline_write(&s->accel, s->k);\n"
               "      a = " + shaped_accel + ";\n" +
               (h ? "      s->accel.switching = 0;\n" : "") +
               "      s->accel.anchor_index = s->k;\n      s->accel.anchor_level = a;\n"
               "      sg = @N@_sign(prev);\n      held = a + s->decel.level;\n"
               "      to = prev * command < 0.0 ? 0.0 : command;\n"
               "      if (sg * to <= sg * held) {\n        s->decel.level = to - a;\n        s->accel.level = a + (command - to);\n"
               "      } else {\n        s->accel.level = command - s->decel.level;\n      }\n" +
               (d.policy == ChangePolicy::kBalanced ? "      s->excess = 0.0;\n" : "") +
               "      d_accel = d_decel = 0.0;\n    }\n";
  }
  advance += "    s->accel.level += d_accel;\n";
  if (decel) advance += "    s->decel.level += d_decel;\n";
  advance += "    @N@_pipeline_write(&s->accel, s->k);\n";
  if (decel) advance += "    @N@_pipeline_write(&s->decel, s->k);\n";
  std::string ideal;
  if (h)
    ideal = std::string("command : @N@_shaped(&s->accel, s->k) + ") + (d.dual ? "@N@_shaped(&s->decel, s->k)" : "0.0");
  else
    ideal = std::string("command\n                  : @N@_shaped(&s->accel, @N@_accel_amplitude, @N@_accel_delay, @N@_ACCEL_TAPS, s->k)") +
            (d.dual ? " +\n                        @N@_shaped(&s->decel, @N@_decel_amplitude, @N@_decel_delay, @N@_DECEL_TAPS, s->k)"
                    : " + 0.0");
  const std::string retune_start = !h ? "" : std::string(R"(  /* Switches in flight end once no tap can still see the frozen history. */
  if (s->accel.switching && s->k - s->accel.switch_index > @N@_reach(&s->accel)) s->accel.switching = 0;
  if (s->decel.switching && s->k - s->decel.switch_index > @N@_reach(&s->decel)) s->decel.switching = 0;
  if (s->pending) {
    if (s->accel.switching || s->decel.switching) {
      status |= @N@_STATUS_RETUNE_PENDING;
    } else {
      @N@_start_switch(&s->accel, &s->pending_accel, s->k);
)") + (d.dual ? "      @N@_start_switch(&s->decel, &s->pending_decel, s->k);\n" : "") + R"(      s->pending = 0;
      s->steady = 0;
    }
  }
  s->busy = s->pending || s->accel.switching || s->decel.switching;
)";
  // The clamping bound on a release's gain: the constant, or the active shapers' (hoisting).
  const std::string gain = h ? "@N@_max(s->accel.active.abs_sum, s->decel.active.abs_sum)" : c_real(d.clamp_gain);
  return subst(R"(
double @N@_step(@N@_state *s, double command) {
  uint32_t status = @N@_STATUS_OK;
  double prev, d_accel = 0.0, d_decel = 0.0, ideal, y, step, t;
  int settled;
  if (!isfinite(command)) {
    status |= @N@_STATUS_INVALID_COMMAND;
    command = s->last_command;
  } else if (fabs(command) > @N@_max_command) {
    status |= @N@_STATUS_COMMAND_OUT_OF_RANGE;
    command = s->last_command;
  }
@RETUNE_START@  prev = s->last_command;
@SPLIT@  s->last_command = command;
  ++s->k;
  s->steady = command == prev ? s->steady + 1 : 0;
  settled = s->steady > (int64_t)@N@_CAPACITY@NOT_SWITCHING@;
  if (settled) {
    /* Every U in reach of a tap equals the level: re-anchor (exact output, no drift). */
@SETTLE@  } else {
@ADVANCE@  }
  ideal = settled ? @IDEAL@;
  y = ideal;
@LIMITS@  s->last_output = y;
  /* Neumaier-compensated position. */
  step = @N@_ts * y;
  t = s->position + step;
  s->position_comp += fabs(s->position) >= fabs(step) ? (s->position - t) + step : (step - t) + s->position;
  s->position = t;
  s->status = status;
  (void)d_decel;
  return y;
}

double @N@_position(const @N@_state *s) { return s->position + s->position_comp; }

uint32_t @N@_status(const @N@_state *s) { return s->status; }
)",
               {{"@RETUNE_START@", retune_start},
                {"@SPLIT@", c_split(d)},
                {"@NOT_SWITCHING@", h ? " && !s->accel.switching && !s->decel.switching" : ""},
                {"@SETTLE@", settle},
                {"@ADVANCE@", advance},
                {"@IDEAL@", ideal},
                {"@LIMITS@", c_limits(d, gain)}});
}

std::string print_c_source(const FilterDescription& d) {
  const bool h = d.hoisting, balanced = d.dual && d.policy == ChangePolicy::kBalanced;
  const bool shaped_decel = d.decel_shaper.has_value();
  const HoistRange& r = d.hoist;
  std::string s = subst(R"(/* @N@.c - generated by `inshape export --format c`; see @N@.h. The algorithm is inshape's
@WHAT@ */
#include "@N@.h"

#include <math.h>

/* IEEE floating point is required: -ffast-math (its -ffinite-math-only and -fassociative-math)
 * lets the compiler delete the isfinite() guard on the command (a NaN command would then enter
 * the filter and poison the position for good, status 0 instead of 4) and the compensated
 * (Neumaier) position sums ((a + b) - a folded to b). Refuse such a build rather than run wrong.
 * (Only this file needs it: the header may be included by code built with any flags.) */
#if defined(__FAST_MATH__) || (defined(__FINITE_MATH_ONLY__) && __FINITE_MATH_ONLY__)
#error "@N@.c needs IEEE floating point: build it without -ffast-math / -ffinite-math-only, which remove its NaN guard and compensated sums"
#endif

@CAPDEF@#define @N@_MASK ((uint64_t)@N@_RING - 1u)
static const double @N@_ts = @TS@;
static const double @N@_max_command = @MC@;
@LIMCONST@)",
                        {{"@WHAT@", h ? " * OperatorFilter (src/filter.cpp) with retune(), in the same operation order; the retune's shapers\n"
                                        " * come from Shaper::retuned + Shaper::digitized(kSplitKeepMode) (src/shaper.cpp), written out below."
                                      : " * OperatorFilter (src/filter.cpp) without retuning, in the same operation order."},
                         {"@CAPDEF@", h ? "" : "#define @N@_CAPACITY @CAP@ /* samples: the settling test and the longest delay */\n"},
                         {"@CAP@", std::to_string(d.capacity)},
                         {"@TS@", c_real(d.sample_period)},
                         {"@MC@", c_real(d.max_command)},
                         {"@LIMCONST@", c_limit_constants(d)},
                         {"@N@", d.name}});
  if (h) {
    s += subst(R"(static const double @N@_f0 = @F0@;   /* [Hz]: the mode the shapers below were designed for */
static const double @N@_damping = @Z@;
static const double @N@_f_min = @FMIN@, @N@_f_max = @FMAX@; /* [Hz] */
static const double @N@_pi = 3.141592653589793;
)",
               {{"@F0@", c_real(d.frequency_hz)}, {"@Z@", c_real(d.damping)}, {"@FMIN@", c_real(r.frequency_min())},
                {"@FMAX@", c_real(r.frequency_max())}});
    if (r.by_cable_length)
      s += subst("static const double @N@_gravity = @G@, @N@_length_min = @LMIN@, @N@_length_max = @LMAX@;\n",
                 {{"@G@", c_real(r.gravity)}, {"@LMIN@", c_real(r.min)}, {"@LMAX@", c_real(r.max)}});
  }
  if (balanced)
    s += subst("#define @N@_JITTER_WINDOW @JW@ /* samples */\nstatic const double @N@_dip_return_fraction = @DRF@;\n",
               {{"@DRF@", c_real(d.dip_return_fraction)}, {"@JW@", std::to_string(d.jitter_window)}});
  if (!h) {
    s += tables(d, "accel", d.accel);
    if (d.dual) s += tables(d, "decel", d.decel);
  } else {
    s += "/* The continuous shapers at f0 (impulse times scale with 1 / f: Shaper::retuned). */\n";
    s += c_impulses(d, "accel", d.accel_shaper);
    if (shaped_decel) s += c_impulses(d, "decel", *d.decel_shaper);
    std::size_t nmax = d.accel_shaper.size();
    if (shaped_decel) nmax = std::max(nmax, d.decel_shaper->size());
    s += fmt::format("#define @N@_SLOTS {} /* samples a digitized shaper can occupy: 2 per impulse + 4 */\n", 2 * nmax + 4);
    s += "/* The tables at f0, digitized by the C++ library at export (DigitalShaper::from). */\n";
    s += tables(d, "accel", d.accel, false);
    if (shaped_decel) s += tables(d, "decel", d.decel, false);
  }
  // (only what is used: C warns about unused static functions)
  if (balanced || (h && d.limits.clamp))
    s += R"(
/* std::max / std::min / std::clamp as libstdc++ defines them (ties and signed zeros alike). */
static double @N@_max(double a, double b) { return a < b ? b : a; }
)";
  if (balanced)
    s += R"(static double @N@_min(double a, double b) { return b < a ? b : a; }
static double @N@_clamp(double v, double lo, double hi) { return @N@_min(@N@_max(v, lo), hi); }
)";
  if (d.dual) s += "static double @N@_sign(double v) { return v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0); }\n";
  if (h)
    s += "\n" + subst(R"(/* DigitalShaper::finish: derived quantities in tap order; 0 unless the gain is 1 within 1e-9. */
static int @N@_shaper_finish(@N@_shaper *s) {
  double gain = 0.0;
  int i;
  s->moment = s->abs_sum = 0.0;
  s->max_delay = 0;
  for (i = 0; i < s->taps; ++i) {
    gain += s->amplitude[i];
    s->moment += s->amplitude[i] * s->delay[i];
    s->abs_sum += fabs(s->amplitude[i]);
    if (s->delay[i] > s->max_delay) s->max_delay = s->delay[i];
  }
  return fabs(gain - 1.0) <= 1e-9;
}
static void @N@_shaper_load(@N@_shaper *s, const double *a, const uint32_t *d, int taps) {
  int i;
  s->taps = taps;
  for (i = 0; i < taps; ++i) {
    s->amplitude[i] = a[i];
    s->delay[i] = d[i];
  }
  (void)@N@_shaper_finish(s);
}
@IDENTITY@
/* Shaper::retuned(f0, f).digitized(Ts, Mode(f, damping), kSplitKeepMode) and DigitalShaper::from:
 * split each impulse between its two neighbouring samples, then restore sum A, sum A t and the
 * vibration vector at the mode by the minimum-norm change of the occupied samples' amplitudes.
 * 0 when the mode is too fast for Ts, the correction fails, or the result does not fit. */
static int @N@_digitize(const double *a0, const double *t0, int n, double f, @N@_shaper *out) {
  const double ts = @N@_ts, zeta = @N@_damping, factor = @N@_f0 / f;
  const double omega = 2.0 * @N@_pi * f, root = sqrt(1.0 - zeta * zeta);
  const double wd = omega * root, sigma = omega * zeta;
  int64_t key[@N@_SLOTS];
  double val[@N@_SLOTS], split[@N@_SLOTS], q[4][@N@_SLOTS], rr[4][4], wanted[4], resid[4], z[4];
  double t[@N@_SLOTS], sum = 0.0, moment = 0.0, t_ref, re = 0.0, im = 0.0, scale, worst = 0.0;
  int m = 0, i, j, c, pass, positive = 1, stays_positive = 1;
  if (!(f > 0.0) || ts > (1.0 / f) / root / 4) return 0; /* Mode::damped_period() / 4 */
  for (i = 0; i < n; ++i) t[i] = t0[i] * factor;    /* Shaper::time_scaled */
  for (i = 0; i < n; ++i) sum += a0[i];
  for (i = 0; i < n; ++i) moment += a0[i] * t[i];
  for (i = 0; i < n; ++i) {
    const double position = t[i] / ts, nearest = round(position);
    int snap, part;
    int64_t k;
    double fr;
    if (!(position <= 1e15)) return 0;
    snap = fabs(position - nearest) < 1e-9; /* exact multiples are not split */
    k = snap ? (int64_t)nearest : (int64_t)floor(position);
    fr = snap ? 0.0 : position - (double)k;
    for (part = 0; part < (fr > 0.0 ? 2 : 1); ++part) {
      const int64_t kk = k + part;
      const double add = part ? a0[i] * fr : a0[i] * (1.0 - fr);
      for (c = 0; c < m && key[c] < kk; ++c) {
      }
      if (c < m && key[c] == kk) {
        val[c] += add;
      } else {
        for (j = m; j > c; --j) key[j] = key[j - 1], val[j] = val[j - 1];
        key[c] = kk;
        val[c] = 0.0 + add;
        ++m;
      }
    }
  }
  while (m < 4) key[m] = key[m - 1] + 1, val[m] = 0.0, ++m;
  t_ref = t[n - 1]; /* Shaper::duration() */
  for (i = 0; i < n; ++i) { /* detail::vibration_vector */
    const double g = a0[i] * exp(sigma * (t[i] - t_ref));
    re += g * cos(wd * t[i]);
    im += g * sin(wd * t[i]);
  }
  wanted[0] = sum, wanted[1] = moment, wanted[2] = re, wanted[3] = im;
  for (c = 0; c < m; ++c) {
    const double tk = (double)key[c] * ts, g = exp(sigma * (tk - t_ref));
    q[0][c] = 1.0, q[1][c] = tk, q[2][c] = g * cos(wd * tk), q[3][c] = g * sin(wd * tk);
  }
  for (i = 0; i < 4; ++i) {
    resid[i] = wanted[i];
    for (c = 0; c < m; ++c) resid[i] -= q[i][c] * val[c];
  }
  for (c = 0; c < m; ++c) split[c] = val[c];
  /* Rows R = Rg^T Q^T (Gram-Schmidt, twice for orthogonality); min-norm delta = Q z, Rg^T z = resid. */
  for (i = 0; i < 4; ++i) {
    double norm0 = 0.0, norm = 0.0;
    for (c = 0; c < m; ++c) norm0 += q[i][c] * q[i][c];
    for (j = 0; j < 4; ++j) rr[j][i] = 0.0;
    for (pass = 0; pass < 2; ++pass)
      for (j = 0; j < i; ++j) {
        double dot = 0.0;
        for (c = 0; c < m; ++c) dot += q[j][c] * q[i][c];
        for (c = 0; c < m; ++c) q[i][c] -= dot * q[j][c];
        rr[j][i] += dot;
      }
    for (c = 0; c < m; ++c) norm += q[i][c] * q[i][c];
    norm = sqrt(norm);
    if (!(norm > 1e-13 * sqrt(norm0))) return 0; /* rank deficient */
    rr[i][i] = norm;
    for (c = 0; c < m; ++c) q[i][c] /= norm;
  }
  for (i = 0; i < 4; ++i) {
    z[i] = resid[i];
    for (j = 0; j < i; ++j) z[i] -= rr[j][i] * z[j];
    z[i] /= rr[i][i];
  }
  for (c = 0; c < m; ++c)
    for (i = 0; i < 4; ++i) val[c] += z[i] * q[i][c];
  /* The constraints after the correction (the C++ check, 1e-9 x (1 + |sum A t|)). */
  scale = 1.0 + fabs(moment);
  for (i = 0; i < 4; ++i) {
    double left = wanted[i];
    for (c = 0; c < m; ++c) {
      const double tk = (double)key[c] * ts, g = exp(sigma * (tk - t_ref));
      const double row = i == 0 ? 1.0 : i == 1 ? tk : i == 2 ? g * cos(wd * tk) : g * sin(wd * tk);
      left -= row * val[c];
    }
    if (fabs(left) > worst) worst = fabs(left);
  }
  if (!(worst <= 1e-9 * scale)) return 0;
  /* A positive shaper stays positive, else the plain split (Shaper::digitized). */
  for (i = 0; i < n; ++i)
    if (!(a0[i] >= 0.0)) positive = 0;
  for (c = 0; c < m; ++c)
    if (!(val[c] >= 0.0)) stays_positive = 0;
  if (positive && !stays_positive)
    for (c = 0; c < m; ++c) val[c] = split[c];
  out->taps = 0;
  for (c = 0; c < m; ++c) {
    if (!(key[c] == 0 || val[c] != 0.0)) continue;
    if (out->taps == @N@_MAX_TAPS || key[c] > (int64_t)@N@_CAPACITY) return 0;
    out->amplitude[out->taps] = val[c];
    out->delay[out->taps] = (uint32_t)key[c];
    ++out->taps;
  }
  return @N@_shaper_finish(out);
}
)", {{"@IDENTITY@", shaped_decel ? "" : R"(static void @N@_shaper_identity(@N@_shaper *s) {
  static const double one = 1.0;
  static const uint32_t zero = 0u;
  @N@_shaper_load(s, &one, &zero, 1);
}
)"}});
  s += R"(
static double @N@_u_at(const @N@_pipeline *p, int64_t i) {
  return i < p->anchor_index ? p->anchor_level : p->u[(uint64_t)i & @N@_MASK];
}
static double @N@_p_at(const @N@_pipeline *p, int64_t i) {
  return i < p->anchor_index ? (double)(i - p->anchor_index + 1) * p->anchor_level : p->p[(uint64_t)i & @N@_MASK];
}
)";
  s += h ? "\n" + std::string(R"(/* A pipeline's shapers as they will be for the next change (OperatorFilter::View). */
typedef struct @N@_view {
  const @N@_shaper *active, *retiring;
  int switching;
  int64_t switch_index;
  double u_at_switch, p_at_switch;
} @N@_view;
static @N@_view @N@_view_of(const @N@_pipeline *p) {
  @N@_view v;
  v.active = &p->active, v.retiring = &p->retiring, v.switching = p->switching;
  v.switch_index = p->switch_index, v.u_at_switch = p->u_at_switch, v.p_at_switch = p->p_at_switch;
  return v;
}
/* The pipeline as it will be when a retune starts at the next step (next_view). */
static @N@_view @N@_next_view(const @N@_pipeline *p, const @N@_shaper *next, int64_t k) {
  @N@_view v;
  v.active = next, v.retiring = &p->active, v.switching = 1;
  v.switch_index = k, v.u_at_switch = p->level, v.p_at_switch = @N@_p_at(p, k);
  return v;
}

/* y_p[k]; with a switch in flight, changes up to the switch finish through the retiring shaper. */
static double @N@_shaped(const @N@_pipeline *p, int64_t k) {
  double y = 0.0;
  int j;
  const @N@_shaper *a = &p->active, *r = &p->retiring;
  if (!p->switching) {
    for (j = 0; j < a->taps; ++j) y += a->amplitude[j] * @N@_u_at(p, k - (int64_t)a->delay[j]);
    return y;
  }
  for (j = 0; j < r->taps; ++j) {
    const int64_t i = k - (int64_t)r->delay[j];
    y += r->amplitude[j] * (i >= p->switch_index ? p->u_at_switch : @N@_u_at(p, i));
  }
  for (j = 0; j < a->taps; ++j) {
    const int64_t i = k - (int64_t)a->delay[j];
    if (i >= p->switch_index) y += a->amplitude[j] * (@N@_u_at(p, i) - p->u_at_switch);
  }
  return y;
}
/* sum of U[min(i, ks)] over i in (k - d, k] */
static double @N@_frozen_window(const @N@_pipeline *p, const @N@_view *v, int64_t k, uint32_t d) {
  const int64_t lo = k + 1 - (int64_t)d;
  if (lo > v->switch_index) return d * v->u_at_switch;
  return (v->p_at_switch - @N@_p_at(p, lo - 1)) + (double)(k - v->switch_index) * v->u_at_switch;
}
/* sum_{m > k} (y_p[m] - final) when U stays at `final` after k (prefix-sum windows). */
static double @N@_future_sum(const @N@_pipeline *p, const @N@_view *v, int64_t k, double final_level) {
  const double pk = @N@_p_at(p, k);
  double s = 0.0;
  int j;
  const @N@_shaper *a = v->active, *r = v->retiring;
  if (!v->switching) {
    for (j = 0; j < a->taps; ++j) s += a->amplitude[j] * (pk - @N@_p_at(p, k - (int64_t)a->delay[j]));
    return s - a->moment * final_level;
  }
  for (j = 0; j < r->taps; ++j) {
    const uint32_t d = r->delay[j];
    s += r->amplitude[j] * (@N@_frozen_window(p, v, k, d) - d * v->u_at_switch);
  }
  for (j = 0; j < a->taps; ++j) {
    const uint32_t d = a->delay[j];
    const double window = (pk - @N@_p_at(p, k - (int64_t)d)) - @N@_frozen_window(p, v, k, d);
    s += a->amplitude[j] * (window - d * (final_level - v->u_at_switch));
  }
  return s;
}
static int64_t @N@_reach(const @N@_pipeline *p) {
  return (int64_t)(p->retiring.max_delay > p->active.max_delay ? p->retiring.max_delay : p->active.max_delay);
}
static int @N@_switch_starts_next(const @N@_state *s) {
  if (!s->pending) return 0;
  if (s->accel.switching && s->k - s->accel.switch_index <= @N@_reach(&s->accel)) return 0;
  if (s->decel.switching && s->k - s->decel.switch_index <= @N@_reach(&s->decel)) return 0;
  return 1;
}
static void @N@_start_switch(@N@_pipeline *p, const @N@_shaper *next, int64_t k) {
  p->retiring = p->active;
  p->active = *next;
  p->switching = 1;
  p->switch_index = k;
  p->u_at_switch = p->level;
  p->p_at_switch = @N@_p_at(p, k);
}
)")
         : std::string(R"(/* y_p[k] = sum_j A_j U[k - d_j] */
static double @N@_shaped(const @N@_pipeline *p, const double *a, const uint32_t *d, int taps, int64_t k) {
  double y = 0.0;
  int j;
  for (j = 0; j < taps; ++j) y += a[j] * @N@_u_at(p, k - (int64_t)d[j]);
  return y;
}
/* sum_{m > k} (y_p[m] - final) when U stays at `final` after k (prefix-sum windows). */
static double @N@_future_sum(const @N@_pipeline *p, const double *a, const uint32_t *d, int taps, double moment,
                             int64_t k, double final_level) {
  const double pk = @N@_p_at(p, k);
  double s = 0.0;
  int j;
  for (j = 0; j < taps; ++j) s += a[j] * (pk - @N@_p_at(p, k - (int64_t)d[j]));
  return s - moment * final_level;
}
)");
  s += R"(static void @N@_pipeline_reset(@N@_pipeline *p) {
  int i;
)";
  if (h) s += "  p->switching = 0;\n  p->switch_index = 0;\n  p->u_at_switch = p->p_at_switch = 0.0;\n";
  s += R"(  p->level = 0.0;
  p->anchor_index = 0;
  p->anchor_level = 0.0;
  for (i = 0; i < @N@_RING; ++i) p->u[i] = p->p[i] = 0.0;
}
static void @N@_pipeline_write(@N@_pipeline *p, int64_t k) {
  const uint64_t slot = (uint64_t)k & @N@_MASK;
  p->u[slot] = p->level;
  p->p[slot] = @N@_p_at(p, k - 1) + p->level;
}
)";
  if (balanced) s += "\n" + std::string(h ? R"(/* Balanced policy (filter_config.hpp ChangePolicy::kBalanced; src/filter.cpp owed_back). */
static double @N@_owed_back(const @N@_state *st, double s) {
  const int next = @N@_switch_starts_next(st);
  const @N@_view va = next ? @N@_next_view(&st->accel, &st->pending_accel, st->k) : @N@_view_of(&st->accel);
  const @N@_shaper *decel = next ? &st->pending_decel : &st->decel.active;
  const double dm = va.active->moment - decel->moment;
  if (!(dm > 0.0)) return 0.0;
  return -s * @N@_future_sum(&st->accel, &va, st->k, st->accel.level) / dm;
}
)" : R"(/* Balanced policy (filter_config.hpp ChangePolicy::kBalanced; src/filter.cpp owed_back). */
static double @N@_owed_back(const @N@_state *st, double s) {
  const double dm = @N@_accel_moment - @N@_decel_moment;
  if (!(dm > 0.0)) return 0.0;
  return -s * @N@_future_sum(&st->accel, @N@_accel_amplitude, @N@_accel_delay, @N@_ACCEL_TAPS, @N@_accel_moment,
                              st->k, st->accel.level) / dm;
}
)") + kSplitBalanced;
  // NAME_init
  s += "\nvoid @N@_init(@N@_state *s) {\n  @N@_pipeline_reset(&s->accel);\n";
  if (h) {
    s += subst(R"(  @N@_pipeline_reset(&s->decel);
  @N@_shaper_load(&s->accel.active, @N@_accel_amplitude, @N@_accel_delay, @N@_ACCEL_TAPS);
  @DECEL_INIT@
  s->accel.retiring = s->accel.active;
  s->decel.retiring = s->decel.active;
  s->pending_accel = s->accel.active;
  s->pending_decel = s->decel.active;
  s->pending = s->busy = 0;
  s->frequency = @N@_f0;
)",
               {{"@DECEL_INIT@", shaped_decel ? "@N@_shaper_load(&s->decel.active, @N@_decel_amplitude, @N@_decel_delay, @N@_DECEL_TAPS);"
                                              : "@N@_shaper_identity(&s->decel.active);"}});
  } else if (d.dual) {
    s += "  @N@_pipeline_reset(&s->decel);\n";
  }
  s += R"(  s->k = -1;
  s->steady = 0;
  s->last_command = s->last_output = s->position = s->position_comp = s->peak = s->excess = s->zero_sign = 0.0;
  s->zero_since = 0;
  s->last_clamp = -((int64_t)1 << 62);
  s->prediction_status = 0u;
  s->status = @N@_STATUS_OK;
}
)";
  s += c_step(d);
  // NAME_predicted_stop (stop_from), and with hoisting NAME_frequency and the retune entry points.
  std::string stop_dual;
  if (d.dual) {
    stop_dual = h ? "  future += @N@_future_sum(&s->decel, &vd, s->k, s->decel.level);\n  {\n"
                  : "  future += @N@_future_sum(&s->decel, @N@_decel_amplitude, @N@_decel_delay, @N@_DECEL_TAPS, @N@_decel_moment,\n"
                    "                          s->k, s->decel.level);\n  {\n";
    if (!balanced)
      stop_dual += "    const double back = 0.0;\n";
    else if (h)
      stop_dual += "    double back = 0.0;\n    if (command != 0.0) {\n"
                   "      const double dm = va.active->moment - vd.active->moment;\n"
                   "      const double owed = dm > 0.0 ? -@N@_sign(command) * accel_future / dm : 0.0;\n"
                   "      back = @N@_clamp(@N@_max(s->excess, owed), 0.0, fabs(command));\n    }\n";
    else
      stop_dual += "    const double back = command != 0.0\n"
                   "        ? @N@_clamp(@N@_max(s->excess, @N@_owed_back(s, @N@_sign(command))), 0.0, fabs(command))\n"
                   "        : 0.0;\n";
    stop_dual += "    to_accel = -@N@_sign(command) * back;\n    to_decel = -command - to_accel;\n  }\n";
  }
  if (h) {
    s += "\ndouble @N@_frequency(const @N@_state *s) { return s->frequency; }\n\n";
    s += R"(/* src/filter.cpp stop_from(): release now, counting a retune that starts at the next step. */
double @N@_predicted_stop(const @N@_state *s) {
  const double command = s->last_command;
  const int next = @N@_switch_starts_next(s);
  const @N@_view va = next ? @N@_next_view(&s->accel, &s->pending_accel, s->k) : @N@_view_of(&s->accel);
  const @N@_view vd = next ? @N@_next_view(&s->decel, &s->pending_decel, s->k) : @N@_view_of(&s->decel);
  const double accel_future = @N@_future_sum(&s->accel, &va, s->k, s->accel.level);
  double future = accel_future;
  double to_accel = -command, to_decel = 0.0;
@STOP_DUAL@  future -= va.active->moment * to_accel + @STOP_DECEL_TERM@;
@STOP_ESTOP@  (void)to_decel;
  (void)vd;
  return s->position + s->position_comp + @N@_ts * future;
}

/* OperatorFilter::prepare + retune: digitize for f, check (valid_for), hand over (latest wins). */
uint32_t @N@_set_frequency(@N@_state *s, double frequency_hz) {
  @N@_shaper a, d;
  if (!(frequency_hz >= @N@_f_min && frequency_hz <= @N@_f_max)) return @N@_STATUS_RETUNE_REJECTED;
  if (!@N@_digitize(@N@_accel_a0, @N@_accel_t0, @N@_ACCEL_IMPULSES, frequency_hz, &a)) return @N@_STATUS_RETUNE_REJECTED;
@DIGITIZE_DECEL@  s->pending_accel = a;
  s->pending_decel = d;
  s->pending = 1;
  s->frequency = frequency_hz;
  return s->busy ? @N@_STATUS_RETUNE_PENDING : @N@_STATUS_OK;
}
)";
    if (r.by_cable_length) s += "\n" + std::string(R"(/* Mode::from_cable_length: small-angle pendulum, w_n = sqrt(g / L). */
uint32_t @N@_set_cable_length(@N@_state *s, double length_m) {
  if (!(length_m >= @N@_length_min && length_m <= @N@_length_max)) return @N@_STATUS_RETUNE_REJECTED;
  return @N@_set_frequency(s, sqrt(@N@_gravity / length_m) / (2.0 * @N@_pi));
}
)");
  } else {
    s += "\n" + std::string(R"(double @N@_predicted_stop(const @N@_state *s) {
  const double command = s->last_command;
  double future = @N@_future_sum(&s->accel, @N@_accel_amplitude, @N@_accel_delay, @N@_ACCEL_TAPS, @N@_accel_moment,
                                 s->k, s->accel.level);
  double to_accel = -command, to_decel = 0.0;
@STOP_DUAL@  future -= @N@_accel_moment * to_accel + @STOP_DECEL_TERM@;
@STOP_ESTOP@  (void)to_decel;
  return s->position + s->position_comp + @N@_ts * future;
}
)");
  }
  s = subst(s, {{"@STOP_DUAL@", stop_dual},
                {"@STOP_ESTOP@", d.estop ? "  if (command != 0.0) future = 0.0; /* E-stop: a release stops at once */\n" : ""},
                {"@STOP_DECEL_TERM@", !d.dual ? "0.0" : h ? "vd.active->moment * to_decel" : "@N@_decel_moment * to_decel"},
                {"@DIGITIZE_DECEL@",
                 shaped_decel ? "  if (!@N@_digitize(@N@_decel_a0, @N@_decel_t0, @N@_DECEL_IMPULSES, frequency_hz, &d)) "
                                "return @N@_STATUS_RETUNE_REJECTED;\n"
                              : "  @N@_shaper_identity(&d);\n"}});
  return subst(s, {{"@N@", d.name}});
}

std::string print_c_bench(const FilterDescription& d) {
  const TestBench& b = d.bench;
  std::string segs, ks, vs, xs, ss;
  for (const auto& g : b.segments)
    segs += fmt::format("    {{{}, {}, {}}},\n", c_real(g.level), g.samples, g.jitter ? 1 : 0);
  for (std::size_t i = 0; i < b.check_sample.size(); ++i) {
    const char* sep = i ? ", " : "";
    ks += fmt::format("{}{}", sep, b.check_sample[i]);
    vs += sep;
    vs += c_real(b.velocity[i]);
    xs += sep;
    xs += c_real(b.position[i]);
    ss += sep;
    ss += c_real(b.predicted_stop[i]);
  }
  std::string retunes, rvar, rcall;
  if (!b.retunes.empty()) {
    std::string rs, rv;
    for (std::size_t i = 0; i < b.retunes.size(); ++i) {
      rs += fmt::format("{}{}", i ? ", " : "", b.retunes[i].sample);
      if (i) rv += ", ";
      rv += c_real(b.retunes[i].value);
    }
    const std::string n = std::to_string(b.retunes.size());
    retunes = "/* Hoisting: before these samples the bench retunes (" +
              std::string(d.hoist.by_cable_length ? "cable length [m]" : "frequency [Hz]") + "). */\n" +
              "static const long retune_sample[" + n + "] = {" + rs + "};\nstatic const double retune_value[" + n +
              "] = {" + rv + "};\n";
    rvar = ", r = 0";
    rcall = fmt::format("      while (r < {} && retune_sample[r] == k) {}(&s, retune_value[r++]);\n", n,
                        d.name + (d.hoist.by_cable_length ? "_set_cable_length" : "_set_frequency"));
  }
  return subst(R"(/* @N@_test.c - generated by `inshape export --format c`: the test bench of @N@.c. Runs a
 * realistic operator trace (joystick steps, hold with jitter, stop, reverse, jog) and compares the
 * output with inshape's C++ OperatorFilter at @NC@ checkpoints (relative to max(1, |x|), 1e-9).
 * Build and run: cc -std=c99 -O2 @N@.c @N@_test.c -lm -o @N@_test && ./@N@_test */
#include <math.h>
#include <stdio.h>

#include "@N@.h"

struct segment {
  double level;
  long samples;
  int jitter; /* + 0.01 when k % 7 == 3, - 0.01 when k % 11 == 5 */
};
static const struct segment segments[] = {
@SEGS@};
static const long check_sample[@NC@] = {@KS@};
static const double check_velocity[@NC@] = {@VS@};
static const double check_position[@NC@] = {@XS@};
static const double check_stop[@NC@] = {@SS@};
@RETUNES@
static int differs(double got, double want) { return !(fabs(got - want) <= 1e-9 * (fabs(want) > 1.0 ? fabs(want) : 1.0)); }

int main(void) {
  static @N@_state s;
  long k = 0, failures = 0;
  size_t seg, c = 0@RVAR@;
  @N@_init(&s);
  for (seg = 0; seg < sizeof segments / sizeof segments[0]; ++seg) {
    long i;
    for (i = 0; i < segments[seg].samples; ++i, ++k) {
      double u = segments[seg].level, v;
      if (segments[seg].jitter) {
        if (k % 7 == 3) u += 0.01;
        if (k % 11 == 5) u -= 0.01;
      }
@RCALL@      v = @N@_step(&s, u);
      if (c < @NC@ && check_sample[c] == k) {
        if (differs(v, check_velocity[c]) || differs(@N@_position(&s), check_position[c]) ||
            differs(@N@_predicted_stop(&s), check_stop[c])) {
          if (failures < 10)
            printf("sample %ld: velocity %.17g (expected %.17g), position %.17g (%.17g), predicted stop %.17g (%.17g)\n",
                   k, v, check_velocity[c], @N@_position(&s), check_position[c], @N@_predicted_stop(&s), check_stop[c]);
          ++failures;
        }
        ++c;
      }
    }
  }
  if (c != @NC@) {
    printf("@N@_test: only %lu of @NC@ checkpoints reached\n", (unsigned long)c);
    return 1;
  }
  printf("@N@_test: %ld samples, %lu checkpoints, %ld mismatches\n", k, (unsigned long)c, failures);
  return failures ? 1 : 0;
}
)",
               {{"@RETUNES@", retunes}, {"@RVAR@", rvar}, {"@RCALL@", rcall}, {"@SEGS@", segs}, {"@KS@", ks}, {"@VS@", vs}, {"@XS@", xs}, {"@SS@", ss},
                {"@NC@", std::to_string(b.check_sample.size())}, {"@N@", d.name}});
}

}  // namespace inshape::detail
