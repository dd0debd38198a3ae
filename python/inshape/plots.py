"""Plotting helpers (matplotlib) for shapers, commands and crane responses."""
from __future__ import annotations

import numpy as np

from . import _inshape as _n


def sensitivity(ax, shapers, mode, lo=0.5, hi=1.5, points=1001, vtol=0.05):
    """Residual vibration [%] against normalized frequency for {label: Shaper}; Vtol dashed."""
    r = np.linspace(lo, hi, points)
    for label, s in shapers.items():
        ax.plot(r, 100 * _n.residual_vibration(s, r * mode.frequency_hz, mode.damping), label=label)
    ax.axhline(100 * vtol, color="k", ls="--", lw=0.8)
    ax.set_xlabel("normalized frequency  $\\omega/\\omega_m$")
    ax.set_ylabel("residual vibration [%]")
    ax.set_ylim(0, 100 * min(1.0, 4 * vtol) if vtol < 0.25 else 100)
    ax.legend()
    ax.grid(alpha=0.3)


def impulses(ax, shaper, period=1.0, label=None, **kw):
    """Impulse diagram, times in periods."""
    t = shaper.times / period
    ax.vlines(t, 0, shaper.amplitudes, lw=2.5, label=label, **kw)
    ax.plot(t, shaper.amplitudes, "o", **kw)
    ax.axhline(0, color="k", lw=0.6)
    ax.set_xlabel("time [periods]")
    ax.set_ylabel("amplitude")


def velocity(ax, profile, t, label=None, **kw):
    """A VelocityProfile sampled at t."""
    ax.plot(t, profile.velocity(np.asarray(t, dtype=float)), label=label, **kw)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("velocity [m/s]")


def response(ax, trajectory, x0=0.0, label="", which=("trolley", "payload"), **kw):
    """Trolley and/or payload position (minus x0) from a Trajectory (simulate(), run_scenario().trajectory)."""
    if "trolley" in which:
        ax.plot(trajectory.t, trajectory.trolley_x - x0, label=f"{label} trolley".strip(), **kw)
    if "payload" in which:
        ax.plot(trajectory.t, trajectory.payload_x - x0, ls="--", label=f"{label} payload".strip(), **kw)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("position [m]")


def identification(ax, result, curve=0):
    """An Identification (inshape.identify): the signal and its fit (free decay) or the PSD with the peaks."""
    c = result.curves[curve]
    if result.method == "free-decay":
        ax.plot(c.x, c.data, color="0.6", lw=0.8, label="data")
        label = "fit " + ", ".join(f"{m.frequency_hz:.4g} Hz z={m.damping:.3g}"
                                   for m in result.modes if m.axis == c.axis)
        ax.plot(c.x, c.model, color="C3", lw=1.2, label=label)
        ax.set_xlabel("time [s]")
    else:
        ax.semilogy(c.x[1:], c.data[1:], label=f"Welch PSD ({c.axis})")
        for m in result.modes:
            if m.axis == c.axis:
                ax.axvline(m.frequency_hz, color="C3", ls="--", lw=0.8)
                ax.axvspan(*m.frequency_hz_ci, color="C3", alpha=0.15)
        ax.set_xlabel("frequency [Hz]")
    ax.legend()
    ax.grid(alpha=0.3)


def recommendation(ax, rec, damping=None, margin=1.0, points=600):
    """A Recommendation (inshape.recommend): each candidate's V(f) [%] around the band (shaded), Vtol dashed."""
    lo, hi = rec.band_hz
    span = hi - lo
    f = np.linspace(max(lo - margin * span, 0.5 * lo), hi + margin * span, points)
    z = rec.damping_range[0] if damping is None else damping
    for c in rec.candidates:
        s = c.shaper
        if s is None:
            continue
        best = c.spec == rec.recommended
        ax.plot(f, 100 * _n.residual_vibration(s, f, z), lw=2.5 if best else 1.0,
                label=c.spec + ("  (recommended)" if best else ""))
    ax.axvspan(lo, hi, color="C2", alpha=0.12)
    ax.axhline(100 * rec.vtol, color="k", ls="--", lw=0.8)
    ax.set_ylim(0, 500 * rec.vtol)
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("residual vibration [%]")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
