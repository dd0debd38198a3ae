// Regenerates the shipped solution maps (src/design/design_maps.inc, see src/design/maps.hpp): the
// certified multi-start designer with automatic n (design() with solution_maps = false, 24 starts
// per count, seed 1) at every grid point of SI-ZO, SI and UM-SI, keeping the best certified shaper of
// every impulse count it tried and the count it chose, then a continuation pass that spreads each
// neighbour's shapers (stage A: the shipped data). Deterministic: the same library gives the same
// file (tests/test_design_maps.cpp re-solves a sample of points against it).
// --refine adds stage B (seeds 2 and 3 merged per count, larger counts grown, 8-neighbour
// continuation; --from-stored takes stage A from the compiled-in data). Measured on 2026-12-14
// (docs/performance.md): 36 min on the loaded machine, 4239 shapers, and it stores long tails of
// 10-15 impulse shapers of which some do not re-certify, so it is not shipped.
//
// Usage: inshape_make_design_maps [--refine [--from-stored]] SRC_DIR [THREADS]
//   (`make maps` runs stage A, then rebuilds)
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <string>
#include <thread>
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

int main(int argc, char** argv) {
  bool from_stored = false, refine = false;
  std::vector<std::string> args;
  for (int k = 1; k < argc; ++k) {
    if (std::string(argv[k]) == "--from-stored") from_stored = true;
    else if (std::string(argv[k]) == "--refine") refine = true;
    else args.push_back(argv[k]);
  }
  if (args.empty() || args.size() > 2 || (from_stored && !refine)) {
    std::fprintf(stderr, "usage: %s [--refine [--from-stored]] SOURCE_DIR [THREADS]\n", argv[0]);
    return 2;
  }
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
  std::string out = fmt::format(
      "// Generated by scripts/make_design_maps.cpp (make maps) -- do not edit.\n"
      "// Grid: I = {} + {} k (k < {}), zeta = {} + {} j (j < {}), vtol {}; families si-zo, si, um-si.\n"
      "// {} of {} grid points certified, {} shapers; {}; generated in {:.0f} s on {} threads{}.\n"
      "// Rows {{family, i, j, chosen n, n, offset}}: values[offset, +n) amplitudes, [+n, +2n) times in periods.\n",
      maps::kInsensitivityLo, maps::kInsensitivityStep, maps::kInsensitivityCount, maps::kDampingLo,
      maps::kDampingStep, maps::kDampingCount, maps::kVtol, solved, tasks.size(), shapers, refine ? fmt::format("best of {} seeds per point", kSeeds) : "seed 1", seconds, threads,
      from_stored ? " (stage A taken from the previous data, --from-stored)" : "");
  for (const Task& t : tasks)
    if (!t.solved)
      out += fmt::format("// not certified: {} I {:.2f} zeta {:.2f}: {}\n", maps::family_name(static_cast<maps::Family>(t.family)),
                         maps::insensitivity_at(t.i), maps::damping_at(t.j), t.failure);
  out += "constexpr MapRow kMapRows[] = {\n" + rows + "{-1, 0, 0, 0, 0, 0}};\n";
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
  std::fprintf(stderr, "wrote %s: %d/%zu points, %d shapers, %.0f s\n", path.c_str(), solved, tasks.size(), shapers,
               seconds);
  return 0;
}
