"""The C API from Python's ctypes (inshape_ctypes.py): another language's FFI, no pybind11.

Checked against closed forms and against a plain numpy convolution, not against the library."""

import math

import numpy as np
import pytest

import inshape_ctypes as ic

lib = ic.load()
pytestmark = pytest.mark.skipif(lib is None, reason="libinshape.so not found (set INSHAPE_C_LIBRARY)")


def test_residual_vibration_matches_singer_seering():
    # V = exp(-z w t_n) |sum A_i exp(z w t_i) e^{i w_d t_i}| (analysis.hpp), computed here in numpy.
    a, t = ic.design(lib, "zvd", 0.7, 0.05)
    assert len(a) == 3
    for f in (0.5, 0.7, 0.9, 1.4):
        w, z = 2 * math.pi * f, 0.05
        wd = w * math.sqrt(1 - z * z)
        ta = np.array(t)
        c = np.sum(np.array(a) * np.exp(z * w * ta) * np.exp(1j * wd * ta))
        expected = math.exp(-z * w * ta[-1]) * abs(c)
        assert ic.residual_vibration(lib, a, t, f, z) == pytest.approx(expected, rel=1e-10, abs=1e-14)
    assert ic.residual_vibration(lib, a, t, 0.7, 0.05) < 1e-10


def test_single_mode_is_the_convolution_of_the_sampled_command():
    # EI at 1 Hz (undamped): impulses at 0, 0.5 s, 1 s -- on the 10 ms grid, so digitizing keeps them
    # and the filter must be the plain convolution y[k] = sum A_i u[k - t_i / Ts] (computed here).
    ts = 0.01
    a, t = ic.design(lib, "ei", 1.0)
    assert t == pytest.approx([0.0, 0.5, 1.0], abs=1e-12)
    f = ic.Filter(lib, ts, 1.0, (a, t))
    assert lib.inshape_filter_capacity(f.handle) >= 100
    rng = np.random.default_rng(7)
    u = np.repeat(np.round(rng.uniform(-1, 1, 40), 2), 37)  # operator steps of 0.37 s
    out, status = f.update_block(list(u))
    assert status == 0
    v = np.array([o.velocity for o in out])
    y = np.zeros(len(u))
    for ai, ti in zip(a, t):
        d = int(round(ti / ts))
        y[d:] += ai * u[:len(u) - d]
    assert np.max(np.abs(v - y)) < 1e-12
    # Position is the integral of the velocity; the predicted stop is where it comes to rest.
    x = np.array([o.position for o in out])
    assert x[-1] == pytest.approx(ts * np.sum(v), abs=1e-9)
    stop = f.predicted_stop()
    for _ in range(300):
        last = f.update(0.0)
    assert last.velocity == pytest.approx(0.0, abs=1e-12)
    assert last.position == pytest.approx(stop, abs=1e-9)


def test_errors_come_back_as_codes_and_messages():
    with pytest.raises(ic.InshapeError, match="no-such"):
        ic.design(lib, "no-such", 1.0)
    with pytest.raises(ic.InshapeError, match="^inshape error 1: sample_period: must be a finite number > 0"):
        ic.Filter(lib, -1.0, 1.0, ([1.0], [0.0]))
    f = ic.Filter(lib, 0.001, 1.0, ([0.5, 0.5], [0.0, 0.5]), decel=ic.design(lib, "zv-zo", 1.0))
    o = f.update(float("nan"))
    assert o.status & ic.STATUS_INVALID_COMMAND
    assert o.velocity == 0.0
