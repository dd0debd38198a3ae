// Issue 26 parts 2 and 3: errors as data (InvalidArgument{field, value, allowed}) and the one schema
// of the filter's configuration (filter_config.hpp). The schema's rows are checked against the
// struct they describe (defaults, ranges at both ends), every bad field is reported under the
// library's own name, and no library message over a set of bad inputs names a CLI option.
#include <cmath>
#include <functional>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "inshape/error.hpp"
#include "inshape/families.hpp"
#include "inshape/filter.hpp"
#include "inshape/filter_config.hpp"
#include "inshape/filter_export.hpp"
#include "inshape/identify.hpp"
#include "inshape/recommend.hpp"

using namespace inshape;

namespace {

FilterConfig good() {
  FilterConfig c;
  c.sample_period = 0.01;
  c.mode = Mode(0.5);
  c.accel_shaper = zv(*c.mode);
  c.decel_shaper = zv_zo(*c.mode);
  return c;
}

// The InvalidArgument `f` throws (fails the test when it throws something else or nothing).
InvalidArgument thrown(const std::function<void()>& f, const std::string& what) {
  try {
    f();
  } catch (const InvalidArgument& e) {
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << what << ": threw another exception: " << e.what();
    return InvalidArgument("", "", "");
  }
  ADD_FAILURE() << what << ": did not throw";
  return InvalidArgument("", "", "");
}

void expect_field(const std::function<void()>& f, const std::string& field, const std::string& what) {
  const InvalidArgument e = thrown(f, what);
  EXPECT_EQ(e.field, field) << what << ": " << e.what();
  EXPECT_EQ(std::string(e.what()).rfind(field + ": ", 0), 0u) << what << ": " << e.what();
  EXPECT_EQ(std::string(e.what()), field + ": " + e.problem) << what;
  EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << what << " names a CLI option: " << e.what();
}

}  // namespace

TEST(FilterConfigSchema, EveryFieldOnceAndTheDefaultsAreTheStructs) {
  std::set<std::string> names;
  const FilterConfig d;
  for (const FilterConfigKey& k : filter_config_keys()) {
    EXPECT_TRUE(names.insert(std::string(k.name)).second) << k.name << " twice";
    EXPECT_EQ(&filter_config_key(k.name), &k);
    if (k.kind == FilterFieldKind::kNumber || k.kind == FilterFieldKind::kFlag) {
      EXPECT_EQ(filter_field(d, k.name), k.default_value) << k.name << ": the table's default is not FilterConfig's";
    }
  }
  EXPECT_EQ(names.size(), 16u);  // FilterConfig's 13 members, DriveLimits' 3
  expect_field([] { filter_config_key("bogus"); }, "filter_config_key", "unknown field");
}

// Each number field: its default and its ends (where closed) pass; just beyond an end, NaN and (but
// for the drive limits) infinity fail under the field's name, saying what is allowed.
TEST(FilterConfigSchema, EachNumberRangeIsCheckedUnderItsName) {
  for (const FilterConfigKey& k : filter_config_keys()) {
    if (k.kind != FilterFieldKind::kNumber) continue;
    const std::string name(k.name);
    const auto with = [&](double v) {
      FilterConfig c = good();
      set_filter_field(c, k.name, v);
      return c;
    };
    EXPECT_NO_THROW(validate_filter_config(with(k.default_value))) << name;
    if (!k.min_open) {
      EXPECT_NO_THROW(validate_filter_config(with(k.min))) << name;
    }
    if (std::isfinite(k.max) && !k.max_open) {
      EXPECT_NO_THROW(validate_filter_config(with(k.max))) << name;
    }
    std::vector<double> bad = {std::numeric_limits<double>::quiet_NaN(),
                               k.min_open ? k.min : std::nextafter(k.min, -INFINITY)};
    if (std::isfinite(k.max)) bad.push_back(k.max_open ? k.max : std::nextafter(k.max, INFINITY));
    else if (k.max_open) bad.push_back(INFINITY);
    for (double v : bad) {
      const InvalidArgument e = thrown([&] { validate_filter_config(with(v)); }, name + " = " + std::to_string(v));
      EXPECT_EQ(e.field, name);
      EXPECT_EQ(e.allowed, allowed_values(k));
      EXPECT_NE(std::string(e.what()).find(allowed_values(k)), std::string::npos) << e.what();
      // The filter itself refuses it the same way (the constructor runs the one check).
      expect_field([&] { OperatorFilter f(with(v)); }, name, "OperatorFilter " + name);
    }
  }
}

TEST(FilterConfigSchema, AModeIsRequired) {
  FilterConfig c = good();
  c.mode.reset();
  expect_field([&] { validate_filter_config(c); }, "mode", "no mode");
  expect_field([&] { OperatorFilter f(c); }, "mode", "OperatorFilter without a mode");
  expect_field([&] { describe_filter(c, "f"); }, "mode", "describe_filter without a mode");
}

TEST(FilterConfigSchema, CombinationsAndDigitizingNameTheirField) {
  FilterConfig estop = good();
  estop.estop = true;
  expect_field([&] { OperatorFilter f(estop); }, "decel_shaper", "estop with a decel shaper");
  FilterConfig clamp = good();
  clamp.limits.clamp = true;
  expect_field([&] { OperatorFilter f(clamp); }, "clamp", "clamp without a limit");
  clamp.limits.max_velocity = 1.0;
  EXPECT_NO_THROW(OperatorFilter f(clamp));
  // 40 impulses between samples (10.37 samples apart): 79 taps once digitized, more than the 64 a
  // DigitalShaper holds.
  std::vector<double> a(40, 1.0 / 40), t(40);
  for (int i = 0; i < 40; ++i) t[i] = 0.1037 * i;
  FilterConfig taps = good();
  taps.accel_shaper = Shaper(a, t);
  expect_field([&] { OperatorFilter f(taps); }, "accel_shaper", "accel shaper of 80 taps");
  taps = good();
  taps.decel_shaper = Shaper(a, t);
  expect_field([&] { OperatorFilter f(taps); }, "decel_shaper", "decel shaper of 80 taps");
  FilterConfig gain = good();
  gain.accel_shaper = Shaper({{0.5, 0.0}, {0.6, 1.0}});
  expect_field([&] { OperatorFilter f(gain); }, "accel_shaper", "gain 1.1");
  FilterConfig ring = good();
  ring.sample_period = 1e-7;  // the ZV-ZO shaper spans ~1e7 samples: beyond the 2^20 ring bound
  expect_field([&] { OperatorFilter f(ring); }, "sample_period", "ring bound");
  FilterConfig retune = good();
  retune.max_shaper_duration_s = 1e6;
  expect_field([&] { OperatorFilter f(retune); }, "max_shaper_duration_s", "retune capacity");
  const OperatorFilter single = [] {
    FilterConfig s = good();
    s.decel_shaper.reset();
    return OperatorFilter(s);
  }();
  expect_field([&] { single.prepare(zv(Mode(0.5)), zv_zo(Mode(0.5)), Mode(0.5)); }, "decel_shaper",
               "retune of a single-mode filter with a decel shaper");
}

TEST(FilterConfigSchema, PolicyNamesRoundTrip) {
  for (ChangePolicy p : {ChangePolicy::kBalanced, ChangePolicy::kPaper})
    EXPECT_EQ(change_policy_from_name(change_policy_name(p)), p);
  expect_field([] { change_policy_from_name("fast"); }, "policy", "policy name");
}

// The filter keeps the shapers it digitized: an export reads them instead of digitizing again, and
// they are what prepare() gives for the same shapers.
TEST(FilterConfigSchema, InitialShapersAreThePreparedOnes) {
  const FilterConfig c = good();
  const OperatorFilter f(c);
  const OperatorFilter::Prepared p = f.prepare(c.accel_shaper, c.decel_shaper, *c.mode);
  const OperatorFilter::Prepared& q = f.initial_shapers();
  ASSERT_EQ(p.accel.taps(), q.accel.taps());
  ASSERT_EQ(p.decel.taps(), q.decel.taps());
  for (std::size_t i = 0; i < p.decel.taps(); ++i) {
    EXPECT_EQ(p.decel.amplitude(i), q.decel.amplitude(i));
    EXPECT_EQ(p.decel.delay(i), q.decel.delay(i));
  }
  const FilterDescription d = describe_filter(c, "f");
  EXPECT_EQ(d.decel.delay.size(), q.decel.taps());
  EXPECT_EQ(d.decel.moment, q.decel.moment());
}

// No library message names a CLI option: a set of bad inputs to every library entry point whose
// messages used to ("--vtol: 2 is not in (0, 1)", "--sample-time: the shapers span ..."); each
// throws an InvalidArgument whose field is the library's name.
TEST(LibraryMessages, NameNoCliOption) {
  const FilterConfig c = good();
  expect_field([&] { describe_filter(c, "1bad"); }, "name", "export name");
  expect_field([&] { describe_filter(c, "WHILE"); }, "name", "ST keyword");
  FilterConfig cap = good();
  cap.max_shaper_duration_s = 5;
  expect_field([&] { describe_filter(cap, "f"); }, "max_shaper_duration_s", "export capacity");
  HoistRange r;
  r.by_cable_length = true;
  r.min = 3, r.max = 1;
  expect_field([&] { describe_hoisting_filter(c, r, "f"); }, "cable_length_range", "hoist range order");
  r.by_cable_length = false;
  r.min = 2, r.max = 3;  // the mode (0.5 Hz) is outside
  expect_field([&] { describe_hoisting_filter(c, r, "f"); }, "frequency_range", "hoist range without the mode");
  expect_field([] { export_format_from_name("pdf"); }, "format", "format");
  expect_field([] { st_test_bench_from_name("x"); }, "st_test", "st test");

  RecommendOptions o;
  o.frequency_hz = 1, o.band_lo_hz = 0.9, o.band_hi_hz = 1.1;
  o.candidates = {"zv"};
  RecommendOptions v = o;
  v.vtol = 2;
  expect_field([&] { recommend(v); }, "vtol", "recommend vtol");
  RecommendOptions m = o;
  m.max_overtravel = -1;
  expect_field([&] { recommend(m); }, "max_overtravel", "recommend max_overtravel");
  RecommendOptions e = o;
  e.candidates.clear();
  expect_field([&] { recommend(e); }, "candidates", "recommend candidates");
  RecommendOptions b = o;
  b.candidates = {"bogus"};
  expect_field([&] { recommend(b); }, "candidates", "recommend bogus candidate");
  expect_field([] { parse_identify_method("guess"); }, "method", "identify method");
  std::vector<double> t(64), x(64);
  for (std::size_t i = 0; i < t.size(); ++i) t[i] = 0.01 * static_cast<double>(i), x[i] = std::cos(6.0 * t[i]);
  FreeDecayOptions fd;
  fd.modes = 9;
  expect_field([&] { identify_free_decay(t, x, fd); }, "modes", "free decay modes");
  fd.modes = 1;
  fd.band_lo_hz = 3, fd.band_hi_hz = 2;
  expect_field([&] { identify_free_decay(t, x, fd); }, "band", "free decay band");
}

// Warnings too: a library warning names its input by the library's field in backquotes, never by a
// CLI option, and each front end shows it under its own name through rename_fields (error.hpp).
// Klipper's recommend with a smoothing bound no shaper meets used to warn "within --max-smoothing".
TEST(LibraryMessages, WarningsNameFieldsNotCliOptions) {
  std::vector<double> f, psd;
  for (int i = 0; i < 400; ++i) {
    f.push_back(1.0 + 0.5 * i);
    psd.push_back(std::exp(-std::pow((f.back() - 40.0) / 3.0, 2)) + 1e-4);
  }
  PsdRecommendOptions o;
  o.max_smoothing = 1e-6;  // below every shaper's smoothing
  const PsdRecommendation r = recommend_psd(klipper_scored_psd(f, psd, false), o);
  bool named = false;
  for (const std::string& w : r.warnings) {
    EXPECT_EQ(w.find("--"), std::string::npos) << "names a CLI option: " << w;
    named = named || w.find("`max_smoothing`") != std::string::npos;
  }
  EXPECT_TRUE(named) << "no warning names `max_smoothing`";
  // A front end's table renames a quoted field; a field not in it loses only its quotes; other
  // quoted text and an unclosed quote stay as they are.
  const auto table = [](std::string_view field) {
    return field == "max_smoothing" ? std::string_view("--max-smoothing") : std::string_view();
  };
  EXPECT_EQ(rename_fields("within `max_smoothing` 0.1; `band` to change", table), "within --max-smoothing 0.1; band to change");
  EXPECT_EQ(rename_fields("run `inshape design --list` or `max_smoothing", table), "run `inshape design --list` or `max_smoothing");
  EXPECT_EQ(rename_fields("", table), "");
}

// Issue 22: the command limit defaults to the drive's max velocity (a command beyond the drive's speed
// is an operator or wiring error, held and flagged), else the numeric bound; an explicit one wins.
// One rule for the native filter, the exports (describe) and every front end: command_limit().
TEST(FilterConfigSchema, TheCommandLimitDefaultsToTheMaxVelocity) {
  FilterConfig c = good();
  EXPECT_EQ(c.max_command, 0.0);
  EXPECT_EQ(command_limit(c), kCommandBound);
  c.limits.max_velocity = 0.8;
  EXPECT_EQ(command_limit(c), 0.8);
  c.limits.max_velocity = 1e300;  // a "limit" beyond the numeric bound does not lift it
  EXPECT_EQ(command_limit(c), kCommandBound);
  c.limits.max_velocity = 0.8;
  c.max_command = 2.0;
  EXPECT_EQ(command_limit(c), 2.0);

  const auto out_of_range = [](const FilterConfig& config, double command) {
    OperatorFilter f(config);
    FilterOutput out;
    return has(f.update(command, out), Status::kCommandOutOfRange);
  };
  FilterConfig limited = good();
  limited.limits.max_velocity = 0.8;
  EXPECT_FALSE(out_of_range(limited, 0.8));
  EXPECT_TRUE(out_of_range(limited, std::nextafter(0.8, 1.0)));
  EXPECT_TRUE(out_of_range(limited, -0.81));
  EXPECT_FALSE(out_of_range(good(), 9e11));
  EXPECT_TRUE(out_of_range(good(), 2e12));
  limited.max_command = 2.0;
  EXPECT_FALSE(out_of_range(limited, 1.5));
}
