"""The new-user tester's findings C6, C11, C12 and E26 in the Python API, one test each."""
import os
import subprocess

import numpy as np
import pytest

import inshape


def test_residual_vibration_rejects_what_is_not_a_number():
    # C11: "1" was read as 1.0 by numpy's forcecast, None as NaN ("got nan").
    s = inshape.design("zv")
    for bad in ("1", None, b"1", True, ["1", "2"], [None], {"f": 1}):
        with pytest.raises(TypeError, match=r"frequencies_hz needs a number or a one-dimensional array of numbers, got "):
            inshape.residual_vibration(s, bad)
    with pytest.raises(TypeError, match=r"got NoneType None"):
        inshape.residual_vibration(s, None)
    for bad in ("0.1", [0.1], np.array([0.1, 0.2])):
        with pytest.raises(TypeError, match=r"damping needs a number, got "):
            inshape.residual_vibration(s, 1.0, bad)
    with pytest.raises(TypeError, match=r"shaper needs a Shaper"):
        inshape.residual_vibration([0.5, 0.5], 1.0)
    # Numbers of every kind still work, and agree: V of ZV at 1.1 Hz, zeta 0, is |cos(pi 1.1 / 2)|.
    expected = abs(np.cos(np.pi * 1.1 / 2))
    for f in (1.1, np.float32(1.1), np.float64(1.1), [1.1], np.array([1.1])):
        v = inshape.residual_vibration(s, f, 0)
        assert np.allclose(v, expected, rtol=1e-6), f
    assert inshape.residual_vibration(s, 2) == pytest.approx(abs(np.cos(np.pi)), abs=1e-12)


def test_recommend_uncertainty_message_is_the_clis():
    # C12: the same words as `inshape recommend --frequency 0.21 --uncertainty 1.5` (there --uncertainty).
    with pytest.raises(ValueError, match=r"^uncertainty: must be a number in \[0, 1\), got 1\.5$") as e:
        inshape.recommend(frequency=0.21, uncertainty=1.5)
    with pytest.raises(ValueError, match=r"^uncertainty: must be a number in \[0, 1\), got -0\.1$"):
        inshape.recommend(frequency=0.21, uncertainty=-0.1)
    cli = os.environ.get("INSHAPE_CLI")
    if cli:  # the CLI's message is the same after its option name
        r = subprocess.run([cli, "recommend", "--frequency", "0.21", "--uncertainty", "1.5"], capture_output=True, text=True)
        assert r.returncode == 2
        assert "--" + str(e.value) in r.stderr, r.stderr


def test_shaper_from_design_carries_its_mode_and_damping_defaults_to_it():
    # E26: residual_vibration(s, f) silently used zeta = 0 (V 0.32 at the design of a 0.1-damped ZV-ZO).
    s = inshape.design("zv-zo", damping=0.1)
    assert s.design_mode == inshape.Mode(1.0, 0.1)
    assert inshape.residual_vibration(s, 1.0) < 1e-9
    assert inshape.residual_vibration(s, 1.0) == inshape.residual_vibration(s, 1.0, 0.1)
    assert inshape.residual_vibration(s, 1.0, 0.0) == pytest.approx(0.3237605, abs=1e-6)  # explicit damping wins
    # Arrays too, and the other makers: shaper(spec, mode), family(name, mode), a cable length.
    assert np.all(inshape.residual_vibration(s, [1.0, 1.0]) < 1e-9)
    m = inshape.Mode(0.4, 0.05)
    assert inshape.shaper("zvd", m).design_mode == m
    assert inshape.family("ei", m).design_mode == m
    c = inshape.design("zv", cable_length=5, damping=0.02)
    assert c.design_mode == inshape.Mode.from_cable_length(5, 0.02)
    assert inshape.residual_vibration(c, c.design_mode.frequency_hz) < 1e-12
    # Backward compatible: a Shaper built from impulses, or derived, has no mode, and damping is 0.
    plain = inshape.Shaper(s.amplitudes, s.times)
    assert plain.design_mode is None and plain == s
    assert inshape.residual_vibration(plain, 1.0) == inshape.residual_vibration(s, 1.0, 0.0)
    assert s.retuned(1.0, 2.0).design_mode is None
    # Settable (e.g. for a Shaper read back from impulses), checked.
    plain.design_mode = inshape.Mode(1.0, 0.1)
    assert inshape.residual_vibration(plain, 1.0) < 1e-9
    with pytest.raises(TypeError, match="design_mode must be a Mode or None"):
        plain.design_mode = 0.1


def test_mode_frequency_range_is_stated():
    # C6: 5e-324 Hz reached the shaper as "time of impulse 1 must be finite, got -nan".
    for f in (5e-324, 1e-13, 1e13, 1e308):
        with pytest.raises(ValueError, match=r"^frequency_hz: must be in \[1e-12, 1e\+12\] \[Hz\]"):
            inshape.Mode(f)
        with pytest.raises(ValueError, match=r"^frequency_hz: must be in \[1e-12, 1e\+12\] \[Hz\]"):
            inshape.design("zv", f)
    for f in (1e-12, 1e12):
        s = inshape.design("zvdn:n=40", f)
        assert np.all(np.isfinite(s.times)) and s.times[-1] * f == pytest.approx(20.5, rel=1e-12)  # (n + 1) / 2 periods


def test_shape_has_exports_filter_options_and_matches_the_filter():
    # Second tester's finding 39: shape lacked --dip-return-fraction, --max-velocity,
    # --max-acceleration, --clamp and --max-command, so an export with them could not be previewed.
    # `shape --input-kind samples` with them equals the library's OperatorFilter with the same settings.
    cli = os.environ.get("INSHAPE_CLI")
    if not cli:
        pytest.skip("INSHAPE_CLI not set (ctest sets it)")
    ts = 0.01
    m = inshape.Mode.from_cable_length(5.0)
    rng = np.random.default_rng(7)
    cmd = np.r_[np.full(150, 0.35), np.full(40, 0.2), np.full(150, 0.35) + 0.01 * rng.normal(size=150), np.zeros(600)]
    text = "t,v\n" + "".join(f"{i * ts:.2f},{v!r}\n" for i, v in enumerate(cmd))
    # (--max-command 1 / max_command=1: without it the command limit is the max velocity, in the CLI and
    # the library alike, and the commands of 0.35 would be held instead of clamped)
    opts = ["--max-velocity", "0.3", "--max-acceleration", "0.5", "--clamp", "--dip-return-fraction", "0.6",
            "--max-command", "1"]
    r = subprocess.run([cli, "shape", "--input", "-", "--output", "-", "--sample-time", "0.01", "--cable-length", "5",
                        "--input-kind", "samples", *opts], input=text, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    got = np.array([float(line.split(",")[1]) for line in r.stdout.splitlines()[1:]])
    f = inshape.OperatorFilter(ts, m, inshape.shaper("zv", m), inshape.shaper("zv-zo", m), max_velocity=0.3,
                               max_acceleration=0.5, clamp=True, dip_return_fraction=0.6, max_command=1.0)
    want = f.update_block(np.r_[cmd, np.full(got.size - cmd.size, cmd[-1])]).velocity
    assert np.array_equal(got, want)
    assert got.max() <= 0.3 and np.max(np.abs(np.diff(got))) <= 0.5 * ts + 1e-15
    # Without --clamp the limits are flagged (a status note), not applied.
    r = subprocess.run([cli, "shape", "--input", "-", "--output", "-", "--sample-time", "0.01", "--cable-length", "5",
                        "--max-velocity", "0.3", "--max-command", "1"], input=text, capture_output=True, text=True)
    assert r.returncode == 0 and "status flags" in r.stderr, r.stderr
    assert max(float(line.split(",")[1]) for line in r.stdout.splitlines()[1:]) > 0.3
    # Without --max-command the command limit is --max-velocity (issue 22): the commands of 0.35 are
    # held (the previous command, a status note), so the output stays at the accepted 0.2.
    r = subprocess.run([cli, "shape", "--input", "-", "--output", "-", "--sample-time", "0.01", "--cable-length", "5",
                        "--max-velocity", "0.3"], input=text, capture_output=True, text=True)
    assert r.returncode == 0 and "status flags" in r.stderr, r.stderr
    assert max(float(line.split(",")[1]) for line in r.stdout.splitlines()[1:]) <= 0.2 + 1e-12
    # --max-command below the command: held (zeros out), a note; --clamp alone is an error naming it.
    r = subprocess.run([cli, "shape", "--input", "-", "--output", "-", "--sample-time", "0.01", "--cable-length", "5",
                        "--max-command", "0.1"], input=text, capture_output=True, text=True)
    assert r.returncode == 0 and "status flags" in r.stderr
    assert all(float(line.split(",")[1]) == 0.0 for line in r.stdout.splitlines()[1:])
    r = subprocess.run([cli, "shape", "--input", "-", "--output", "-", "--sample-time", "0.01", "--cable-length", "5",
                        "--clamp"], input=text, capture_output=True, text=True)
    assert r.returncode == 2 and "--clamp: needs a drive limit" in r.stderr and r.stdout == ""
