/* tests/plc/harness_st.c - runs a function block of `inshape export --format st` as compiled by
 * MatIEC (the IEC 61131-3 compiler of Beremiz / OpenPLC: iec2c translates the ST to C, POUS.c /
 * POUS.h), for scripts/plc-check (`make plc-check`).
 *
 * Built with -DPLC_FB=<NAME> (the block's name in upper case: MatIEC's C names) and, for a hoisting
 * block, -DPLC_TUNING=CABLELENGTH or FREQUENCY (its retune input), against MatIEC's lib/C headers.
 * Reads one sample a line from stdin, "command retune value" (retune 1: the tuning input takes
 * value before this cycle, and keeps it), runs one PLC cycle (the block's body) per line and prints
 * "velocity position predicted_stop status" (%.17g: a double round-trips), as tests/plc/harness_c.c
 * does for the exported C.
 */
#include <stdio.h>
#include <stdlib.h>

#include "POUS.h"

/* What iec_std_lib.h declares extern and a Beremiz runtime defines (the block reads neither). */
TIME __CURRENT_TIME;
BOOL __DEBUG;

#include "POUS.c"

#define PLC_CAT2(a, b) a##b
#define PLC_CAT(a, b) PLC_CAT2(a, b)

static PLC_FB fb; /* static: the ring buffers are large for a stack */

int main(void) {
  double u, v;
  int r;
  PLC_CAT(PLC_FB, _init__)(&fb, 0);
  while (scanf("%lf %d %lf", &u, &r, &v) == 3) {
    fb.COMMAND.value = u;
    fb.RESET.value = 0;
#ifdef PLC_TUNING
    if (r) fb.PLC_TUNING.value = v;
#else
    (void)r;
    (void)v;
#endif
    PLC_CAT(PLC_FB, _body__)(&fb);
    printf("%.17g %.17g %.17g %lu\n", fb.VELOCITY.value, fb.POSITION.value, fb.PREDICTEDSTOP.value,
           (unsigned long)fb.STATUS.value);
  }
  return 0;
}
