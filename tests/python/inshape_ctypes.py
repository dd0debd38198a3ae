"""The inshape C API (include/inshape/inshape.h) through ctypes: how another language's FFI uses it.

The shared library is found from INSHAPE_C_LIBRARY (set by ctest), else next to the build tree's
Python package (PYTHONPATH=build/python -> build/lib/libinshape.so).
"""

import ctypes
import math
import os
import sys
from pathlib import Path


def library_path():
    env = os.environ.get("INSHAPE_C_LIBRARY")
    if env:
        return env
    for p in sys.path:
        cand = Path(p).resolve().parent / "lib" / "libinshape.so"
        if cand.exists():
            return str(cand)
    return None


class Impulses(ctypes.Structure):
    _fields_ = [("amplitudes", ctypes.POINTER(ctypes.c_double)), ("times", ctypes.POINTER(ctypes.c_double)),
                ("count", ctypes.c_size_t)]


class FilterConfig(ctypes.Structure):
    _fields_ = [("sample_period", ctypes.c_double), ("frequency_hz", ctypes.c_double), ("damping", ctypes.c_double),
                ("accel", Impulses), ("decel", Impulses), ("estop", ctypes.c_int), ("policy", ctypes.c_int),
                ("jitter_window_s", ctypes.c_double), ("dip_return_fraction", ctypes.c_double),
                ("max_shaper_duration_s", ctypes.c_double), ("max_command", ctypes.c_double),
                ("max_velocity", ctypes.c_double), ("max_acceleration", ctypes.c_double), ("clamp", ctypes.c_int),
                ("guard", ctypes.c_int), ("guard_reserve", ctypes.c_double), ("predict", ctypes.c_int)]


class Output(ctypes.Structure):
    _fields_ = [("velocity", ctypes.c_double), ("ideal_velocity", ctypes.c_double), ("position", ctypes.c_double),
                ("predicted_stop", ctypes.c_double), ("status", ctypes.c_uint32)]


POLICY = {"balanced": 0, "paper": 1}
STATUS_INVALID_COMMAND = 1 << 2


class InshapeError(Exception):
    def __init__(self, code, message):
        super().__init__(f"inshape error {code}: {message}")
        self.code = code


def load():
    path = library_path()
    if path is None:
        return None
    lib = ctypes.CDLL(path)
    P = ctypes.POINTER
    lib.inshape_last_error.restype = ctypes.c_char_p
    lib.inshape_filter_config_init.argtypes = [P(FilterConfig)]
    lib.inshape_filter_create.argtypes = [P(FilterConfig), P(ctypes.c_void_p)]
    lib.inshape_filter_create.restype = ctypes.c_int
    lib.inshape_filter_destroy.argtypes = [ctypes.c_void_p]
    lib.inshape_filter_update.argtypes = [ctypes.c_void_p, ctypes.c_double, P(Output)]
    lib.inshape_filter_update.restype = ctypes.c_uint32
    lib.inshape_filter_update_block.argtypes = [ctypes.c_void_p, P(ctypes.c_double), P(Output), ctypes.c_size_t]
    lib.inshape_filter_update_block.restype = ctypes.c_uint32
    lib.inshape_filter_predicted_stop.argtypes = [ctypes.c_void_p]
    lib.inshape_filter_predicted_stop.restype = ctypes.c_double
    lib.inshape_filter_retune.argtypes = [ctypes.c_void_p, Impulses, Impulses, ctypes.c_double, ctypes.c_double,
                                          P(ctypes.c_uint32)]
    lib.inshape_filter_retune.restype = ctypes.c_int
    lib.inshape_filter_capacity.argtypes = [ctypes.c_void_p]
    lib.inshape_filter_capacity.restype = ctypes.c_size_t
    lib.inshape_residual_vibration.argtypes = [Impulses, ctypes.c_double, ctypes.c_double, P(ctypes.c_double)]
    lib.inshape_residual_vibration.restype = ctypes.c_int
    lib.inshape_design_named.argtypes = [ctypes.c_char_p, ctypes.c_double, ctypes.c_double, P(ctypes.c_double),
                                         P(ctypes.c_double), ctypes.c_size_t, P(ctypes.c_size_t)]
    lib.inshape_design_named.restype = ctypes.c_int
    return lib


def check(lib, code):
    if code != 0:
        raise InshapeError(code, lib.inshape_last_error().decode())


def impulses(amplitudes, times):
    n = len(amplitudes)
    a = (ctypes.c_double * n)(*amplitudes)
    t = (ctypes.c_double * n)(*times)
    s = Impulses(ctypes.cast(a, ctypes.POINTER(ctypes.c_double)), ctypes.cast(t, ctypes.POINTER(ctypes.c_double)), n)
    s._keep = (a, t)  # the arrays must outlive the call
    return s


def design(lib, name, frequency_hz, damping=0.0):
    a = (ctypes.c_double * 64)()
    t = (ctypes.c_double * 64)()
    n = ctypes.c_size_t(0)
    check(lib, lib.inshape_design_named(name.encode(), frequency_hz, damping, a, t, 64, ctypes.byref(n)))
    return list(a[:n.value]), list(t[:n.value])


def residual_vibration(lib, amplitudes, times, frequency_hz, damping=0.0):
    out = ctypes.c_double(math.nan)
    check(lib, lib.inshape_residual_vibration(impulses(amplitudes, times), frequency_hz, damping, ctypes.byref(out)))
    return out.value


class Filter:
    """The operator filter through the C API."""

    def __init__(self, lib, sample_period, frequency_hz, accel, decel=None, damping=0.0, estop=False,
                 policy="balanced", jitter_window=None, dip_return_fraction=None, max_velocity=None,
                 max_acceleration=None, clamp=False, max_shaper_duration=None, max_command=None):
        self.lib = lib
        self.damping = damping
        c = FilterConfig()
        lib.inshape_filter_config_init(ctypes.byref(c))
        c.sample_period, c.frequency_hz, c.damping = sample_period, frequency_hz, damping
        self._a = impulses(*accel)
        c.accel = self._a
        if decel is not None:
            self._d = impulses(*decel)
            c.decel = self._d
        c.estop = int(estop)
        c.policy = POLICY[policy]
        if jitter_window is not None:
            c.jitter_window_s = jitter_window
        if dip_return_fraction is not None:
            c.dip_return_fraction = dip_return_fraction
        if max_velocity is not None:
            c.max_velocity = max_velocity
        if max_acceleration is not None:
            c.max_acceleration = max_acceleration
        c.clamp = int(clamp)
        if max_command is not None:
            c.max_command = max_command
        if max_shaper_duration is not None:
            c.max_shaper_duration_s = max_shaper_duration
        self.handle = ctypes.c_void_p()
        check(lib, lib.inshape_filter_create(ctypes.byref(c), ctypes.byref(self.handle)))

    def update(self, command):
        o = Output()
        self.lib.inshape_filter_update(self.handle, command, ctypes.byref(o))
        return o

    def update_block(self, commands):
        n = len(commands)
        u = (ctypes.c_double * n)(*commands)
        out = (Output * n)()
        status = self.lib.inshape_filter_update_block(self.handle, u, out, n)
        return list(out), status

    def retune(self, accel, decel, frequency_hz):
        """New shapers (impulses) for changes from now on; returns the status bits."""
        st = ctypes.c_uint32(0)
        empty = Impulses(None, None, 0)
        check(self.lib, self.lib.inshape_filter_retune(self.handle, impulses(*accel), impulses(*decel) if decel else empty,
                                                       frequency_hz, self.damping, ctypes.byref(st)))
        return st.value

    def predicted_stop(self):
        return self.lib.inshape_filter_predicted_stop(self.handle)

    def close(self):
        if self.handle:
            self.lib.inshape_filter_destroy(self.handle)
            self.handle = ctypes.c_void_p()

    def __del__(self):
        self.close()
