// Regenerates the shipped solution maps (src/design/design_maps.inc, see src/design/maps.hpp): the
// certified multi-start designer with automatic n (design() with solution_maps = false, 24 starts
// per count, seed 1) at every grid point of SI-ZO, SI and UM-SI, keeping the best certified shaper of
// every impulse count it tried and the count it chose. Deterministic: the same library gives the
// same file (tests/test_design_maps.cpp re-solves a sample of points against it). A continuation
// pass then spreads each neighbour's shapers (see maps.hpp).
//
// Usage: inshape_make_design_maps SRC_DIR [THREADS]   (`make maps` runs it, then rebuilds)
#include <algorithm>
#include <atomic>
#include <chrono>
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

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: %s SOURCE_DIR [THREADS]\n", argv[0]);
    return 2;
  }
  const std::string root = argv[1];
  const unsigned threads = argc == 3 ? static_cast<unsigned>(std::stoul(argv[2]))
                                     : std::max(1u, std::thread::hardware_concurrency());
  std::vector<Task> tasks;
  for (int f = 0; f < maps::kFamilies; ++f)
    for (int i = 0; i < maps::kInsensitivityCount; ++i)
      for (int j = 0; j < maps::kDampingCount; ++j) {
        Task t;
        t.family = f, t.i = i, t.j = j;
        tasks.push_back(std::move(t));
      }

  const auto start = std::chrono::steady_clock::now();
  std::atomic<std::size_t> next{0};
  std::mutex print;
  auto work = [&] {
    for (std::size_t k; (k = next++) < tasks.size();) {
      Task& t = tasks[k];
      const auto family = static_cast<maps::Family>(t.family);
      const inshape::DesignSpec spec = maps::grid_spec(family, maps::insensitivity_at(t.i), maps::damping_at(t.j));
      try {
        const inshape::DesignResult r = inshape::design_detail::design_multistart(spec, &t.solutions);
        t.solved = true;
        t.chosen_n = r.impulses;
      } catch (const inshape::DesignError& e) {
        t.failure = e.what();
        t.solutions.clear();
      }
      std::lock_guard lock(print);
      std::fprintf(stderr, "%-6s I %.2f zeta %.2f: %s\n", maps::family_name(family), maps::insensitivity_at(t.i),
                   maps::damping_at(t.j), t.solved ? fmt::format("n = {}", t.chosen_n).c_str() : t.failure.c_str());
    }
  };
  auto run_pool = [&](auto&& job) {
    next = 0;
    std::vector<std::thread> pool;
    for (unsigned k = 0; k < threads; ++k) pool.emplace_back(job);
    for (std::thread& th : pool) th.join();
  };
  run_pool(work);

  // Continuation: every grid point polishes its 4 neighbours' shapers (each count) and keeps a
  // certified one that is shorter than its own for that count, or a count it lacks. Jacobi sweeps
  // (each reads the previous sweep's map) until nothing changes or kSweeps.
  constexpr int kSweeps = 3;
  auto at = [&](int f, int i, int j) -> Task& {
    return tasks[static_cast<std::size_t>((f * maps::kInsensitivityCount + i) * maps::kDampingCount + j)];
  };
  for (int sweep = 0; sweep < kSweeps; ++sweep) {
    const std::vector<Task> before = tasks;
    std::atomic<int> improved{0};
    auto relax = [&] {
      for (std::size_t k; (k = next++) < tasks.size();) {
        Task& t = tasks[k];
        if (!t.solved) continue;
        const inshape::DesignSpec spec = maps::grid_spec(static_cast<maps::Family>(t.family), maps::insensitivity_at(t.i),
                                                         maps::damping_at(t.j));
        const int di[] = {-1, 1, 0, 0}, dj[] = {0, 0, -1, 1};
        for (int d = 0; d < 4; ++d) {
          const int i = t.i + di[d], j = t.j + dj[d];
          if (i < 0 || j < 0 || i >= maps::kInsensitivityCount || j >= maps::kDampingCount) continue;
          const Task& nb = before[static_cast<std::size_t>(&at(t.family, i, j) - tasks.data())];
          for (const CountSolution& s : nb.solutions) {
            auto own = std::find_if(t.solutions.begin(), t.solutions.end(), [&](const CountSolution& o) { return o.n == s.n; });
            const std::optional<std::vector<inshape::Impulse>> p = inshape::design_detail::polish_start(spec, s.impulses);
            if (!p) continue;
            if (own == t.solutions.end()) {
              t.solutions.push_back({s.n, *p});
              std::sort(t.solutions.begin(), t.solutions.end(), [](const CountSolution& a, const CountSolution& b) { return a.n < b.n; });
              ++improved;
            } else if (p->back().time < own->impulses.back().time * (1 - 1e-9)) {
              own->impulses = *p;
              ++improved;
            }
          }
        }
      }
    };
    run_pool(relax);
    std::fprintf(stderr, "continuation sweep %d: %d shapers improved or added\n", sweep + 1, improved.load());
    if (improved == 0) break;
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
      "// {} of {} grid points certified, {} shapers; generated in {:.0f} s on {} threads.\n"
      "// Rows {{family, i, j, chosen n, n, offset}}: values[offset, +n) amplitudes, [+n, +2n) times in periods.\n",
      maps::kInsensitivityLo, maps::kInsensitivityStep, maps::kInsensitivityCount, maps::kDampingLo,
      maps::kDampingStep, maps::kDampingCount, maps::kVtol, solved, tasks.size(), shapers, seconds, threads);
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
