/* filter_state.h - the state of inshape's real-time operator filter step, written once.
 *
 * This file and the step (filter_step.h and its parts step_*.h) are THE description of the real-time step (seed Section IV-A: each
 * change of the operator's command goes through the acceleration shaper or the Zero Overtravel
 * deceleration shaper). Three programs are produced from them and nowhere else:
 *   - the native C++ OperatorFilter (src/core/filter.cpp compiles them as C++, with run-time sizes);
 *   - `inshape export --format c`: this text, printed as C99 with isf_ renamed NAME_ and the
 *     configuration as constants (src/export/print_c.cpp only adds the tables and the API shell);
 *   - `inshape export --format st`: their translation to IEC 61131-3 Structured Text, made at build
 *     time by scripts/step_to_st.py (src/export/print_st.cpp adds the declarations and the block's
 *     interface).
 * They are written in a small C subset the translator accepts (scripts/step_to_st.py states it):
 * every name a program refers to is declared here, booleans are bool, integer types are int64_t
 * (sample indices), int32_t (delays, tap counts, ring slots) and uint32_t (status bits), and every
 * conversion between an integer and a real type is one of the ISF_* macros below.
 *
 * Two real types (issue 22, `export --precision float`): isf_real for what a single-precision FPU
 * must compute fast and may round at 2^-24 (velocities, amplitudes, the rings of U and the guard's
 * future and its walk), double for what must stay exact over 1e9 samples: the position sum, the
 * prefix sums P (a window P[k] - P[k - d] late in a long cruise needs 53 bits), the levels U[k] and
 * each change's split (a level is the sum of every change: in float it random-walks away from the
 * command, in double the differences of float commands add exactly), and the predicted stop (prefix-
 * sum windows). isf_real is double natively and in the double export, which so stay bit for bit
 * what they were; the two mix by C's usual conversions (the ST translation is LREAL throughout).
 *
 * The embedding program defines before including this file:
 *   ISF_MAX_TAPS          taps a shaper slot holds;
 *   ISF_REAL              the type isf_real is (double natively; float or double in the export);
 *   ISF_RING(name)        the declaration of a ring of isf_real (a pointer natively, an array of
 *                         NAME_RING in the export);
 *   ISF_SUMS(name)        the same for a ring of doubles (the prefix sums);
 *   ISF_BLOCKS(name)      the declaration of one isf_real per block of the guard's ring (a pointer
 *                         natively, an array of NAME_GUARD_BLOCKS in the export).
 */
#ifndef ISF_FILTER_STATE_H
#define ISF_FILTER_STATE_H

typedef ISF_REAL isf_real;

/* A shaper on the sample grid (inshape::DigitalShaper): taps in any order. */
typedef struct isf_shaper {
  int32_t taps;
  isf_real amp[ISF_MAX_TAPS];
  int32_t delay[ISF_MAX_TAPS]; /* samples */
  double moment;               /* sum amp * delay [samples], in tap order */
  isf_real abs_sum;            /* sum |amp|: bound on the gain to any change (clamping prediction) */
  isf_real pmax;               /* largest partial sum in delay order (ZO shapers: > 1) */
  isf_real pmin;               /* smallest partial sum (0 before a first tap later than 0) */
  int32_t max_delay;
  /* The step response as steps: at step_delay[i] (increasing) the partial sum becomes step_sum[i]. */
  int32_t steps;
  int32_t step_delay[ISF_MAX_TAPS];
  isf_real step_sum[ISF_MAX_TAPS];
} isf_shaper;

/* One pipeline: the accumulated changes U[k] it received, shaped by its shaper. While a retune is
 * in flight (switching), changes up to switch_index finish through the retiring shaper. */
typedef struct isf_pipe {
  isf_shaper active;
  isf_shaper retiring;
  bool switching;
  int64_t switch_index;
  isf_real u_at_switch;
  double p_at_switch;
  double level;         /* U[k] */
  int64_t anchor_index; /* U[i] = anchor_level for i < anchor_index (re-anchoring when settled) */
  double anchor_level;
  ISF_RING(u);          /* ring: U */
  ISF_SUMS(p);          /* ring: prefix sums of U */
} isf_pipe;

/* The configuration, fixed when the filter is built (constants in an export). */
typedef struct isf_config {
  double ts;                   /* sample period [s] */
  bool dual;                   /* two pipelines: acceleration and deceleration shapers */
  bool estop;                  /* dual with an unshaped deceleration */
  bool balanced;               /* ChangePolicy::kBalanced (else the seed's literal rule) */
  bool guard;                  /* the maneuver invariant (balanced, dual, not E-stop) */
  isf_real max_command;        /* |command| above it is refused */
  int64_t capacity;            /* samples: the longest delay any shaper may have */
  int64_t ring_mask;           /* ring length - 1 (a power of two) */
  int32_t block;               /* guard: samples per block of its ring (a power of two; the ring is
                                  >= capacity + block + 1, so a block is cleared whole before use) */
  int32_t blocks;              /* guard: blocks in its ring (ring length / block; 1 without guard) */
  int64_t jitter_window;       /* samples */
  isf_real dip_return_fraction;
  isf_real reserve;            /* guard: a slow-down's committed future stays >= reserve x |command| */
  bool limit_velocity;         /* drive limits: check (and with clamp, clamp) */
  bool limit_acceleration;
  bool clamp;
  isf_real max_velocity;
  isf_real max_acceleration;
} isf_config;

/* The guard's walk over a change's future (isf_cursor_next): on samples [n, end] after the change
 * both shapers' partial sums are constant (pa, pd); ia / id are the next steps of each. */
typedef struct isf_cursor {
  int32_t ia;
  int32_t id;
  isf_real pa;
  isf_real pd;
  int64_t n;
  int64_t end;
} isf_cursor;

typedef struct isf_state {
  isf_pipe accel;
  isf_pipe decel;
  int64_t k;      /* sample index of the last step */
  int64_t steady; /* samples since the command last changed */
  bool settled;   /* the last output is the held command, and stays so while it holds */
  isf_real last_command;
  isf_real last_output;
  isf_real last_ideal;  /* the shaped command before the drive limits */
  double position;      /* Neumaier-compensated sum of Ts y */
  double position_comp;
  double peak;          /* balanced: the move's largest |command| */
  double excess;        /* balanced: acceleration level above what the move's peaks put there */
  isf_real zero_sign;   /* balanced: direction of the move that last reached 0 (0: none) */
  int64_t zero_since;   /* balanced: the sample it reached 0 */
  int64_t move_start;   /* balanced: the last sample before the move's first change (its lag is its own) */
  int64_t last_rise;    /* balanced: the sample before the move's last rise */
  int64_t resumed_at;   /* balanced: the sample before the move's last resume (rule 4) */
  double resume_sum;    /* balanced: the sum of the commands since then [samples x command] */
  bool move_exact;      /* balanced: rule 3's account holds: the move left rest, no reversal or retune since */
  double move_sum;      /* balanced: the sum of the commands since the move left rest [samples x command] */
  double move_accel;    /* balanced: the changes the acceleration pipeline received since then */
  isf_real fall_from;   /* guard: |command| where the current run of falls started */
  int64_t reversed_at;  /* guard: the sample of the last reversal of the command */
  isf_real last_sign;   /* guard: the sign of the last nonzero command */
  int64_t zero_at;      /* guard: the sample the command last reached 0 */
  isf_real return_bound;  /* guard: how far the output may return after the last stop */
  /* The guard's view of the future (config guard only): with the command held, the output at sample
     m in [k, k + capacity] will be fut_level + fut[m] + fut_add[b], b the block of m's slot; beyond,
     fut_level. fut_lo / fut_hi: each block's smallest and largest fut[] (without fut_add). */
  ISF_RING(fut);
  ISF_BLOCKS(fut_add);
  ISF_BLOCKS(fut_lo);
  ISF_BLOCKS(fut_hi);
  isf_cursor cur;
  isf_real fut_level;
  isf_real lb;          /* guard: lb_sign x that future output is >= lb everywhere */
  isf_real lb_sign;     /* 0: no bound known */
  isf_real guard_lo;    /* guard: the interval of the ZO share being narrowed */
  isf_real guard_hi;
  bool guard_feasible;
  double d_accel;       /* the split of the current change */
  double d_decel;
  int64_t last_clamp;   /* sample of the last clamping (drive limits or the guard's hold) */
  int64_t held_until;   /* guard: the output may be held up to this sample (an infeasible change) */
  int64_t pulsed_until; /* guard: a held sample's pulse (isf_hold_pulse) is in reach of a tap up to here */
  uint32_t prediction_status;
  uint32_t status;
  bool pending;         /* a retune waits for the switch in flight to end */
  bool busy;            /* a switch is in flight or pending */
  isf_shaper pending_accel;
  isf_shaper pending_decel;
  isf_real tuned;       /* hoisting exports: the value (of the range's kind) of the last accepted retune */
} isf_state;

#endif /* ISF_FILTER_STATE_H */
