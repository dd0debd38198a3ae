/* tests/mcu/costs.c - the per-iteration instruction costs of the real-time step's loops on a Cortex-M
 * (scripts/mcu-check --costs). They are the constants of the exported header's cost model
 * (src/export/cost_model.cpp): a bound on each entry point's instructions is a fixed part plus, per
 * loop of the step, its worst-case iteration count (from the configuration) times its cost here.
 *
 * The step is compiled here from its own text (src/core/step/ *.h, the text NAME.c carries byte for
 * byte) with a run-time configuration behind a volatile pointer, so nothing is folded into a
 * constant (an export folds its configuration: its loops cost at most this). Each loop is timed
 * on random data at two iteration counts; its cost is the largest (t(n) - t(0)) / n over several
 * data sets (soft-float double on the M4F takes data-dependent paths: random operands of mixed
 * sign and exponent). The fixed parts (everything outside the loops) are the worst calls of long
 * random traces on a minimal configuration (1-tap shapers, a ring of 8: the loops there are a few
 * iterations, counted in the fixed part as well: conservative), over the configuration kinds (guard,
 * E-stop, paper policy, single pipeline, drive limits with clamping) and with retunes in flight.
 * Stack: the deepest of those calls, by painting (as tests/mcu/harness.c).
 *
 * Timing and painting as tests/mcu/harness.c (CMSDK timer of the mps2 boards under QEMU -icount,
 * calibrated by a loop of known length). Output: lines "cost: NAME=VALUE".
 */
#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#define ISF_MAX_TAPS 32
#define RING 4096
/* The step's real type (filter_state.h): double, or -DCOSTS_REAL=float for the float export's row. */
#ifndef COSTS_REAL
#define COSTS_REAL double
#endif
#define ISF_REAL COSTS_REAL
#define ISF_RING(name) COSTS_REAL name[RING]
#define ISF_SUMS(name) double name[RING]
#define ISF_BLOCKS(name) COSTS_REAL name[RING]
#include "filter_state.h"
#include "filter_step.h"
#include "step_rings.h"
#include "step_split.h"
#include "step_guard.h"
#include "step_update.h"
#include "step_predict.h"

/* ---- timing (tests/mcu/harness.c) ---- */
#define WINDOW 2048u
#include "qemu_timing.h"
static uint32_t last_stack;
#define TIMED(out, call)                       \
  do {                                         \
    uint32_t *top_, ta_, tb_;                  \
    __asm volatile("mov %0, sp" : "=r"(top_)); \
    paint(top_ - WINDOW, top_);                \
    ta_ = TIMER_VALUE;                         \
    call;                                      \
    tb_ = TIMER_VALUE;                         \
    last_stack = depth(top_);                  \
    out = insns(ta_ - tb_);                    \
  } while (0)

/* ---- random data ---- */
static uint32_t lcg = 2463534242u;
static uint32_t rnd(void) {
  lcg = lcg * 1664525u + 1013904223u;
  return lcg >> 8;
}
/* Mixed signs and exponents (2^-20 .. 2^4): soft-float alignment shifts of every size. */
static double rnd_real(void) {
  double m = 1.0 + (double)(rnd() & 0xffffu) / 65536.0;
  int e = (int)(rnd() % 25u) - 20;
  return ((rnd() & 1u) ? -1.0 : 1.0) * ldexp(m, e);
}

static isf_state S;
static isf_config C;
static isf_config *volatile cfg_ptr = &C;
static isf_state *volatile state_ptr = &S;
#define CFG ((const isf_config *)cfg_ptr)
#define ST (state_ptr)
static volatile double sink;

static void config(int64_t capacity, int64_t ring, int32_t block) {
  memset(&C, 0, sizeof C);
  C.ts = 0.01;
  C.dual = true;
  C.balanced = true;
  C.guard = true;
  C.max_command = 1e12;
  C.capacity = capacity;
  C.ring_mask = ring - 1;
  C.block = block;
  C.blocks = (int32_t)(ring / block);
  C.jitter_window = 5;
  C.dip_return_fraction = 0.5;
  C.reserve = 0.05;
}

static void random_shaper(isf_shaper *h, int32_t taps, int32_t steps, int32_t reach) {
  int32_t j;
  h->taps = taps;
  for (j = 0; j < ISF_MAX_TAPS; ++j) {
    h->amp[j] = rnd_real();
    h->delay[j] = (int32_t)(rnd() % (uint32_t)(reach + 1));
    h->step_delay[j] = j + 1; /* increasing; overwritten where the layout matters */
    h->step_sum[j] = rnd_real();
  }
  h->moment = rnd_real();
  h->abs_sum = 1.5;
  h->pmax = 1.2;
  h->pmin = -0.1;
  h->max_delay = reach;
  h->steps = steps;
}

static void random_pipe(isf_pipe *p) {
  int32_t i;
  for (i = 0; i < RING; ++i) {
    p->u[i] = rnd_real();
    p->p[i] = rnd_real();
  }
  p->anchor_index = ISF_NEVER; /* every read from the ring */
  p->anchor_level = rnd_real();
  p->level = rnd_real();
  p->u_at_switch = rnd_real();
  p->p_at_switch = rnd_real();
  p->switching = false;
}

static void random_state(void) {
  int32_t i;
  random_pipe(&S.accel);
  random_pipe(&S.decel);
  for (i = 0; i < RING; ++i) {
    S.fut[i] = rnd_real();
    S.fut_add[i] = rnd_real();
    S.fut_lo[i] = rnd_real();
    S.fut_hi[i] = rnd_real();
  }
  S.k = 100000 + (int64_t)(rnd() % 4096u);
}

/* The largest (t(n) - t(0)) / n over `trials` data sets of the loop `body` run with n iterations:
 * `set(n)` prepares it, then `body` is timed. */
#define TRIALS 12
static double worst_slope;
#define SLOPE(label, n, set, body)                                            \
  do {                                                                        \
    int tr_;                                                                  \
    double w_ = 0.0;                                                          \
    for (tr_ = 0; tr_ < TRIALS; ++tr_) {                                      \
      uint32_t t0_, tn_, seed_;                                               \
      random_state();                                                         \
      seed_ = lcg;                                                            \
      set(0);                                                                 \
      TIMED(t0_, body);                                                       \
      lcg = seed_;                                                            \
      set(n);                                                                 \
      TIMED(tn_, body);                                                       \
      if (tn_ > t0_ && (double)(tn_ - t0_) / (double)(n) > w_)                \
        w_ = (double)(tn_ - t0_) / (double)(n);                               \
    }                                                                         \
    printf("cost: loop %s=%.2f\n", label, w_);                                \
    if (w_ > worst_slope) worst_slope = w_;                                   \
  } while (0)

/* ---- tap loops: one iteration per tap of one shaper ---- */
static void set_plain(int n) {
  random_shaper(&S.accel.active, n, n, 400);
  S.accel.switching = false;
}
static void set_ret(int n) { /* the retiring loop, every tap before the switch (isf_u_at) */
  random_shaper(&S.accel.retiring, n, n, 400);
  random_shaper(&S.accel.active, 0, 0, 400);
  S.accel.switching = true;
  S.accel.switch_index = S.k + 1000;
}
static void set_act(int n) { /* the active loop, every tap after the switch */
  random_shaper(&S.accel.retiring, 0, 0, 400);
  random_shaper(&S.accel.active, n, n, 400);
  S.accel.switching = true;
  S.accel.switch_index = ISF_NEVER;
}
static void set_fsw_ret(int n) { /* isf_future_switching's loops, the windows before the switch */
  random_shaper(&S.accel.retiring, n, n, 400);
  random_shaper(&S.accel.active, 0, 0, 400);
  S.accel.switch_index = S.k;
}
static void set_fsw_act(int n) {
  random_shaper(&S.accel.retiring, 0, 0, 400);
  random_shaper(&S.accel.active, n, n, 400);
  S.accel.switch_index = S.k;
}
static isf_shaper copy_dst;
static void set_copy(int n) { random_shaper(&S.accel.active, n, n, 400); }

/* ---- the guard's ring: slots (partial blocks), blocks, intervals ---- */
static int64_t ra, rb;
static void set_slots(int n) { /* a range of n samples inside one block of 64 */
  int64_t bs = S.k - S.k % 64 + 64;
  ra = bs + 1;
  rb = bs + 1 + n; /* n + 1 samples, n < 62: a partial block */
}
static void set_blocks(int n) { /* n whole blocks of 64 (n = 0: one) */
  int64_t bs = S.k - S.k % 64 + 64;
  ra = bs;
  rb = bs + 64 * (n == 0 ? 1 : n + 1) - 1;
}
static int32_t bb_block;
static void set_bb(int n) { /* isf_block_bounds / isf_fut_clear over blocks of n (n = 0: 1) */
  config(400, RING, n == 0 ? 1 : n);
  bb_block = 1;
}
/* Intervals of constant partial sums: accel steps at 64, 128, ..., 64 n, decel none, blocks of 64,
 * the change at a block's start and the reach 25 blocks: every interval is whole blocks and the
 * block visits stay 25 whatever n (the scan's work is counted by the block and slot costs). */
static void set_intervals(int n) {
  int32_t j;
  config(4000, RING, 64);
  random_shaper(&S.accel.active, 1, n, 64 * 25 - 1);
  random_shaper(&S.decel.active, 1, 0, 64 * 25 - 1);
  for (j = 0; j < n; ++j) S.accel.active.step_delay[j] = 64 * (j + 1);
  S.k = 64 * 1000 - 1; /* the change at k + 1, a block's start */
  S.accel.switching = false;
  S.decel.switching = false;
  S.lb_sign = 0.0; /* no bound known: the scan runs */
  S.reversed_at = ISF_NEVER;
  S.fall_from = 1.0;
  S.d_accel = rnd_real();
  S.d_decel = rnd_real();
}

static void loop_costs(void) {
  double shaped, future, copy, scan, update, block;
  config(400, RING, 64);
  worst_slope = 0.0;
  SLOPE("shaped", 32, set_plain, sink = isf_shaped(CFG, &ST->accel, ST->k, ST->k));
  SLOPE("shaped_retiring", 32, set_ret, sink = isf_shaped(CFG, &ST->accel, ST->k, ST->k));
  SLOPE("shaped_active", 32, set_act, sink = isf_shaped(CFG, &ST->accel, ST->k, ST->k));
  shaped = worst_slope;
  worst_slope = 0.0;
  SLOPE("future_plain", 32, set_plain, sink = isf_future_plain(CFG, &ST->accel, &ST->accel.active, ST->k, 0.3));
  SLOPE("future_switching_retiring", 32, set_fsw_ret,
        sink = isf_future_switching(CFG, &ST->accel, &ST->accel.active, &ST->accel.retiring, ST->k - 50, 0.2, 0.7, ST->k, 0.3));
  SLOPE("future_switching_active", 32, set_fsw_act,
        sink = isf_future_switching(CFG, &ST->accel, &ST->accel.active, &ST->accel.retiring, ST->k - 50, 0.2, 0.7, ST->k, 0.3));
  SLOPE("future_before", 32, set_plain, sink = isf_future_before(CFG, &ST->accel, &ST->accel.active, ST->k, ST->k - 30));
  future = worst_slope;
  worst_slope = 0.0;
  /* isf_copy_shaper: n taps and n steps, 2n iterations */
  SLOPE("copy_shaper(per tap+step pair)", 32, set_copy, isf_copy_shaper(&copy_dst, &ST->accel.active));
  copy = worst_slope / 2.0;
  worst_slope = 0.0;
  SLOPE("fut_extreme_slot_min", 60, set_slots, sink = isf_fut_extreme(ST, CFG, ra, rb, 1.0));
  SLOPE("fut_extreme_slot_max", 60, set_slots, sink = isf_fut_extreme(ST, CFG, ra, rb, -1.0));
  scan = worst_slope;
  worst_slope = 0.0;
  SLOPE("fut_range_add_slot", 60, set_slots, isf_fut_range_add(ST, CFG, ra, rb, 0.125));
  SLOPE("block_bounds_slot", 64, set_bb, isf_block_bounds(ST, CFG, bb_block));
  SLOPE("fut_clear_slot", 64, set_bb, isf_fut_clear(ST, CFG, 64 * 7));
  update = worst_slope;
  worst_slope = 0.0;
  config(400, RING, 64);
  SLOPE("fut_extreme_block_min", 40, set_blocks, sink = isf_fut_extreme(ST, CFG, ra, rb, 1.0));
  SLOPE("fut_extreme_block_max", 40, set_blocks, sink = isf_fut_extreme(ST, CFG, ra, rb, -1.0));
  SLOPE("fut_range_add_block", 40, set_blocks, isf_fut_range_add(ST, CFG, ra, rb, 0.125));
  block = worst_slope;
  printf("cost: shaped_tap=%.2f\ncost: future_tap=%.2f\ncost: copy=%.2f\ncost: scan_slot=%.2f\n", shaped, future, copy, scan);
  printf("cost: update_slot=%.2f\ncost: block=%.2f\n", update, block);
  /* per iteration of the guard's interval loop: both passes (a step), pass 0 alone (a predicted stop) */
  worst_slope = 0.0;
  SLOPE("guard_interval_commit", 24, set_intervals, sink = isf_guard(ST, CFG, ST->k + 1, 0.5, 0.25, 0.1, 0.0, true));
  printf("cost: guard_interval=%.2f\n", worst_slope);
  worst_slope = 0.0;
  SLOPE("guard_interval_probe", 24, set_intervals, sink = isf_guard(ST, CFG, ST->k + 1, 0.5, 0.0, 0.1, 0.3, false));
  printf("cost: probe_interval=%.2f\n", worst_slope);
  worst_slope = 0.0;
  SLOPE("fut_add_interval", 24, set_intervals, isf_fut_add(ST, CFG, ST->k + 1));
  printf("cost: add_interval=%.2f\n", worst_slope);
}

/* ---- the fixed parts: long random traces on a minimal configuration ---- */
static isf_shaper one_a, one_b, one_d, one_e;
static void one_tap(isf_shaper *h, int32_t delay, double pmax) {
  memset(h, 0, sizeof *h);
  h->taps = 1;
  h->amp[0] = 1.0;
  h->delay[0] = delay;
  h->moment = (double)delay;
  h->abs_sum = 1.0;
  h->pmax = pmax;
  h->pmin = 0.0;
  h->max_delay = delay;
  h->steps = 1;
  h->step_delay[0] = delay;
  h->step_sum[0] = 1.0;
}

static double command_of(uint32_t r) {
  static const double levels[] = {0.0, 0.0, 0.25, -0.25, 0.5, -0.5, 1.0, -1.0, 0.75, 0.01};
  uint32_t kind = r % 16u;
  if (kind < 10u) return levels[kind];
  if (kind < 14u) return rnd_real();
  if (kind == 14u) return NAN;
  return 1e13; /* beyond max_command */
}

struct fixed_worst {
  uint32_t step, stop, step_stack, stop_stack;
};
static void fixed_trace(bool dual, bool estop, bool balanced, bool guard, bool clamp, struct fixed_worst *w) {
  long n;
  double u = 0.0;
  config(4, 8, 2); /* sizes.hpp: ring_for(4) = 8, block_for(8) = 2 */
  C.dual = dual;
  C.estop = estop;
  C.balanced = balanced;
  C.guard = guard;
  C.jitter_window = 2;
  C.limit_velocity = clamp;
  C.limit_acceleration = clamp;
  C.clamp = clamp;
  C.max_velocity = 0.6;
  C.max_acceleration = 20.0;
  one_tap(&one_a, 2, 1.0);
  one_tap(&one_b, 3, 1.0);
  one_tap(&one_d, 1, 1.3);
  one_tap(&one_e, 2, 1.3);
  memset(&S, 0, sizeof S);
  S.accel.active = one_a;
  S.decel.active = one_d;
  S.pending = false;
  isf_reset(&S, CFG);
  for (n = 0; n < 40000; ++n) {
    uint32_t t, r = rnd();
    double p;
    if (r % 5u == 0u) u = command_of(rnd()); /* holds of a few samples: settles too */
    if (r % 97u == 0u && dual) {             /* a retune handed over (a hoisting export's set_*) */
      S.pending_accel = (n & 1) ? one_a : one_b;
      S.pending_decel = (n & 2) ? one_d : one_e;
      S.pending = true;
      S.busy = true;
    }
    TIMED(t, sink = isf_step(ST, CFG, u));
    if (t > w->step) w->step = t;
    if (last_stack > w->step_stack) w->step_stack = last_stack;
    TIMED(t, p = isf_predicted_stop(ST, CFG));
    sink = p;
    if (t > w->stop) w->stop = t;
    if (last_stack > w->stop_stack) w->stop_stack = last_stack;
  }
}

static void fixed_costs(void) {
  struct fixed_worst g = {0, 0, 0, 0}, p = {0, 0, 0, 0};
  fixed_trace(true, false, true, true, false, &g);  /* balanced, guard */
  fixed_trace(true, false, true, true, true, &g);   /* balanced, guard, clamping */
  fixed_trace(true, true, true, false, true, &p);   /* E-stop, clamping */
  fixed_trace(true, true, true, false, false, &p);  /* E-stop */
  fixed_trace(true, false, false, false, true, &p); /* paper policy, clamping */
  fixed_trace(false, false, true, false, true, &p); /* one pipeline, clamping */
  printf("cost: fixed_step_guard=%lu\ncost: fixed_stop_guard=%lu\n", (unsigned long)g.step, (unsigned long)g.stop);
  printf("cost: fixed_step_plain=%lu\ncost: fixed_stop_plain=%lu\n", (unsigned long)p.step, (unsigned long)p.stop);
  printf("cost: stack_step=%lu\ncost: stack_stop=%lu\n",
         (unsigned long)(g.step_stack > p.step_stack ? g.step_stack : p.step_stack),
         (unsigned long)(g.stop_stack > p.stop_stack ? g.stop_stack : p.stop_stack));
}

/* ---- the hoisting retune: NAME_set_cable_length's text (src/export/print_c.cpp), on a grid of
 * 2^b points: the search's turns (log2 of the grid) and the copy of two shapers (memcpy) ---- */
#define GRID_MAX 1024
static double grid[GRID_MAX], grid_edge[GRID_MAX], grid_frequency[GRID_MAX];
static isf_shaper grid_accel[2], grid_decel[2];
static int grid_n;
__attribute__((noinline)) static uint32_t set_value(isf_state *s, double length_m) {
  int lo = 0, hi = grid_n - 1, it;
  if (!(length_m >= grid[0] && length_m <= grid[grid_n - 1])) return 16u;
  for (it = 0; it < 32; ++it) {
    if (lo < hi) {
      const int mid = (lo + hi) / 2;
      if (length_m < grid_edge[mid]) hi = mid;
      else lo = mid + 1;
    }
  }
  s->pending_accel = grid_accel[lo & 1];
  s->pending_decel = grid_decel[lo & 1];
  s->pending = true;
  s->tuned = grid_frequency[lo];
  return s->busy ? 8u : 0u;
}
static uint32_t retune_worst(int points, uint32_t *stack) {
  int i;
  uint32_t w = 0, t;
  grid_n = points;
  for (i = 0; i < points; ++i) {
    grid[i] = 2.0 * pow(1.01, i);
    grid_frequency[i] = 1.0 / grid[i];
  }
  for (i = 0; i + 1 < points; ++i) grid_edge[i] = sqrt(grid[i] * grid[i + 1]);
  for (i = 0; i < 400; ++i) {
    double x = grid[0] + (grid[points - 1] - grid[0]) * (double)(rnd() % 100000u) / 99999.0;
    TIMED(t, sink = (double)set_value(ST, x));
    if (t > w) w = t;
    if (last_stack > *stack) *stack = last_stack;
  }
  return w;
}
static void retune_costs(double copy_byte) {
  uint32_t stack = 0, w16, w1024, turn, fixed, copies;
  w16 = retune_worst(16, &stack);
  w1024 = retune_worst(1024, &stack);
  turn = (w1024 - w16 + 5) / 6; /* 10 vs 4 turns with lo < hi */
  /* the fixed part: without the turns and without the copies of two shapers of this file's size */
  copies = (uint32_t)(2.0 * (double)sizeof(isf_shaper) * copy_byte);
  fixed = w16 > 4 * turn + copies ? w16 - 4 * turn - copies : 0;
  printf("cost: retune_turn=%lu\ncost: retune_fixed=%lu\ncost: stack_retune=%lu\n", (unsigned long)turn,
         (unsigned long)fixed, (unsigned long)stack);
  printf("cost: shaper_bytes=%lu\n", (unsigned long)sizeof(isf_shaper));
}

/* memcpy per byte (a struct assignment of a shaper is one): the slope between 256 and 4096 bytes. */
static double buf_a[512], buf_b[512];
static double copy_costs(void) {
  uint32_t t256, t4096, i, w = 0;
  for (i = 0; i < 8; ++i) {
    TIMED(t256, memcpy(buf_a, buf_b, 256));
    TIMED(t4096, memcpy(buf_a, buf_b, 4096));
    if (t4096 - t256 > w) w = t4096 - t256;
  }
  printf("cost: copy_byte=%.4f\n", (double)w / 3840.0);
  return (double)w / 3840.0;
}

int main(void) {
  timer_start();
  printf("cost: ticks_per_insn=%.6f\n", ticks_per_insn);
  loop_costs();
  fixed_costs();
  retune_costs(copy_costs());
  return 0;
}
