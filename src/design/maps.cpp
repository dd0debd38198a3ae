// Loader of the shipped solution maps (see maps.hpp); the numbers are in design_maps.inc.
#include "design/maps.hpp"

#include <algorithm>
#include <iterator>
#include <span>
#include <tuple>
#include <type_traits>

namespace inshape::design_detail::maps {

namespace {

struct MapRow {
  int family, i, j, chosen_n, n, offset;  // values[offset..+n) amplitudes, [offset+n..+2n) times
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
  // The shipped maps were made before the cluster rule of issue 11 (designer.cpp cluster_window);
  // they stay the maps of that problem until `make maps` is rerun without this line. design() still
  // applies the rule: a map start is polished and certified under it (or the multi-start runs).
  spec.cluster_window_s = 0.0;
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

int stored_points() {
  int count = 0;
  const auto all = rows();
  for (std::size_t k = 0; k < all.size(); ++k) count += k == 0 || key(all[k]) != key(all[k - 1]) ? 1 : 0;
  return count;
}

}  // namespace inshape::design_detail::maps
