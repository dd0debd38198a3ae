"""The Python module: the same numbers as the C++ library, numpy in and out, errors mapped."""
import json
import os

import numpy as np
import pytest

import inshape


def test_zv_zo_design_reproduces_seed_eq6():
    s = inshape.design("zv-zo")
    assert isinstance(s.amplitudes, np.ndarray) and isinstance(s.times, np.ndarray)
    np.testing.assert_allclose(s.amplitudes, [0.8164, 1.0, -0.8164], atol=5e-5)
    np.testing.assert_allclose(s.times, [0.0, 0.6451, 0.7902], atol=5e-5)
    assert abs(s.normalized_overtravel(1.0)) < 1e-12


def test_damped_zv_zo_and_fit_agree():
    solved = inshape.design("zv-zo", damping=0.1)
    fit = inshape.design("zv-zo:fit", damping=0.1)
    np.testing.assert_allclose(fit.times, solved.times, atol=1e-7)
    assert inshape.residual_vibration(solved, 1.0, 0.1) < 1e-9


def test_families_by_name_with_crane_mode():
    s = inshape.design("zv", cable_length=5.0)
    period = inshape.mode(cable_length=5.0).period
    assert s.times[1] == pytest.approx(period / 2, rel=1e-12)
    assert set(["zv", "ei", "um-zv", "sna"]) <= set(inshape.family_names())
    assert len(inshape.design("zvdn", n=4)) == 6
    assert inshape.design("zvdn:n=4") == inshape.design("zvdn", n=4)


def test_vectorized_residual_vibration_matches_closed_form():
    zvd = inshape.design("zvd")
    r = np.linspace(0.1, 2.5, 57)
    np.testing.assert_allclose(inshape.residual_vibration(zvd, r), np.abs(np.cos(np.pi * r / 2)) ** 2, atol=1e-13)


def test_insensitivity_and_report():
    m = inshape.Mode(1.0)
    assert inshape.insensitivity(inshape.design("ei"), m).width == pytest.approx(0.3994, abs=1e-4)
    r = inshape.report(inshape.design("zv"), m)
    assert r.normalized_overtravel == pytest.approx(0.25)


def test_si_zo_result_is_certified():
    r = inshape.design_result("si-zo", insensitivity=0.06)
    assert r.bands[0].max_vibration <= 0.05 * (1 + 1e-6)
    assert abs(r.normalized_overtravel) < 1e-9
    # The default path starts from the shipped solution maps; its table lists the counts it polished.
    assert r.solver_path == "map"
    assert r.impulses in [row.impulses for row in r.impulse_table]
    # The full multi-start's automatic search starts at n = 3 (zero overtravel needs three impulses).
    full = inshape.design_spec({"modes": [{"frequency_hz": 1.0, "constraint": "si", "insensitivity": 0.06}],
                                "overtravel": "zero", "amplitudes": "bounded", "solver": "multistart"})
    assert full.solver_path == "multistart"
    assert full.impulse_table[0].impulses == 3
    assert r.duration_s <= full.duration_s * (1 + 1e-6)


def test_design_spec_dict():
    r = inshape.design_spec({"modes": [{"frequency_hz": 0.5}, {"frequency_hz": 1.5}]})
    assert max(r.vibration_at_modes) < 1e-9


def test_errors_are_mapped_with_the_message():
    with pytest.raises(ValueError, match=r"^damping: must be in \[0, 1\), got 1.2"):
        inshape.design("zv", damping=1.2)
    with pytest.raises(ValueError, match="unknown shaper family"):
        inshape.family("bogus", inshape.Mode(1.0))
    with pytest.raises(inshape.DesignError, match="damping ratio <= 0.2"):
        inshape.design("ei3", damping=0.25)
    with pytest.raises(RuntimeError):
        inshape.design_result("si", insensitivity=0.4, n=3)
    with pytest.raises(ValueError, match="zv-zo: unknown key 'impulses'"):
        inshape.design("zv-zo", impulses=5)
    with pytest.raises(ValueError, match="unknown shaper 'bogus'; known shapers: unshaped, zv,"):
        inshape.shaper("bogus", inshape.Mode(1.0))
    with pytest.raises(ValueError, match="is not a numerical design"):
        inshape.design_result("zv")
    with pytest.raises(ValueError, match="non-decreasing"):
        inshape.Shaper([0.5, 0.3, 0.2], [0.0, 1.0, 0.5])


def test_filter_per_sample_and_block_equal_and_stop_where_unshaped():
    m = inshape.Mode.from_cable_length(5.0)
    accel, decel = inshape.design("zv", cable_length=5.0), inshape.design("zv-zo", cable_length=5.0, fit=True)
    u = np.concatenate([np.full(3000, 0.35), np.zeros(2000)])
    block = inshape.OperatorFilter(0.01, m, accel, decel).update_block(u)
    single = inshape.OperatorFilter(0.01, m, accel, decel)
    per_sample = np.array([single.update(x).velocity for x in u])
    np.testing.assert_allclose(block.velocity, per_sample, atol=0)
    overtravel = block.position[-1] - block.position[2999]
    assert abs(overtravel) < 1e-9  # a ZO deceleration: no travel beyond the unshaped (step) stop
    assert block.predicted_stop[2999] == pytest.approx(block.position[-1], abs=1e-9)


def test_crane_sweep_matches_seed_eq1():
    crane = inshape.CraneParameters()
    rows = inshape.sweep(crane, [0.0, 1.0, 2.0], ["unshaped", "zv", "zv-zo"])
    tau = inshape.pendulum_mode(crane).period
    by = {(r.ramp_time, r.shaper): r for r in rows}
    for ramp in (0.0, 1.0, 2.0):
        un = by[(ramp, "unshaped")].trolley_overtravel_final
        assert un == pytest.approx(0.35 * ramp / 2, abs=1e-9)
        assert by[(ramp, "zv")].trolley_overtravel_final - un == pytest.approx(0.25 * 0.35 * tau, abs=1e-9)
        assert by[(ramp, "zv-zo")].trolley_overtravel_final == pytest.approx(un, abs=1e-8)


def test_simulate_returns_arrays():
    out = inshape.simulate(inshape.CraneParameters(), inshape.VelocityProfile.trapezoid(0, 0.35, 1, 10), end_time=20)
    assert all(isinstance(getattr(out, k), np.ndarray) for k in ("t", "v", "trolley_x", "payload_x", "angle"))
    assert out.t.shape == (20001,) and len(out) == 20001
    assert out.trolley_x[-1] == pytest.approx(0.35 * 10, rel=1e-12)


def test_report_writes_every_figure(tmp_path):
    from inshape import reproduce
    reproduce.main(["--out", str(tmp_path)])
    html = (tmp_path / "index.html").read_text()
    figures = sorted(os.listdir(tmp_path / "figures"))
    assert len(figures) == 12  # the paper's 10, identify/recommend (issue 13), the placement study (issue 23)
    for name in figures:
        assert f"figures/{name}" in html
        assert (tmp_path / "figures" / name).stat().st_size > 10000
    assert html.count("class='claim'") >= 18
    for title in ("Fig. 1 ", "Figs. 2 and 5", "Fig. 6 ", "Fig. 7 ", "Fig. 8 ", "Fig. 9 ", "Fig. 10 ", "Fig. 11 ",
                  "Fig. 12 ", "Table I", "Figs. 14-15", "Measure, then shape", "Virtual operators placing a load"):
        assert title in html


def test_operator_filter_policy_on_a_jittery_hold():
    # The joystick log: 0.5 m/s with 5 mm/s of jitter at 100 Hz, 12 m cable, ZV / ZV-ZO.
    import numpy as np
    mode = inshape.Mode.from_cable_length(12.0)
    rng = np.random.default_rng(4)
    u = np.concatenate([np.linspace(0.005, 0.5, 100), 0.5 + 0.005 * rng.standard_normal(4000), np.zeros(3000)])
    out = {}
    for policy in ("balanced", "paper"):
        f = inshape.OperatorFilter(0.01, mode, inshape.family("zv", mode), inshape.zv_zo_fit(mode), policy=policy)
        assert f.policy == policy
        out[policy] = f.update_block(u)
    hold = slice(1100, 4100)
    bias = {p: float(np.mean(out[p].velocity[hold] - u[hold])) for p in out}
    assert abs(bias["balanced"]) < 0.0025  # 0.5 % of 0.5 m/s
    assert bias["paper"] < -0.05           # what the issue measured
    assert out["balanced"].velocity[hold].min() > 0  # no reverse velocity during the hold
    assert out["balanced"].position[-1] > 0.0
    with pytest.raises(ValueError):
        inshape.OperatorFilter(0.01, mode, inshape.family("zv", mode), policy="fuzzy")
def test_operator_filter_retune_refuses_a_missing_or_extra_decel_shaper():
    # Finding 28: retune(accel, None, mode) on a ZV/ZV-ZO filter returned 0 and replaced the ZO
    # deceleration by the identity (every later stop unshaped); now a ValueError as in the C API.
    import numpy as np
    m = inshape.mode(cable_length=5)
    z = inshape.shaper("zv", m)
    f = inshape.OperatorFilter(0.01, m, z, inshape.shaper("zv-zo", m))
    with pytest.raises(ValueError, match="dual-mode filter needs one"):
        f.retune(z, None, m)
    # The filter is unchanged: the stop after a hold is still the ZO stop (first sample 0.8164 x V
    # above 0 and the full residual-free decay), not an unshaped step to 0.
    b = f.update_block(np.r_[np.full(500, 0.35), np.zeros(600)])
    assert b.velocity[500] > 0.05
    assert f.retune(z, inshape.shaper("zv-zo", m), m) == 0
    with pytest.raises(ValueError, match="E-stop filter"):
        inshape.OperatorFilter(0.01, m, z, estop=True).retune(z, z, m)
    with pytest.raises(ValueError, match="single-mode filter"):
        inshape.OperatorFilter(0.01, m, z).retune(z, z, m)
    assert inshape.OperatorFilter(0.01, m, z, estop=True).retune(z, None, m) == 0


def test_spec_strings_equal_direct_calls():
    m = inshape.Mode.from_cable_length(5.0, 0.05)
    assert inshape.shaper("ei:vtol=0.02", m) == inshape.family("ei", m, vtol=0.02)
    assert inshape.shaper("sna:negative=0.3", m) == inshape.family("sna", m, negative=0.3)
    assert inshape.shaper("zv-zo:fit", m) == inshape.zv_zo_fit(m)
    assert inshape.shaper("si-zo:insensitivity=0.2,n=5", m) == inshape.design_si_zo(m, 0.2, 0.05, 5).shaper
    r = inshape.design_result("si-zo:insensitivity=0.2", damping=0.05, cable_length=5.0, n=5)
    assert r.shaper == inshape.design_si_zo(m, 0.2, 0.05, 5).shaper
    names = [e.name for e in inshape.shaper_vocabulary()]
    assert names[:2] == ["unshaped", "zv"] and "si-zo" in names
    sizo = next(e for e in inshape.shaper_vocabulary() if e.name == "si-zo")
    assert sizo.keys[0].name == "insensitivity" and sizo.keys[0].default is None


def test_sweep_takes_specs(tmp_path):
    crane = inshape.CraneParameters()
    m = inshape.pendulum_mode(crane)
    f = tmp_path / "sizo.json"
    s = inshape.shaper("si-zo:insensitivity=0.2", m)
    f.write_text(json.dumps({"amplitudes": list(s.amplitudes), "times": list(s.times), "times_unit": "s"}))
    rows = inshape.sweep(crane, [0.5], ["si-zo:insensitivity=0.2", "@" + str(f), "ei:vtol=0.1"])
    assert rows[0].trolley_overtravel_final == rows[1].trolley_overtravel_final
    assert rows[0].trolley_overtravel_final == pytest.approx(0.35 * 0.5 / 2, abs=1e-8)  # ZO: as unshaped
    assert [r.shaper for r in rows] == ["si-zo:insensitivity=0.2", "@" + str(f), "ei:vtol=0.1"]


def test_python_rough_edges():
    s = inshape.design("zvd")
    v = inshape.residual_vibration(s, 0.5)  # a scalar in, a float out
    assert isinstance(v, float) and v == pytest.approx(np.cos(np.pi / 4) ** 2, abs=1e-13)
    assert inshape.residual_vibration(s, [0.5])[0] == v
    m = inshape.Mode(1.0 / 3.0, 0.1)
    assert m == inshape.Mode(1.0 / 3.0, 0.1) and m != inshape.Mode(1.0 / 3.0, 0.2)
    assert eval(repr(m), {"Mode": inshape.Mode}) == m  # full precision
    c = inshape.CraneParameters(rigging_length=0.7, hook_mass=2.0)
    assert (c.rigging_length, c.hook_mass, c.payload_mass, c.gravity) == (0.7, 2.0, 1.0, 9.80665)
    with pytest.raises(ValueError, match=r"^cable_length: must be a finite number > 0 \[m\]"):
        inshape.CraneParameters(cable_length=0.0)
    assert callable(inshape.plots.sensitivity)  # no separate import needed
    for name in inshape.__all__:
        assert hasattr(inshape, name), name
    import pathlib
    assert (pathlib.Path(inshape.__file__).parent / "py.typed").exists()


def test_operator_filter_tiny_sample_period_is_a_value_error():
    # Finding 30: OperatorFilter(1e-9, ...) allocated (delay / Ts)-entry rings: MemoryError or OOM.
    m = inshape.mode(cable_length=5)
    with pytest.raises(ValueError, match="^sample_period: the shapers span .* at most 1048576"):
        inshape.OperatorFilter(1e-9, m, inshape.shaper("zv", m))
