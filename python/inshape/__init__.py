"""inshape: input shapers for flexible machines, with the Zero Overtravel shapers of
Vaughan & Singhose, "Input shapers for reducing overshoot in human-operated flexible systems".

    >>> import inshape
    >>> s = inshape.design("zv-zo", damping=0.1)        # certified numerical design
    >>> s = inshape.shaper("si-zo:insensitivity=0.3", inshape.mode(cable_length=5.0))
    >>> s.amplitudes, s.times                             # numpy arrays (times in seconds)
    >>> inshape.residual_vibration(s, [0.9, 1.0, 1.1], damping=0.1)

Errors: bad input raises ValueError, an unmet design raises inshape.DesignError (a RuntimeError),
both with the library's message.
"""
from __future__ import annotations

from typing import Optional

from ._inshape import (  # noqa: F401  (re-exported)
    CraneParameters,
    DesignError,
    DesignResult,
    Mode,
    OperatorFilter,
    Shaper,
    VelocityProfile,
    design_reduced_overtravel,
    design_si,
    design_si_zo,
    design_sna,
    design_um_si,
    design_zv_zo,
    double_pendulum_modes,
    family,
    family_names,
    insensitivity,
    pendulum_mode,
    report,
    residual_vibration,
    shaper,
    shaper_vocabulary,
    run_scenario,
    shape,
    shape_dual,
    simulate,
    sweep,
    zv_zo_fit,
)

__all__ = [
    "CraneParameters", "DesignError", "DesignResult", "Mode", "OperatorFilter", "Shaper", "VelocityProfile",
    "design", "design_result", "design_spec", "mode", "family", "family_names", "insensitivity", "report",
    "residual_vibration", "run_scenario", "shape", "shape_dual", "simulate", "sweep", "pendulum_mode",
    "double_pendulum_modes", "zv_zo_fit", "shaper", "shaper_vocabulary", "design_reduced_overtravel",
    "design_si", "design_si_zo", "design_sna", "design_um_si", "design_zv_zo", "plots",
]

from .identify import identify, read_csv, recommend  # noqa: E402,F401  (issue 13)

def __getattr__(name: str):
    """`inshape.plots` imports on first use (it needs matplotlib; the rest of the module does not)."""
    if name == "plots":
        import importlib
        return importlib.import_module(".plots", __name__)
    raise AttributeError(f"module 'inshape' has no attribute '{name}'")

def mode(frequency: Optional[float] = None, damping: float = 0.0, *, period: Optional[float] = None,
         cable_length: Optional[float] = None, gravity: float = 9.80665) -> Mode:
    """A Mode from exactly one of frequency [Hz], period [s] or cable_length [m] (default 1 Hz)."""
    given = sum(x is not None for x in (frequency, period, cable_length))
    if given > 1:
        raise ValueError("give only one of frequency, period, cable_length")
    if cable_length is not None:
        return Mode.from_cable_length(cable_length, damping, gravity)
    if period is not None:
        return Mode.from_period(period, damping)
    return Mode(1.0 if frequency is None else frequency, damping)


def _with_keys(spec: str, keys: dict) -> str:
    """`spec` with keyword arguments appended as spec keys (None and False left out, True as a
    flag); the library rejects keys the shaper does not have, so an argument that does not apply
    raises ValueError."""
    items = []
    for key, value in keys.items():
        if value is None or value is False:
            continue
        items.append(key if value is True else f"{key}={value!r}")
    if not items:
        return spec
    return spec + ("," if ":" in spec else ":") + ",".join(items)


def design_result(spec: str, frequency: Optional[float] = None, damping: float = 0.0, *,
                  period: Optional[float] = None, cable_length: Optional[float] = None,
                  **keys) -> DesignResult:
    """A numerical design (zv-zo, si-zo, ro, si, um-si) with its certification figures.

    `spec` is a shaper spec string ("si-zo:insensitivity=0.3"); keyword arguments are added as its
    keys: design_result("si-zo", insensitivity=0.3, n=5). Raises ValueError for a spec that is not
    a numerical design or a key it does not have."""
    from ._inshape import design_result_spec
    return design_result_spec(_with_keys(spec, keys), mode(frequency, damping, period=period, cable_length=cable_length))


def design(spec: str, frequency: Optional[float] = None, damping: float = 0.0, *,
           period: Optional[float] = None, cable_length: Optional[float] = None, **keys) -> Shaper:
    """The shaper a spec string names, for the mode given by frequency [Hz] (default 1), period [s]
    or cable_length [m], and damping. Times are in seconds.

    `spec` is NAME[:key=value,...] or @FILE (shaper_vocabulary() lists names and keys); keyword
    arguments are added as keys: design("ei", vtol=0.02) is design("ei:vtol=0.02"). A key the
    shaper does not have raises ValueError: design("zv-zo", n=5)."""
    return shaper(_with_keys(spec, keys), mode(frequency, damping, period=period, cable_length=cable_length))


def design_spec(spec) -> DesignResult:
    """Design from a spec (a dict or JSON text; schema in docs/design-spec.md)."""
    import json
    from ._inshape import design_spec_json
    return design_spec_json(spec if isinstance(spec, str) else json.dumps(spec))
