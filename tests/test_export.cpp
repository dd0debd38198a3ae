// `inshape export`: options and errors, the JSON tables against the C++ filter's digitized shapers
// (parsed back and run through an independent convolution), and the Structured Text / PLCopen XML
// output against golden files (tests/golden/; INSHAPE_UPDATE_GOLDEN=1 rewrites them). The ST is run
// and syntax-checked by tests/python/test_export_st.py.
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.hpp"
#include "inshape/filter_export.hpp"
#include "inshape/filter.hpp"

namespace {

namespace fs = std::filesystem;
using namespace inshape;

using inshape_test::slurp;

// The CLI through the shared runner (tests/cli_run.hpp).
inshape_test::CliRun cli(const std::string& args) { return inshape_test::run_cli(args); }

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(testing::TempDir()) / ("inshape_export_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  return d;
}

TEST(Export, JsonTablesAreTheFiltersAndReproduceItsOutput) {
  const fs::path dir = fresh_dir("json");
  const inshape_test::CliRun r = cli("export --format json --accel-shaper zv --decel-shaper zv-zo --frequency 0.5 --damping 0.05 "
                    "--sample-time 0.01 --name crane_x --output " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("crane_x.json"), std::string::npos);
  const auto j = nlohmann::json::parse(slurp((dir / "crane_x.json").string()));
  EXPECT_EQ(j["kind"], "dual");
  EXPECT_EQ(j["policy"], "balanced");
  EXPECT_DOUBLE_EQ(j["sample_period_s"].get<double>(), 0.01);
  // The tables are the filter's: the library digitizes the same shapers to the same taps.
  const Mode mode(0.5, 0.05);
  FilterConfig c;
  c.sample_period = 0.01;
  c.mode = mode;
  c.accel_shaper = shaper_from_name("zv", mode);
  c.decel_shaper = shaper_from_name("zv-zo", mode);
  const DigitalShaper a = DigitalShaper::from(*&c.accel_shaper, 0.01, mode);
  ASSERT_EQ(j["accel"]["amplitude"].size(), a.taps());
  for (std::size_t i = 0; i < a.taps(); ++i) {
    EXPECT_EQ(j["accel"]["amplitude"][i].get<double>(), a.amplitude(i));  // exact round trip
    EXPECT_EQ(j["accel"]["delay_samples"][i].get<std::uint32_t>(), a.delay(i));
  }
  // Single mode is the plain convolution y[k] = sum A_j u[k - d_j] of the sampled command: the JSON
  // tables alone (a port's view) reproduce the library's single-mode output on a jogging trace.
  FilterConfig single = c;
  single.decel_shaper.reset();
  OperatorFilter f(single);
  std::vector<double> u(3000);
  for (std::size_t k = 0; k < u.size(); ++k) u[k] = (k / 150) % 3 == 0 ? 0.0 : ((k / 150) % 3 == 1 ? 0.6 : -0.3);
  FilterOutput o;
  double worst = 0;
  for (std::size_t k = 0; k < u.size(); ++k) {
    f.update(u[k], o);
    double y = 0;
    for (std::size_t t = 0; t < j["accel"]["amplitude"].size(); ++t) {
      const auto d = j["accel"]["delay_samples"][t].get<std::size_t>();
      if (k >= d) y += j["accel"]["amplitude"][t].get<double>() * u[k - d];
    }
    worst = std::max(worst, std::abs(y - o.velocity));
  }
  EXPECT_LT(worst, 1e-12);
  // Zero overtravel survives digitizing: sum A d = 0 for the deceleration table (seed eq 2).
  EXPECT_NEAR(j["decel"]["moment_samples"].get<double>(), 0.0, 1e-9);
  fs::remove_all(dir);
}

TEST(Export, BadInputIsRejectedNamingItAndWritesNothing) {
  const fs::path dir = fresh_dir("bad");
  struct Bad {
    std::string args, message;
  } bad[] = {
      {"--format fortran --accel-shaper zv --sample-time 0.01", "--format"},
      {"--format c --accel-shaper nope --sample-time 0.01", "nope"},
      {"--format c --accel-shaper zv --sample-time -1", "--sample-time"},
      {"--format c --accel-shaper zv --sample-time 0.01 --name 9lives", "--name"},
      {"--format c --accel-shaper zv --sample-time 0.01 --name a__b", "--name"},
      {"--format c --accel-shaper zv --sample-time 0.01 --policy lazy", "--policy"},
      {"--format c --accel-shaper zv --sample-time 0.4", "sampl"},  // too coarse for a 1 Hz mode
      {"--format c --accel-shaper zv --decel-shaper zv-zo --sample-time 0.01 --dip-return-fraction 2", "--dip-return-fraction: must be a number in [0, 1], got 2"},
      {"--format st --accel-shaper zv --decel-shaper zv-zo --frequency 0.001 --sample-time 0.0005", "ring of"},
      {"--format c --accel-shaper zv --sample-time 0.01 --name crane-x", "--name"},
      {"--format st --accel-shaper zv --sample-time 0.01 --name filter", "Structured Text keyword"},  // the bench's instance
      {"--format c --accel-shaper zv --sample-time 0.01 --name end_if", "Structured Text keyword"},
      {"--format c --accel-shaper zv --sample-time 0.01 --name _x", "--name"},
      // hoisting and limits
      {"--format c --accel-shaper zv --cable-length 5 --cable-length-range 12:2 --sample-time 0.01", "--cable-length-range"},
      {"--format c --accel-shaper zv --cable-length 5 --cable-length-range two:12 --sample-time 0.01", "MIN:MAX"},
      {"--format c --accel-shaper zv --cable-length 5 --cable-length-range 2 --sample-time 0.01", "MIN:MAX"},
      {"--format c --accel-shaper zv --cable-length 20 --cable-length-range 2:12 --sample-time 0.01", "must lie in the range"},
      {"--format c --accel-shaper zv --frequency 1 --frequency-range 0.5:3 --sample-time 0.1", "--frequency-range: at"},
      {"--format st --accel-shaper zv --cable-length 5 --cable-length-range 12:2 --sample-time 0.01", "--cable-length-range"},
      {"--format st --accel-shaper zv --frequency 1 --frequency-range 0.5:3 --sample-time 0.1", "--frequency-range: at"},
      {"--format c --accel-shaper zv --sample-time 0.01 --clamp", "--clamp"},
      {"--format c --accel-shaper zv --sample-time 0.01 --max-velocity 0", "--max-velocity: must be a finite number > 0, got 0"},
      // the TcUnit bench is an ST option; its names (Passed, TolV, ...) are reserved as the bench's
      {"--format st --accel-shaper zv --sample-time 0.01 --st-test junit", "--st-test: 'junit' is not one of portable, tcunit"},
      {"--format c --accel-shaper zv --sample-time 0.01 --st-test tcunit", "--st-test: only with --format st"},
      {"--format st --accel-shaper zv --sample-time 0.01 --name Passed", "Structured Text keyword"},
  };
  for (const Bad& b : bad) {
    const inshape_test::CliRun r = cli("export " + b.args + " --output " + dir.string());
    EXPECT_EQ(r.exit_code, 2) << b.args;
    EXPECT_NE(r.err.find(b.message), std::string::npos) << b.args << ": " << r.err;
    EXPECT_TRUE(r.out.empty());
    EXPECT_FALSE(fs::exists(dir) && !fs::is_empty(dir)) << b.args;
  }
  EXPECT_NE(cli("export --format c --accel-shaper zv --decel-shaper zv-zo --estop --sample-time 0.01 --output " +
                dir.string()).exit_code, 0);
}

// `file` in `dir` equals tests/golden/`file` (INSHAPE_UPDATE_GOLDEN=1 rewrites the golden file instead).
void expect_golden(const fs::path& dir, const std::string& file) {
  const fs::path golden = fs::path(INSHAPE_SOURCE_DIR) / "tests" / "golden" / file;
  const std::string got = slurp((dir / file).string());
  ASSERT_FALSE(got.empty()) << file;
  if (std::getenv("INSHAPE_UPDATE_GOLDEN")) {
    std::ofstream(golden, std::ios::binary) << got;
    return;
  }
  EXPECT_EQ(got, slurp(golden.string())) << file << " differs from tests/golden/" << file
                                         << " (INSHAPE_UPDATE_GOLDEN=1 ctest -R Export rewrites it after review)";
}

// Golden files: the exported ST and PLCopen XML for one configuration. A change in the printer or
// in the digitized tables shows up here as a diff to review.
TEST(Export, StructuredTextAndPlcOpenMatchGoldenFiles) {
  const fs::path dir = fresh_dir("st");
  const inshape_test::CliRun r = cli("export --format st --accel-shaper zv --decel-shaper zv-zo:fit --frequency 0.5 --sample-time 0.05 "
                    "--name CraneSway --output " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"CraneSway.st", "CraneSway.xml", "CraneSway_test.st"}) expect_golden(dir, f);
  // The TcUnit test suite of the same configuration (tests/python/test_export_st.py runs it and checks
  // that it carries the portable bench's vectors).
  const fs::path tc_dir = fresh_dir("st_tcunit");
  const inshape_test::CliRun t = cli("export --format st --st-test tcunit --accel-shaper zv --decel-shaper zv-zo:fit "
                                     "--frequency 0.5 --sample-time 0.05 --name CraneSway --output " + tc_dir.string());
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_FALSE(fs::exists(tc_dir / "CraneSway_test.st"));
  EXPECT_EQ(slurp((tc_dir / "CraneSway.st").string()), slurp((dir / "CraneSway.st").string()));
  expect_golden(tc_dir, "FB_CraneSway_Test.st");
  fs::remove_all(tc_dir);
  // The XML carries the ST body and the block interface.
  const std::string xml = slurp((dir / "CraneSway.xml").string());
  for (const char* s : {"pouType=\"functionBlock\"", "<inputVars>", "name=\"Command\"", "name=\"PredictedStop\"",
                        "<localVars constant=\"true\">", "<ST>", "END_IF;"})
    EXPECT_NE(xml.find(s), std::string::npos) << s;
  fs::remove_all(dir);
}

TEST(Export, DescribeCarriesDriveLimitsAndTheHoistingCapacity) {
  FilterConfig c;
  c.sample_period = 0.01;
  c.accel_shaper = shaper_from_name("zv", c.mode);
  c.limits.max_velocity = 1.0;
  c.limits.clamp = true;
  const FilterDescription d = describe_filter(c, "x");
  EXPECT_EQ(d.limits.max_velocity, 1.0);
  EXPECT_TRUE(d.limits.clamp);
  EXPECT_EQ(d.capacity, OperatorFilter(c).capacity_samples());
  EXPECT_GE(d.ring_size, d.capacity + 2);
  EXPECT_EQ(d.ring_size & (d.ring_size - 1), 0u);
  EXPECT_FALSE(d.dual);
  EXPECT_FALSE(d.hoisting);
  // Hoisting from 1 Hz down to 0.25 Hz: the capacity holds the ZV at 0.25 Hz (half a period, 2 s).
  HoistRange r;
  r.min = 0.25;
  r.max = 2.0;
  const FilterDescription h = describe_hoisting_filter(c, r, "x");
  EXPECT_TRUE(h.hoisting);
  EXPECT_GE(h.capacity, 204u);  // ceil(2 s / Ts) + 4, as OperatorFilter sizes a retune capacity
  EXPECT_LE(h.capacity, 205u);
  EXPECT_EQ(h.capacity, OperatorFilter(hoisting_config(c, r)).capacity_samples());
  EXPECT_EQ(h.bench.retunes.size(), 6u);
  c.max_shaper_duration_s = 3;
  EXPECT_THROW(describe_filter(c, "x"), std::invalid_argument);
}

// The files go through the CLI's output helper: a symlink in the output directory stays a symlink
// (its target gets the file), and nothing is left half written.
TEST(Export, WritesThroughSymlinksAndLeavesNoTemporaries) {
  const fs::path dir = fresh_dir("links");
  fs::create_directories(dir / "real");
  std::ofstream(dir / "real" / "old.json") << "old";
  fs::create_symlink(dir / "real" / "old.json", dir / "crane_l.json");
  const inshape_test::CliRun r = cli("export --format json --accel-shaper zv --frequency 0.5 --sample-time 0.01 "
                                     "--name crane_l --output " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(dir / "crane_l.json"));
  EXPECT_NE(slurp((dir / "real" / "old.json").string()).find("\"crane_l\""), std::string::npos);
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) entries += e.path().filename() != "real";
  EXPECT_EQ(entries, 1u);  // crane_l.json only: no temporaries
  fs::remove_all(dir);
}

// Golden files for the hoisting C and ST exports (the same configuration) and an ST block with
// clamping drive limits.
TEST(Export, HoistingCAndClampingStMatchGoldenFiles) {
  const fs::path dir = fresh_dir("golden2");
  const inshape_test::CliRun a = cli("export --format c --accel-shaper zv --decel-shaper zv-zo --cable-length 4 "
                                     "--cable-length-range 2:8 --sample-time 0.05 --name hoist_crane --output " + dir.string());
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const inshape_test::CliRun b = cli("export --format st --accel-shaper zv --decel-shaper zv-zo --frequency 0.5 --sample-time 0.05 "
                                     "--max-velocity 0.8 --max-acceleration 0.5 --clamp --name ClampSway --output " + dir.string());
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const inshape_test::CliRun c = cli("export --format st --accel-shaper zv --decel-shaper zv-zo --cable-length 4 "
                                     "--cable-length-range 2:8 --sample-time 0.05 --name HoistSway --output " + dir.string());
  ASSERT_EQ(c.exit_code, 0) << c.err;
  for (const char* f : {"hoist_crane.h", "hoist_crane.c", "hoist_crane_test.c", "ClampSway.st", "HoistSway.st", "HoistSway.xml",
                        "HoistSway_test.st"})
    expect_golden(dir, f);
  fs::remove_all(dir);
}

}  // namespace
