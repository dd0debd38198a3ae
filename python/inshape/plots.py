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
    """Trolley and/or payload position (minus x0) from a simulate()/run_scenario trajectory."""
    if "trolley" in which:
        ax.plot(trajectory["t"], trajectory["trolley_x"] - x0, label=f"{label} trolley".strip(), **kw)
    if "payload" in which:
        ax.plot(trajectory["t"], trajectory["payload_x"] - x0, ls="--", label=f"{label} payload".strip(), **kw)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("position [m]")
