"""The joystick trace examples 02, 05 and 06 feed the operator filter (joystick.hpp for the C++
twins): a 10 ms operator log of a bridge crane - accelerate in two joystick notches, hold full speed
with sensor jitter, release, reverse, rest, a 0.3 s jog, rest."""

SAMPLE_PERIOD = 0.01  # Ts [s]: a 100 Hz PLC cycle
SAMPLES = 3600        # 36 s


def joystick(k: int) -> float:
    if k < 100:
        return 0.0
    if k < 150:
        return 0.1
    if k < 200:
        return 0.2
    if k < 1000:
        return 0.35 + (0.004 if k % 7 == 3 else 0.0) - (0.004 if k % 11 == 5 else 0.0)
    if k < 1600:
        return 0.0
    if k < 2000:
        return -0.2
    if k < 2600:
        return 0.0
    if k < 2630:
        return 0.1
    return 0.0
