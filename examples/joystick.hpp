// The joystick trace examples 02, 05 and 06 feed the operator filter (their Python twins write the same
// function in joystick.py): a 10 ms operator log of a bridge crane - accelerate in two joystick
// notches, hold full speed with sensor jitter, release, reverse, rest, a 0.3 s jog, rest.
#pragma once

namespace example {

inline constexpr double kSamplePeriod = 0.01;  // Ts [s]: a 100 Hz PLC cycle
inline constexpr int kSamples = 3600;          // 36 s

inline double joystick(int k) {
  if (k < 100) return 0.0;
  if (k < 150) return 0.1;
  if (k < 200) return 0.2;
  if (k < 1000) return 0.35 + (k % 7 == 3 ? 0.004 : 0.0) - (k % 11 == 5 ? 0.004 : 0.0);
  if (k < 1600) return 0.0;
  if (k < 2000) return -0.2;
  if (k < 2600) return 0.0;
  if (k < 2630) return 0.1;
  return 0.0;
}

}  // namespace example
