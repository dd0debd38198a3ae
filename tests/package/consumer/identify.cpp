// inshape::identify: Klipper's ZV at its own frequency and damping leaves no vibration (the
// residual of its _estimate_shaper is ~0), and a detuned one does.
#include <cstdio>

#include <inshape/recommend.hpp>

int main() {
  const inshape::KlipperImpulses zv = inshape::klipper_shaper("zv", 50.0, 0.1);
  const double tuned = inshape::klipper_residual(zv, 50.0, 0.1);
  const double detuned = inshape::klipper_residual(zv, 70.0, 0.1);
  std::printf("identify: klipper zv residual %.3g at 50 Hz, %.3g at 70 Hz\n", tuned, detuned);
  return zv.a.size() == 2 && tuned < 1e-6 && detuned > 0.05 ? 0 : 1;
}
