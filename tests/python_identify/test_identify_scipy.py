"""`inshape identify` checked against SciPy, independently of our C++ code: scipy.signal.welch for
the PSD peak, scipy.optimize.curve_fit for the free-decay fit and its standard errors."""
import json
import os
import subprocess

import numpy as np
import pytest
import scipy.optimize
import scipy.signal

CLI = os.environ.get("INSHAPE_CLI", "build/bin/inshape")


def run(args):
    r = subprocess.run([CLI] + args, capture_output=True, text=True, check=False)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


def klipper_sweep(fn, zeta, fs=3200.0, f0=5.0, f1=133.0, rate=2.0, seed=0):
    """Base-excited mode under Klipper's back-and-forth test, absolute acceleration (scipy lsim)."""
    t = np.arange(0, (f1 - f0) / rate, 1 / fs)
    base = np.sign(np.sin(2 * np.pi * (f0 * t + 0.5 * rate * t * t))) * 75.0 * (f0 + rate * t)
    wn = 2 * np.pi * fn
    _, a, _ = scipy.signal.lsim(([2 * zeta * wn, wn * wn], [1, 2 * zeta * wn, wn * wn]), base, t)
    return t, a + np.random.default_rng(seed).normal(0, 100, t.size)


def test_sweep_peak_matches_scipy_welch(tmp_path):
    fn, zeta, fs = 58.0, 0.06, 3200.0
    t, a = klipper_sweep(fn, zeta)
    path = tmp_path / "raw_data_x.csv"
    np.savetxt(path, np.column_stack([100 + t, a, 0 * a, 0 * a + 9806.65]), delimiter=",", fmt="%.9f",
               header="time,accel_x,accel_y,accel_z", comments="#")
    out = run(["identify", "--input", str(path), "--axis", "x", "--json"])
    mode = out["modes"][0]
    f, p = scipy.signal.welch(a, fs=fs, window="hann", nperseg=2048, noverlap=1024, detrend="constant")
    q = p / np.maximum(f, 1e-9) ** 2  # Klipper's input grows as f^2 (see SpectrumOptions)
    band = (f > 16) & (f < 1500)
    k = np.flatnonzero(band)[np.argmax(q[band])]
    la, lb, lc = np.log(q[k - 1 : k + 2])
    peak = f[k] + 0.5 * (la - lc) / (la - 2 * lb + lc) * (f[1] - f[0])
    # The natural frequency sits a little below the transmissibility peak; within one bin of SciPy's.
    assert abs(mode["frequency_hz"] - peak) < (f[1] - f[0])
    assert mode["frequency_hz"] == pytest.approx(fn, rel=0.02)
    assert mode["damping"] == pytest.approx(zeta, rel=0.35)
    lo, hi = mode["frequency_hz_ci"]
    assert lo <= fn <= hi


def test_free_decay_matches_scipy_curve_fit(tmp_path):
    rng = np.random.default_rng(3)
    t = np.arange(0, 50, 0.05)
    f, z = 0.37, 0.025
    x = 0.2 + 0.003 * t + 1.5 * np.exp(-z * 2 * np.pi * f * t) * np.cos(2 * np.pi * f * np.sqrt(1 - z * z) * t + 0.3)
    x += rng.normal(0, 0.03, t.size)
    path = tmp_path / "decay.csv"
    np.savetxt(path, np.column_stack([t, x]), delimiter=",", fmt="%.9f", header="t,angle", comments="")
    out = run(["identify", "--input", str(path), "--start", "0", "--json"])
    mode = out["modes"][0]

    def model(tt, w, zz, a, b, c0, c1):
        e = np.exp(-zz * w * tt)
        wd = w * np.sqrt(1 - zz * zz)
        return c0 + c1 * tt + e * (a * np.cos(wd * tt) + b * np.sin(wd * tt))

    popt, pcov = scipy.optimize.curve_fit(model, t, x, p0=[2 * np.pi * 0.36, 0.02, 1, 0, 0, 0])
    sw, sz = np.sqrt(np.diag(pcov))[:2]
    assert mode["frequency_hz"] == pytest.approx(popt[0] / (2 * np.pi), abs=0.05 * sw / (2 * np.pi))
    assert mode["damping"] == pytest.approx(popt[1], abs=0.05 * sz)
    half_f = (mode["frequency_hz_ci"][1] - mode["frequency_hz_ci"][0]) / 2
    assert half_f == pytest.approx(1.96 * sw / (2 * np.pi), rel=0.05)
    half_z = (mode["damping_ci"][1] - mode["damping_ci"][0]) / 2
    assert half_z == pytest.approx(1.96 * sz, rel=0.05)
    assert mode["frequency_hz"] == pytest.approx(f, rel=0.005)
    assert mode["damping"] == pytest.approx(z, rel=0.2)
