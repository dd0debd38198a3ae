// inshape::spec: the whole vocabulary by spec string; ZVD at a 0.5 s period is 1/4, 1/2, 1/4 at
// 0, T/2, T (the seed's eq 4 family with one derivative).
#include <cmath>
#include <cstdio>

#include <inshape/spec.hpp>

int main() {
  const inshape::Shaper s = inshape::parse_shaper("zvd", inshape::Mode(2.0));
  std::printf("spec: zvd %zu impulses, t3 = %.3f s, %zu names\n", s.size(), s[2].time, inshape::shaper_vocabulary().size());
  return s.size() == 3 && std::abs(s[1].amplitude - 0.5) < 1e-12 && std::abs(s[2].time - 0.5) < 1e-12 &&
                 inshape::shaper_vocabulary().size() > 5
             ? 0
             : 1;
}
