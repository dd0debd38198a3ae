"""inshape: input shapers for flexible machines, with the Zero Overtravel shapers of
Vaughan & Singhose, "Input shapers for reducing overshoot in human-operated flexible systems".

    >>> import inshape
    >>> s = inshape.design("zv-zo", damping=0.1)        # certified numerical design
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
    "double_pendulum_modes", "zv_zo_fit",
]

from .identify import identify, read_csv, recommend  # noqa: E402,F401  (issue 13)

DESIGNS = ("zv-zo", "zv-zo-fit", "si-zo", "ro", "si", "um-si", "sna-design")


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


def design_result(name: str, frequency: Optional[float] = None, damping: float = 0.0, *,
                  period: Optional[float] = None, cable_length: Optional[float] = None,
                  vtol: float = 0.05, insensitivity: Optional[float] = None,
                  max_overtravel: Optional[float] = None, impulses: int = 0,
                  negative: float = 0.5) -> DesignResult:
    """A numerical design (zv-zo, si-zo, ro, si, um-si, sna-design) with its certification figures."""
    m = mode(frequency, damping, period=period, cable_length=cable_length)
    def need(value, what):
        if value is None:
            raise ValueError(f"design '{name}' needs {what}")
        return value
    if name == "zv-zo":
        return design_zv_zo(m)
    if name == "si-zo":
        return design_si_zo(m, need(insensitivity, "insensitivity="), vtol, impulses)
    if name == "ro":
        return design_reduced_overtravel(m, need(max_overtravel, "max_overtravel="), impulses or 3)
    if name == "si":
        return design_si(m, need(insensitivity, "insensitivity="), vtol, impulses)
    if name == "um-si":
        return design_um_si(m, need(insensitivity, "insensitivity="), vtol, impulses)
    if name == "sna-design":
        return design_sna(m, negative, impulses or 3)
    raise ValueError(f"unknown design '{name}'; designs: {', '.join(DESIGNS)}")


def design(name: str, frequency: Optional[float] = None, damping: float = 0.0, *,
           period: Optional[float] = None, cable_length: Optional[float] = None, vtol: float = 0.05,
           derivatives: int = 2, negative: float = 0.5, insensitivity: Optional[float] = None,
           max_overtravel: Optional[float] = None, impulses: int = 0) -> Shaper:
    """A shaper by name: a family (zv, zvd, zvdd, zvdn, mzv, ei, ei2, ei3, um-zv, um-zvd, um-ei,
    sna) or a design (zv-zo, zv-zo-fit, si-zo, ro, si, um-si, sna-design). Times are in seconds."""
    m = mode(frequency, damping, period=period, cable_length=cable_length)
    if name in family_names():
        return family(name, m, vtol, derivatives, negative)
    if name == "zv-zo-fit":
        return zv_zo_fit(m)
    return design_result(name, frequency, damping, period=period, cable_length=cable_length, vtol=vtol,
                         insensitivity=insensitivity, max_overtravel=max_overtravel, impulses=impulses,
                         negative=negative).shaper


def design_spec(spec) -> DesignResult:
    """Design from a spec (a dict or JSON text; schema in docs/design-spec.md)."""
    import json
    from ._inshape import design_spec_json
    return design_spec_json(spec if isinstance(spec, str) else json.dumps(spec))
