// The shipped solution maps (src/design/maps.hpp): the data is fresh (a sample of grid points
// re-solved by the multi-start), the map path agrees with the multi-start off the grid (duration no
// worse, constraints met on a dense check independent of the certifier), and it steps aside where
// the maps do not apply.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "design/maps.hpp"
#include "inshape/analysis.hpp"
#include "inshape/design.hpp"
#include "inshape/error.hpp"

using namespace inshape;
namespace maps = inshape::design_detail::maps;

namespace {

// V over the band on a dense grid through the public analysis function (not the certifier's
// recurrence), the largest value.
double dense_band_max(const Shaper& s, const Mode& mode, double insensitivity) {
  constexpr int kPoints = 20000;
  double worst = 0.0;
  for (int k = 0; k <= kPoints; ++k) {
    const double f = mode.frequency_hz() * (1 - insensitivity / 2 + insensitivity * k / kPoints);
    worst = std::max(worst, residual_vibration(s, f, mode.damping()));
  }
  return worst;
}

DesignSpec named_spec(maps::Family family, const Mode& mode, double insensitivity,
                      std::optional<int> impulses = std::nullopt) {
  DesignSpec spec = maps::grid_spec(family, insensitivity, mode.damping());
  spec.constraints = {VibrationConstraint::specified_insensitivity(mode, insensitivity, 0.05)};
  spec.impulses = impulses;
  spec.solution_maps = true;
  return spec;
}

void expect_valid(const DesignResult& r, maps::Family family, const Mode& mode, double insensitivity) {
  const Shaper& s = r.shaper;
  EXPECT_LE(dense_band_max(s, mode, insensitivity), 0.05 * (1 + 2e-6));
  EXPECT_NEAR(s.sum(), 1.0, 1e-12);
  for (const Impulse& p : s.impulses()) {
    if (family == maps::Family::kSi) {
      EXPECT_GE(p.amplitude, -1e-12);
    }
    if (family == maps::Family::kUmSi) {
      EXPECT_NEAR(std::abs(p.amplitude), 1.0, 1e-15);
    }
    EXPECT_LE(std::abs(p.amplitude), 1.0 + 1e-12);
  }
  if (family == maps::Family::kSiZo) {
    EXPECT_NEAR(s.normalized_overtravel(mode.period()), 0.0, 1e-9);
  }
}

}  // namespace

// Freshness: the generator's own computation at a sample of grid points (cheap ones, one per family).
// The multi-start there chooses the stored count, and for every count it certifies the stored shaper
// is that one or a shorter one the continuation pass brought from a neighbour; every stored shaper
// is a fixed point of the polish (it certifies and the polish moves its duration by less than 1e-6: the band certification tolerance). A change
// of the designer that moves any of this fails here; then run `make maps`.
TEST(DesignMaps, StoredPointsMatchAFreshMultiStart) {
  EXPECT_GE(maps::stored_points(), maps::kFamilies * maps::kInsensitivityCount * maps::kDampingCount * 9 / 10);
  const struct {
    maps::Family family;
    int i, j;
  } sample[] = {{maps::Family::kSiZo, 4, 1}, {maps::Family::kSi, 14, 2}, {maps::Family::kUmSi, 9, 0}};
  for (const auto& p : sample) {
    SCOPED_TRACE(fmt::format("{} I {} zeta {}", maps::family_name(p.family), maps::insensitivity_at(p.i), maps::damping_at(p.j)));
    const maps::Point& stored = maps::point(p.family, p.i, p.j);
    ASSERT_TRUE(stored.solved);
    const DesignSpec spec = maps::grid_spec(p.family, maps::insensitivity_at(p.i), maps::damping_at(p.j));
    std::vector<design_detail::CountSolution> fresh;
    const DesignResult r = design_detail::design_multistart(spec, &fresh);
    EXPECT_EQ(r.solver_path, "multistart");
    EXPECT_EQ(stored.chosen_n, r.impulses);
    for (const design_detail::CountSolution& f : fresh) {
      const design_detail::CountSolution* s = stored.find(f.n);
      ASSERT_NE(s, nullptr) << "count " << f.n << " missing from the map";
      EXPECT_LE(s->impulses.back().time, f.impulses.back().time * (1 + 1e-9)) << "count " << f.n;
    }
    for (const design_detail::CountSolution& s : stored.solutions) {
      const std::optional<std::vector<Impulse>> again = design_detail::polish_start(spec, s.impulses);
      ASSERT_TRUE(again.has_value()) << "stored count " << s.n << " does not certify";
      EXPECT_NEAR(again->back().time, s.impulses.back().time, 1e-6 * s.impulses.back().time) << "count " << s.n;
    }
  }
}

// The anchors (maps.hpp): each stored shaper is a certified fixed point of the polish under the
// run-time rules (cluster rule included), and design() at an anchor takes the map path and is no
// longer than the anchor's stored choice (whose counts are the multi-start's there or shorter).
TEST(DesignMaps, AnchorsAreFreshAndUsed) {
  const std::vector<maps::Anchor> anchors = maps::stored_anchors();
  for (const maps::Anchor& a : anchors) {
    SCOPED_TRACE(fmt::format("anchor {} I {} zeta {}", maps::family_name(a.family), a.insensitivity, a.damping));
    const std::optional<maps::Point> stored = maps::anchor_point(a.family, a.insensitivity, a.damping);
    ASSERT_TRUE(stored.has_value());
    ASSERT_FALSE(stored->solutions.empty());
    const DesignSpec spec = maps::grid_spec(a.family, a.insensitivity, a.damping);
    for (const design_detail::CountSolution& s : stored->solutions) {
      const std::optional<std::vector<Impulse>> again = design_detail::polish_start(spec, s.impulses);
      ASSERT_TRUE(again.has_value()) << "stored count " << s.n << " does not certify";
      EXPECT_NEAR(again->back().time, s.impulses.back().time, 1e-6 * s.impulses.back().time) << "count " << s.n;
    }
    const design_detail::CountSolution* chosen = stored->find(stored->chosen_n);
    ASSERT_NE(chosen, nullptr);
    const Mode mode(0.2229, a.damping);
    const DesignResult r = design(named_spec(a.family, mode, a.insensitivity));
    EXPECT_EQ(r.solver_path, "map");
    EXPECT_LE(r.duration_s, chosen->impulses.back().time * mode.period() * (1 + 1e-6));
    expect_valid(r, a.family, mode, a.insensitivity);
  }
  // Off an anchor by more than the tolerance the grid's cell is used (no anchor found).
  if (!anchors.empty()) {
    EXPECT_FALSE(maps::anchor_point(anchors[0].family, anchors[0].insensitivity + 1e-6, anchors[0].damping).has_value());
  }
}

// The data holds exactly the anchors scripts/design_map_anchors.csv lists (a point added to the
// list without `make maps` fails here), and at the cheapest of them the map path is no longer than
// a fresh multi-start (what the anchor is for).
TEST(DesignMaps, AnchorsMatchTheirList) {
  std::ifstream in(INSHAPE_ANCHORS_CSV);
  ASSERT_TRUE(in) << INSHAPE_ANCHORS_CSV;
  std::vector<maps::Anchor> listed;
  for (std::string line; std::getline(in, line);) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    char name[16] = {};
    double i = 0, z = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), " %15[a-z-] , %lf , %lf", name, &i, &z), 3) << line;
    const std::string f = name;
    listed.push_back({f == "si-zo" ? maps::Family::kSiZo : f == "si" ? maps::Family::kSi : maps::Family::kUmSi, i, z});
  }
  const std::vector<maps::Anchor> stored = maps::stored_anchors();
  ASSERT_EQ(stored.size(), listed.size()) << "run `make maps`";
  for (const maps::Anchor& a : listed) {
    EXPECT_TRUE(maps::anchor_point(a.family, a.insensitivity, a.damping).has_value())
        << maps::family_name(a.family) << " I " << a.insensitivity << " zeta " << a.damping << " not in the data: run `make maps`";
  }
  const auto cheap = std::find_if(listed.begin(), listed.end(), [](const maps::Anchor& a) {
    return a.family != maps::Family::kSiZo && a.insensitivity < 0.1;
  });
  if (cheap == listed.end()) GTEST_SKIP() << "no cheap anchor to compare with the multi-start";
  const Mode mode(0.2229, cheap->damping);
  DesignSpec spec = named_spec(cheap->family, mode, cheap->insensitivity);
  const DesignResult fast = design(spec);
  spec.solution_maps = false;
  const DesignResult full = design(spec);
  EXPECT_EQ(fast.solver_path, "map");
  EXPECT_LE(fast.duration_s, full.duration_s * (1 + 1e-6));
}

// Off the grid (inside cells, damped, another frequency): the map path certifies, is no longer than
// the multi-start (relative 1e-6), and meets the band on the dense independent check.
TEST(DesignMaps, MapPathNoWorseThanMultiStartOffGrid) {
  const struct {
    maps::Family family;
    double insensitivity, damping;
  } cases[] = {{maps::Family::kSiZo, 0.13, 0.03}, {maps::Family::kSiZo, 0.37, 0.12}, {maps::Family::kSi, 0.51, 0.07},
               {maps::Family::kSi, 0.09, 0.18},   {maps::Family::kUmSi, 0.23, 0.02}, {maps::Family::kUmSi, 0.45, 0.16}};
  for (const auto& c : cases) {
    SCOPED_TRACE(fmt::format("{} I {} zeta {}", maps::family_name(c.family), c.insensitivity, c.damping));
    const Mode mode(0.2229, c.damping);
    DesignSpec spec = named_spec(c.family, mode, c.insensitivity);
    const DesignResult fast = design(spec);
    spec.solution_maps = false;
    const DesignResult full = design(spec);
    EXPECT_EQ(fast.solver_path, "map");
    EXPECT_EQ(full.solver_path, "multistart");
    EXPECT_LE(fast.max_constraint_violation, 1.0);
    EXPECT_LE(fast.duration_s, full.duration_s * (1 + 1e-6));
    expect_valid(fast, c.family, mode, c.insensitivity);
  }
}

// The cells where the map path's SI-ZO polishes stall (src/design/slsqp.cpp, Stall): every
// corner's start for the count the map predicts shortest fails there, and at I 0.26375 zeta 0.07
// only a slow polish certifies the 6-impulse shaper (the stalled start's second, patient polish).
// The multi-start takes 4-5 s per cell, so its durations are read from the committed bench
// reference (bench/design_grid_multistart.csv, computed by inshape_design_grid at 0.2229 Hz).
TEST(DesignMaps, MapPathNoWorseThanMultiStartWherePolishesStall) {
  std::ifstream in(INSHAPE_MULTISTART_CSV);
  ASSERT_TRUE(in) << INSHAPE_MULTISTART_CSV;
  const struct {
    double insensitivity, damping;
  } cases[] = {{0.26375, 0.07}, {0.50750, 0.03}, {0.26375, 0.03}, {0.31250, 0.07}};
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  for (const auto& c : cases) {
    SCOPED_TRACE(fmt::format("si-zo I {} zeta {}", c.insensitivity, c.damping));
    const std::string key = fmt::format("si-zo,{:.5f},{:.3f},", c.insensitivity, c.damping);
    const auto row = std::find_if(lines.begin(), lines.end(), [&](const std::string& l) { return l.rfind(key, 0) == 0; });
    ASSERT_NE(row, lines.end()) << key;
    // Columns: family, I, zeta, path, n, duration, wall_ms, cpu_ms, multistart_n, multistart_duration, ...
    std::vector<std::string> cols;
    for (std::size_t at = 0, next; at <= row->size(); at = next + 1) {
      next = row->find(',', at);
      if (next == std::string::npos) next = row->size();
      cols.push_back(row->substr(at, next - at));
    }
    ASSERT_GE(cols.size(), 10u);
    const double multistart = std::stod(cols[9]);
    const Mode mode(0.2229, c.damping);
    const DesignResult fast = design(named_spec(maps::Family::kSiZo, mode, c.insensitivity));
    EXPECT_EQ(fast.solver_path, "map");
    EXPECT_LE(fast.max_constraint_violation, 1.0);
    EXPECT_LE(fast.duration_s, multistart * (1 + 1e-6));
    expect_valid(fast, maps::Family::kSiZo, mode, c.insensitivity);
  }
}

// The named entry points take the map path, also for a fixed impulse count (the issue's SI-ZO
// I = 0.40, n = 6 case), and ZV-ZO polishes the Table I fit to the multi-start's shaper.
TEST(DesignMaps, NamedDesignsUseTheMaps) {
  const Mode mode(0.2229, 0.0);
  const DesignResult fast = design_si_zo(mode, 0.40, 0.05, 6);
  EXPECT_EQ(fast.solver_path, "map");
  EXPECT_EQ(fast.impulses, 6);
  DesignSpec spec = named_spec(maps::Family::kSiZo, mode, 0.40, 6);
  spec.solution_maps = false;
  const DesignResult full = design(spec);
  EXPECT_LE(fast.duration_s, full.duration_s * (1 + 1e-6));
  expect_valid(fast, maps::Family::kSiZo, mode, 0.40);

  for (double zeta : {0.0, 0.07, 0.25}) {
    const Mode m(0.5, zeta);
    const DesignResult zo = design_zv_zo(m);
    EXPECT_EQ(zo.solver_path, "map");
    DesignSpec ms;
    ms.constraints = {VibrationConstraint::zero_vibration(m)};
    ms.overtravel = OvertravelConstraint::kZero;
    ms.amplitudes = AmplitudeClass::kBounded;
    ms.impulses = 3;
    ms.solution_maps = false;
    const DesignResult ref = design(ms);
    ASSERT_EQ(zo.shaper.size(), ref.shaper.size());
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_NEAR(zo.shaper.impulses()[k].amplitude, ref.shaper.impulses()[k].amplitude, 1e-8);
      EXPECT_NEAR(zo.shaper.impulses()[k].time, ref.shaper.impulses()[k].time, 1e-8 * m.period());
    }
    EXPECT_LE(residual_vibration(zo.shaper, m), 1e-9);
  }
}

// Where the maps do not apply the multi-start runs and says so.
TEST(DesignMaps, OutsideTheMapsTheMultiStartRuns) {
  const Mode mode(0.3, 0.05);
  EXPECT_EQ(design_si_zo(mode, 0.2, 0.04).solver_path, "multistart");          // another vtol
  EXPECT_EQ(design_si(mode, 0.9).solver_path, "multistart");                   // beyond I = 0.8
  EXPECT_EQ(design_si(Mode(0.3, 0.25), 0.2).solver_path, "multistart");        // beyond zeta = 0.2
  EXPECT_EQ(design_reduced_overtravel(mode, 0.1).solver_path, "multistart");   // no map
  DesignSpec two;
  two.constraints = {VibrationConstraint::specified_insensitivity(Mode(0.2229), 0.2),
                     VibrationConstraint::specified_insensitivity(Mode(0.7, 0.02), 0.2)};
  EXPECT_EQ(design(two).solver_path, "multistart");                            // several modes
  DesignSpec seeded = named_spec(maps::Family::kSi, mode, 0.2);
  seeded.seed = 7;
  EXPECT_EQ(design(seeded).solver_path, "multistart");                         // a custom search
  const DesignSpec json = design_spec_from_json(
      R"({"modes": [{"frequency_hz": 1, "constraint": "si", "insensitivity": 0.2}], "solver": "multistart"})");
  EXPECT_FALSE(json.solution_maps);
  EXPECT_THROW(design_spec_from_json(R"({"modes": [{"frequency_hz": 1}], "solver": "fast"})"), std::invalid_argument);
}
