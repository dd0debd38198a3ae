/* The C API (inshape.h) from a C99 program (built with -std=c99 -Wall -Wextra -Werror -pedantic).
 * Numbers are checked against closed forms, not against the library itself:
 *  - a ZV shaper whose impulses lie on the sample grid (1 Hz, Ts = 1 ms: 0.5 at 0 and 500 samples)
 *    turns a unit step into 0.5 for 500 samples and 1 after; position = Ts * sum of those;
 *  - residual vibration of ZV at its design mode is 0, of one unit impulse 1, and of two equal
 *    impulses half a period apart at twice the frequency |cos(pi)| = 1 (Singer & Seering);
 *  - the predicted stop equals where the output comes to rest. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "inshape/inshape.h"

/* Against core alone `zv-zo` means solving, which needs inshape::design: core has the Table I fit. */
#ifdef INSHAPE_CORE_ONLY
#define ZV_ZO "zv-zo:fit"
#else
#define ZV_ZO "zv-zo"
#endif

static int failures = 0;
#define CHECK(cond)                                                      \
  do {                                                                   \
    if (!(cond)) {                                                       \
      fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
      ++failures;                                                        \
    }                                                                    \
  } while (0)
#define NEAR(a, b, tol) CHECK(fabs((a) - (b)) <= (tol))

static void test_step_through_zv(void) {
  const double amps[2] = {0.5, 0.5}, times[2] = {0.0, 0.5};
  inshape_filter_config c;
  inshape_filter *f = NULL;
  inshape_output out;
  double position = 0.0;
  int k;
  inshape_filter_config_init(&c);
  c.sample_period = 0.001;
  c.frequency_hz = 1.0;
  c.accel.amplitudes = amps;
  c.accel.times = times;
  c.accel.count = 2;
  CHECK(inshape_filter_create(&c, &f) == INSHAPE_OK);
  CHECK(f != NULL);
  if (f == NULL) return;
  CHECK(inshape_filter_capacity(f) >= 500);
  NEAR(inshape_filter_sample_period(f), 0.001, 0.0);
  for (k = 0; k < 2000; ++k) {
    const uint32_t s = inshape_filter_update(f, 1.0, &out);
    const double expected = k < 500 ? 0.5 : 1.0;
    CHECK(s == INSHAPE_STATUS_OK);
    NEAR(out.velocity, expected, 1e-12);
    position += 0.001 * expected;
    NEAR(out.position, position, 1e-9);
  }
  /* Release: single mode, a ZV stop travels 0.5 * 0.5 s past the unshaped stop. */
  NEAR(inshape_filter_predicted_stop(f), position + 0.25, 1e-9);
  for (k = 0; k < 1000; ++k) inshape_filter_update(f, 0.0, &out);
  NEAR(out.velocity, 0.0, 1e-12);
  NEAR(out.position, position + 0.25, 1e-9);
  NEAR(out.predicted_stop, out.position, 1e-12);
  /* Bad command: held, flagged. */
  CHECK((inshape_filter_update(f, NAN, &out) & INSHAPE_STATUS_INVALID_COMMAND) != 0);
  CHECK((inshape_filter_update(f, 1e300, &out) & INSHAPE_STATUS_COMMAND_OUT_OF_RANGE) != 0);
  inshape_filter_reset(f);
  inshape_filter_update(f, 0.0, &out);
  NEAR(out.position, 0.0, 0.0);
  inshape_filter_destroy(f);
  /* max_command 0 (the default): the limit is the max velocity when one is given (issue 22). */
  c.max_velocity = 0.8;
  CHECK(inshape_filter_create(&c, &f) == INSHAPE_OK);
  CHECK((inshape_filter_update(f, 0.8, &out) & INSHAPE_STATUS_COMMAND_OUT_OF_RANGE) == 0);
  CHECK((inshape_filter_update(f, 0.9, &out) & INSHAPE_STATUS_COMMAND_OUT_OF_RANGE) != 0);
  inshape_filter_destroy(f);
  c.max_velocity = INFINITY;
}

static void test_dual_named_block_and_retune(void) {
  double acc_a[64], acc_t[64], dec_a[64], dec_t[64];
  size_t na = 0, nd = 0, k;
  inshape_filter_config c;
  inshape_filter *f = NULL, *g = NULL;
  enum { N = 6000 };
  static double cmd[N];
  static inshape_output block[N];
  inshape_output one;
  uint32_t st = 0, all;
  double v = 1.0;
  CHECK(inshape_design_named("zv", 0.5, 0.0, acc_a, acc_t, 64, &na) == INSHAPE_OK);
  CHECK(na == 2);
  NEAR(acc_t[1], 1.0, 1e-12); /* half the 2 s period */
  CHECK(inshape_design_named(ZV_ZO, 0.5, 0.0, dec_a, dec_t, 64, &nd) == INSHAPE_OK);
  CHECK(nd >= 3);
  /* Zero overtravel: sum A_i t_i = 0 (seed eq 2). */
  {
    double m = 0.0, sum = 0.0, vres = 1.0;
    inshape_impulses zvzo;
    for (k = 0; k < nd; ++k) m += dec_a[k] * dec_t[k], sum += dec_a[k];
    NEAR(m, 0.0, 1e-9);
    NEAR(sum, 1.0, 1e-12);
    zvzo.amplitudes = dec_a;
    zvzo.times = dec_t;
    zvzo.count = nd;
    CHECK(inshape_residual_vibration(zvzo, 0.5, 0.0, &vres) == INSHAPE_OK);
    NEAR(vres, 0.0, 1e-6); /* the Table I curve fit: V ~ 3e-8 at its mode (docs/table1.md) */
  }
  inshape_filter_config_init(&c);
  c.sample_period = 0.002;
  c.frequency_hz = 0.5;
  c.accel.amplitudes = acc_a;
  c.accel.times = acc_t;
  c.accel.count = na;
  c.decel.amplitudes = dec_a;
  c.decel.times = dec_t;
  c.decel.count = nd;
  c.max_shaper_duration_s = 3.0;
  CHECK(inshape_filter_create(&c, &f) == INSHAPE_OK);
  CHECK(inshape_filter_create(&c, &g) == INSHAPE_OK);
  if (f == NULL || g == NULL) return;
  /* Accelerate, hold with jitter, stop. */
  for (k = 0; k < N; ++k) {
    if (k > 1500) v = 0.0;
    cmd[k] = v + ((k > 200 && k < 1500 && k % 7 == 0) ? 0.01 : 0.0);
  }
  all = inshape_filter_update_block(f, cmd, block, N);
  CHECK((all & ~INSHAPE_STATUS_PREDICTION_ESTIMATE) == 0);
  for (k = 0; k < N; ++k) {
    inshape_filter_update(g, cmd[k], &one);
    CHECK(one.velocity == block[k].velocity && one.position == block[k].position &&
          one.predicted_stop == block[k].predicted_stop);
  }
  /* At rest: where it stopped is what was predicted at the release (sample 1500). */
  NEAR(block[N - 1].velocity, 0.0, 1e-12);
  NEAR(block[1500].predicted_stop, block[N - 1].position, 1e-9);
  /* Retune to a slower mode within the capacity: accepted; beyond it: rejected with a message. */
  {
    inshape_impulses a, d;
    CHECK(inshape_design_named("zv", 0.4, 0.0, acc_a, acc_t, 64, &na) == INSHAPE_OK);
    CHECK(inshape_design_named(ZV_ZO, 0.4, 0.0, dec_a, dec_t, 64, &nd) == INSHAPE_OK);
    a.amplitudes = acc_a, a.times = acc_t, a.count = na;
    d.amplitudes = dec_a, d.times = dec_t, d.count = nd;
    CHECK(inshape_filter_retune(f, a, d, 0.4, 0.0, &st) == INSHAPE_OK);
    CHECK(st == INSHAPE_STATUS_OK);
    CHECK(inshape_design_named("zv", 0.05, 0.0, acc_a, acc_t, 64, &na) == INSHAPE_OK);
    CHECK(inshape_design_named(ZV_ZO, 0.05, 0.0, dec_a, dec_t, 64, &nd) == INSHAPE_OK);
    CHECK(inshape_filter_retune(f, a, d, 0.05, 0.0, &st) == INSHAPE_ERROR_INVALID_ARGUMENT);
    CHECK((st & INSHAPE_STATUS_RETUNE_REJECTED) != 0);
    CHECK(strstr(inshape_last_error(), "capacity") != NULL);
    d.count = 0;
    CHECK(inshape_filter_retune(f, a, d, 0.05, 0.0, &st) == INSHAPE_ERROR_INVALID_ARGUMENT);
  }
  inshape_filter_destroy(f);
  inshape_filter_destroy(g);
}

static void test_errors_and_vibration(void) {
  const double one_a[1] = {1.0}, one_t[1] = {0.0};
  const double zv_a[2] = {0.5, 0.5}, zv_t[2] = {0.0, 0.5};
  const double bad_a[2] = {0.5, 0.4};
  inshape_impulses s;
  inshape_filter_config c;
  inshape_filter *f = (inshape_filter *)&c; /* must be reset to NULL on failure */
  double v = -1.0, a[2], t[2];
  size_t n = 0;
  s.amplitudes = one_a, s.times = one_t, s.count = 1;
  CHECK(inshape_residual_vibration(s, 1.0, 0.0, &v) == INSHAPE_OK);
  NEAR(v, 1.0, 1e-12);
  s.amplitudes = zv_a, s.times = zv_t, s.count = 2;
  CHECK(inshape_residual_vibration(s, 1.0, 0.0, &v) == INSHAPE_OK);
  NEAR(v, 0.0, 1e-12);
  CHECK(inshape_residual_vibration(s, 2.0, 0.0, &v) == INSHAPE_OK);
  NEAR(v, 1.0, 1e-12); /* 0.5 + 0.5 cos(2 pi 2 0.5) = 1 */
  CHECK(inshape_residual_vibration(s, -1.0, 0.0, &v) == INSHAPE_ERROR_INVALID_ARGUMENT);
  CHECK(strlen(inshape_last_error()) > 0);

  inshape_filter_config_init(&c);
  c.accel.amplitudes = zv_a, c.accel.times = zv_t, c.accel.count = 2;
  c.frequency_hz = 1.0;
  c.sample_period = -0.001;
  CHECK(inshape_filter_create(&c, &f) == INSHAPE_ERROR_INVALID_ARGUMENT);
  CHECK(f == NULL);
  CHECK(strstr(inshape_last_error(), "sample_period") != NULL);
  c.sample_period = 0.001;
  c.accel.amplitudes = bad_a;
  CHECK(inshape_filter_create(&c, &f) == INSHAPE_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(inshape_last_error(), "sum") != NULL);
  c.accel.count = 0;
  CHECK(inshape_filter_create(&c, &f) == INSHAPE_ERROR_INVALID_ARGUMENT);
  CHECK(inshape_filter_create(NULL, &f) == INSHAPE_ERROR_INVALID_ARGUMENT);

  CHECK(inshape_design_named("no-such-shaper", 1.0, 0.0, a, t, 2, &n) == INSHAPE_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(inshape_last_error(), "no-such-shaper") != NULL);
  CHECK(inshape_design_named("zvd", 1.0, 0.0, a, t, 2, &n) == INSHAPE_ERROR_BUFFER_TOO_SMALL);
  CHECK(n == 3);
  CHECK(inshape_design_named("zv", 1.0, 0.0, a, t, 2, &n) == INSHAPE_OK);
  CHECK(strcmp(inshape_last_error(), "") == 0);
  /* Second tester's 34/35: NULL arrays with a capacity are an invalid argument, not a small buffer;
   * capacity 0 with NULL asks for the count; "unshaped" (not "none") is the identity. */
  CHECK(inshape_design_named("zv", 1.0, 0.0, NULL, NULL, 64, &n) == INSHAPE_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(inshape_last_error(), "must be non-NULL when capacity > 0") != NULL);
  CHECK(inshape_design_named("zvd", 1.0, 0.0, NULL, NULL, 0, &n) == INSHAPE_ERROR_BUFFER_TOO_SMALL);
  CHECK(n == 3);
  CHECK(inshape_design_named("unshaped", 1.0, 0.0, a, t, 2, &n) == INSHAPE_OK);
  CHECK(n == 1 && a[0] == 1.0 && t[0] == 0.0);
  CHECK(inshape_design_named("none", 1.0, 0.0, a, t, 2, &n) == INSHAPE_ERROR_INVALID_ARGUMENT);
  inshape_filter_destroy(NULL);
}

/* Which vocabulary inshape_design_named() reaches: linked against inshape::core alone (ctest
 * c_api_core, INSHAPE_CORE_ONLY) the core families, and the numerical designs are an error naming
 * the allowed names; with the umbrella library they are designed (SI-ZO needs the solver). */
static void test_vocabulary(void) {
  double a[64], t[64];
  size_t n = 0;
#ifdef INSHAPE_CORE_ONLY
  CHECK(inshape_design_named("si-zo", 0.5, 0.0, a, t, 64, &n) == INSHAPE_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(inshape_last_error(), "si-zo") != NULL);
  CHECK(strstr(inshape_last_error(), "zvd") != NULL); /* the allowed names are listed */
  CHECK(inshape_design_named("zv-zo", 0.5, 0.0, a, t, 64, &n) == INSHAPE_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(inshape_last_error(), "zv-zo:fit") != NULL); /* says what core has instead */
#else
  CHECK(inshape_enable_designs() == INSHAPE_OK);
  CHECK(inshape_design_named("si-zo:insensitivity=0.2", 0.5, 0.0, a, t, 64, &n) == INSHAPE_OK);
  CHECK(n >= 3);
#endif
  CHECK(inshape_design_named("ei:vtol=0.05", 0.5, 0.0, a, t, 64, &n) == INSHAPE_OK);
  CHECK(n == 3);
  NEAR(a[0] + a[1] + a[2], 1.0, 1e-12);
  NEAR(t[2], 2.0, 1e-12); /* EI spans one period */
}

/* Issue 26: a bad field is reported under its inshape_filter_config member (the C API's one table
 * of names over the library's InvalidArgument field), the message starting with it; the mode is
 * required (init leaves frequency_hz NAN). */
static int starts_with(const char *s, const char *prefix) { return strncmp(s, prefix, strlen(prefix)) == 0; }

static void test_field_names(void) {
  const double zv_a[2] = {0.5, 0.5}, zv_t[2] = {0.0, 0.5};
  const double bad_a[2] = {0.5, 0.4};
  inshape_filter_config c;
  inshape_filter *f = NULL;
  int i;
  struct {
    const char *member;
    const char *allowed;
  } cases[] = {{"frequency_hz", "required"},        {"sample_period", "> 0"},
               {"jitter_window_s", "[0, 10000]"},    {"dip_return_fraction", "[0, 1]"},
               {"guard_reserve", "[0, 1]"},          {"max_shaper_duration_s", "[0, 1e+07]"},
               {"max_command", "[0, 1e+100]"},       {"max_velocity", "> 0"},
               {"max_acceleration", "> 0"},          {"clamp", "drive limit"},
               {"accel", "sum"},                     {"decel", "E-stop"},
               {"policy", "INSHAPE_POLICY_PAPER"}};
  for (i = 0; i < (int)(sizeof cases / sizeof cases[0]); ++i) {
    inshape_filter_config_init(&c);
    c.frequency_hz = 1.0;
    c.accel.amplitudes = zv_a, c.accel.times = zv_t, c.accel.count = 2;
    switch (i) {
      case 0: c.frequency_hz = NAN; break;
      case 1: c.sample_period = 0.0; break;
      case 2: c.jitter_window_s = 2e4; break;
      case 3: c.dip_return_fraction = 1.5; break;
      case 4: c.guard_reserve = -0.5; break;
      case 5: c.max_shaper_duration_s = -1.0; break;
      case 6: c.max_command = -1.0; break;
      case 7: c.max_velocity = -1.0; break;
      case 8: c.max_acceleration = NAN; break;
      case 9: c.clamp = 1; break;
      case 10: c.accel.amplitudes = bad_a; break;
      case 11: c.estop = 1, c.decel.amplitudes = zv_a, c.decel.times = zv_t, c.decel.count = 2; break;
      default: c.policy = (inshape_policy)7; break;
    }
    CHECK(inshape_filter_create(&c, &f) == INSHAPE_ERROR_INVALID_ARGUMENT);
    CHECK(f == NULL);
    if (!starts_with(inshape_last_error(), cases[i].member) || inshape_last_error()[strlen(cases[i].member)] != ':' ||
        strstr(inshape_last_error(), cases[i].allowed) == NULL || strstr(inshape_last_error(), "--") != NULL) {
      fprintf(stderr, "field %s: '%s' does not name it and say '%s'\n", cases[i].member, inshape_last_error(),
              cases[i].allowed);
      ++failures;
    }
  }
  /* The new members reach the filter: predict 0 leaves predicted_stop NaN. */
  inshape_filter_config_init(&c);
  CHECK(c.guard == 1 && c.predict == 1 && c.guard_reserve == 0.0);
  c.frequency_hz = 1.0;
  c.accel.amplitudes = zv_a, c.accel.times = zv_t, c.accel.count = 2;
  c.predict = 0;
  CHECK(inshape_filter_create(&c, &f) == INSHAPE_OK);
  {
    inshape_output o;
    inshape_filter_update(f, 1.0, &o);
    CHECK(o.predicted_stop != o.predicted_stop); /* NaN */
  }
  inshape_filter_destroy(f);
}

int main(void) {
  test_field_names();
  test_vocabulary();
  test_step_through_zv();
  test_dual_named_block_and_retune();
  test_errors_and_vibration();
  if (failures) fprintf(stderr, "%d check(s) failed\n", failures);
  else printf("C API: all checks passed\n");
  return failures ? EXIT_FAILURE : EXIT_SUCCESS;
}
