"""inshape.identify / inshape.recommend on numpy arrays, and their plots."""
import numpy as np
import pytest

import inshape
import inshape.plots


def decay(f=0.3, z=0.02, seed=0):
    t = np.arange(0, 60, 0.05)
    w = 2 * np.pi * f
    x = np.exp(-z * w * t) * np.cos(w * np.sqrt(1 - z * z) * t) + np.random.default_rng(seed).normal(0, 0.02, t.size)
    return t, x


def test_identify_free_decay_arrays():
    t, x = decay()
    r = inshape.identify(t, x, method="free-decay", start=0.0)
    m = r.modes[0]
    assert m.frequency_hz == pytest.approx(0.3, rel=0.005)
    assert m.damping == pytest.approx(0.02, rel=0.2)
    assert m.frequency_hz_ci[0] <= 0.3 <= m.frequency_hz_ci[1]
    assert r.method == "free-decay" and r.samples == t.size


def test_identify_errors_are_value_errors():
    t, x = decay()
    x[10] = np.nan
    with pytest.raises(ValueError, match="sample 10 is not finite"):
        inshape.identify(t, x)
    with pytest.raises(ValueError, match="is not one of auto"):
        inshape.identify(*decay(), method="fft")


def test_recommend_from_identification_zero_overtravel():
    t, x = decay(f=0.2229, z=0.01)
    r = inshape.identify(t, x)
    rec = inshape.recommend(identification=r, uncertainty=0.08, max_overtravel=0.0)
    assert rec.recommended.startswith("si-zo")
    best = rec.best
    assert abs(best.normalized_overtravel) < 1e-6
    s = best.shaper
    f = np.linspace(*rec.band_hz, 4001)
    assert np.max(inshape.residual_vibration(s, f, rec.damping_range[0])) <= 0.05 * 1.001
    assert rec.line.startswith("Recommended: si-zo")


def test_plots(tmp_path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    t, x = decay()
    r = inshape.identify(t, x)
    rec = inshape.recommend(frequency=0.3, uncertainty=0.1)
    fig, (a, b) = plt.subplots(2, 1)
    inshape.plots.identification(a, r)
    inshape.plots.recommendation(b, rec)
    fig.savefig(tmp_path / "p.png")
    assert (tmp_path / "p.png").stat().st_size > 10000
