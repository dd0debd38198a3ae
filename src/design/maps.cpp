// Loader of the shipped solution maps (see maps.hpp); the numbers are in design_maps.inc.
#include "design/maps.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <span>
#include <tuple>
#include <type_traits>

namespace inshape::design_detail::maps {

namespace {

struct MapRow {
  int family, i, j, chosen_n, n, offset;  // values[offset..+n) amplitudes, [offset+n..+2n) times
};
struct AnchorRow {
  int family;
  double insensitivity, damping;
  int chosen_n, n, offset;  // as MapRow
};

#include "design/design_maps.inc"

// The rows without the trailing sentinel, sorted by (family, i, j, n) as the generator writes them.
std::span<const MapRow> rows() { return {kMapRows, std::size(kMapRows) - 1}; }

auto key(const MapRow& r) { return std::tuple(r.family, r.i, r.j); }

}  // namespace

DesignSpec grid_spec(Family family, double insensitivity, double damping) {
  DesignSpec spec;
  spec.constraints = {VibrationConstraint::specified_insensitivity(Mode(1.0, damping), insensitivity, kVtol)};
  switch (family) {
    case Family::kSiZo:
      spec.overtravel = OvertravelConstraint::kZero;
      spec.amplitudes = AmplitudeClass::kBounded;
      break;
    case Family::kSi:
      spec.amplitudes = AmplitudeClass::kPositive;
      break;
    case Family::kUmSi:
      spec.amplitudes = AmplitudeClass::kUnityMagnitude;
      break;
  }
  spec.solution_maps = false;
  // cluster_window_s stays unset: the maps are made under the same cluster rule (issue 11,
  // problem_setup.cpp cluster_window, a third of the period) that design() applies at run time, so a
  // stored shaper is a certified optimum of the problem the run time polishes.
  return spec;
}

// Built on demand from the constant rows (binary search, a few small copies): no start-up cost for
// loading the whole map into the process.
Point point(Family family, int i, int j) {
  const auto wanted = std::tuple(static_cast<int>(family), i, j);
  const auto all = rows();
  const auto [first, last] = std::equal_range(all.begin(), all.end(), wanted, [](const auto& a, const auto& b) {
    if constexpr (std::is_same_v<std::decay_t<decltype(a)>, MapRow>) return key(a) < b;
    else return a < key(b);
  });
  Point p;
  for (auto r = first; r != last; ++r) {
    p.solved = true;
    p.chosen_n = r->chosen_n;
    CountSolution s;
    s.n = r->n;
    s.impulses.reserve(static_cast<std::size_t>(r->n));
    for (int k = 0; k < r->n; ++k) s.impulses.push_back({kMapValues[r->offset + k], kMapValues[r->offset + r->n + k]});
    p.solutions.push_back(std::move(s));
  }
  return p;
}

std::optional<Point> anchor_point(Family family, double insensitivity, double damping) {
  std::optional<Point> p;
  for (std::size_t k = 0; k + 1 < std::size(kAnchorRows); ++k) {
    const AnchorRow& r = kAnchorRows[k];
    if (r.family != static_cast<int>(family) || std::abs(r.insensitivity - insensitivity) > kAnchorTolerance ||
        std::abs(r.damping - damping) > kAnchorTolerance)
      continue;
    if (!p) p.emplace(), p->solved = true, p->chosen_n = r.chosen_n;
    CountSolution s;
    s.n = r.n;
    for (int q = 0; q < r.n; ++q) s.impulses.push_back({kMapValues[r.offset + q], kMapValues[r.offset + r.n + q]});
    p->solutions.push_back(std::move(s));
  }
  return p;
}

std::vector<Anchor> stored_anchors() {
  std::vector<Anchor> out;
  for (std::size_t k = 0; k + 1 < std::size(kAnchorRows); ++k) {
    const AnchorRow& r = kAnchorRows[k];
    if (k == 0 || r.family != kAnchorRows[k - 1].family || r.insensitivity != kAnchorRows[k - 1].insensitivity ||
        r.damping != kAnchorRows[k - 1].damping)
      out.push_back({static_cast<Family>(r.family), r.insensitivity, r.damping});
  }
  return out;
}

int stored_points() {
  int count = 0;
  const auto all = rows();
  for (std::size_t k = 0; k < all.size(); ++k) count += k == 0 || key(all[k]) != key(all[k - 1]) ? 1 : 0;
  return count;
}

}  // namespace inshape::design_detail::maps
