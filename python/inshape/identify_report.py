"""Report section (issue 13): identify a simulated crane's sway, then recommend a shaper for it."""
from __future__ import annotations

import numpy as np

import inshape
from . import plots


def crane_identification(rep):
    import matplotlib.pyplot as plt

    # The operator believes the cable is 5 m; hook, rigging and the payload's centre make the
    # pendulum 5.6 m long. Our nonlinear crane model swings after a stop, an encoder reads the angle.
    believed, actual, zeta = 5.0, 5.6, 0.008
    crane = inshape.CraneParameters(cable_length=actual, max_velocity=0.35, damping=zeta)
    truth = inshape.pendulum_mode(crane)
    guess = inshape.mode(cable_length=believed)
    cmd = inshape.VelocityProfile([0, 0.5, 10, 10.5], [0, 0.35, 0.35, 0])
    sim = inshape.simulate(crane, cmd, model="nonlinear", end_time=80, output_period=0.02)
    keep = sim.t >= 10.5
    rng = np.random.default_rng(13)
    t = sim.t[keep]
    angle = np.degrees(sim.angle[keep]) + 0.3 + 0.002 * t + rng.normal(0, 0.02, t.size)  # offset, drift, noise
    r = inshape.identify(t, angle, method="free-decay")
    m = r.modes[0]
    rec = inshape.recommend(identification=r, uncertainty=0.05, max_overtravel=0.0)
    shaper = rec.best.shaper
    f = np.linspace(*rec.band_hz, 20001)
    dense = float(np.max(inshape.residual_vibration(shaper, f, rec.damping_range[0])))
    zv_guess = inshape.family("zv", guess)
    v_guess = float(inshape.residual_vibration(zv_guess, truth.frequency_hz, zeta))

    fig, ax = plt.subplots(1, 2, figsize=(13, 4))
    plots.identification(ax[0], r)
    ax[0].set_ylabel("cable angle [deg]")
    ax[0].set_title("Measured sway (nonlinear model, noise, offset, drift) and the fit")
    plots.recommendation(ax[1], rec, damping=m.damping)
    ax[1].axvline(guess.frequency_hz, color="k", ls=":", lw=1)
    ax[1].set_title(f"Candidates over the band; dotted: pendulum guess (L = {believed} m)")
    err = m.frequency_hz / truth.frequency_hz - 1
    inside = m.frequency_hz_ci[0] <= truth.frequency_hz <= m.frequency_hz_ci[1]
    rep.figure("identify_crane", fig, "Measure, then shape: identifying a crane's sway and recommending a shaper",
               [("Identification lands within 0.5 % of the true frequency and 20 % of the damping (issue 13).",
                 f"{m.frequency_hz:.6f} Hz vs {truth.frequency_hz:.6f} Hz ({100 * err:+.3f} %), damping "
                 f"{m.damping:.4f} vs {zeta} ({100 * (m.damping / zeta - 1):+.1f} %); truth inside the 95 % CI: "
                 f"{'yes' if inside else 'no'} (the interval covers noise only; the small-angle truth is off by the "
                 f"pendulum's amplitude effect, about theta0^2/16 = "
                 f"{100 * np.radians(np.abs(angle[:250] - 0.3).max()) ** 2 / 16:.4f} % at the start)",
                 abs(err) < 0.005 and abs(m.damping / zeta - 1) < 0.2),
                ("The recommended Zero Overtravel shaper keeps V <= 5 % over the band (identified CI widened to +-5 %).",
                 f"{rec.line}; dense check max V {100 * dense:.3f} %", dense <= 0.05 * 1.001),
                ("A ZV shaper tuned to the sensor-free pendulum guess leaves vibration on the real crane.",
                 f"guess {guess.frequency_hz:.4f} Hz ({100 * (guess.frequency_hz / truth.frequency_hz - 1):+.1f} %): "
                 f"V = {100 * v_guess:.1f} % at the true mode", v_guess > 0.05)],
               "<code>inshape.identify</code> fits damped sinusoids (offset and drift removed) started from a matrix "
               "pencil; <code>inshape.recommend</code> scores every candidate by its worst residual vibration over the "
               "band and damping range, and under <code>max_overtravel=0</code> keeps only ZO shapers. The same from "
               "the command line: <code>inshape identify --input sway.csv --cable-length 5</code>, "
               "<code>inshape recommend --input sway.csv --uncertainty 0.05 --max-overtravel 0 --plot rec.png</code>.")
