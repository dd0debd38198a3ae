/* tests/plc/harness_bench.c - runs the exported Structured Text test bench (PROGRAM <NAME>_TEST of
 * `inshape export --format st`, the golden vectors of inshape's C++ filter) as compiled by MatIEC,
 * for scripts/plc-check. Built with -DPLC_PROGRAM=<NAME>_TEST (upper case); one call of the
 * program's body is one PLC cycle. Prints "cycles failures first_failure"; exit 1 unless the bench
 * finished with no failure.
 */
#include <stdio.h>

#include "POUS.h"

TIME __CURRENT_TIME;
BOOL __DEBUG;

#include "POUS.c"

#define PLC_CAT2(a, b) a##b
#define PLC_CAT(a, b) PLC_CAT2(a, b)

static PLC_PROGRAM prog;

int main(void) {
  long cycles = 0;
  PLC_CAT(PLC_PROGRAM, _init__)(&prog, 0);
  while (!prog.DONE.value && cycles < 100000000L) {
    PLC_CAT(PLC_PROGRAM, _body__)(&prog);
    ++cycles;
  }
  printf("%ld %ld %lld\n", cycles, (long)prog.FAILURES.value, (long long)prog.FIRSTFAILURE.value);
  return prog.DONE.value && prog.FAILURES.value == 0 ? 0 : 1;
}
