// Loader of the shipped solution maps (see maps.hpp); the numbers are in design_maps.inc.
#include "design/maps.hpp"

#include <array>

namespace inshape::design_detail::maps {

namespace {

struct MapRow {
  int family, i, j, chosen_n, n, offset;  // values[offset..+n) amplitudes, [offset+n..+2n) times
};

#include "design/design_maps.inc"

using Grid = std::array<Point, static_cast<std::size_t>(kFamilies * kInsensitivityCount * kDampingCount)>;

std::size_t index(int family, int i, int j) {
  return static_cast<std::size_t>((family * kInsensitivityCount + i) * kDampingCount + j);
}

const Grid& grid() {
  static const Grid g = [] {
    Grid out;
    for (const MapRow& r : kMapRows) {
      if (r.family < 0) continue;  // the sentinel that keeps the array non-empty
      Point& p = out[index(r.family, r.i, r.j)];
      p.solved = true;
      p.chosen_n = r.chosen_n;
      CountSolution s;
      s.n = r.n;
      for (int k = 0; k < r.n; ++k)
        s.impulses.push_back({kMapValues[r.offset + k], kMapValues[r.offset + r.n + k]});
      p.solutions.push_back(std::move(s));
    }
    return out;
  }();
  return g;
}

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
  return spec;
}

const Point& point(Family family, int i, int j) { return grid()[index(static_cast<int>(family), i, j)]; }

int stored_points() {
  int count = 0;
  for (const Point& p : grid()) count += p.solved ? 1 : 0;
  return count;
}

}  // namespace inshape::design_detail::maps
