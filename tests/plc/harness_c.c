/* tests/plc/harness_c.c - the exported C of the same configuration (`inshape export --format c`) on
 * the same input as tests/plc/harness_st.c, for scripts/plc-check: the reference the MatIEC-compiled
 * Structured Text is compared with (the exported C is bit-identical to the C++ filter: test_export_c).
 *
 * Built with -DPLC_NAME=<name> -DPLC_HEADER='"<name>.h"' [-DPLC_SETTER=_set_cable_length or
 * _set_frequency]. Reads "command retune value" lines, calls the setter before the step when retune
 * is 1 and prints "velocity position predicted_stop status" per line. The ST block reports a
 * rejected retune in its Status (16#10, until a valid value arrives); the C setter returns it, so
 * the harness ORs it in the same way.
 */
#include <stdint.h>
#include <stdio.h>

#include PLC_HEADER

#define PLC_CAT2(a, b) a##b
#define PLC_CAT(a, b) PLC_CAT2(a, b)
#define F(x) PLC_CAT(PLC_NAME, x)

static F(_state) s;

int main(void) {
  double u, v;
  int r;
  uint32_t rejected = 0;
  F(_init)(&s);
  while (scanf("%lf %d %lf", &u, &r, &v) == 3) {
    double y;
#ifdef PLC_SETTER
    if (r) rejected = F(PLC_SETTER)(&s, v) & 16u;
#else
    (void)r;
    (void)v;
#endif
    y = F(_step)(&s, u);
    printf("%.17g %.17g %.17g %lu\n", y, F(_position)(&s), F(_predicted_stop)(&s),
           (unsigned long)(F(_status)(&s) | rejected));
  }
  return 0;
}
