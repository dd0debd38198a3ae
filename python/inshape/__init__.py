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

import enum as _enum

from . import _inshape
from ._inshape import (  # noqa: F401  (re-exported)
    BandReport,
    CraneParameters,
    DesignError,
    DesignResult,
    FilterBlock,
    FilterOutput,
    ImpulseCountRow,
    Insensitivity,
    Metrics,
    Mode,
    OperatorFilter,
    Shaper,
    ShaperReport,
    ShaperSpecInfo,
    ShaperSpecKey,
    SweepRow,
    Trajectory,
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

# The operator filter's status bits (FilterOutput.status, FilterBlock.status, retune()), named by
# the C++ library (status.hpp): Status.VELOCITY_LIMIT & out.status, Status(out.status) to list them.
Status = _enum.IntFlag("Status", _inshape.status_flags(), module=__name__)
Status.__doc__ = "Bits of the operator filter's status (status.hpp); 0 is OK."

from .identify import (  # noqa: E402,F401  (issue 13)
    Candidate,
    Curve,
    Identification,
    IdentifiedMode,
    Recommendation,
    identify,
    read_csv,
    read_klipper_psd,
    recommend,
    recommend_psd,
)

__all__ = [
    # classes
    "BandReport", "Candidate", "CraneParameters", "Curve", "DesignError", "DesignResult", "FilterBlock",
    "FilterOutput", "Identification", "IdentifiedMode", "ImpulseCountRow", "Insensitivity", "Metrics", "Mode",
    "OperatorFilter", "Recommendation", "Shaper", "ShaperReport", "ShaperSpecInfo", "ShaperSpecKey", "Status",
    "SweepRow", "Trajectory", "VelocityProfile",
    # functions
    "design", "design_result", "design_spec", "mode", "family", "family_names", "insensitivity", "report",
    "residual_vibration", "run_scenario", "shape", "shape_dual", "simulate", "sweep", "pendulum_mode",
    "double_pendulum_modes", "zv_zo_fit", "shaper", "shaper_vocabulary", "design_reduced_overtravel",
    "design_si", "design_si_zo", "design_sna", "design_um_si", "design_zv_zo", "identify", "read_csv", "read_klipper_psd", "recommend", "recommend_psd",
    # modules
    "plots", "reproduce",
]

def __getattr__(name: str):
    """`inshape.plots` and `inshape.reproduce` import on first use (they need matplotlib, which takes
    a while to import; the rest of the module does not)."""
    if name in ("plots", "reproduce"):
        import importlib
        return importlib.import_module("." + name, __name__)
    raise AttributeError(f"module 'inshape' has no attribute '{name}'")


def __dir__():
    return sorted(set(globals()) | {"plots", "reproduce"})

def mode(frequency: Optional[float] = None, damping: float = 0.0, *, period: Optional[float] = None,
         cable_length: Optional[float] = None, gravity: Optional[float] = None) -> Mode:
    """A Mode from exactly one of frequency [Hz], period [s] or cable_length [m] (default 1 Hz),
    with damping ratio `damping`; gravity [m/s^2] (default 9.80665) only with cable_length."""
    given = sum(x is not None for x in (frequency, period, cable_length))
    if given > 1:
        raise ValueError("give only one of frequency, period, cable_length")
    if gravity is not None and cable_length is None:
        raise ValueError("gravity applies only with cable_length")
    if cable_length is not None:
        return Mode.from_cable_length(cable_length, damping, 9.80665 if gravity is None else gravity)
    if period is not None:
        return Mode.from_period(period, damping)
    return Mode(1.0 if frequency is None else frequency, damping)


def _with_keys(spec: str, keys: dict) -> str:
    """`spec` with keyword arguments appended as spec keys: None (the key's default; for n,
    automatic) and False are left out, True is a flag, numbers are written in full precision and
    the one word a count takes is "auto". The library rejects keys the shaper does not have, so an
    argument that does not apply raises ValueError; a value of another type raises TypeError."""
    import numbers
    items = []
    for key, value in keys.items():
        if value is None or value is False:
            continue
        if value is True:
            items.append(key)
        elif isinstance(value, str):
            if value.strip() != "auto":
                raise TypeError(f"{key} must be a number (or 'auto' for an impulse count), got the string {value!r}")
            items.append(f"{key}=auto")
        elif isinstance(value, numbers.Integral):
            items.append(f"{key}={int(value)}")
        elif isinstance(value, numbers.Real):
            items.append(f"{key}={float(value)!r}")
        else:
            raise TypeError(f"{key} must be a number, got {type(value).__name__} {value!r}")
    if not items:
        return spec
    return spec + ("," if ":" in spec else ":") + ",".join(items)


def design_result(spec: str, frequency: Optional[float] = None, damping: float = 0.0, *,
                  period: Optional[float] = None, cable_length: Optional[float] = None,
                  gravity: Optional[float] = None, **keys) -> DesignResult:
    """A numerical design (zv-zo, si-zo, ro, si, um-si) with its certification figures.

    `spec` is a shaper spec string ("si-zo:insensitivity=0.3"); keyword arguments are added as its
    keys: design_result("si-zo", insensitivity=0.3, n=5). Raises ValueError for a spec that is not
    a numerical design or a key it does not have."""
    from ._inshape import design_result_spec
    return design_result_spec(_with_keys(spec, keys),
                              mode(frequency, damping, period=period, cable_length=cable_length, gravity=gravity))


def design(spec: str, frequency: Optional[float] = None, damping: float = 0.0, *,
           period: Optional[float] = None, cable_length: Optional[float] = None, gravity: Optional[float] = None,
           **keys) -> Shaper:
    """The shaper a spec string names, for the mode given by frequency [Hz] (default 1), period [s]
    or cable_length [m], and damping. Times are in seconds.

    `spec` is NAME[:key=value,...] or @FILE (shaper_vocabulary() lists names and keys); keyword
    arguments are added as keys: design("ei", vtol=0.02) is design("ei:vtol=0.02"). A key the
    shaper does not have raises ValueError: design("zv-zo", n=5)."""
    return shaper(_with_keys(spec, keys), mode(frequency, damping, period=period, cable_length=cable_length, gravity=gravity))


def design_spec(spec) -> DesignResult:
    """Design from a spec (a dict or JSON text; schema in docs/design-spec.md): several modes,
    bands, damping ranges, amplitude classes. Unknown keys raise ValueError. The GIL is released
    while the solver runs."""
    import json
    from ._inshape import design_spec_json
    return design_spec_json(spec if isinstance(spec, str) else json.dumps(spec))
