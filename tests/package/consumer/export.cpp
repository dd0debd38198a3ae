// inshape::export: a dual-shaper filter exported to C: NAME.h, NAME.c and the test bench NAME_test.c.
#include <cstdio>
#include <string>

#include <inshape/families.hpp>
#include <inshape/filter_export.hpp>

int main() {
  const inshape::Mode mode(0.5);
  inshape::FilterConfig config;
  config.sample_period = 0.004;
  config.mode = mode;
  config.accel_shaper = inshape::zv(mode);
  config.decel_shaper = inshape::zv(mode);
  const auto files = inshape::export_filter(inshape::describe_filter(config, "crane"), inshape::ExportFormat::kC);
  bool ok = files.size() == 3;
  for (const auto& f : files) {
    std::printf("export: %s, %zu bytes\n", f.filename.c_str(), f.contents.size());
    ok = ok && f.filename.rfind("crane", 0) == 0 && f.contents.find("crane") != std::string::npos;
  }
  return ok ? 0 : 1;
}
