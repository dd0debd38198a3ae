// Regenerates the shipped solution maps (src/design/design_maps.inc, see src/design/maps.hpp): the
// certified multi-start designer with automatic n (design() with solution_maps = false, 24 starts
// per count, seed 1) at every grid point of SI-ZO, SI and UM-SI, keeping the best certified shaper of
// every impulse count it tried and the count it chose, then a continuation pass that spreads each
// neighbour's shapers (stage A: the shipped data, with the anchors below). The problem is the
// run-time one, cluster rule included (maps::grid_spec). Deterministic: the same library gives the same
// file (tests/test_design_maps.cpp re-solves a sample of points against it).
// --refine adds stage B (seeds 2 and 3 merged per count, larger counts grown, 8-neighbour
// continuation; --from-stored takes stage A from the compiled-in data). Measured on 2026-12-14
// (docs/performance.md): 36 min on the loaded machine, 4239 shapers, and it stores long tails of
// 10-15 impulse shapers of which some do not re-certify, so it is not shipped.
//
// --anchors FILE adds the anchors (maps.hpp): at each listed off-grid point (family,I,zeta) the
// multi-start's shaper per count, or the polish of a cell corner's shaper where that is shorter.
// --from-stored (without --refine) takes stage A from the compiled-in data and only recomputes the
// anchors: minutes instead of the whole grid, the same file when the data is fresh.
//
// Usage: inshape_make_design_maps [--refine] [--from-stored] [--anchors FILE] SRC_DIR [THREADS]
//   (`make maps` runs stage A and the anchors of scripts/design_map_anchors.csv, then rebuilds)
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include <fmt/format.h>

#include "design/maps.hpp"
#include "inshape/error.hpp"

namespace maps = inshape::design_detail::maps;
using inshape::design_detail::CountSolution;

namespace {

struct Task {
  int family, i, j;
  bool solved = false;
  int chosen_n = 0;
  std::vector<CountSolution> solutions;
  std::string failure;
};

// Independent multi-starts per grid point (seeds 1..kSeeds, 24 starts per count each): the map keeps
// the best of them per count, so a branch one seed's random starts miss is still stored.
constexpr unsigned kSeeds = 3;
// Larger counts tried past the largest stored one while they keep shortening the shaper (each from
// the previous one grown by a zero impulse, the multi-start's continuation start).
constexpr int kGrowCounts = 2;

// Keeps s as t's shaper of its count when t has none or a longer one; true when it did.
bool keep(Task& t, CountSolution s) {
  auto own = std::find_if(t.solutions.begin(), t.solutions.end(), [&](const CountSolution& o) { return o.n == s.n; });
  if (own == t.solutions.end()) {
    t.solutions.push_back(std::move(s));
    std::sort(t.solutions.begin(), t.solutions.end(), [](const CountSolution& a, const CountSolution& b) { return a.n < b.n; });
    return true;
  }
  if (s.impulses.back().time < own->impulses.back().time * (1 - 1e-9)) {
    own->impulses = std::move(s.impulses);
    return true;
  }
  return false;
}

void grow(Task& t, const inshape::DesignSpec& spec) {
  const bool alternating = spec.amplitudes == inshape::AmplitudeClass::kUnityMagnitude;
  for (int extra = 0; extra < kGrowCounts && !t.solutions.empty(); ++extra) {
    const CountSolution& top = t.solutions.back();
    const bool shortest = std::all_of(t.solutions.begin(), t.solutions.end(), [&](const CountSolution& s) {
      return s.impulses.back().time >= top.impulses.back().time;
    });
    if (!shortest || top.n + (alternating ? 2 : 1) > spec.max_impulses) return;
    std::vector<inshape::Impulse> start = top.impulses;
    const double tn = start.back().time;
    if (alternating) start.push_back({-1.0, tn + 0.02}), start.push_back({1.0, tn + 0.04});
    else start.push_back({0.0, tn + 0.05});
    const auto p = inshape::design_detail::polish_start(spec, start);
    if (!p || !(p->back().time < top.impulses.back().time)) return;
    keep(t, {static_cast<int>(p->size()), *p});
  }
}

// The automatic choice over the stored counts, as the run-time map path makes it: the fewest
// impulses within the improvement threshold (5 %) of the shortest stored shaper.
int choice(const Task& t) {
  double shortest = INFINITY;
  for (const CountSolution& s : t.solutions) shortest = std::min(shortest, s.impulses.back().time);
  for (const CountSolution& s : t.solutions)
    if ((s.impulses.back().time - shortest) / s.impulses.back().time <= inshape::DesignSpec{}.improvement_threshold) return s.n;
  return 0;
}

}  // namespace

// The anchors file: lines "family,I,zeta" (family si-zo, si or um-si), '#' comments, blank lines.
struct AnchorTask {
  maps::Family family;
  double insensitivity, damping;
  bool solved = false;
  int chosen_n = 0;
  std::vector<CountSolution> solutions;
  std::string failure;
};

std::vector<AnchorTask> read_anchors(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read the anchors file " + path);
  std::vector<AnchorTask> out;
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    char name[16] = {};
    double i = 0, z = 0;
    if (std::sscanf(line.c_str(), " %15[a-z-] , %lf , %lf", name, &i, &z) != 3)
      throw std::runtime_error(fmt::format("{}:{}: expected family,I,zeta", path, line_no));
    AnchorTask t{};
    const std::string f = name;
    if (f == "si-zo") t.family = maps::Family::kSiZo;
    else if (f == "si") t.family = maps::Family::kSi;
    else if (f == "um-si") t.family = maps::Family::kUmSi;
    else throw std::runtime_error(fmt::format("{}:{}: family '{}' is not si-zo, si or um-si", path, line_no, f));
    const double i_hi = maps::insensitivity_at(maps::kInsensitivityCount - 1), z_hi = maps::damping_at(maps::kDampingCount - 1);
    if (!(i >= maps::kInsensitivityLo && i <= i_hi && z >= maps::kDampingLo && z <= z_hi))
      throw std::runtime_error(fmt::format("{}:{}: I {} or zeta {} outside the grid [{}, {}] x [{}, {}]", path, line_no, i, z,
                                           maps::kInsensitivityLo, i_hi, maps::kDampingLo, z_hi));
    t.insensitivity = i, t.damping = z;
    out.push_back(std::move(t));
  }
  std::sort(out.begin(), out.end(), [](const AnchorTask& a, const AnchorTask& b) {
    return std::tuple(static_cast<int>(a.family), a.insensitivity, a.damping) < std::tuple(static_cast<int>(b.family), b.insensitivity, b.damping);
  });
  return out;
}

int main(int argc, char** argv) try {
  bool from_stored = false, refine = false;
  std::string anchors_path;
  std::vector<std::string> args;
  for (int k = 1; k < argc; ++k) {
    if (std::string(argv[k]) == "--from-stored") from_stored = true;
    else if (std::string(argv[k]) == "--refine") refine = true;
    else if (std::string(argv[k]) == "--anchors" && k + 1 < argc) anchors_path = argv[++k];
    else args.push_back(argv[k]);
  }
  if (args.empty() || args.size() > 2) {
    std::fprintf(stderr, "usage: %s [--refine] [--from-stored] [--anchors FILE] SOURCE_DIR [THREADS]\n", argv[0]);
    return 2;
  }
  std::vector<AnchorTask> anchors = anchors_path.empty() ? std::vector<AnchorTask>{} : read_anchors(anchors_path);
  const std::string root = args[0];
  const unsigned threads = args.size() == 2 ? static_cast<unsigned>(std::stoul(args[1]))
                                            : std::max(1u, std::thread::hardware_concurrency());
  std::vector<Task> tasks;
  for (int f = 0; f < maps::kFamilies; ++f)
    for (int i = 0; i < maps::kInsensitivityCount; ++i)
      for (int j = 0; j < maps::kDampingCount; ++j) {
        Task t;
        t.family = f, t.i = i, t.j = j;
        tasks.push_back(std::move(t));
      }
  auto spec_of = [](const Task& t) {
    return maps::grid_spec(static_cast<maps::Family>(t.family), maps::insensitivity_at(t.i), maps::damping_at(t.j));
  };

  const auto start = std::chrono::steady_clock::now();
  std::atomic<std::size_t> next{0};
  std::mutex print;
  auto run_pool = [&](auto&& job) {
    next = 0;
    std::vector<std::thread> pool;
    for (unsigned k = 0; k < threads; ++k) pool.emplace_back(job);
    for (std::thread& th : pool) th.join();
  };
  auto at = [&](int f, int i, int j) -> std::size_t {
    return static_cast<std::size_t>((f * maps::kInsensitivityCount + i) * maps::kDampingCount + j);
  };
  // Continuation: every grid point polishes its neighbours' shapers (each count) and keeps a
  // certified one that is shorter than its own for that count, or a count it lacks. Jacobi sweeps
  // (each reads the previous sweep's map) until nothing changes or `sweeps`; after the first sweep
  // only the shapers that changed in the previous one are passed on. `diagonal`: the 8 neighbours
  // (the run-time path polishes all four corners of a cell at a point inside it), else 4.
  // `regrow`: each point also grows its largest count (see grow) and re-chooses n.
  auto continuation = [&](int sweeps, bool diagonal, bool regrow, const char* stage) {
    std::vector<std::vector<bool>> changed(tasks.size());
    for (std::size_t k = 0; k < tasks.size(); ++k) changed[k].assign(tasks[k].solutions.size(), true);
    for (int sweep = 0; sweep < sweeps; ++sweep) {
      const std::vector<Task> before = tasks;
      const std::vector<std::vector<bool>> fresh = changed;
      std::atomic<int> improved{0};
      auto relax = [&] {
        for (std::size_t k; (k = next++) < tasks.size();) {
          Task& t = tasks[k];
          if (!t.solved) continue;
          const inshape::DesignSpec spec = spec_of(t);
          std::vector<int> gained;  // counts improved or added here
          for (int di = -1; di <= 1; ++di)
            for (int dj = -1; dj <= 1; ++dj) {
              const int i = t.i + di, j = t.j + dj;
              if ((di == 0 && dj == 0) || (!diagonal && di != 0 && dj != 0)) continue;
              if (i < 0 || j < 0 || i >= maps::kInsensitivityCount || j >= maps::kDampingCount) continue;
              const std::size_t q = at(t.family, i, j);
              const Task& nb = before[q];
              for (std::size_t c = 0; c < nb.solutions.size(); ++c) {
                if (!fresh[q][c]) continue;
                const CountSolution& s = nb.solutions[c];
                const std::optional<std::vector<inshape::Impulse>> p = inshape::design_detail::polish_start(spec, s.impulses);
                if (p && keep(t, {s.n, *p})) gained.push_back(s.n), ++improved;
              }
            }
          if (regrow) {
            const std::size_t counts = t.solutions.size();
            grow(t, spec);
            for (std::size_t c = counts; c < t.solutions.size(); ++c) gained.push_back(t.solutions[c].n), ++improved;
            t.chosen_n = choice(t);
          }
          changed[k].assign(t.solutions.size(), false);
          for (std::size_t c = 0; c < t.solutions.size(); ++c)
            changed[k][c] = std::find(gained.begin(), gained.end(), t.solutions[c].n) != gained.end();
        }
      };
      run_pool(relax);
      std::fprintf(stderr, "%s continuation sweep %d: %d shapers improved or added\n", stage, sweep + 1, improved.load());
      if (improved == 0) break;
    }
  };

  // Stage A (the maps' first version): seed 1's multi-start and its choice of n at every point, then
  // three sweeps of 4-neighbour continuation. --from-stored takes stage A's result from the
  // compiled-in data instead (the same numbers when the data is fresh: this binary's library
  // reproduces it), to save its minutes on a loaded machine.
  if (from_stored) {
    for (Task& t : tasks) {
      const maps::Point p = maps::point(static_cast<maps::Family>(t.family), t.i, t.j);
      t.solved = p.solved, t.chosen_n = p.chosen_n, t.solutions = p.solutions;
      if (!t.solved) t.failure = "not certified in the stored map";
    }
  } else {
    auto work = [&] {
      for (std::size_t k; (k = next++) < tasks.size();) {
        Task& t = tasks[k];
        try {
          const inshape::DesignResult r = inshape::design_detail::design_multistart(spec_of(t), &t.solutions);
          t.solved = true;
          t.chosen_n = r.impulses;
        } catch (const inshape::DesignError& e) {
          t.failure = e.what();
          t.solutions.clear();
        }
        std::lock_guard lock(print);
        std::fprintf(stderr, "%-6s I %.2f zeta %.2f: %s\n", maps::family_name(static_cast<maps::Family>(t.family)),
                     maps::insensitivity_at(t.i), maps::damping_at(t.j),
                     t.solved ? fmt::format("n = {}", t.chosen_n).c_str() : t.failure.c_str());
      }
    };
    run_pool(work);
    continuation(3, false, false, "stage A");
  }

  // Stage B (--refine, experimental, not what the shipped data holds): the best per count over
  // seeds 2..kSeeds too (each multi-start stops at its own
  // stepwise n), the largest count grown while it shortens the shaper, n re-chosen by the run-time
  // rule, then 8-neighbour continuation (with growth) until it settles.
  std::atomic<int> done{0};
  auto reseed = [&] {
    if (!refine) return;
    for (std::size_t k; (k = next++) < tasks.size();) {
      Task& t = tasks[k];
      const inshape::DesignSpec spec = spec_of(t);
      for (unsigned seed = 2; seed <= kSeeds; ++seed) {
        inshape::DesignSpec s = spec;
        s.seed = seed;
        std::vector<CountSolution> found;
        try {
          inshape::design_detail::design_multistart(s, &found);
          if (!t.solved) t.solved = true, t.failure.clear();
        } catch (const inshape::DesignError&) {
        }
        for (CountSolution& f : found) keep(t, std::move(f));
      }
      if (t.solved) {
        grow(t, spec);
        t.chosen_n = choice(t);
      }
      std::lock_guard lock(print);
      std::fprintf(stderr, "stage B %3d/%zu %-6s I %.2f zeta %.2f: n = %d of %zu counts\n", ++done, tasks.size(),
                   maps::family_name(static_cast<maps::Family>(t.family)), maps::insensitivity_at(t.i),
                   maps::damping_at(t.j), t.chosen_n, t.solutions.size());
    }
  };
  if (refine) {
    run_pool(reseed);
    continuation(6, true, true, "stage B");
  }

  // Anchors: the multi-start at the point, then the cell corners' shapers polished there (so the
  // anchor is no worse than what the run time's interpolation would have reached from them).
  auto anchor_work = [&] {
    for (std::size_t k; (k = next++) < anchors.size();) {
      AnchorTask& a = anchors[k];
      const inshape::DesignSpec spec = maps::grid_spec(a.family, a.insensitivity, a.damping);
      try {
        const inshape::DesignResult r = inshape::design_detail::design_multistart(spec, &a.solutions);
        a.solved = true;
        a.chosen_n = r.impulses;
      } catch (const inshape::DesignError& e) {
        a.failure = e.what();
      }
      const auto cell = [](double value, double lo, double step, int count) {
        return std::clamp(static_cast<int>(std::floor((value - lo) / step)), 0, count - 2);
      };
      const int ci = cell(a.insensitivity, maps::kInsensitivityLo, maps::kInsensitivityStep, maps::kInsensitivityCount);
      const int cj = cell(a.damping, maps::kDampingLo, maps::kDampingStep, maps::kDampingCount);
      Task t;
      t.solutions = a.solutions;
      for (int i = ci; i <= ci + 1; ++i)
        for (int j = cj; j <= cj + 1; ++j)
          for (const CountSolution& s : tasks[at(static_cast<int>(a.family), i, j)].solutions)
            if (const auto p = inshape::design_detail::polish_start(spec, s.impulses)) keep(t, {s.n, *p});
      a.solutions = std::move(t.solutions);
      if (!a.solved && !a.solutions.empty()) {  // the multi-start found nothing; a corner's shaper certifies
        a.solved = true;
        t.solutions = a.solutions;
        a.chosen_n = choice(t);
      }
      std::lock_guard lock(print);
      std::fprintf(stderr, "anchor %-6s I %.5f zeta %.3f: %s\n", maps::family_name(a.family), a.insensitivity, a.damping,
                   a.solved ? fmt::format("n = {} of {} counts", a.chosen_n, a.solutions.size()).c_str() : a.failure.c_str());
    }
  };
  run_pool(anchor_work);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::string rows, values;
  int offset = 0, solved = 0, shapers = 0;
  for (const Task& t : tasks) {
    if (!t.solved) continue;
    ++solved;
    for (const CountSolution& s : t.solutions) {
      rows += fmt::format("{{{}, {}, {}, {}, {}, {}}},\n", t.family, t.i, t.j, t.chosen_n, s.n, offset);
      for (const inshape::Impulse& p : s.impulses) values += fmt::format("{:.17g},", p.amplitude);
      for (const inshape::Impulse& p : s.impulses) values += fmt::format("{:.17g},", p.time);
      values += "\n";
      offset += 2 * s.n;
      ++shapers;
    }
  }
  std::string anchor_rows;
  int anchored = 0;
  for (const AnchorTask& a : anchors) {
    if (!a.solved) continue;
    ++anchored;
    for (const CountSolution& s : a.solutions) {
      anchor_rows += fmt::format("{{{}, {:.17g}, {:.17g}, {}, {}, {}}},\n", static_cast<int>(a.family), a.insensitivity,
                                 a.damping, a.chosen_n, s.n, offset);
      for (const inshape::Impulse& p : s.impulses) values += fmt::format("{:.17g},", p.amplitude);
      for (const inshape::Impulse& p : s.impulses) values += fmt::format("{:.17g},", p.time);
      values += "\n";
      offset += 2 * s.n;
      ++shapers;
    }
  }
  std::string out = fmt::format(
      "// Generated by scripts/make_design_maps.cpp (make maps) -- do not edit.\n"
      "// Grid: I = {} + {} k (k < {}), zeta = {} + {} j (j < {}), vtol {}; families si-zo, si, um-si.\n"
      "// {} of {} grid points certified, {} of {} anchors, {} shapers; cluster rule on (design()'s default); {}.\n"
      "// Rows {{family, i, j, chosen n, n, offset}}: values[offset, +n) amplitudes, [+n, +2n) times in periods.\n"
      "// Anchor rows {{family, I, zeta, chosen n, n, offset}}: the same for the anchors off the grid.\n",
      maps::kInsensitivityLo, maps::kInsensitivityStep, maps::kInsensitivityCount, maps::kDampingLo,
      maps::kDampingStep, maps::kDampingCount, maps::kVtol, solved, tasks.size(), anchored, anchors.size(), shapers,
      refine ? fmt::format("best of {} seeds per point", kSeeds) : "seed 1");
  // (The run time is not in the file, so that a regeneration with the same library gives the same
  // bytes; it is printed on stderr.)
  for (const Task& t : tasks)
    if (!t.solved)
      out += fmt::format("// not certified: {} I {:.2f} zeta {:.2f}: {}\n", maps::family_name(static_cast<maps::Family>(t.family)),
                         maps::insensitivity_at(t.i), maps::damping_at(t.j), t.failure);
  for (const AnchorTask& a : anchors)
    if (!a.solved)
      out += fmt::format("// anchor not certified: {} I {:.5f} zeta {:.3f}: {}\n", maps::family_name(a.family), a.insensitivity,
                         a.damping, a.failure);
  out += "constexpr MapRow kMapRows[] = {\n" + rows + "{-1, 0, 0, 0, 0, 0}};\n";
  out += "constexpr AnchorRow kAnchorRows[] = {\n" + anchor_rows + "{-1, 0.0, 0.0, 0, 0, 0}};\n";
  out += "constexpr double kMapValues[] = {\n" + values + "0.0};\n";
  const std::string path = root + "/src/design/design_maps.inc";
  const std::string tmp = path + ".tmp";
  {
    std::ofstream file(tmp);
    file << out;
    if (!file) {
      std::fprintf(stderr, "cannot write %s\n", tmp.c_str());
      return 1;
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::fprintf(stderr, "cannot rename %s\n", tmp.c_str());
    return 1;
  }
  std::fprintf(stderr, "wrote %s: %d/%zu points, %d/%zu anchors, %d shapers, %.0f s on %u threads\n", path.c_str(), solved,
               tasks.size(), anchored, anchors.size(), shapers, seconds, threads);
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "inshape_make_design_maps: %s\n", e.what());
  return 1;
}
