// `inshape export --format c --precision float` against the C++ OperatorFilter (double): the float C,
// built by gcc and clang (when installed) at -O0 and -O2 with the strict flags (tests/CMakeLists.txt),
// runs 2e5 samples of random operator maneuvers (tests/float_compare.hpp) and must stay within the
// float variant's stated bounds (docs/deploy.md, "Float"): velocity within 1e-4 of max(1, |v|),
// position and predicted stop within 1e-4 command unit x s (E-stop: 1e-6 and 1e-5), exactly 0 at rest,
// the same status bits and retune results; on its own, its position is the sum of Ts x its float
// outputs (1e-9) and a release comes to rest where its predicted stop said (1e-6). With clamping 2e-3 / 3e-3, and the status may differ on a
// few samples: a change within float rounding of the acceleration limit is clamped by one filter only,
// and the clamped output feeds the next sample's limit (the guard's binding bounds amplify the same way).
// The drift over 1e9 samples is measured by `make float-drift` (tests/float_drift.cpp), not here.
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include <filesystem>

#include "cli_run.hpp"
#include "float_compare.hpp"
#include "inshape/spec.hpp"

extern "C" {
#include "flt_all.h"
}

namespace {

using namespace inshape;
using inshape_float::FloatFilter;

FilterConfig config(const char* accel, const char* decel, bool estop, double ts) {
  FilterConfig c;
  c.sample_period = ts;
  c.mode = Mode::from_cable_length(5.0);
  c.accel_shaper = parse_shaper(accel, *c.mode);
  if (decel) c.decel_shaper = parse_shaper(decel, *c.mode);
  c.estop = estop;
  return c;
}

struct Case {
  std::string name;
  FloatFilter gen;
  FilterConfig config;
  std::optional<HoistRange> range;
  double tol_v = 1e-4, tol_x = 1e-4;  // velocity (of max(1, |v|)); position and predicted stop
  std::size_t status_may_differ = 0;  // samples
};

// Keep in sync with inshape_float_case() in tests/CMakeLists.txt: each configuration, compiled four ways.
#ifdef INSHAPE_FLOAT_NO_CLANG
#define INSHAPE_FLOAT_VARIANTS(base, make) {#base "_gcc_O0", make(base##_gcc_O0)}, {#base "_gcc_O2", make(base##_gcc_O2)}
#else
#define INSHAPE_FLOAT_VARIANTS(base, make)                                            \
  {#base "_gcc_O0", make(base##_gcc_O0)}, {#base "_gcc_O2", make(base##_gcc_O2)},     \
      {#base "_clang_O0", make(base##_clang_O0)}, {#base "_clang_O2", make(base##_clang_O2)}
#endif

std::vector<Case> cases() {
  std::vector<Case> v;
  const FilterConfig zvzo = config("zv", "zv-zo", false, 0.001);
  const FilterConfig estop = config("zv", nullptr, true, 0.01);
  FilterConfig clamp = config("zv", "zv-zo", false, 0.01);
  // The limits as the float export holds them (0.8 -> 0.8f): a command of 0.8f is then in range
  // for both filters (with 0.8 it is 1.2e-8 above it for the double one and held).
  clamp.limits.max_velocity = static_cast<double>(0.8f);
  clamp.limits.max_acceleration = static_cast<double>(0.6f);
  clamp.limits.clamp = true;
  clamp.max_command = static_cast<double>(0.8f);  // the export's default: the max velocity
  HoistRange h;
  h.by_cable_length = true;
  h.min = 2;
  h.max = 12;
  const FilterConfig hoist = hoisting_config(config("zv", "zv-zo", false, 0.004), h);
  struct Named {
    const char* name;
    FloatFilter gen;
  };
#define F INSHAPE_FLOAT_FILTER
#define FH(N) INSHAPE_FLOAT_FILTER_HOIST(N, set_cable_length)
  const std::vector<Named> zvzo_v = {INSHAPE_FLOAT_VARIANTS(flt_zvzo, F)};
  const std::vector<Named> estop_v = {INSHAPE_FLOAT_VARIANTS(flt_estop, F)};
  const std::vector<Named> clamp_v = {INSHAPE_FLOAT_VARIANTS(flt_clamp, F)};
  const std::vector<Named> hoist_v = {INSHAPE_FLOAT_VARIANTS(flt_hoist, FH)};
  for (const Named& n : zvzo_v) v.push_back({n.name, n.gen, zvzo, std::nullopt});
  for (const Named& n : estop_v) v.push_back({n.name, n.gen, estop, std::nullopt, 1e-6, 1e-5});
  for (const Named& n : clamp_v) v.push_back({n.name, n.gen, clamp, std::nullopt, 2e-3, 3e-3, 50});
  for (const Named& n : hoist_v) v.push_back({n.name, n.gen, hoist, h});
#undef F
#undef FH
  return v;
}

class ExportFloat : public testing::TestWithParam<int> {};

TEST_P(ExportFloat, FollowsTheDoubleFilterOnRandomManeuvers) {
  Case c = cases()[static_cast<std::size_t>(GetParam())];
  const std::size_t n = 200000;
  const inshape_float::Drift d = inshape_float::compare(c.config, c.range, c.gen, n, 4321u);
  std::printf("%s: %zu samples: velocity %.3g (relative to max(1, |v|)), position %.3g, predicted stop %.3g "
              "(|x| up to %.3g); status differs on %zu, %zu at rest (%zu not 0), %zu retunes, %zu rejected\n",
              c.name.c_str(), d.samples, d.dv, d.dx, d.ds, d.max_x, d.status_differs, d.at_rest, d.rest_not_zero,
              d.retunes, d.rejected);
  std::printf("  on its own: position against sum Ts y %.3g, predicted stop at %zu releases against the rest %.3g\n",
              d.dx_own, d.releases, d.stop_own);
  EXPECT_LT(d.dv, c.tol_v) << c.name;
  EXPECT_LT(d.dx, c.tol_x) << c.name;
  EXPECT_LT(d.ds, c.tol_x) << c.name;
  EXPECT_LE(d.status_differs, c.status_may_differ) << c.name << " first at sample " << d.first_status_diff.value_or(0);
  EXPECT_GT(d.at_rest, 2000u) << c.name;  // rests were reached
  // On its own: the position is the sum of its own float outputs, and a release stops where it said.
  EXPECT_LT(d.dx_own, 1e-9) << c.name;
  EXPECT_LT(d.stop_own, 1e-6) << c.name;  // the release's float outputs round (2^-24 of the speed)
  if (!c.range) {
    EXPECT_GE(d.releases, 3u) << c.name;
  }
  EXPECT_EQ(d.rest_not_zero, 0u) << c.name << " first at sample " << d.first_rest_not_zero.value_or(0) << ": float "
                                 << d.rest_float << ", double " << d.rest_double;
  EXPECT_GT(d.flagged, 0u) << c.name;  // the invalid samples were exercised
  EXPECT_GT(d.max_x, 1.0) << c.name;   // the maneuvers moved
  if (c.range) {
    EXPECT_GT(d.retunes, 50u) << c.name;
    EXPECT_GT(d.rejected, 3u) << c.name;
    EXPECT_EQ(d.retune_differs, 0u) << c.name;
  }
}

// Issue 22: the float export at rest through retunes every 0.1..1.5 s, which keep a switch in flight
// or pending nearly all the time. A held command settles all the same (the switch in flight ends, the
// pipelines re-anchor): at every sample of a rest (the command 0 for longer than the capacity, and no
// sample held by the guard within the capacity: its pulse goes through the acceleration shaper) the
// float output and the double filter's are exactly 0, and the float export's pipeline levels (double) are within the
// largest |command| given. Before, the levels were re-anchored only with no switch in flight and
// wandered (to +-4 at command 0): the double filter's rest was their rounding (1e-15) and the float's
// an ulp of 4 (2.4e-7) once a level's float rounding no longer matched the other's (docs/deploy.md,
// "Float"; 3647 of 3.2e6 rest samples of `float_drift 2e8 hoist-4ms` then).
TEST(ExportFloatHoist, RestsAreExactlyZeroThroughRetunesInFlight) {
  HoistRange h;
  h.by_cable_length = true;
  h.min = 2;
  h.max = 12;
  const double ts = 0.004;
  const FilterConfig c = hoisting_config(config("zv", "zv-zo", false, ts), h);
  OperatorFilter filter(c);
  auto s = std::make_unique<flt_hoist_gcc_O2_state>();
  flt_hoist_gcc_O2_init(s.get());
  // (On the step before the fix, these seeds' run had 2505 float rest samples not 0 of 54337, 47490
  // double ones, levels up to 4.2 at rest.)
  inshape_float::Maneuvers m(ts, 26u);
  std::mt19937_64 rng(1026u);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const auto gap = [&] { return static_cast<std::size_t>((0.1 + 1.4 * uni(rng)) / ts); };
  const std::vector<double> grid = hoist_grid(h);
  const std::size_t n = 300000, capacity = filter.capacity_samples();
  std::size_t next_retune = gap(), zero_run = 0, rests = 0, float_not_zero = 0, double_not_zero = 0, outside = 0,
              retunes = 0, pending = 0, differs = 0;
  std::size_t last_held = 0;  // by either filter
  double max_u = 0, max_level = 0;
  FilterOutput out;
  for (std::size_t k = 0; k < n; ++k) {
    if (k == next_retune) {
      next_retune += gap();
      const float value = static_cast<float>(h.min + (h.max - h.min) * uni(rng));
      const double point = grid[hoist_grid_index(grid, static_cast<double>(value))];
      const Status want = filter.retune(hoisting_prepare(filter, c, h.frequency_of(point)));
      differs += flt_hoist_gcc_O2_set_cable_length(s.get(), value) != static_cast<std::uint32_t>(want);
      ++retunes;
      pending += want == Status::kRetunePending;
    }
    const float u = m.next();
    const Status ws = filter.update(static_cast<double>(u), out);
    const float y = flt_hoist_gcc_O2_step(s.get(), u);
    if (has(ws, Status::kDirectionHeld) || (s->status & static_cast<std::uint32_t>(Status::kDirectionHeld)) != 0)
      last_held = k;
    if (std::isfinite(u) && std::abs(u) < 1e12f) max_u = std::max(max_u, static_cast<double>(std::abs(u)));
    zero_run = u == 0.0f ? zero_run + 1 : 0;
    if (zero_run > capacity + 1 && k > last_held + capacity) {
      ++rests;
      float_not_zero += y != 0.0f;
      double_not_zero += out.velocity != 0.0;
      const double level = std::max(std::abs(s->accel.level), std::abs(s->decel.level));
      outside += level > max_u;
      max_level = std::max(max_level, level);
    }
  }
  std::printf("flt_hoist_gcc_O2: %zu rest samples (float not 0 %zu, double not 0 %zu, a level above max |u| %.3g: "
              "%zu, largest %.3g), %zu retunes (%zu pending)\n",
              rests, float_not_zero, double_not_zero, max_u, outside, max_level, retunes, pending);
  EXPECT_GT(rests, 10000u);
  EXPECT_GT(pending, retunes / 2);  // a switch was in flight for most retunes
  EXPECT_EQ(differs, 0u);
  EXPECT_EQ(float_not_zero, 0u);
  EXPECT_EQ(double_not_zero, 0u);
  EXPECT_EQ(outside, 0u);
}

// --precision: double or float, and float only for the C export; each refusal names the option and
// what is allowed, and writes nothing.
TEST(ExportFloatCli, BadPrecisionIsRefusedNamingIt) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "inshape_test_export_float_cli";
  fs::remove_all(dir);
  const std::string common = " --accel-shaper zv --decel-shaper zv-zo --cable-length 5 --sample-time 0.01 --output " + dir.string();
  const inshape_test::CliRun bad = inshape_test::run_cli("export --format c --precision single" + common);
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.err.find("--precision"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("single"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("double"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("float"), std::string::npos) << bad.err;
  for (const char* format : {"st", "json"}) {
    const inshape_test::CliRun r = inshape_test::run_cli(std::string("export --format ") + format + " --precision float" + common);
    EXPECT_NE(r.exit_code, 0) << format;
    EXPECT_NE(r.err.find("--precision float: only with --format c"), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists(dir));
  // The float export itself: float API, the real type float, its RAM below the double one's.
  const inshape_test::CliRun f = inshape_test::run_cli("export --format c --precision float --name fl" + common);
  ASSERT_EQ(f.exit_code, 0) << f.err;
  const inshape_test::CliRun d = inshape_test::run_cli("export --format c --name db" + common);
  ASSERT_EQ(d.exit_code, 0) << d.err;
  const std::string fh = inshape_test::slurp((dir / "fl.h").string()), dh = inshape_test::slurp((dir / "db.h").string());
  EXPECT_NE(fh.find("float fl_step(fl_state *s, float command);"), std::string::npos);
  EXPECT_NE(fh.find("typedef float fl_isf_real;"), std::string::npos);
  EXPECT_NE(dh.find("double db_step(db_state *s, double command);"), std::string::npos);
  const auto bytes = [](const std::string& h, const std::string& n) {
    const std::size_t at = h.find("#define " + n + "_STATE_BYTES ");
    return at == std::string::npos ? 0.0 : std::stod(h.substr(at + n.size() + 21));
  };
  EXPECT_GT(bytes(fh, "fl"), 0.0);
  EXPECT_LT(bytes(fh, "fl"), 0.75 * bytes(dh, "db"));
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Cases, ExportFloat, testing::Range(0, static_cast<int>(cases().size())),
                         [](const testing::TestParamInfo<int>& i) { return cases()[static_cast<std::size_t>(i.param)].name; });

}  // namespace
