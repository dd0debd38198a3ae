"""inshape.read_klipper_psd / inshape.recommend_psd (issue 24) against Klipper's metric written here in
numpy from its documented definitions (Klipper's shaper_calibrate.py: _estimate_shaper,
_estimate_remaining_vibrations, _get_shaper_smoothing, fit_shaper, find_best_shaper)."""
import numpy as np
import pytest

import inshape


def klipper_shaper(name, f, z):
    v, df = 0.05, np.sqrt(1 - z * z)
    K, td = np.exp(-z * np.pi / df), 1 / (f * df)
    if name == "zv":
        return [1, K], [0, .5 * td]
    if name == "mzv":
        k = np.exp(-.75 * z * np.pi / df)
        a1 = 1 - 1 / np.sqrt(2)
        return [a1, (np.sqrt(2) - 1) * k, a1 * k * k], [0, .375 * td, .75 * td]
    if name == "zvd":
        return [1, 2 * K, K * K], [0, .5 * td, td]
    if name == "ei":
        a1 = .25 * (1 + v)
        return [a1, .5 * (1 - v) * K, a1 * K * K], [0, .5 * td, td]
    if name == "2hump_ei":
        V2 = v * v
        X = (V2 * (np.sqrt(1 - V2) + 1)) ** (1 / 3)
        a1 = (3 * X * X + 2 * X + 3 * V2) / (16 * X)
        a2 = (.5 - a1) * K
        return [a1, a2, a2 * K, a1 * K ** 3], [0, .5 * td, td, 1.5 * td]
    K2 = K * K
    a1 = .0625 * (1 + 3 * v + 2 * np.sqrt(2 * (v + 1) * v))
    a2 = .25 * (1 - v) * K
    return [a1, a2, (.5 * (1 + v) - 2 * a1) * K2, a2 * K2, a1 * K2 * K2], [0, .5 * td, td, 1.5 * td, 2 * td]


def estimate_shaper(shaper, z, freqs):
    A, T = np.array(shaper[0]), np.array(shaper[1])
    omega = 2 * np.pi * freqs
    W = A * np.exp(np.outer(-z * omega, T[-1] - T))
    S = W * np.sin(np.outer(omega * np.sqrt(1 - z * z), T))
    C = W * np.cos(np.outer(omega * np.sqrt(1 - z * z), T))
    return np.sqrt(S.sum(axis=1) ** 2 + C.sum(axis=1) ** 2) / A.sum()


def vibrations(shaper, freqs, psd):
    thr = psd.max() / 20
    return max(np.maximum(estimate_shaper(shaper, z, freqs) * psd - thr, 0).sum() / np.maximum(psd - thr, 0).sum()
               for z in (0.075, 0.1, 0.15))


def smoothing(shaper, accel=5000, scv=5):
    A, T = np.array(shaper[0], dtype=float), np.array(shaper[1], dtype=float)
    ts = (A * T).sum() / A.sum()
    d = T - ts
    o90 = (A * (scv + accel / 2 * d) * d)[T >= ts].sum() * np.sqrt(2) / A.sum()
    o180 = (A * accel / 2 * d * d).sum() / A.sum()
    return max(o90, o180)


def klipper_pick(freqs, psd):
    mins = {"zv": 21, "mzv": 23, "ei": 29, "2hump_ei": 39, "3hump_ei": 48}
    best = None
    for name, lo in mins.items():
        results, top = [], None
        for f in np.arange(lo, 150, .2)[::-1]:
            s = klipper_shaper(name, f, 0.1)
            v, sm = vibrations(s, freqs, psd), smoothing(s)
            r = dict(name=name, freq=f, vibrs=v, smoothing=sm, score=sm * (v ** 1.5 + v * .2 + .01))
            results.append(r)
            if top is None or top["vibrs"] > v:
                top = r
        sel = top
        for r in results[::-1]:
            if r["vibrs"] < top["vibrs"] * 1.1 and r["score"] < sel["score"]:
                sel = r
        if best is None or sel["score"] * 1.2 < best["score"] or (
                sel["score"] * 1.05 < best["score"] and sel["smoothing"] * 1.1 < best["smoothing"]):
            best = sel
    return best


def resonance_psd(fn=58.0, z=0.06):
    f = np.arange(0, 200, 1.5625)
    r = f / fn
    t2 = (1 + (2 * z * r) ** 2) / ((1 - r * r) ** 2 + (2 * z * r) ** 2)
    base = 1e2 * (f + 0.1)  # the test's excitation grows with f; Klipper divides it out
    return f, base * t2 + np.random.default_rng(1).uniform(0, 30, f.size)


def test_recommend_psd_beats_klippers_pick_scored_in_numpy(tmp_path):
    f, p = resonance_psd()
    path = tmp_path / "resonances_x_test.csv"
    with open(path, "w") as out:
        out.write("freq,psd_x,psd_y,psd_z,psd_xyz\n")
        for fk, pk in zip(f, p):
            out.write("%.1f,%.3e,%.3e,%.3e,%.3e\n" % (fk, pk * 0.8, pk * 0.15, pk * 0.05, pk))
    k = inshape.read_klipper_psd(str(path))
    assert k["format"] == "resonances" and not k["normalized"]
    rec = inshape.recommend_psd(k["freq"], k["psd_xyz"])
    freqs = np.asarray(k["freq"])
    scored = np.where(freqs < 5, 0.0, np.asarray(k["psd_xyz"]) / (freqs + 0.1))
    ref = klipper_pick(freqs, scored)
    assert rec["klipper_pick"]["shaper"] == ref["name"]
    assert rec["klipper_pick"]["frequency_hz"] == pytest.approx(ref["freq"], abs=1e-6)
    c = rec["recommended"]
    s = klipper_shaper(c["shaper"], c["frequency_hz"], c["damping_ratio"])
    assert vibrations(s, freqs, scored) == pytest.approx(c["vibration"], abs=1e-9)
    assert vibrations(s, freqs, scored) <= ref["vibrs"] + 1e-12
    assert smoothing(s) <= ref["smoothing"] + 1e-12
    assert rec["dominates_klipper"]


def test_read_klipper_psd_errors_name_the_format(tmp_path):
    path = tmp_path / "calibration_data_y.csv"
    path.write_text("freq,psd_x,psd_y,psd_z,psd_xyz,shapers:,zv(40.0)\n0.0,0,0,0,0,,0.5\n1.6,x,0,0,0,,0.5\n")
    with pytest.raises(ValueError, match=r"line 3: Klipper's processed PSD file.*column 2 is not a finite number \('x'\)"):
        inshape.read_klipper_psd(str(path))
    with pytest.raises(ValueError, match="not a shaper Klipper runs"):
        inshape.recommend_psd(*resonance_psd(), shapers=["si"])
