/* tests/mcu/harness.c - runs an exported C filter (`inshape export --format c`) on a deterministic
 * operator trace, on the host and under QEMU (scripts/mcu-check, `make mcu-check`).
 *
 * Built with -DMCU_NAME=<name> -DMCU_HEADER='"<name>.h"' [-DMCU_HOIST=1] [-DMCU_TARGET=1].
 * The trace (a function of Ts only): accelerate in steps, hold with jitter, stop, reverse, jogs,
 * stop; hoisting exports are retuned a few times (during holds and in motion). Every output, the
 * position after every step, the predicted stop every 10 samples and every retune's status go into
 * an FNV-1a hash of their bits: host and target agree bit for bit when the hashes do.
 *
 * With MCU_TARGET (the Cortex-M boards of QEMU, run with -icount): every call is timed with the
 * CMSDK APB timer 0 of the mps2 boards (25 MHz, virtual time: with -icount shift=S one instruction
 * is 2^S ns), the ticks converted to instructions by a calibration loop of known length, and the
 * stack depth of each call measured by painting the stack below the caller and scanning it after.
 * On the host, with an argument FILE: the trace and the outputs as CSV (k,t,command,v,x) for the
 * comparison with `inshape shape`.
 */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include MCU_HEADER

#define MCU_CAT2(a, b) a##b
#define MCU_CAT(a, b) MCU_CAT2(a, b)
#define F(x) MCU_CAT(MCU_NAME, x)

static F(_state) s;
static uint64_t hash = 1469598103934665603ull;

static void mix(uint64_t v) {
  int i;
  for (i = 0; i < 8; ++i) {
    hash ^= (v >> (8 * i)) & 0xffu;
    hash *= 1099511628211ull;
  }
}
static void mixd(double d) {
  uint64_t v;
  memcpy(&v, &d, sizeof v);
  mix(v);
}
static uint64_t bits(double d) {
  uint64_t v;
  memcpy(&v, &d, sizeof v);
  return v;
}

/* The operator's command at sample k: piecewise constant in seconds, jitter of +-0.01 from an LCG. */
struct segment {
  double level, seconds;
  int jitter;
};
static const struct segment trace[] = {
    {0.0, 0.05, 0},  {0.25, 0.5, 0}, {0.5, 0.5, 0},  {0.75, 0.5, 0}, {1.0, 8.0, 1}, {0.0, 4.0, 0},
    {-0.6, 4.0, 1},  {0.6, 4.0, 0},  {0.0, 2.0, 0},  {0.3, 0.35, 0}, {0.0, 1.0, 0}, {-0.3, 0.35, 0},
    {0.0, 1.0, 0},   {0.3, 0.2, 0},  {0.0, 0.3, 0},  {0.3, 0.2, 0},  {0.0, 4.0, 0},
};
#define SEGMENTS (sizeof trace / sizeof trace[0])

#ifdef MCU_HOIST
/* Retunes: (time [s], cable length [m]), in the hold, the stop, the reverse, the jogs. */
static const double retune[][2] = {{3.0, 8.0}, {9.5, 3.0}, {12.0, 12.0}, {15.0, 5.0}, {21.5, 2.0}, {23.0, 7.5}};
#define RETUNES (sizeof retune / sizeof retune[0])
#endif

#ifdef MCU_TARGET
#define WINDOW 4096u /* words below the caller's stack pointer painted before each call: 16 KB */
#include "qemu_timing.h"
#define TIMED(stat, call)                                 \
  do {                                                    \
    uint32_t *top_, t0_, t1_, d_;                         \
    __asm volatile("mov %0, sp" : "=r"(top_));            \
    paint(top_ - WINDOW, top_);                           \
    t0_ = now();                                          \
    call;                                                 \
    t1_ = now();                                          \
    d_ = depth(top_);                                     \
    record(&stat, insns(t0_ - t1_), d_);                  \
  } while (0)
#else
#define TIMED(stat, call) \
  do {                    \
    call;                 \
  } while (0)
#endif

struct stat {
  uint64_t sum;
  uint32_t n, worst, first, stack;
  long worst_k; /* the sample of the worst call */
};
static long cur_k;
static struct stat st_step, st_stop, st_init;
#ifdef MCU_HOIST
static struct stat st_retune;
#endif
#ifdef MCU_TARGET
static void record(struct stat *x, uint32_t insn, uint32_t stack) {
  if (x->n == 0) x->first = insn;
  x->sum += insn;
  ++x->n;
  if (insn > x->worst) {
    x->worst = insn;
    x->worst_k = cur_k;
  }
  if (stack > x->stack) x->stack = stack;
}
#endif

static void report(const char *name, const struct stat *x) {
  printf("mcu: %s calls=%lu", name, (unsigned long)x->n);
#ifdef MCU_TARGET
  if (x->n)
    printf(" mean=%lu worst=%lu worst_at=%ld first=%lu stack=%lu", (unsigned long)((x->sum + x->n / 2) / x->n),
           (unsigned long)x->worst, x->worst_k, (unsigned long)x->first, (unsigned long)x->stack);
#endif
  printf("\n");
}

int main(int argc, char **argv) {
  const double ts = MCU_CAT(MCU_NAME, _SAMPLE_PERIOD);
  FILE *csv = 0;
  long k = 0;
  size_t seg;
  double last_stop = 0.0;
#ifdef MCU_HOIST
  size_t r = 0;
#endif
#ifdef MCU_TARGET
  (void)argc;
  (void)argv;
  timer_start();
  printf("mcu: timer ticks per instruction %.6f, read overhead %lu ticks\n", ticks_per_insn,
         (unsigned long)overhead);
#else
  if (argc > 1) {
    csv = fopen(argv[1], "w");
    if (!csv) return 2;
    fprintf(csv, "k,t,command,v,x\n");
  }
#endif
  TIMED(st_init, F(_init)(&s));
  for (seg = 0; seg < SEGMENTS; ++seg) {
    long n = (long)(trace[seg].seconds / ts + 0.5), i;
    for (i = 0; i < n; ++i, ++k) {
      double u = trace[seg].level, y;
      cur_k = k;
      if (trace[seg].jitter) {
        /* LCG (Numerical Recipes), its top bits: -0.01, 0 or +0.01 */
        static uint32_t lcg = 12345u;
        lcg = lcg * 1664525u + 1013904223u;
        u += 0.01 * (double)((int)(lcg >> 30) % 3 - 1);
      }
#ifdef MCU_HOIST
      if (r < RETUNES && (double)k * ts >= retune[r][0]) {
        uint32_t rs = 0;
        TIMED(st_retune, rs = F(_set_cable_length)(&s, retune[r][1]));
        mix(rs);
        mixd(F(_frequency)(&s));
        ++r;
      }
#endif
      TIMED(st_step, y = F(_step)(&s, u));
      mixd(y);
      mixd(F(_position)(&s));
      mix(F(_status)(&s));
      if (k % 10 == 0) {
        TIMED(st_stop, last_stop = F(_predicted_stop)(&s));
        mixd(last_stop);
      }
      if (csv) fprintf(csv, "%ld,%.17g,%.17g,%.17g,%.17g\n", k, (double)k * ts, u, y, F(_position)(&s));
    }
  }
  if (csv) fclose(csv);
  printf("mcu: samples=%ld state_bytes=%lu\n", k, (unsigned long)sizeof s);
  report("init", &st_init);
  report("step", &st_step);
  report("predicted_stop", &st_stop);
#ifdef MCU_HOIST
  report("set_cable_length", &st_retune);
#endif
  printf("mcu: position=%016llx last_stop=%016llx\n", (unsigned long long)bits(F(_position)(&s)),
         (unsigned long long)bits(last_stop));
  printf("mcu: hash=%016llx\n", (unsigned long long)hash);
  return 0;
}
