/* qemu_timing.h - instruction counting and stack painting on the mps2 boards under QEMU -icount,
 * shared by tests/mcu/harness.c (the exports' figures) and tests/mcu/costs.c (the cost model's
 * constants). The includer defines WINDOW: words below the caller's stack pointer painted before a
 * call. */
#ifndef INSHAPE_QEMU_TIMING_H
#define INSHAPE_QEMU_TIMING_H
#include <stdint.h>

#define TIMER_CTRL (*(volatile uint32_t *)0x40000000u)
#define TIMER_VALUE (*(volatile uint32_t *)0x40000004u)
#define TIMER_RELOAD (*(volatile uint32_t *)0x40000008u)
#define PAINT 0xA5C3E1F7u

static uint32_t overhead; /* ticks of two back-to-back timer reads */
static double ticks_per_insn;

/* Paints [lo, hi): a leaf without a stack frame (it may paint below its own stack pointer). */
__attribute__((noinline)) static void paint(uint32_t *lo, uint32_t *hi) {
  while (lo < hi) *lo++ = PAINT;
}
/* Bytes below top overwritten since paint (the deepest written word). */
static uint32_t depth(uint32_t *top) {
  uint32_t *p = top - WINDOW;
  while (p < top && *p == PAINT) ++p;
  return (uint32_t)((char *)top - (char *)p);
}
static inline uint32_t now(void) { return TIMER_VALUE; }

/* A loop of exactly 2 * n + 1 instructions (subs, bne per turn, and a final mov). */
__attribute__((noinline)) static uint32_t calibrate(uint32_t n) {
  uint32_t t0, t1;
  t0 = TIMER_VALUE;
  __asm volatile("1: subs %0, %0, #1\n\tbne 1b\n\tmov %0, #0" : "+r"(n) : : "cc");
  t1 = TIMER_VALUE;
  return t0 - t1;
}
static void timer_start(void) {
  uint32_t a, b, i;
  TIMER_CTRL = 0;
  TIMER_RELOAD = 0xffffffffu;
  TIMER_VALUE = 0xffffffffu;
  TIMER_CTRL = 1;
  overhead = 0xffffffffu;
  for (i = 0; i < 8; ++i) {
    a = TIMER_VALUE;
    b = TIMER_VALUE;
    if (a - b < overhead) overhead = a - b;
  }
  a = calibrate(1000000u);
  b = calibrate(2000000u);
  ticks_per_insn = (double)(b - a) / 2000000.0;
}
static uint32_t insns(uint32_t ticks) {
  double t = (double)(ticks > overhead ? ticks - overhead : 0) / ticks_per_insn;
  return (uint32_t)(t + 0.5);
}

#endif /* INSHAPE_QEMU_TIMING_H */
