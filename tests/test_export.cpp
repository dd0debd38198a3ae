// `inshape export`: options and errors, the JSON tables against the C++ filter's digitized shapers
// (parsed back and run through an independent convolution), and the Structured Text / PLCopen XML
// output against golden files (tests/golden/; INSHAPE_UPDATE_GOLDEN=1 rewrites them). The ST is run
// and syntax-checked by tests/python/test_export_st.py.
#include <sys/wait.h>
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

#include "inshape/filter_export.hpp"
#include "inshape/filter.hpp"

namespace {

namespace fs = std::filesystem;
using namespace inshape;

struct CliResult {
  int code;
  std::string out, err;
};

CliResult cli(const std::string& args) {
  static int calls = 0;
  const std::string err_file = testing::TempDir() + "inshape_export_err_" + std::to_string(getpid()) + "_" +
                               std::to_string(++calls);
  CliResult r{-1, {}, {}};
  FILE* p = popen((std::string(INSHAPE_CLI) + " " + args + " 2>" + err_file).c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int st = pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  std::ifstream in(err_file);
  std::stringstream ss;
  ss << in.rdbuf();
  r.err = ss.str();
  std::remove(err_file.c_str());
  return r;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(testing::TempDir()) / ("inshape_export_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  return d;
}

TEST(Export, JsonTablesAreTheFiltersAndReproduceItsOutput) {
  const fs::path dir = fresh_dir("json");
  const CliResult r = cli("export --format json --accel-shaper zv --decel-shaper zv-zo --frequency 0.5 --damping 0.05 "
                    "--sample-time 0.01 --name crane_x --output " + dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("crane_x.json"), std::string::npos);
  const auto j = nlohmann::json::parse(slurp(dir / "crane_x.json"));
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
      {"--format c --accel-shaper zv --decel-shaper zv-zo --sample-time 0.01 --dip-return-fraction 2", "dip return"},
      {"--format st --accel-shaper zv --decel-shaper zv-zo --frequency 0.001 --sample-time 0.0005", "ring of"},
      {"--format c --accel-shaper zv --sample-time 0.01 --name crane-x", "--name"},
      {"--format st --accel-shaper zv --sample-time 0.01 --name filter", "Structured Text keyword"},  // the bench's instance
      {"--format c --accel-shaper zv --sample-time 0.01 --name end_if", "Structured Text keyword"},
      {"--format c --accel-shaper zv --sample-time 0.01 --name _x", "--name"},
  };
  for (const Bad& b : bad) {
    const CliResult r = cli("export " + b.args + " --output " + dir.string());
    EXPECT_EQ(r.code, 2) << b.args;
    EXPECT_NE(r.err.find(b.message), std::string::npos) << b.args << ": " << r.err;
    EXPECT_TRUE(r.out.empty());
    EXPECT_FALSE(fs::exists(dir) && !fs::is_empty(dir)) << b.args;
  }
  EXPECT_NE(cli("export --format c --accel-shaper zv --decel-shaper zv-zo --estop --sample-time 0.01 --output " +
                dir.string()).code, 0);
}

// Golden files: the exported ST and PLCopen XML for one configuration. A change in the printer or
// in the digitized tables shows up here as a diff to review.
TEST(Export, StructuredTextAndPlcOpenMatchGoldenFiles) {
  const fs::path dir = fresh_dir("st");
  const CliResult r = cli("export --format st --accel-shaper zv --decel-shaper zv-zo:fit --frequency 0.5 --sample-time 0.05 "
                    "--name CraneSway --output " + dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const fs::path golden = fs::path(INSHAPE_SOURCE_DIR) / "tests" / "golden";
  for (const char* f : {"CraneSway.st", "CraneSway.xml", "CraneSway_test.st"}) {
    const std::string got = slurp(dir / f);
    ASSERT_FALSE(got.empty()) << f;
    if (std::getenv("INSHAPE_UPDATE_GOLDEN")) {
      std::ofstream(golden / f, std::ios::binary) << got;
      continue;
    }
    EXPECT_EQ(got, slurp(golden / f)) << f << " differs from tests/golden/" << f
                                      << " (INSHAPE_UPDATE_GOLDEN=1 ctest -R Export rewrites it after review)";
  }
  // The XML carries the ST body and the block interface.
  const std::string xml = slurp(dir / "CraneSway.xml");
  for (const char* s : {"pouType=\"functionBlock\"", "<inputVars>", "name=\"Command\"", "name=\"PredictedStop\"",
                        "<localVars constant=\"true\">", "<ST>", "END_IF;"})
    EXPECT_NE(xml.find(s), std::string::npos) << s;
  fs::remove_all(dir);
}

TEST(Export, DescribeRejectsDriveLimits) {
  FilterConfig c;
  c.sample_period = 0.01;
  c.accel_shaper = shaper_from_name("zv", c.mode);
  c.limits.max_velocity = 1.0;
  EXPECT_THROW(describe_filter(c, "x"), std::invalid_argument);
  c.limits.max_velocity = std::numeric_limits<double>::infinity();
  const FilterDescription d = describe_filter(c, "x");
  EXPECT_EQ(d.capacity, OperatorFilter(c).capacity_samples());
  EXPECT_GE(d.ring_size, d.capacity + 2);
  EXPECT_EQ(d.ring_size & (d.ring_size - 1), 0u);
  EXPECT_FALSE(d.dual);
}

}  // namespace
