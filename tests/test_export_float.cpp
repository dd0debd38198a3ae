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
  if (!c.range) EXPECT_GE(d.releases, 3u) << c.name;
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
