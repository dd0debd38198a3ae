"""Identify modes from recorded data and recommend a shaper (issue 13; the C++ inshape::identify).

    >>> import numpy as np, inshape
    >>> t = np.arange(0, 60, 0.02)
    >>> x = np.exp(-0.01 * 1.4 * t) * np.cos(1.4 * t) + 0.01 * np.random.randn(t.size)
    >>> r = inshape.identify(t, x)                  # an Identification
    >>> r.modes[0].frequency_hz, r.modes[0].damping
    >>> rec = inshape.recommend(identification=r, uncertainty=0.1, max_overtravel=0.0)
    >>> rec.line                                     # 'Recommended: si-zo:insensitivity=0.2:... at ... Hz, ...'
    >>> rec.best.shaper                              # the recommended Shaper

Results are classes (like every inshape result); `to_dict()` gives the schema of
`inshape identify --json` / `inshape recommend --json`.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from typing import Any, Optional, Sequence

import numpy as np

from . import _identify
from ._inshape import Mode, Shaper

__all__ = ["identify", "recommend", "read_csv", "Identification", "IdentifiedMode", "Curve", "Recommendation",
           "Candidate"]


@dataclass(frozen=True)
class IdentifiedMode:
    """One identified mode: undamped natural frequency [Hz], damping ratio, their 95 % intervals."""
    frequency_hz: float
    damping: float
    frequency_hz_ci: tuple
    damping_ci: tuple
    amplitude: float = 0.0
    axis: str = "x"

    @property
    def mode(self) -> Mode:
        """The identified Mode (for shaper(), design(), ...)."""
        return Mode(self.frequency_hz, self.damping)


@dataclass(frozen=True)
class Curve:
    """What the fit saw: data and model against x (time [s] for free decay, frequency [Hz] for a spectrum)."""
    axis: str
    x: np.ndarray
    data: np.ndarray
    model: np.ndarray


@dataclass(frozen=True)
class Identification:
    """The result of identify(): modes, the method used, and the curves behind the fit."""
    modes: list
    method: str
    samples: int
    sample_rate_hz: float
    warnings: list = field(default_factory=list)
    details: str = ""
    curves: list = field(default_factory=list)
    rows: int = 0  # data rows read (samples: fitted, summed over the axes)

    @staticmethod
    def from_dict(d: dict) -> "Identification":
        """From the schema of `inshape identify --json` (e.g. a saved file)."""
        modes = [IdentifiedMode(float(m["frequency_hz"]), float(m["damping"]), tuple(m["frequency_hz_ci"]),
                                tuple(m["damping_ci"]), float(m.get("amplitude", 0.0)), m.get("axis", "x"))
                 for m in d["modes"]]
        curves = [Curve(c["axis"], np.asarray(c["x"], dtype=float), np.asarray(c["data"], dtype=float),
                        np.asarray(c["model"], dtype=float)) for c in d.get("curves", [])]
        return Identification(modes, d["method"], int(d.get("samples", 0)), float(d.get("sample_rate_hz", math.nan)),
                              list(d.get("warnings", [])), d.get("details", ""), curves, int(d.get("rows", 0)))

    def to_dict(self) -> dict:
        """The schema of `inshape identify --json` (arrays as lists)."""
        out = asdict(self)
        for c in out["curves"]:
            for k in ("x", "data", "model"):
                c[k] = np.asarray(c[k]).tolist()
        for m in out["modes"]:
            m["frequency_hz_ci"], m["damping_ci"] = list(m["frequency_hz_ci"]), list(m["damping_ci"])
        return out


@dataclass(frozen=True)
class Candidate:
    """One shaper recommend() scored: its worst V over the band, overtravel, and impulses (or the error)."""
    candidate: str
    spec: str
    ok: bool
    duration_s: float = math.nan
    worst_vibration: float = math.nan
    worst_at_hz: float = math.nan
    normalized_overtravel: float = math.nan
    design_frequency_hz: float = math.nan
    amplitudes: Optional[list] = None
    times: Optional[list] = None
    error: Optional[str] = None

    @property
    def shaper(self) -> Optional[Shaper]:
        """The candidate's Shaper (None when its design failed)."""
        if self.amplitudes is None:
            return None
        return Shaper(np.asarray(self.amplitudes), np.asarray(self.times))


@dataclass(frozen=True)
class Recommendation:
    """The result of recommend(): every candidate and the spec of the shortest that meets the tolerances."""
    recommended: Optional[str]
    line: str
    band_hz: tuple
    damping_range: tuple
    vtol: float
    candidates: list

    @property
    def best(self) -> Optional[Candidate]:
        """The recommended Candidate (None when no candidate meets the tolerances)."""
        return next((c for c in self.candidates if c.spec == self.recommended), None)

    def to_dict(self) -> dict:
        """The schema of `inshape recommend --json`."""
        out = asdict(self)
        out["band_hz"], out["damping_range"] = list(self.band_hz), list(self.damping_range)
        out["candidates"] = [{k: v for k, v in c.items() if v is not None} for c in out["candidates"]]
        return out


def identify(t, x, *, method: str = "auto", modes: int = 1, band: Optional[Sequence[float]] = None,
             start: Optional[float] = None, segment: int = 0, input_exponent: Optional[float] = None,
             axis: str = "x") -> Identification:
    """Modes (undamped natural frequency, damping, 95 % CIs) of signal x(t), as an Identification.

    method: "free-decay" (damped-sinusoid least squares from a matrix pencil), "spectrum" (Welch PSD,
    half-power damping corrected for the window) or "auto". band: (lo, hi) Hz. start: where the free
    decay starts [s] (default: found from the data). segment: Welch segment length (0: automatic).
    input_exponent: the spectrum's input slope (for swept-sine excitation). The GIL is released
    while the C++ code runs.
    """
    lo, hi = (0.0, 0.0) if band is None else (float(band[0]), float(band[1]))
    d = _identify.identify(np.asarray(t, dtype=float), np.asarray(x, dtype=float), method, int(modes), lo, hi,
                           math.nan if start is None else float(start), int(segment),
                           math.nan if input_exponent is None else float(input_exponent), axis)
    return Identification.from_dict(d)


def read_csv(path: str, skip_bad_rows: bool = False) -> dict:
    """A trace CSV (t/time/#time first) as {"t": array, column: array, ...} (named columns of one
    file, not a result); errors name the line."""
    return _identify.read_csv(path, skip_bad_rows)


def recommend(frequency: Optional[float] = None, *, damping: float = 0.0, uncertainty: Optional[float] = None,
              band: Optional[Sequence[float]] = None, damping_range: Optional[Sequence[float]] = None,
              identification: Optional[Identification] = None, vtol: float = 0.05,
              max_overtravel: Optional[float] = None, candidates: Sequence[str] = ()) -> Recommendation:
    """The shortest candidate keeping V <= vtol over the band (and xbar+ <= max_overtravel), as a
    Recommendation.

    The band is `band`, else frequency*(1 +- uncertainty) (default 0.1), else the identification's
    95 % CI of its strongest mode widened to +-uncertainty (default 0.05, the spread a real machine's
    mode shows; 0 for the CI alone). `identification` is an Identification (or its dict form).
    `candidates` are shaper spec strings (default: the CLI's list). Arguments that do not apply
    raise ValueError.
    """
    if identification is not None:
        if frequency is not None or band is not None:
            raise ValueError("recommend: give identification or frequency/band, not both")
        if damping != 0.0:
            raise ValueError("recommend: damping comes from the identification; use damping_range to override it")
        if isinstance(identification, dict):
            identification = Identification.from_dict(identification)
        b = _identify.band_from_identification(identification.to_dict(),
                                               0.05 if uncertainty is None else float(uncertainty))
        f, lo, hi, z, zlo, zhi = b["frequency"], b["band_lo"], b["band_hi"], b["damping"], b["damping_lo"], b["damping_hi"]
    else:
        if frequency is None:
            raise ValueError("recommend: give frequency or identification")
        if band is not None and uncertainty is not None:
            raise ValueError("recommend: give band or uncertainty, not both")
        f, z = float(frequency), float(damping)
        u = 0.1 if uncertainty is None else float(uncertainty)
        if not 0.0 <= u < 1.0:  # the words of the library and the CLI (--uncertainty there)
            raise ValueError(f"uncertainty: must be a number in [0, 1), got {u!r}")
        lo, hi = (f * (1 - u), f * (1 + u)) if band is None else (float(band[0]), float(band[1]))
        zlo = zhi = z
    if damping_range is not None:
        zlo, zhi = float(damping_range[0]), float(damping_range[1])
        z = min(max(z, zlo), zhi)
    d = _identify.recommend(f, lo, hi, z, zlo, zhi, float(vtol),
                            math.nan if max_overtravel is None else float(max_overtravel), list(candidates))
    cands = [Candidate(**c) for c in d["candidates"]]
    return Recommendation(d["recommended"], d["line"], tuple(d["band_hz"]), tuple(d["damping_range"]), float(d["vtol"]),
                          cands)


def read_klipper_psd(path: str) -> dict:
    """Klipper's processed PSD file (resonances_*.csv, calibration_data_*.csv, with or without the
    shaper columns) as {"format", "normalized", "freq", "psd_x", "psd_y", "psd_z", "psd_xyz",
    "shapers": [(name, freq, response), ...]}; errors name the format and the line."""
    return _identify.read_klipper_psd(path)


def recommend_psd(freq, psd, *, normalized: bool = False, shapers: Sequence[str] = (),
                  design_dampings: Sequence[float] = (), max_smoothing: float = 0.0, scv: float = 5.0) -> dict:
    """A printer's shaper scored over a measured PSD with Klipper's metric (shaper_calibrate.py's
    remaining vibrations, smoothing, max_accel; docs/identify.md): {"recommended", "klipper_pick",
    "dominates_klipper", "shapers", "pareto_front", "freq", "psd", "response", "warnings"}.
    `normalized`: the PSD is already divided by f + 0.1 (SHAPER_CALIBRATE's calibration_data files).
    `shapers`: Klipper names or the aliases ei2 / ei3 (default zv, mzv, zvd, ei, 2hump_ei, 3hump_ei)."""
    return _identify.recommend_psd(np.asarray(freq, dtype=float), np.asarray(psd, dtype=float), bool(normalized),
                                   list(shapers), [float(z) for z in design_dampings], float(max_smoothing), float(scv))
