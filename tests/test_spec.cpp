// Shaper spec strings (spec.hpp, registry.hpp): every spec is the shaper of the direct call,
// errors list what is allowed, files round-trip, and core's registry works without the solver.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "inshape/error.hpp"
#include "inshape/families.hpp"
#include "inshape/named_designs.hpp"
#include "inshape/report_json.hpp"
#include "inshape/shaper_file.hpp"
#include "inshape/spec.hpp"

using namespace inshape;

namespace {

const Mode kMode = Mode::from_cable_length(5.0, 0.05);

// A double as nlohmann-json prints it (shortest round-trip form), for a search in the JSON text.
std::string fmt_double(double x) {
  char buf[32];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, x);
    if (std::stod(buf) == x) break;
  }
  return buf;
}

std::string error_of(const std::string& spec, const ShaperRegistry& r = shaper_registry()) {
  try {
    r.parse(spec, kMode);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace

TEST(Spec, FamiliesEqualDirectCalls) {
  EXPECT_EQ(parse_shaper("unshaped", kMode), Shaper({{1.0, 0.0}}));
  EXPECT_EQ(parse_shaper("zv", kMode), zv(kMode));
  EXPECT_EQ(parse_shaper("zvd", kMode), zvd(kMode));
  EXPECT_EQ(parse_shaper("zvdd", kMode), zvdd(kMode));
  EXPECT_EQ(parse_shaper("zvdn", kMode), zv_dn(kMode, 2));
  EXPECT_EQ(parse_shaper("zvdn:n=4", kMode), zv_dn(kMode, 4));
  EXPECT_EQ(parse_shaper("mzv", kMode), mzv(kMode));
  EXPECT_EQ(parse_shaper("ei", kMode), ei(kMode, 0.05));
  EXPECT_EQ(parse_shaper("ei:vtol=0.02", kMode), ei(kMode, 0.02));
  EXPECT_EQ(parse_shaper(" ei : vtol = 0.02 ", kMode), ei(kMode, 0.02));
  EXPECT_EQ(parse_shaper("ei2:vtol=0.03", kMode), ei2(kMode, 0.03));
  EXPECT_EQ(parse_shaper("ei3", kMode), ei3(kMode));
  EXPECT_EQ(parse_shaper("ei2-fit", kMode), ei2_fit(kMode));
  EXPECT_EQ(parse_shaper("ei3-fit:vtol=0.05", kMode), ei3_fit(kMode));
  EXPECT_EQ(parse_shaper("um-zv", kMode), um_zv(kMode));
  EXPECT_EQ(parse_shaper("um-zvd", kMode), um_zvd(kMode));
  EXPECT_EQ(parse_shaper("um-ei:vtol=0.1", kMode), um_ei(kMode, 0.1));
  EXPECT_EQ(parse_shaper("sna:negative=0.3", kMode), sna(kMode, 0.3));
  EXPECT_EQ(parse_shaper("sna", kMode), sna(kMode, 0.5));
  EXPECT_EQ(parse_shaper("zv-zo:fit", kMode), zv_zo(kMode));
  EXPECT_EQ(parse_shaper("zv-zo:fit=1", kMode), zv_zo(kMode));
  // Every family of families() is in the vocabulary.
  for (const FamilyInfo& f : families()) EXPECT_NE(shaper_registry().find(f.name), nullptr) << f.name;
}

TEST(Spec, DesignsEqualDirectCalls) {
  const Mode m(1.0);
  EXPECT_EQ(parse_shaper("zv-zo", m), design_zv_zo(m).shaper);
  EXPECT_EQ(parse_shaper("zv-zo:fit=0", m), design_zv_zo(m).shaper);
  EXPECT_EQ(parse_shaper("si-zo:insensitivity=0.3", m), design_si_zo(m, 0.3).shaper);
  EXPECT_EQ(parse_shaper("si-zo:insensitivity=0.4,vtol=0.03,n=6", m), design_si_zo(m, 0.4, 0.03, 6).shaper);
  EXPECT_EQ(parse_shaper("ro:max_overtravel=0.1", m), design_reduced_overtravel(m, 0.1).shaper);
  EXPECT_EQ(parse_shaper("si:insensitivity=0.3,n=4", m), design_si(m, 0.3, 0.05, 4).shaper);
  EXPECT_EQ(parse_shaper("um-si:insensitivity=0.2", m), design_um_si(m, 0.2).shaper);
  // The detailed form carries the certificate of numerical designs, not of closed forms.
  const ParsedShaper p = parse_shaper_detailed("si-zo:insensitivity=0.3", m);
  ASSERT_TRUE(p.design.has_value());
  EXPECT_EQ(p.name, "si-zo");
  EXPECT_LE(p.design->bands.at(0).max_vibration, 0.05 * (1 + 1e-6));
  EXPECT_FALSE(parse_shaper_detailed("zv-zo:fit", m).design.has_value());
  EXPECT_FALSE(parse_shaper_detailed("ei", m).design.has_value());
}

// Issue 11: the impulse count key `n` of the numerical designs is automatic when left out (si-zo,
// si, um-si) or written `n=auto` (ro, whose default is 3); n=0 is an error naming the key and range.
TEST(Spec, ImpulseCountKeyIsAutomaticNotZero) {
  const Mode m(1.0);
  EXPECT_EQ(parse_shaper("si-zo:insensitivity=0.3,n=auto", m), design_si_zo(m, 0.3).shaper);
  EXPECT_EQ(parse_shaper("ro:max_overtravel=0.1,n=auto", m), design_reduced_overtravel(m, 0.1, std::nullopt).shaper);
  EXPECT_EQ(parse_shaper("ro:max_overtravel=0.1", m).size(), 3u);
  EXPECT_FALSE(shaper_registry().resolve("si-zo:insensitivity=0.3").find("n").has_value());
  EXPECT_FALSE(shaper_registry().resolve("si-zo:insensitivity=0.3,n=auto").find("n").has_value());
  EXPECT_TRUE(shaper_registry().resolve("si-zo:insensitivity=0.3,n=auto").given("n"));
  EXPECT_EQ(shaper_registry().resolve("ro:max_overtravel=0.1").find_int("n"), 3);
  for (const char* spec : {"si-zo:insensitivity=0.3,n=0", "si:insensitivity=0.3,n=41", "ro:max_overtravel=0.1,n=-1",
                           "um-si:insensitivity=0.2,n=2.5"}) {
    try {
      parse_shaper(spec, m);
      ADD_FAILURE() << spec << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("n must be an integer in [2, 40] or auto"), std::string::npos) << e.what();
    }
  }
  // `auto` is only for automatic keys: zvdn's n (derivatives) has no automatic value.
  EXPECT_THROW(parse_shaper("zvdn:n=auto", m), std::invalid_argument);
  EXPECT_THROW(parse_shaper("si-zo:insensitivity=0.3,n=auto,n=5", m), std::invalid_argument);  // twice
}

TEST(Spec, ErrorsListWhatIsAllowed) {
  EXPECT_TRUE(contains(error_of("bogus"), "unknown shaper 'bogus'; known shapers: unshaped, zv, zvd,")) << error_of("bogus");
  EXPECT_TRUE(contains(error_of("bogus"), "si-zo, ro, si, um-si, @FILE"));
  EXPECT_TRUE(contains(error_of("ei:vtl=0.1"), "ei: unknown key 'vtl' (keys of 'ei': vtol (in (0, 1)) default 0.05)"));
  EXPECT_TRUE(contains(error_of("zv:n=2"), "zv: unknown key 'n' ('zv' takes no keys)"));
  EXPECT_TRUE(contains(error_of("ei:vtol=1"), "ei: vtol must be in (0, 1), got 1"));
  EXPECT_TRUE(contains(error_of("ei:vtol=nan"), "ei: vtol must be a number, got 'nan'"));
  EXPECT_TRUE(contains(error_of("ei:vtol"), "ei: key 'vtol' needs a value"));
  EXPECT_TRUE(contains(error_of("ei:vtol=0.1,vtol=0.2"), "key 'vtol' given twice"));
  EXPECT_TRUE(contains(error_of("zvdn:n=1.5"), "zvdn: n must be an integer in [0, 40], got 1.5"));
  EXPECT_TRUE(contains(error_of("si-zo"), "si-zo: key 'insensitivity' is required"));
  EXPECT_TRUE(contains(error_of("si-zo:vtol=0.1"), "insensitivity (in (0, 2)) required"));
  EXPECT_TRUE(contains(error_of("ei:"), "nothing after ':'"));
  EXPECT_TRUE(contains(error_of("ei:vtol=0.1,"), "empty key"));
  EXPECT_TRUE(contains(error_of(":vtol=1"), "no name"));
  EXPECT_TRUE(contains(error_of("@"), "no file name after '@'"));
  EXPECT_TRUE(contains(error_of("@/nonexistent/x.json"), "@/nonexistent/x.json: cannot read the file"));
  // A well-formed spec the library cannot meet is a DesignError, not bad input.
  EXPECT_THROW(parse_shaper("zv-zo:fit", Mode(1.0, 0.35)), DesignError);
}

TEST(Spec, CoreRegistryHasTheFamiliesOnly) {
  const ShaperRegistry& core = family_registry();
  EXPECT_EQ(core.parse("ei:vtol=0.02", kMode), ei(kMode, 0.02));
  EXPECT_EQ(core.parse("zv-zo:fit", kMode), zv_zo(kMode));
  EXPECT_TRUE(contains(error_of("zv-zo", core), "solving needs inshape::design"));
  EXPECT_TRUE(contains(error_of("si-zo:insensitivity=0.3", core), "unknown shaper 'si-zo'"));
  EXPECT_TRUE(contains(error_of("@x.json", core), "this registry reads no files"));
  // The umbrella vocabulary extends core's in the same order, replacing zv-zo in place.
  const auto& all = shaper_vocabulary();
  ASSERT_GT(all.size(), core.vocabulary().size());
  for (std::size_t i = 0; i < core.vocabulary().size(); ++i) EXPECT_EQ(all[i].name, core.vocabulary()[i].name);
}

// One table of shapers (registry.hpp): families, designs, aliases, `same` and `estop` are rows;
// FamilyInfo, design_family and the designer's starts are views of it.
TEST(Spec, OneTableOfShapers) {
  const ShaperRegistry& table = shaper_registry();
  // The family view: every family is a row with its title, source and keys, and design_family
  // builds the row (each key as an option).
  ASSERT_EQ(families().size(), 12u);
  std::vector<int> ranks;
  for (const FamilyInfo& f : families()) {
    const ShaperSpecInfo* row = family_registry().find(f.name);
    ASSERT_NE(row, nullptr) << f.name;
    ASSERT_TRUE(row->family.has_value()) << f.name;
    EXPECT_EQ(row->family->title, f.title);
    EXPECT_EQ(row->family->max_damping, f.max_damping);
    EXPECT_EQ(design_family(f.name, Mode(0.7, 0.05)), table.parse(f.name, Mode(0.7, 0.05))) << f.name;
    if (row->family->start_rank) ranks.push_back(*row->family->start_rank);
  }
  EXPECT_EQ(design_family("zvdn", kMode, {.n = 3}), parse_shaper("zvdn:n=3", kMode));
  EXPECT_EQ(design_family("ei2", kMode, {.vtol = 0.03}), parse_shaper("ei2:vtol=0.03", kMode));
  // The designer's closed-form starts: every family once, ranks 0..11.
  std::sort(ranks.begin(), ranks.end());
  ASSERT_EQ(ranks.size(), 12u);
  for (std::size_t i = 0; i < ranks.size(); ++i) EXPECT_EQ(ranks[i], static_cast<int>(i));
  // Aliases: Klipper's names are the rows they name, keys and all.
  EXPECT_EQ(parse_shaper("2hump_ei:vtol=0.03", kMode), parse_shaper("ei2:vtol=0.03", kMode));
  EXPECT_EQ(parse_shaper_detailed("3hump_ei", kMode).name, "ei3");
  EXPECT_TRUE(contains(error_of("2hump_ei:n=3", table), "ei2: unknown key 'n'"));
  // `same` and `estop` are rows, named where a deceleration is asked, and no shapers.
  EXPECT_EQ(table.kind_of("same"), ShaperSpecKind::kSameAsAcceleration);
  EXPECT_EQ(table.kind_of(" estop "), ShaperSpecKind::kEstop);
  EXPECT_EQ(table.kind_of("ei:vtol=0.1"), ShaperSpecKind::kShaper);
  EXPECT_EQ(table.kind_of("2hump_ei"), ShaperSpecKind::kShaper);
  EXPECT_EQ(table.kind_of("@x.json"), ShaperSpecKind::kShaper);
  EXPECT_THROW(table.kind_of("bogus"), std::invalid_argument);
  EXPECT_TRUE(contains(error_of("estop", table), "'estop' is no shaper: it names a deceleration"));
  EXPECT_TRUE(contains(error_of("same", table), "'same' is no shaper"));
  EXPECT_THROW(sweep_case("same", kMode), std::invalid_argument);
  // Listings of shapers hold the shapers only; the table holds every row.
  for (const ShaperSpecInfo& row : shaper_vocabulary())
    EXPECT_EQ(row.kind, ShaperSpecKind::kShaper) << row.name;
  for (const char* name : {"same", "estop", "2hump_ei", "3hump_ei"}) {
    EXPECT_NE(table.find(name), nullptr) << name;
    EXPECT_FALSE(contains(table.names(), name)) << name;
  }
}

// SI, SI-ZO and UM-SI take a damping range as keys: the designer's damping-range constraint.
TEST(Spec, InsensitivityDesignsTakeADampingRange) {
  const Mode m(0.4, 0.02);
  VibrationConstraint c = VibrationConstraint::specified_insensitivity(m, 0.3, 0.05);
  c.damping_range = VibrationConstraint::DampingRange{0.0, 0.05};
  DesignSpec spec;
  spec.constraints = {c};
  spec.impulses = 3;  // one count: seconds under ASan too
  const DesignResult direct = design(spec);
  EXPECT_EQ(parse_shaper("si:insensitivity=0.3,n=3,damping_lo=0,damping_hi=0.05", m), direct.shaper);
  ASSERT_EQ(direct.bands.size(), 1u);
  EXPECT_EQ(direct.bands[0].damping_lo, 0.0);
  EXPECT_EQ(direct.bands[0].damping_hi, 0.05);
  // Without the keys: the named design, at the mode's damping alone.
  EXPECT_EQ(parse_shaper("si:insensitivity=0.3", m), design_si(m, 0.3).shaper);
  EXPECT_TRUE(contains(error_of("si:insensitivity=0.3,damping_lo=0"), "damping_lo and damping_hi go together"));
  EXPECT_TRUE(contains(error_of("si-zo:insensitivity=0.3,damping_lo=0,damping_hi=1"), "damping_hi must be in [0, 1)"));
}

TEST(Spec, FilesRoundTripInSecondsAndPeriods) {
  const std::string path = testing::TempDir() + "inshape_spec_file_" + std::to_string(::getpid()) + ".json";
  const Shaper s = parse_shaper("ei:vtol=0.02", kMode);
  std::ofstream(path) << shaper_to_json(s);
  EXPECT_EQ(parse_shaper("@" + path, kMode), s);  // seconds: exactly the same impulses
  EXPECT_EQ(parse_shaper("@" + path, Mode(3.0)), s);  // ... whatever the mode
  EXPECT_EQ(parse_shaper_detailed("@" + path, kMode).name, "@FILE");
  std::ofstream(path) << R"({"amplitudes": [0.5, 0.5], "times": [0, 0.5], "times_unit": "periods", "other": 1})";
  EXPECT_EQ(parse_shaper("@" + path, Mode(0.25)), Shaper({{0.5, 0.0}, {0.5, 2.0}}));
  for (const auto& [text, message] : std::initializer_list<std::pair<const char*, const char*>>{
           {R"({"amplitudes": [1], "times": [0]})", "\"times_unit\" must state the unit"},
           {R"({"amplitudes": [1], "times": [0], "times_unit": "ms"})", "must be \"s\" or \"periods\", got \"ms\""},
           {R"({"amplitudes": [0.5, 0.5], "times": [0], "times_unit": "s"})", "2 amplitudes but 1 times"},
           {R"({"amplitudes": [0.5, "x"], "times": [0, 1], "times_unit": "s"})", "\"amplitudes\"[1] is not a number"},
           {R"({"times": [0], "times_unit": "s"})", "no \"amplitudes\" array"},
           {R"([1, 2])", "must be a JSON object"},
           {R"({"amplitudes": [0.5, 0.5], "times": [1, 0], "times_unit": "s"})", "@"},
           {"{", "not valid JSON"}}) {
    std::ofstream(path) << text;
    EXPECT_TRUE(contains(error_of("@" + path), message)) << text << ": " << error_of("@" + path);
  }
  std::remove(path.c_str());
}

// Finding 29: a shaper file is read by chunks up to kMaxShaperFileBytes. An endless device
// (/dev/zero) is refused after the cap, a large regular file from its size, a directory by name;
// a file of exactly the cap is read whole (the bound is "more than", not "at least").
TEST(Spec, ShaperFilesAreBoundedInSize) {
  EXPECT_TRUE(contains(error_of("@/dev/zero"), "@/dev/zero: larger than 16 MiB, not a shaper file")) << error_of("@/dev/zero");
  EXPECT_TRUE(contains(error_of("@/"), "@/: is a directory")) << error_of("@/");
  const std::string path = testing::TempDir() + "inshape_spec_big_" + std::to_string(::getpid()) + ".json";
  {
    std::ofstream out(path);
    out << shaper_to_json(parse_shaper("zv", kMode)) << std::string(kMaxShaperFileBytes, ' ');
  }
  EXPECT_TRUE(contains(error_of("@" + path), "bytes, larger than 16 MiB, not a shaper file")) << error_of("@" + path);
  std::remove(path.c_str());
  std::istringstream exact(std::string(1000, 'x')), over(std::string(1001, 'x'));
  EXPECT_EQ(read_text_bounded(exact, "exact", "a shaper file", 1000).size(), 1000u);
  try {
    read_text_bounded(over, "over", "a design spec", 1000);
    ADD_FAILURE() << "1001 bytes were read under a cap of 1000";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "over: larger than 1000 bytes, not a design spec");
  }
}

TEST(Spec, ListsAndSweepCases) {
  EXPECT_EQ(split_shaper_list("zv,si-zo:insensitivity=0.3,vtol=0.03,ei"),
            (std::vector<std::string>{"zv", "si-zo:insensitivity=0.3,vtol=0.03", "ei"}));
  EXPECT_EQ(split_shaper_list("ei,vtol=0.1"), (std::vector<std::string>{"ei:vtol=0.1"}));
  EXPECT_EQ(split_shaper_list(" zv-zo:fit , @a.json"), (std::vector<std::string>{"zv-zo:fit", "@a.json"}));
  EXPECT_THROW(split_shaper_list("zv,,ei"), std::invalid_argument);
  EXPECT_THROW(split_shaper_list("vtol=0.1"), std::invalid_argument);
  EXPECT_THROW(split_shaper_list(""), std::invalid_argument);
  // Zero-overtravel shapers go on the deceleration with ZV accelerating; others on both.
  const SweepCase zo = sweep_case("zv-zo:fit", kMode);
  EXPECT_EQ(zo.accel, zv(kMode));
  EXPECT_EQ(zo.decel, zv_zo(kMode));
  const SweepCase e = sweep_case("ei:vtol=0.1", kMode);
  EXPECT_EQ(e.accel, ei(kMode, 0.1));
  EXPECT_EQ(e.decel, e.accel);
  EXPECT_EQ(e.name, "ei:vtol=0.1");
  const SweepCase stop = sweep_case("estop", kMode);
  EXPECT_EQ(stop.accel, zv(kMode));
  EXPECT_FALSE(stop.decel.has_value());
  EXPECT_FALSE(sweep_case("unshaped", kMode).accel.has_value());
}

// The one JSON builder of `design/analyze --json` and the web module (report_json.hpp): the report's
// figures under their keys, the optional fields only when set, a design's record only with a design,
// and a shaper file that reads back as the same shaper.
TEST(Spec, ReportJsonCarriesTheReportAndReadsBackAsAFile) {
  const ParsedShaper zv = parse_shaper_detailed("zv", kMode);
  const ShaperReport r = report(zv.shaper, kMode, 0.02);
  const std::string plain = report_json(r, {}, -1);
  EXPECT_EQ(plain.find('\n'), std::string::npos);  // indent < 0: one line
  EXPECT_EQ(plain.find("\"family\""), std::string::npos);
  EXPECT_EQ(plain.find("\"certification\""), std::string::npos);
  EXPECT_NE(plain.find("\"vtol\":0.02"), std::string::npos);
  EXPECT_NE(plain.find(fmt_double(r.duration_s)), std::string::npos);

  const ParsedShaper zo = parse_shaper_detailed("zv-zo", kMode);  // solved: a design record
  ASSERT_TRUE(zo.design.has_value());
  const std::string text = report_json(report(zo.shaper, kMode), spec_report_fields("zv-zo", zo.name, "ZV-ZO", &*zo.design));
  for (const char* key : {"\"family\": \"zv-zo\"", "\"title\": \"ZV-ZO\"", "\"times_unit\": \"s\"", "\"certified\": true",
                          "\"n\": 3", "\"solver\""})
    EXPECT_NE(text.find(key), std::string::npos) << key;
  const Shaper back = shaper_from_json(text, kMode);
  ASSERT_EQ(back.size(), zo.shaper.size());
  for (std::size_t i = 0; i < back.size(); ++i) {
    EXPECT_EQ(back[i].amplitude, zo.shaper[i].amplitude);
    EXPECT_EQ(back[i].time, zo.shaper[i].time);
  }
  // The fit has no design record and says where it comes from.
  const ParsedShaper fit = parse_shaper_detailed("zv-zo:fit", kMode);
  EXPECT_NE(report_json(report(fit.shaper, kMode), spec_report_fields("zv-zo:fit", fit.name, "fit", nullptr))
                .find("Table I fit"),
            std::string::npos);
}
