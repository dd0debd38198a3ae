// 05: export the operator filter of example 02 (ZV / ZV-ZO, 5 m, Ts = 10 ms) as self-contained C99
// and IEC 61131-3 Structured Text for a controller, then compile the C with the system's C compiler
// ($CC, default cc) and run it on the joystick trace: the printed samples are the generated code's.
// 05_export_c.py prints the same samples from the Python module's OperatorFilter, so the test that
// compares the two outputs checks the exported C against the library's filter. The export's own
// test bench (crane_x_test.c, ~400 checkpoints of the C++ filter) is compiled and run too.
// Usage: 05_export_c [output directory]  (default: export_out; docs/deploy.md explains the files)
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <inshape/families.hpp>
#include <inshape/filter_export.hpp>
#include <inshape/named_designs.hpp>

#include "joystick.hpp"

namespace {

// The driver the controller would be: read commands, step the generated filter, print samples in
// 02_shape_joystick's format.
const char* const kDriver = R"(#include <stdio.h>
#include <stdlib.h>
#include "crane_x.h"

static crane_x_state s; /* the rings: static, not on a small stack */

int main(int argc, char **argv) {
  FILE *in = fopen(argv[1], "r");
  const int samples = atoi(argv[2]);
  double u = 0.0;
  if (!in) return 2;
  crane_x_init(&s);
  for (int k = 0; k < samples && fscanf(in, "%lf", &u) == 1; ++k) {
    double v = crane_x_step(&s, u);
    double x = crane_x_position(&s);
    double stop = crane_x_predicted_stop(&s);
    if (k % 200 == 0 || k == samples - 1)
      printf("%5d %7.2f %8.4f %10.6f %10.6f %10.6f %6u\n", k, k * crane_x_SAMPLE_PERIOD, u, v, x, stop,
             (unsigned)crane_x_status(&s));
  }
  fclose(in);
  return 0;
}
)";

int run(const std::string& command) {
  std::fflush(stdout);
  return std::system(command.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  using namespace inshape;
  namespace fs = std::filesystem;
  const fs::path dir = argc > 1 ? argv[1] : "export_out";
  fs::create_directories(dir);

  const Mode crane = Mode::from_cable_length(5.0);
  FilterConfig config;
  config.sample_period = example::kSamplePeriod;
  config.mode = crane;
  config.accel_shaper = zv(crane);
  config.decel_shaper = design_zv_zo(crane).shaper;
  const FilterDescription description = describe_filter(config, "crane_x", "zv", "zv-zo");

  // The taps the export (and the C++ filter) hold: the shapers on the 10 ms grid, keeping sum,
  // first moment and zero vibration at the mode exactly (Shaper::digitized, kSplitKeepMode).
  for (const auto& [name, shaper] : {std::pair{"ZV", config.accel_shaper}, std::pair{"ZV-ZO", *config.decel_shaper}}) {
    const Shaper taps = shaper.digitized(config.sample_period, crane);
    std::printf("%s on the %.0f ms grid, %zu taps (amplitude @ sample):", name, 1e3 * config.sample_period,
                taps.size());
    for (const Impulse& p : taps.impulses()) std::printf("  %.6f @ %.0f", p.amplitude, p.time / config.sample_period);
    std::printf("\n");
  }

  for (const ExportFormat format : {ExportFormat::kC, ExportFormat::kStructuredText})
    for (const ExportedFile& file : export_filter(description, format)) {
      std::ofstream(dir / file.filename, std::ios::binary) << file.contents;
      std::fprintf(stderr, "wrote %s (%zu bytes)\n", (dir / file.filename).c_str(), file.contents.size());
    }
  {
    std::ofstream(dir / "main.c") << kDriver;
    std::ofstream commands(dir / "joystick.txt");
    commands.precision(17);
    for (int k = 0; k < example::kSamples; ++k) commands << example::joystick(k) << '\n';
  }

  // -ffp-contract=off: no fused multiply-add, so the C gives the C++ filter's numbers bit for bit.
  const char* cc_env = std::getenv("CC");
  const std::string cc = std::string(cc_env && *cc_env ? cc_env : "cc") + " -std=c99 -O2 -ffp-contract=off -I" +
                         dir.string() + " ";
  const std::string d = dir.string() + "/";
  if (run(cc + d + "crane_x.c " + d + "crane_x_test.c -lm -o " + d + "crane_x_test") != 0 ||
      run(cc + d + "crane_x.c " + d + "main.c -lm -o " + d + "crane_x_main") != 0) {
    std::fprintf(stderr, "05_export_c: compiling the exported C failed\n");
    return 1;
  }
  if (run(d + "crane_x_test > " + d + "bench.txt") != 0) {
    std::fprintf(stderr, "05_export_c: the exported C's test bench failed (%sbench.txt)\n", d.c_str());
    return 1;
  }
  std::fprintf(stderr, "the exported C's test bench passed\n");
  std::printf("exported C (crane_x.c), Ts = %.3f s:\n", config.sample_period);
  std::printf("%5s %7s %8s %10s %10s %10s %6s\n", "k", "t [s]", "command", "velocity", "position", "stop at",
              "status");
  if (run(d + "crane_x_main " + d + "joystick.txt " + std::to_string(example::kSamples)) != 0) {
    std::fprintf(stderr, "05_export_c: the exported C failed to run\n");
    return 1;
  }
}
