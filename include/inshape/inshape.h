/* inshape/inshape.h - the C API (C99): the real-time operator filter and a few shaper tools for C
 * programs and other languages' FFI (ctypes, cffi, Rust, Go, ...).
 *
 * Conventions
 *  - Opaque handles; every object made by inshape_*_create is freed by its inshape_*_destroy.
 *  - Functions that can fail return an inshape_error code (INSHAPE_OK = 0); the message of the last
 *    failure on the calling thread is inshape_last_error(). No C++ exception crosses this boundary.
 *  - The real-time calls (inshape_filter_update*, inshape_filter_predicted_stop, ..._reset) never
 *    fail and never allocate; they report problems as INSHAPE_STATUS_* bit flags, the same bits as
 *    the C++ inshape::Status (status.hpp).
 *  - Shapers are given as impulse arrays: amplitudes[i] at times[i] seconds, t_0 = 0, times
 *    non-decreasing, amplitudes summing to 1. inshape_design_named() fills such arrays for a named
 *    design (zv, zvd, ei, zv-zo, si-zo, ...).
 *  - Threading: as the C++ OperatorFilter (filter.hpp): one control thread updates; retune may be
 *    called from one other thread at the same time.
 *  - Floating point: the library must be built with IEEE semantics (no -ffast-math): the filter's
 *    NaN guard (isfinite) and compensated position sum would be optimised away; src/core/filter.cpp
 *    refuses such a build with #error. Code calling this API may use any flags.
 */
#ifndef INSHAPE_INSHAPE_H
#define INSHAPE_INSHAPE_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Error codes of the functions that can fail. */
typedef enum inshape_error {
  INSHAPE_OK = 0,
  INSHAPE_ERROR_INVALID_ARGUMENT = 1, /* bad input; the message names it and the allowed range */
  INSHAPE_ERROR_DESIGN_FAILED = 2,    /* a valid request that could not be met */
  INSHAPE_ERROR_BUFFER_TOO_SMALL = 3, /* an output array is too short; *count says how long */
  INSHAPE_ERROR_INTERNAL = 4          /* anything else (out of memory, ...) */
} inshape_error;

/* The message of the last failed call on this thread ("" if none). Valid until the next call. */
const char *inshape_last_error(void);

/* Status bits of the real-time calls (inshape::Status). */
#define INSHAPE_STATUS_OK 0u
#define INSHAPE_STATUS_VELOCITY_LIMIT (1u << 0)
#define INSHAPE_STATUS_ACCELERATION_LIMIT (1u << 1)
#define INSHAPE_STATUS_INVALID_COMMAND (1u << 2)    /* NaN/inf command: the previous one is held */
#define INSHAPE_STATUS_RETUNE_PENDING (1u << 3)
#define INSHAPE_STATUS_RETUNE_REJECTED (1u << 4)
#define INSHAPE_STATUS_SIZE_MISMATCH (1u << 5)
#define INSHAPE_STATUS_COMMAND_OUT_OF_RANGE (1u << 6) /* |command| > max_command: previous held */
#define INSHAPE_STATUS_PREDICTION_ESTIMATE (1u << 7)
/* The maneuver guard's last resort held the output at its bound (docs/operator-input.md); the hold
   is shaped (the difference goes through the acceleration shaper), so it leaves no sway of its own. */
#define INSHAPE_STATUS_DIRECTION_HELD (1u << 8)

/* How a dual-mode filter splits a change between its shapers (filter_config.hpp ChangePolicy). */
typedef enum inshape_policy {
  INSHAPE_POLICY_BALANCED = 0, /* the default: safe on jittery, quantized and short commands */
  INSHAPE_POLICY_PAPER = 1     /* seed Section IV-A literally */
} inshape_policy;

/* A shaper as impulse arrays (not owned). count = 0 means "none". */
typedef struct inshape_impulses {
  const double *amplitudes;
  const double *times; /* [s] */
  size_t count;
} inshape_impulses;

typedef struct inshape_filter_config {
  double sample_period;        /* Ts [s] */
  double frequency_hz;         /* the design mode, for digitizing the shapers */
  double damping;              /* 0 <= zeta < 1 */
  inshape_impulses accel;      /* required */
  inshape_impulses decel;      /* dual mode when count > 0 */
  int estop;                   /* nonzero: dual mode with an unshaped deceleration (no decel) */
  inshape_policy policy;
  double jitter_window_s;      /* kBalanced jitter window [s] */
  double dip_return_fraction;  /* kBalanced, 0..1 */
  double max_shaper_duration_s;/* capacity for retuning; 0: the given shapers' duration */
  double max_command;          /* |command| above this is rejected; 0: max_velocity if finite, else 1e12 */
  double max_velocity;         /* drive limits (INFINITY: none) */
  double max_acceleration;
  int clamp;                   /* nonzero: clamp the output to the limits */
  int guard;                   /* kBalanced dual: the maneuver invariant (nonzero, the default) */
  double guard_reserve;        /* the guard's reserve on a slow-down, 0..1 */
  int predict;                 /* nonzero (the default): update fills predicted_stop */
} inshape_filter_config;

/* The C++ defaults (filter_config.hpp): Ts 1 ms, balanced policy, no limits, no shapers, and no mode:
 * frequency_hz is NAN, which inshape_filter_create refuses (a filter is never silently tuned to a
 * made-up frequency). A bad field's message names the member of this struct ("max_command: must be
 * ..."), the library's schema checking every field. */
void inshape_filter_config_init(inshape_filter_config *config);

typedef struct inshape_filter inshape_filter;

/* One sample out of the filter (inshape::FilterOutput). */
typedef struct inshape_output {
  double velocity;       /* shaped command (after clamping, if enabled) */
  double ideal_velocity; /* before clamping */
  double position;       /* integral of velocity */
  double predicted_stop; /* where the output comes to rest if the command is 0 from the next sample */
  uint32_t status;       /* INSHAPE_STATUS_* bits */
} inshape_output;

/* Builds a filter (allocates; not real time). *out is NULL on failure. */
inshape_error inshape_filter_create(const inshape_filter_config *config, inshape_filter **out);
void inshape_filter_destroy(inshape_filter *filter); /* NULL is fine */

/* One sample; returns the status bits (also in out->status). Real time. */
uint32_t inshape_filter_update(inshape_filter *filter, double command, inshape_output *out);
/* n samples; returns the union of their status bits. Real time. */
uint32_t inshape_filter_update_block(inshape_filter *filter, const double *commands, inshape_output *out,
                                     size_t n);
/* Where the output comes to rest if the command is 0 from the next sample (counting a retune handed
 * over since the last update). Control thread only. */
double inshape_filter_predicted_stop(inshape_filter *filter);
uint32_t inshape_filter_prediction_status(const inshape_filter *filter);
void inshape_filter_reset(inshape_filter *filter); /* back to rest at position 0 */
double inshape_filter_sample_period(const inshape_filter *filter);
size_t inshape_filter_capacity(const inshape_filter *filter); /* samples */

/* New shapers for changes from now on (the cable hoists): digitized here (not real time), then
 * handed over lock-free. decel: count 0 keeps the filter's kind (E-stop stays unshaped; a dual
 * filter needs a decel shaper). *status (may be NULL) gets INSHAPE_STATUS_RETUNE_PENDING or
 * _REJECTED (the shapers are longer than the capacity). */
inshape_error inshape_filter_retune(inshape_filter *filter, inshape_impulses accel, inshape_impulses decel,
                                    double frequency_hz, double damping, uint32_t *status);

/* Residual vibration V (Singer & Seering 1990, a fraction: 1 = an unshaped impulse) of the impulses
 * on a mode of frequency_hz and damping. */
inshape_error inshape_residual_vibration(inshape_impulses shaper, double frequency_hz, double damping,
                                         double *out);

/* The full shaper vocabulary for inshape_design_named (the numerical designs such as si-zo, and
 * @FILE): in the umbrella library libinshape, not in libinshape_core. Loading libinshape (dlopen,
 * ctypes) installs it; a program linked with --as-needed must call this once (it keeps the library
 * linked). Without it the core families are available (zv, zvd, ei, ..., zv-zo:fit). */
inshape_error inshape_enable_designs(void);

/* A named design at a mode: writes up to capacity impulses into amplitudes/times and the count into
 * *count (INSHAPE_ERROR_BUFFER_TOO_SMALL with *count = needed if capacity is too small; capacity 0
 * with NULL arrays asks for the count that way; NULL arrays with capacity > 0 are
 * INSHAPE_ERROR_INVALID_ARGUMENT). Names: any shaper spec of `inshape design --list` (zv, zvd, ei,
 * ..., zv-zo, si-zo, ro, ...; keys as "ei:vtol=0.02"), unshaped (the identity), and @FILE after
 * inshape_enable_designs(). */
inshape_error inshape_design_named(const char *name, double frequency_hz, double damping, double *amplitudes,
                                   double *times, size_t capacity, size_t *count);

#ifdef __cplusplus
}
#endif

#endif /* INSHAPE_INSHAPE_H */
