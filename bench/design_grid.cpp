// Automatic-n design time over a grid of insensitivity and damping (SI-ZO, SI, UM-SI at vtol 0.05),
// with the shipped solution maps, and the shortest duration against the full multi-start at every
// point (docs/performance.md). Not a Google Benchmark: the figure is a distribution over the grid.
//
// Usage: inshape_design_grid [--no-compare] [--reference FILE] [--reps R] [--csv FILE]
//   --no-compare  skip the multi-start runs (minutes); --reps: timed map runs per point (median);
//   --reference   take the multi-start's results from the CSV of an earlier run (--csv) instead of
//                 re-running it (the multi-start is deterministic: seed 1, 24 starts per count).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "inshape/design.hpp"
#include "inshape/error.hpp"

using namespace inshape;

namespace {

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Family {
  const char* name;
  OvertravelConstraint overtravel;
  AmplitudeClass amplitudes;
};

std::string fmt_value(const char* format, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // progress shows when redirected
  bool compare = true;
  int reps = 3;
  std::string csv_path, reference_path;
  for (int k = 1; k < argc; ++k) {
    if (!std::strcmp(argv[k], "--no-compare")) compare = false;
    else if (!std::strcmp(argv[k], "--reps") && k + 1 < argc) reps = std::max(1, std::atoi(argv[++k]));
    else if (!std::strcmp(argv[k], "--csv") && k + 1 < argc) csv_path = argv[++k];
    else if (!std::strcmp(argv[k], "--reference") && k + 1 < argc) reference_path = argv[++k];
    else {
      std::fprintf(stderr, "usage: %s [--no-compare] [--reference FILE] [--reps R] [--csv FILE]\n", argv[0]);
      return 2;
    }
  }
  const Family families[] = {{"si-zo", OvertravelConstraint::kZero, AmplitudeClass::kBounded},
                             {"si", OvertravelConstraint::kNone, AmplitudeClass::kPositive},
                             {"um-si", OvertravelConstraint::kNone, AmplitudeClass::kUnityMagnitude}};
  // 17 x 6 points spanning I in [0.02, 0.8] and zeta in [0, 0.2], most of them between map grid
  // points (I step 0.04875 against the map's 0.02; zeta off the map's 0.05 steps).
  std::vector<double> widths, dampings = {0.0, 0.03, 0.07, 0.11, 0.155, 0.2};
  for (int k = 0; k < 17; ++k) widths.push_back(0.02 + 0.78 * k / 16.0);
  // family, I, zeta (as printed) -> multi-start n, duration [s] (NaN: found nothing), time [ms].
  std::map<std::tuple<std::string, std::string, std::string>, std::tuple<int, double, double>> reference;
  if (!reference_path.empty()) {
    std::ifstream in(reference_path);
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      std::vector<std::string> f;
      std::stringstream ss(line);
      for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
      if (f.size() >= 11 && f[3] != "failed") reference[{f[0], f[1], f[2]}] = {std::stoi(f[8]), std::stod(f[9]), std::stod(f[10])};
    }
    if (reference.empty()) {
      std::fprintf(stderr, "no multi-start results in %s\n", reference_path.c_str());
      return 2;
    }
  }
  FILE* csv = csv_path.empty() ? nullptr : std::fopen(csv_path.c_str(), "w");
  if (csv) std::fprintf(csv, "family,I,zeta,path,n,duration,wall_ms,cpu_ms,multistart_n,multistart_duration,multistart_ms,slsqp_runs,evaluations\n");

  std::vector<double> all_wall, all_cpu;
  std::printf("%-6s %6s %7s %8s %8s %8s %6s %7s %7s %9s %12s\n", "family", "points", "on map", "median", "p90",
              "worst", "cpu50", "cpu-max", "worse", "max worse", "mean ms/full");
  for (const Family& fam : families) {
    std::vector<double> wall, cpu;
    int on_map = 0, worse = 0, shorter = 0, map_failed = 0, full_failed = 0;
    double max_worse = 0.0, full_time = 0.0;
    for (double width : widths)
      for (double zeta : dampings) {
        DesignSpec spec;
        spec.constraints = {VibrationConstraint::specified_insensitivity(Mode(0.2229, zeta), width, 0.05)};
        spec.overtravel = fam.overtravel;
        spec.amplitudes = fam.amplitudes;
        std::vector<double> w, c;
        std::optional<DesignResult> fast;
        for (int k = 0; k < reps; ++k) {
          const double c0 = thread_cpu_seconds();
          const auto t0 = std::chrono::steady_clock::now();
          try {
            fast = design(spec);
          } catch (const DesignError&) {
            fast.reset();
          }
          w.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
          c.push_back(thread_cpu_seconds() - c0);
        }
        if (!fast) {  // neither path certified anything here
          ++map_failed;
          if (csv) std::fprintf(csv, "%s,%.5f,%.3f,failed,0,nan,nan,nan,0,nan,nan,0,0\n", fam.name, width, zeta);
          continue;
        }
        const DesignResult& r = *fast;
        const double wall_s = quantile(w, 0.5), cpu_s = quantile(c, 0.5);
        wall.push_back(wall_s), cpu.push_back(cpu_s);
        on_map += r.solver_path == "map";
        double full_duration = NAN, full_s = NAN;
        int full_n = 0;
        const auto ref = reference.find({fam.name, fmt_value("%.5f", width), fmt_value("%.3f", zeta)});
        if (compare && !reference.empty()) {
          if (ref == reference.end()) {
            std::fprintf(stderr, "%s I %.5f zeta %.3f: not in the reference\n", fam.name, width, zeta);
            return 2;
          }
          std::tie(full_n, full_duration, full_s) = ref->second;
          full_s *= 1e-3;
          full_time += full_s;
          if (std::isnan(full_duration)) ++full_failed;
          else {
            const double rel = (r.duration_s - full_duration) / full_duration;
            if (rel > 1e-6) ++worse, max_worse = std::max(max_worse, rel);
            if (rel < -1e-6) ++shorter;
          }
        } else if (compare) {
          spec.solution_maps = false;
          const auto t0 = std::chrono::steady_clock::now();
          std::optional<DesignResult> full;
          try {
            full = design(spec);
          } catch (const DesignError&) {
            ++full_failed;
          }
          full_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          full_time += full_s;
          if (full) {
            full_duration = full->duration_s, full_n = full->impulses;
            const double rel = (r.duration_s - full->duration_s) / full->duration_s;
            if (rel > 1e-6) ++worse, max_worse = std::max(max_worse, rel);
            if (rel < -1e-6) ++shorter;
          }
        }
        if (compare && std::isfinite(full_duration) && r.duration_s > full_duration * (1 + 1e-6))
          std::printf("        %s I %.4f zeta %.3f: map path n %d %.6f s, multi-start n %d %.6f s (+%.2f %%)\n", fam.name,
                      width, zeta, r.impulses, r.duration_s, full_n, full_duration, 100 * (r.duration_s / full_duration - 1));
        if (csv)
          std::fprintf(csv, "%s,%.5f,%.3f,%s,%d,%.9f,%.3f,%.3f,%d,%.9f,%.1f,%d,%ld\n", fam.name, width, zeta, r.solver_path.c_str(),
                       r.impulses, r.duration_s, 1e3 * wall_s, 1e3 * cpu_s, full_n, full_duration, 1e3 * full_s, r.starts_run,
                       r.evaluations);
      }
    all_wall.insert(all_wall.end(), wall.begin(), wall.end());
    all_cpu.insert(all_cpu.end(), cpu.begin(), cpu.end());
    std::printf("%-6s %6zu %7d %7.2fms %7.2fms %7.2fms %5.2fms %6.2fms %7s %9s %12s\n", fam.name, wall.size(), on_map,
                1e3 * quantile(wall, 0.5), 1e3 * quantile(wall, 0.9), 1e3 * quantile(wall, 1.0), 1e3 * quantile(cpu, 0.5),
                1e3 * quantile(cpu, 1.0), compare ? std::to_string(worse).c_str() : "-",
                compare ? (std::to_string(max_worse)).c_str() : "-",
                compare ? std::to_string(1e3 * full_time / static_cast<double>(wall.size())).c_str() : "-");
    if (compare)
      std::printf("        multi-start shorter than the map path at %d points, map path shorter at %d; "
                  "multi-start found nothing at %d\n", worse, shorter, full_failed);
    if (map_failed) std::printf("        no certified shaper from either path at %d points\n", map_failed);
  }
  std::printf("%-6s %6zu %7s %7.2fms %7.2fms %7.2fms %5.2fms %6.2fms\n", "all", all_wall.size(), "", 1e3 * quantile(all_wall, 0.5),
              1e3 * quantile(all_wall, 0.9), 1e3 * quantile(all_wall, 1.0), 1e3 * quantile(all_cpu, 0.5),
              1e3 * quantile(all_cpu, 1.0));
  if (csv) std::fclose(csv);
  return 0;
}
