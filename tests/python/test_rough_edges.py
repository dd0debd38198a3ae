"""Issue 11's Python rough edges, one test each: what a new user hit, shown gone."""
import inspect
import math
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import inshape


# --- scalars where arrays are -------------------------------------------------------------------

def test_scalars_accepted_where_arrays_are():
    s = inshape.design("zv")
    for x in (0.22, 1, np.float32(0.22), np.float64(0.22), np.array(0.22)):
        v = inshape.residual_vibration(s, x)
        assert isinstance(v, float), type(x)
        assert v == pytest.approx(abs(math.cos(math.pi * float(x) / 2)), abs=1e-6)
    assert inshape.residual_vibration(s, [0.22]).shape == (1,)
    p = inshape.VelocityProfile.trapezoid(0.0, 1.0, 2.0, 10.0)
    assert isinstance(p.velocity(1.0), float) and p.velocity(1.0) == pytest.approx(0.5)
    assert isinstance(p.position(2.0), float) and p.position(2.0) == pytest.approx(1.0)
    np.testing.assert_allclose(p.velocity([1.0, 5.0]), [0.5, 1.0])
    with pytest.raises(ValueError, match="frequencies_hz must be a one-dimensional array"):
        inshape.residual_vibration(s, [[1.0]])


# --- the impulse count: None is automatic, 0 an error -------------------------------------------

def test_impulses_none_is_automatic_and_zero_raises():
    m = inshape.Mode(1.0)
    auto = inshape.design_si_zo(m, 0.3)
    assert inshape.design_si_zo(m, 0.3, 0.05, None).shaper == auto.shaper
    assert len(auto.impulse_table) >= 2
    fixed = inshape.design_si_zo(m, 0.3, 0.05, auto.impulses)
    assert fixed.impulses == auto.impulses and fixed.duration_s == pytest.approx(auto.duration_s, rel=1e-6)
    for bad in (0, 1, -2, 41):
        with pytest.raises(ValueError, match=r"^n: must be an integer in \[2, 40\]"):
            inshape.design_si_zo(m, 0.3, 0.05, bad)
    with pytest.raises(ValueError, match=r"^n: must be an integer in \[2, 40\]"):
        inshape.design_sna(m, 0.5, n=0)
    assert inshape.design_reduced_overtravel(m, 0.1).impulses == 3
    assert len(inshape.design_reduced_overtravel(m, 0.1, n=None).impulse_table) >= 2
    # One name for the impulse count everywhere: `n`, as in the specs (si-zo:n=5); no `impulses=`.
    assert inshape.design_si_zo(m, 0.3, 0.05, n=5).impulses == 5
    with pytest.raises(TypeError):
        inshape.design_si_zo(m, 0.3, 0.05, impulses=5)
    # The spec-string spelling: n left out or None is automatic, n=0 raises naming the key.
    assert inshape.design("si-zo", insensitivity=0.3, n=None) == auto.shaper
    assert inshape.design("si-zo", insensitivity=0.3, n="auto") == auto.shaper
    with pytest.raises(ValueError, match=r"si-zo: n must be an integer in \[2, 40\] or auto, got 0"):
        inshape.design("si-zo", insensitivity=0.3, n=0)
    n_key = [k for e in inshape.shaper_vocabulary() if e.name == "si-zo" for k in e.keys if k.name == "n"][0]
    assert n_key.automatic and n_key.default is None


# --- arguments that do not apply raise ----------------------------------------------------------

def test_arguments_that_do_not_apply_raise():
    with pytest.raises(ValueError, match="zv-zo: unknown key 'impulses'"):
        inshape.design("zv-zo", impulses=5)
    with pytest.raises(ValueError, match="unknown key 'vtol'"):
        inshape.design("zv", vtol=0.1)
    with pytest.raises(ValueError, match="gravity applies only with cable_length"):
        inshape.design("zv", 1.0, gravity=9.7)
    with pytest.raises(ValueError, match="only one of"):
        inshape.mode(1.0, period=2.0)
    assert inshape.mode(cable_length=1.0, gravity=4.0).omega == pytest.approx(2.0)
    with pytest.raises(ValueError, match="band or uncertainty, not both"):
        inshape.recommend(0.3, band=(0.2, 0.4), uncertainty=0.1)
    with pytest.raises(ValueError, match="family 'zv' takes no vtol"):
        inshape.family("zv", inshape.Mode(1.0), vtol=0.02)
    with pytest.raises(ValueError, match="family 'ei' takes no negative"):
        inshape.family("ei", inshape.Mode(1.0), negative=0.2)
    assert inshape.family("sna", inshape.Mode(1.0), negative=0.3) == inshape.shaper("sna:negative=0.3", inshape.Mode(1.0))
    # family() takes the spec keys: zvdn's `n` (ZV-D^4: 6 impulses), not a `derivatives` of its own.
    assert inshape.family("zvdn", inshape.Mode(1.0), n=4) == inshape.shaper("zvdn:n=4", inshape.Mode(1.0))
    assert len(inshape.family("zvdn", inshape.Mode(1.0), n=4)) == 6
    with pytest.raises(ValueError, match="family 'zv' takes no n"):
        inshape.family("zv", inshape.Mode(1.0), n=2)
    with pytest.raises(TypeError):
        inshape.family("zvdn", inshape.Mode(1.0), derivatives=4)
    with pytest.raises(TypeError):
        inshape.OperatorFilter(0.01, inshape.Mode(1.0), inshape.design("zv"), bogus=1)



def test_spec_key_arguments_are_numbers_or_auto():
    # A string that is not "auto" was passed into the spec text as is (vtol='0.1' gave "got ''0.1''").
    with pytest.raises(TypeError, match="vtol must be a number .*got the string '0.1'"):
        inshape.design("ei", vtol="0.1")
    with pytest.raises(TypeError, match="vtol must be a number, got list"):
        inshape.design("ei", vtol=[0.1])
    # numpy scalars are written in full precision: the same shaper as the spec string
    assert inshape.design("ei", vtol=np.float64(0.02)) == inshape.design("ei:vtol=0.02")
    assert inshape.design("zvdn", n=np.int64(3)) == inshape.design("zvdn:n=3")
    assert inshape.design("si-zo", insensitivity=0.3, n="auto") == inshape.design("si-zo:insensitivity=0.3")
    # None is the key's default
    assert inshape.design("ei", vtol=None) == inshape.design("ei")

# --- docstrings ---------------------------------------------------------------------------------

def _doc_body(obj):
    """The docstring without pybind11's generated signature lines."""
    doc = inspect.getdoc(obj) or ""
    name = getattr(obj, "__name__", "")
    lines = [ln for ln in doc.splitlines() if not (ln.startswith(name + "(") or ln.startswith("Overloaded function"))]
    lines = [ln for ln in lines if not ln.strip()[:2].rstrip(".").isdigit()]  # "1. f(...)" overload lines
    return "\n".join(lines).strip()


def test_every_public_function_and_class_has_a_docstring():
    missing = []
    for name in inshape.__all__:
        obj = getattr(inshape, name)
        if inspect.ismodule(obj):
            if not (obj.__doc__ or "").strip():
                missing.append(name)
            continue
        if not _doc_body(obj):
            missing.append(name)
        if inspect.isclass(obj) and not issubclass(obj, BaseException) and name != "Status":
            for member, value in vars(obj).items():
                if member.startswith("_") or isinstance(value, property) or not callable(value) and not isinstance(value, staticmethod):
                    continue
                if not _doc_body(getattr(obj, member)):
                    missing.append(f"{name}.{member}")
    assert missing == []


# --- py.typed and the stubs ---------------------------------------------------------------------

def test_py_typed_shipped():
    import pathlib
    assert (pathlib.Path(inshape.__file__).parent / "py.typed").exists()


# --- GIL ----------------------------------------------------------------------------------------

def _longest_stall(call):
    """Runs `call` in this thread while another Python thread counts; returns (the longest stretch
    of the call in which the other thread made no progress, the call's duration). With the GIL held
    for the whole call the other thread cannot run a bytecode inside it: the stall is the whole call
    (less a switch interval or two at its ends). Released: the stall is a scheduler time slice."""
    stamps = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            stamps.append(time.perf_counter())

    t = threading.Thread(target=count)
    t.start()
    time.sleep(0.02)
    t0 = time.perf_counter()
    call()
    t1 = time.perf_counter()
    stop.set()
    t.join()
    inside = [t0] + [s for s in stamps if t0 < s < t1] + [t1]
    return float(np.max(np.diff(inside))), t1 - t0


def _long(make_call, at_least=0.4, limit=64):
    """A call lasting at least `at_least` s: make_call(scale) with scale doubled until it does (the
    shorter of two timings, so that one descheduled run on a loaded machine does not count)."""
    if limit == 1:
        return make_call(1)
    scale = 1
    while True:
        call = make_call(scale)
        durations = []
        for _ in range(2):
            start = time.perf_counter()
            call()
            durations.append(time.perf_counter() - start)
        if min(durations) >= at_least or scale >= limit:
            return call
        scale *= 2


def test_gil_check_can_fail():
    # A long C call that holds the GIL (list.sort) lets the other thread do nothing inside it.
    data = np.random.default_rng(0).random(100000).tolist()  # Python floats: sorted without the eval loop
    call = _long(lambda k: (lambda big: lambda: sorted(big))(data * k), limit=64)  # one C call
    stall, duration = _longest_stall(call)
    assert duration > 0.3
    # Not the whole call: after the C call returns, the waiting thread may take the GIL before this
    # thread reads the clock (and on a loaded machine keep it for a while).
    assert stall > 0.5 * duration


MODE = inshape.Mode.from_cable_length(5.0)
CRANE = inshape.CraneParameters()
SLOW_MODE = inshape.Mode(1.0, 0.05)
# name -> (make_call(scale), largest scale). Each must be ONE long C++ call: a loop of short calls
# would let the other thread run between them even with the GIL held. The simulations scale by
# their output rate (a longer end time costs the adaptive integrator little once the crane rests). The designs: a multi-start
# ZV-ZO from a JSON spec (24 starts per impulse count take ~0.05 s on an idle machine: scaled) and an SI-ZO forced to 9 impulses (its polish falls back to
# the multi-start: seconds). shaper() and design_result() release the GIL the same way
# (call_guard / gil_scoped_release in bindings.cpp) and are not timed here to keep CI short.
GIL_CALLS = {
    "design_spec (multistart)": (lambda k: lambda: inshape.design_spec(
        {"modes": [{"frequency_hz": 1.0}], "overtravel": "zero", "amplitudes": "bounded", "solver": "multistart",
         "starts": 24 * k}), 64),
    "design_si_zo": (lambda k: lambda: inshape.design_si_zo(SLOW_MODE, 0.55, 0.05, 9), 1),
    "simulate": (lambda k: lambda: inshape.simulate(CRANE, inshape.VelocityProfile.trapezoid(0, 0.35, 1, 10),
                                                    model="nonlinear", end_time=20.0, output_period=0.01 / k), 256),
    "run_scenario": (lambda k: lambda: inshape.run_scenario(CRANE, 0.5, model="nonlinear", settle_time=50.0,
                                                            output_period=0.01 / k), 256),
    "sweep": (lambda k: lambda: inshape.sweep(CRANE, list(np.linspace(0, 2, 4 * k)), ["zv", "zv-zo"],
                                              model="nonlinear"), 32),
    "update_block": (lambda k: (lambda u: lambda: inshape.OperatorFilter(
        0.001, MODE, inshape.design("zvd", cable_length=5.0)).update_block(u))(np.sin(np.arange(500000 * k) * 1e-4)), 16),
    "identify": (lambda k: (lambda t: lambda: inshape.identify(t, np.exp(-0.01 * t) * np.cos(2.0 * t),
                                                               method="free-decay"))(np.arange(0, 50.0 * k, 0.01)), 4),
}


@pytest.mark.parametrize("name", list(GIL_CALLS))
def test_gil_released_while_cpp_runs(name):
    make, limit = GIL_CALLS[name]
    call = _long(make, limit=limit)
    stall, duration = _longest_stall(call)
    if duration < 0.3 and limit > 1:  # the machine's load dropped since the calibration: once more, longer
        call = _long(make, at_least=0.8, limit=2 * limit)
        stall, duration = _longest_stall(call)
    assert duration > 0.05, f"{name}: the call is too short to show anything ({duration:.3f} s)"
    # Released: the counting thread runs alongside (on a loaded machine in time slices, far shorter
    # than the call); held: one stall as long as the call (test_gil_check_can_fail).
    assert stall < 0.5 * duration, f"{name}: no Python progress for {stall:.2f} s of a {duration:.2f} s call"


# --- Mode, filter results, crane ----------------------------------------------------------------

def test_mode_equality_and_full_precision_repr():
    m = inshape.Mode(0.1 + 0.2, 0.07)
    assert repr(m) == "Mode(frequency_hz=0.30000000000000004, damping=0.07)"
    assert eval(repr(m), {"Mode": inshape.Mode}) == m and hash(m) == hash(inshape.Mode(0.1 + 0.2, 0.07))
    assert m != inshape.Mode(0.3, 0.07) and m != "Mode"


def test_filter_update_returns_a_named_result_and_block_status_integers():
    s = inshape.design("zv", cable_length=5.0)
    f = inshape.OperatorFilter(0.01, MODE, s, max_velocity=0.2, clamp=True, max_command=1.0)  # 0.5 > 0.2: clamped, not held
    out = f.update(0.5)
    assert isinstance(out, inshape.FilterOutput)
    assert out.ideal_velocity == pytest.approx(0.5 * s.amplitudes[0]) and out.ideal_velocity > 0.2
    assert out.velocity == pytest.approx(0.2)
    assert out.status & inshape.Status.VELOCITY_LIMIT
    assert inshape.Status.VELOCITY_LIMIT in inshape.Status(out.status)
    v, x, p, st = out  # the old tuple form still unpacks
    assert (v, x, p, st) == (out.velocity, out.position, out.predicted_stop, out.status)
    assert repr(out).startswith("FilterOutput(velocity=")
    g = inshape.OperatorFilter(0.01, MODE, s, max_velocity=0.2, clamp=True, max_command=1.0)
    u = np.concatenate([np.full(400, 0.5), [np.nan], np.zeros(400)])
    block = g.update_block(u)
    assert isinstance(block, inshape.FilterBlock) and len(block) == u.size
    assert block.status.dtype == np.uint32
    h = inshape.OperatorFilter(0.01, MODE, s, max_velocity=0.2, clamp=True, max_command=1.0)
    single = [h.update(x) for x in u]
    np.testing.assert_array_equal(block.status, [o.status for o in single])
    np.testing.assert_array_equal(block.ideal_velocity, [o.ideal_velocity for o in single])
    assert block.status[400] & inshape.Status.INVALID_COMMAND
    assert (block.status[:400] & inshape.Status.VELOCITY_LIMIT).any()


def test_crane_parameters_every_field_and_validation():
    fields = dict(cable_length=7.5, gravity=9.7, damping=0.02, max_velocity=0.5, hook_mass=3.0, payload_mass=2.0,
                  rigging_length=0.8)
    c = inshape.CraneParameters(**fields)
    for k, v in fields.items():
        assert getattr(c, k) == v, k
    assert eval(repr(c), {"CraneParameters": inshape.CraneParameters}).cable_length == 7.5
    for bad in (0.0, -1.0, math.nan):
        with pytest.raises(ValueError, match=r"^cable_length: must be a finite number > 0 \[m\]"):
            inshape.CraneParameters(cable_length=bad)
        with pytest.raises(ValueError, match=r"^cable_length: must be a finite number > 0 \[m\]"):
            c.cable_length = bad
    assert c.cable_length == 7.5  # a rejected assignment leaves the crane as it was
    with pytest.raises(ValueError, match="^hook_mass: must be a finite number > 0 \\[kg\\]"):
        c.hook_mass = 0.0
    c.cable_length = 2.0
    assert inshape.pendulum_mode(c).frequency_hz == pytest.approx(math.sqrt(9.7 / 2.0) / (2 * math.pi))


# --- package ------------------------------------------------------------------------------------

def test_import_inshape_makes_plots_available_lazily():
    code = ("import sys, inshape; assert 'matplotlib' not in sys.modules, 'eager matplotlib'; "
            "assert callable(inshape.plots.sensitivity); assert 'plots' in dir(inshape); "
            "assert callable(inshape.reproduce.main)")
    subprocess.run([sys.executable, "-c", code], check=True)


def test_all_is_complete():
    assert len(set(inshape.__all__)) == len(inshape.__all__)
    for name in inshape.__all__:
        assert hasattr(inshape, name), name
    public = {n for n, v in vars(inshape).items()
              if not n.startswith("_") and (inspect.isclass(v) or inspect.isroutine(v) or isinstance(v, type))
              and getattr(v, "__module__", "").startswith("inshape")}
    assert public - set(inshape.__all__) == set()


def _no_dicts(obj, path="result"):
    assert not isinstance(obj, dict), path
    if isinstance(obj, (list, tuple)):
        for i, x in enumerate(obj):
            _no_dicts(x, f"{path}[{i}]")


def test_one_result_type_classes_not_dicts():
    s = inshape.design("ei")
    r = inshape.design_result("si-zo", insensitivity=0.2)
    t = np.arange(0, 60, 0.02)
    ident = inshape.identify(t, np.exp(-0.02 * t) * np.cos(2 * np.pi * 0.5 * t))
    rec = inshape.recommend(identification=ident, uncertainty=0.05)
    results = {
        "insensitivity": inshape.insensitivity(s, inshape.Mode(1.0)),
        "report": inshape.report(s, inshape.Mode(1.0)),
        "design_result": r, "bands": r.bands, "impulse_table": r.impulse_table, "r.insensitivity": r.insensitivity,
        "shaper_vocabulary": inshape.shaper_vocabulary(),
        "keys": inshape.shaper_vocabulary()[1].keys,
        "simulate": inshape.simulate(CRANE, inshape.VelocityProfile.trapezoid(0, 0.35, 1, 5), end_time=10),
        "run_scenario": inshape.run_scenario(CRANE, 0.5, keep_trajectory=True),
        "sweep": inshape.sweep(CRANE, [0.5], ["zv"]),
        "update": inshape.OperatorFilter(0.01, MODE, s).update(1.0),
        "update_block": inshape.OperatorFilter(0.01, MODE, s).update_block([1.0, 0.0]),
        "identify": ident, "modes": ident.modes, "curves": ident.curves,
        "recommend": rec, "candidates": rec.candidates,
    }
    for name, value in results.items():
        _no_dicts(value, name)
    assert isinstance(results["run_scenario"].trajectory, inshape.Trajectory)
    assert inshape.run_scenario(CRANE, 0.5).trajectory is None
    assert results["sweep"][0].metrics.trolley_overtravel_final == results["sweep"][0].trolley_overtravel_final
    # The JSON schema of the CLI is one call away, and round-trips.
    assert inshape.Identification.from_dict(ident.to_dict()).modes == ident.modes
    assert rec.to_dict()["recommended"] == rec.recommended
    assert rec.best.shaper == inshape.Shaper(rec.best.amplitudes, rec.best.times)
    assert ident.modes[0].mode.frequency_hz == ident.modes[0].frequency_hz
