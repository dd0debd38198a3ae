// `inshape export`: options and errors, the JSON tables against the C++ filter's digitized shapers
// (parsed back and run through an independent convolution), what ties the ST, XML and C files to the
// one real-time step. The C is run by tests/test_export_c.cpp, the ST by tests/python/test_export_st.py.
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
#include "inshape/spec.hpp"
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
  c.accel_shaper = parse_shaper("zv", mode);
  c.decel_shaper = parse_shaper("zv-zo", mode);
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
      {"--format fortran --accel-shaper zv --sample-time 0.01 --frequency 1", "--format"},
      {"--format c --accel-shaper nope --sample-time 0.01 --frequency 1", "nope"},
      {"--format c --accel-shaper zv --sample-time -1 --frequency 1", "--sample-time"},
      {"--format c --accel-shaper zv --sample-time 0.01 --name 9lives --frequency 1", "--name"},
      {"--format c --accel-shaper zv --sample-time 0.01 --name a__b --frequency 1", "--name"},
      {"--format c --accel-shaper zv --sample-time 0.01 --policy lazy --frequency 1", "--policy"},
      {"--format c --accel-shaper zv --sample-time 0.4 --frequency 1", "sampl"},  // too coarse for a 1 Hz mode
      {"--format c --accel-shaper zv --decel-shaper zv-zo --sample-time 0.01 --dip-return-fraction 2 --frequency 1", "--dip-return-fraction: must be a number in [0, 1], got 2"},
      {"--format st --accel-shaper zv --decel-shaper zv-zo --frequency 0.001 --sample-time 0.0005", "ring of"},
      {"--format c --accel-shaper zv --sample-time 0.01 --name crane-x --frequency 1", "--name"},
      {"--format st --accel-shaper zv --sample-time 0.01 --name filter --frequency 1", "Structured Text keyword"},  // the bench's instance
      {"--format c --accel-shaper zv --sample-time 0.01 --name end_if --frequency 1", "Structured Text keyword"},
      {"--format c --accel-shaper zv --sample-time 0.01 --name _x --frequency 1", "--name"},
      // hoisting and limits
      {"--format c --accel-shaper zv --cable-length 5 --cable-length-range 12:2 --sample-time 0.01", "--cable-length-range"},
      {"--format c --accel-shaper zv --cable-length 5 --cable-length-range two:12 --sample-time 0.01", "MIN:MAX"},
      {"--format c --accel-shaper zv --cable-length 5 --cable-length-range 2 --sample-time 0.01", "MIN:MAX"},
      {"--format c --accel-shaper zv --cable-length 20 --cable-length-range 2:12 --sample-time 0.01", "must lie in the range"},
      {"--format c --accel-shaper zv --frequency 1 --frequency-range 0.5:3 --sample-time 0.1", "--frequency-range: at"},
      {"--format st --accel-shaper zv --cable-length 5 --cable-length-range 12:2 --sample-time 0.01", "--cable-length-range"},
      {"--format st --accel-shaper zv --frequency 1 --frequency-range 0.5:3 --sample-time 0.1", "--frequency-range: at"},
      {"--format c --accel-shaper zv --sample-time 0.01 --clamp --frequency 1", "--clamp"},
      {"--format c --accel-shaper zv --sample-time 0.01 --max-velocity 0 --frequency 1", "--max-velocity: must be a number > 0 (infinity: no limit), got 0"},
      // the TcUnit bench is an ST option; its names (Passed, TolV, ...) are reserved as the bench's
      {"--format st --accel-shaper zv --sample-time 0.01 --st-test junit --frequency 1", "--st-test: 'junit' is not one of portable, tcunit"},
      {"--format c --accel-shaper zv --sample-time 0.01 --st-test tcunit --frequency 1", "--st-test: only with --format st"},
      {"--format st --accel-shaper zv --sample-time 0.01 --name Passed --frequency 1", "Structured Text keyword"},
      // a mode is required (no silent 1 Hz), as shape requires one
      {"--format c --accel-shaper zv --sample-time 0.01", "export: the mode to export the filter for is required: --frequency HZ"},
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


// The exported files are run, not pinned (tests/test_export_c.cpp runs the C against the C++ filter,
// tests/python/test_export_st.py the ST): here what holds them together. The ST block is one text
// whichever bench comes with it, and the XML carries that block's body and interface, in the
// <xhtml:p><![CDATA[...]]> form every importer reads (--plcopen-flavor codesys: CODESYS's own form).
TEST(Export, StructuredTextAndPlcOpenCarryOneBlock) {
  const fs::path dir = fresh_dir("st");
  const std::string args = "export --format st --accel-shaper zv --decel-shaper zv-zo:fit --frequency 0.5 --sample-time 0.05 "
                           "--name CraneSway --output ";
  const inshape_test::CliRun r = cli(args + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path tc_dir = fresh_dir("st_tcunit");
  const inshape_test::CliRun t = cli(args + tc_dir.string() + " --st-test tcunit");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_FALSE(fs::exists(tc_dir / "CraneSway_test.st"));
  EXPECT_TRUE(fs::exists(tc_dir / "FB_CraneSway_Test.st"));
  const std::string st = slurp((dir / "CraneSway.st").string());
  EXPECT_EQ(slurp((tc_dir / "CraneSway.st").string()), st);
  const std::string xml = slurp((dir / "CraneSway.xml").string());
  for (const char* s : {"pouType=\"functionBlock\"", "<inputVars>", "name=\"Command\"", "name=\"PredictedStop\"",
                        "<localVars constant=\"true\">", "<ST>", "xmlns:xhtml=\"http://www.w3.org/1999/xhtml\"",
                        "<xhtml:p><![CDATA["})
    EXPECT_NE(xml.find(s), std::string::npos) << s;
  // The CDATA is the .st file's body, character for character.
  const std::size_t c0 = xml.find("<![CDATA[") + 9, c1 = xml.find("]]></xhtml:p>");
  ASSERT_NE(c1, std::string::npos);
  const std::string body = xml.substr(c0, c1 - c0);
  EXPECT_NE(st.find(body), std::string::npos);
  EXPECT_NE(body.find("(* isf_step *)"), std::string::npos);  // the translated step
  const fs::path cs_dir = fresh_dir("st_codesys");
  const inshape_test::CliRun c = cli(args + cs_dir.string() + " --plcopen-flavor codesys");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const std::string cs = slurp((cs_dir / "CraneSway.xml").string());
  EXPECT_NE(cs.find("<xhtml xmlns=\"http://www.w3.org/1999/xhtml\">"), std::string::npos);
  EXPECT_EQ(cs.find("CDATA"), std::string::npos);
  EXPECT_EQ(slurp((cs_dir / "CraneSway.st").string()), st);
  const inshape_test::CliRun bad = cli("export --format c --accel-shaper zv --frequency 0.5 --sample-time 0.05 "
                                       "--plcopen-flavor codesys --output " + cs_dir.string());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--plcopen-flavor"), std::string::npos) << bad.err;
  for (const fs::path& d : {dir, tc_dir, cs_dir}) fs::remove_all(d);
}

// The exported C is the step's own text (src/core/step/filter_step.h and step_*.h, unchanged) and its state layout
// (src/core/step/filter_state.h, renamed): no second copy of the algorithm exists to drift.
TEST(Export, TheCIsTheRealTimeStepsOwnText) {
  const fs::path dir = fresh_dir("ctext");
  const inshape_test::CliRun r = cli("export --format c --accel-shaper zv --decel-shaper zv-zo --cable-length 4 "
                                     "--cable-length-range 2:8 --sample-time 0.05 --name hoist_crane --output " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string c = slurp((dir / "hoist_crane.c").string()), h = slurp((dir / "hoist_crane.h").string());
  // Every part of the step (src/core/sources.cmake lists them in order), verbatim and in that order.
  std::size_t at = 0, total = 0;
  for (const char* part : {"filter_step.h", "step_rings.h", "step_split.h", "step_guard.h", "step_update.h", "step_predict.h"}) {
    const std::string step = slurp((fs::path(INSHAPE_SOURCE_DIR) / "src" / "core" / "step" / part).string());
    total += step.size();
    const std::size_t found = c.find(step, at);
    EXPECT_NE(found, std::string::npos) << "hoist_crane.c does not carry src/core/step/" << part << " verbatim, in order";
    if (found != std::string::npos) at = found + step.size();
  }
  ASSERT_GT(total, 10000u);
  for (const char* s : {"typedef struct hoist_crane_isf_state", "double u[hoist_crane_RING];", "hoist_crane_set_cable_length",
                        "hoist_crane_set_frequency", "hoist_crane_frequency"})
    EXPECT_NE(h.find(s), std::string::npos) << s;
  fs::remove_all(dir);
}

TEST(Export, DescribeCarriesDriveLimitsAndTheHoistingCapacity) {
  FilterConfig c;
  c.sample_period = 0.01;
  c.mode = Mode(1.0);  // required (issue 26): a filter is never silently 1 Hz
  c.accel_shaper = parse_shaper("zv", *c.mode);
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

}  // namespace
