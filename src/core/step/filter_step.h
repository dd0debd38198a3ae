/* filter_step.h - inshape's real-time operator filter step, written once (filter_state.h says how the
 * native filter, the exported C and the exported Structured Text are produced from it).
 *
 * The step is in parts, one concept each, compiled in this order (src/core/sources.cmake):
 *   filter_step.h   this introduction, the status bits, conversions, min/max/sign;
 *   step_rings.h    the pipelines' rings, the shaped output and the future sums the prediction reads;
 *   step_split.h    the split of a change between the pipelines (the change policies);
 *   step_guard.h    the maneuver guard (docs/operator-input.md, "The invariant");
 *   step_update.h   the fall bound, retuning, reset, the E-stop fall, and isf_step itself;
 *   step_predict.h  the predicted stop.
 *
 * Every sample the operator's velocity command goes in and the shaped command comes out. Each change
 * is split between the acceleration pipeline (a positive shaper: ZV, EI, ...) and, in dual mode, the
 * deceleration pipeline (a Zero Overtravel shaper: ZV-ZO, SI-ZO, seed Section III; or unshaped for an
 * E-stop). Every part goes through a shaper with zero vibration at the mode, so their sum does too;
 * with a ZO deceleration a stop travels as far as the unshaped one (seed eq 1-4).
 *
 * Discrete time: the command is a zero-order hold u[k], u[-1] = 0; pipeline p holds U_p[k], the sum
 * of the changes it received; its output is sum_j A_j U_p[k - D_j] (delays in samples); position[k] =
 * position[k-1] + Ts y[k]. The rings hold U and its prefix sums P (for the predicted stop, O(taps)).
 *
 * Real time: no allocation, no recursion, every loop bounded by the taps or the capacity, problems
 * reported in status bits (the C++ inshape::Status values).
 *
 * The C subset (scripts/step_to_st.py enforces it when it translates this file): functions are
 * static; a function's locals are declared at its top; a function returns a value only by a
 * `return` that is its last statement; calls to isf_* functions stand alone or as the whole right
 * side of an assignment (the ST printer inlines them); loops are `for (j = 0; j < n; ++j)`; if/else
 * always with braces; no ?:, no pointer arithmetic, no casts but the ISF_* conversion macros.
 */
#ifndef ISF_FILTER_STEP_H
#define ISF_FILTER_STEP_H

#define ISF_STATUS_VELOCITY_LIMIT 1u
#define ISF_STATUS_ACCELERATION_LIMIT 2u
#define ISF_STATUS_INVALID_COMMAND 4u
#define ISF_STATUS_RETUNE_PENDING 8u
#define ISF_STATUS_COMMAND_OUT_OF_RANGE 64u
#define ISF_STATUS_PREDICTION_ESTIMATE 128u
#define ISF_STATUS_DIRECTION_HELD 256u

/* Conversions (ST: LINT_TO_LREAL, DINT_TO_LINT, DINT_TO_LREAL, the ring slot as a DINT). */
#define ISF_F(i) ((double)(i))
#define ISF_L(i) ((int64_t)(i))
#define ISF_D(i) ((double)(i))
#define ISF_SLOT(c, i) ((int32_t)((i) & (c)->ring_mask))
/* A sample index long before any (2^40 samples: 35 years at 1 ms). */
#define ISF_NEVER (-1099511627776)
/* Rounding slacks, relative to a speed, sized for isf_real's rounding (these are double's, 2^-53;
 * a float export, 2^-24, defines wider ones before this file): the guard's own (isf_guard), the
 * output's sum against the guard's sum of the same taps (isf_step), the drive limits' (isf_step),
 * and the acceleration limit's rounding of the change y - last_output, relative to the velocities
 * (0 in double, where the relative slack covers it; in float it is 100x max_acceleration x Ts at 1 ms). */
#ifndef ISF_SLACK_GUARD
#define ISF_SLACK_GUARD 1e-12
#define ISF_SLACK_OUTPUT 1e-9
#define ISF_SLACK_LIMIT 1e-12
#define ISF_SLACK_ULPS 0.0
#endif
/* The centre of a pipeline's shaped sum (isf_shaped): 0 in double, the literal sum_j A_j U[k - D_j];
 * a float export centres it on the level, level + sum_j A_j (U[k - D_j] - level), equal since
 * sum_j A_j = 1 (seed eq 1-4's unity gain): its rounding then scales with the changes in flight, not
 * with the speed, and a pipeline at rest outputs its level exactly (the output is exactly 0 at rest
 * without waiting for the re-anchoring, which a retune's switch can hold off). */
#ifndef ISF_CENTER
#define ISF_CENTER(level) 0.0
#endif

/* std::max, std::min, std::clamp as libstdc++ defines them (ST: MAX, MIN, LIMIT). */
static isf_real isf_max(isf_real a, isf_real b) {
  isf_real r = a;
  if (a < b) {
    r = b;
  }
  return r;
}
static isf_real isf_min(isf_real a, isf_real b) {
  isf_real r = a;
  if (b < a) {
    r = b;
  }
  return r;
}
static isf_real isf_clamp(isf_real v, isf_real lo, isf_real hi) {
  isf_real r = v;
  if (v < lo) {
    r = lo;
  } else if (hi < v) {
    r = hi;
  }
  return r;
}
static int64_t isf_max_i(int64_t a, int64_t b) {
  int64_t r = a;
  if (a < b) {
    r = b;
  }
  return r;
}
static int64_t isf_min_i(int64_t a, int64_t b) {
  int64_t r = a;
  if (b < a) {
    r = b;
  }
  return r;
}

static isf_real isf_sign(isf_real v) {
  isf_real r = 0.0;
  if (v > 0.0) {
    r = 1.0;
  } else if (v < 0.0) {
    r = -1.0;
  }
  return r;
}

#endif /* ISF_FILTER_STEP_H */
