// inshape::io: a shaper file read back in periods.
#include <cstdio>

#include <inshape/shaper_file.hpp>

int main() {
  const inshape::Shaper s = inshape::shaper_from_json(
      R"({"amplitudes": [0.5, 0.5], "times": [0, 0.5], "times_unit": "periods"})", inshape::Mode(0.25));
  std::printf("io: t2 = %.3f s\n", s[1].time);
  return s[1].time == 2.0 ? 0 : 1;
}
