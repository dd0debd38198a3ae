"""Identify modes from recorded data and recommend a shaper (issue 13; the C++ inshape::identify).

    >>> import numpy as np, inshape
    >>> t = np.arange(0, 60, 0.02)
    >>> x = np.exp(-0.01 * 1.4 * t) * np.cos(1.4 * t) + 0.01 * np.random.randn(t.size)
    >>> r = inshape.identify(t, x)                  # {"modes": [{"frequency_hz", "damping", ...}], ...}
    >>> rec = inshape.recommend(identification=r, uncertainty=0.1, max_overtravel=0.0)
    >>> rec["line"]                                  # 'Recommended: si-zo:insensitivity=0.2:... at ... Hz, ...'

Results are dicts in the schema of `inshape identify --json` / `inshape recommend --json`.
"""
from __future__ import annotations

import math
from typing import Optional, Sequence

import numpy as np

from . import _identify

__all__ = ["identify", "recommend", "read_csv"]


def identify(t, x, *, method: str = "auto", modes: int = 1, band: Optional[Sequence[float]] = None,
             start: Optional[float] = None, segment: int = 0, input_exponent: Optional[float] = None,
             axis: str = "x") -> dict:
    """Modes (undamped natural frequency, damping, 95 % CIs) of signal x(t).

    method: "free-decay" (damped-sinusoid least squares from a matrix pencil), "spectrum" (Welch PSD,
    half-power damping corrected for the window) or "auto". band: (lo, hi) Hz.
    """
    lo, hi = (0.0, 0.0) if band is None else (float(band[0]), float(band[1]))
    return _identify.identify(np.asarray(t, dtype=float), np.asarray(x, dtype=float), method, int(modes), lo, hi,
                              math.nan if start is None else float(start), int(segment),
                              math.nan if input_exponent is None else float(input_exponent), axis)


def read_csv(path: str, skip_bad_rows: bool = False) -> dict:
    """A trace CSV (t/time/#time first) as {"t": array, column: array, ...}; errors name the line."""
    return _identify.read_csv(path, skip_bad_rows)


def recommend(frequency: Optional[float] = None, *, damping: float = 0.0, uncertainty: Optional[float] = None,
              band: Optional[Sequence[float]] = None, damping_range: Optional[Sequence[float]] = None,
              identification: Optional[dict] = None, vtol: float = 0.05, max_overtravel: Optional[float] = None,
              candidates: Sequence[str] = ()) -> dict:
    """The shortest candidate keeping V <= vtol over the band (and xbar+ <= max_overtravel).

    The band is `band`, else frequency*(1 +- uncertainty) (default 0.1), else the identification's
    95 % CI widened to +-uncertainty.
    """
    if identification is not None:
        b = _identify.band_from_identification(identification, 0.0 if uncertainty is None else float(uncertainty))
        f, lo, hi, z, zlo, zhi = b["frequency"], b["band_lo"], b["band_hi"], b["damping"], b["damping_lo"], b["damping_hi"]
    else:
        if frequency is None:
            raise ValueError("recommend: give frequency or identification")
        f, z = float(frequency), float(damping)
        u = 0.1 if uncertainty is None else float(uncertainty)
        lo, hi = (f * (1 - u), f * (1 + u)) if band is None else (float(band[0]), float(band[1]))
        zlo = zhi = z
    if damping_range is not None:
        zlo, zhi = float(damping_range[0]), float(damping_range[1])
        z = min(max(z, zlo), zhi)
    return _identify.recommend(f, lo, hi, z, zlo, zhi, float(vtol),
                               math.nan if max_overtravel is None else float(max_overtravel), list(candidates))
