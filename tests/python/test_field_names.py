"""Issue 26: the library reports a bad field under its own name; the Python module names the keyword
through its one table (python/src/field_names.hpp), for every OperatorFilter keyword, and no
message names a CLI option (recommend(vtol=2) used to say `--vtol: ...`)."""
import math

import pytest

import inshape

MODE = inshape.Mode(0.5)


def filt(**kw):
    args = dict(sample_period=0.01, mode=MODE, accel=inshape.shaper("zv", MODE), decel=inshape.shaper("zv-zo", MODE))
    args.update(kw)
    return inshape.OperatorFilter(**args)


@pytest.mark.parametrize("keyword,value,allowed", [
    ("sample_period", 0.0, "> 0"),
    ("sample_period", 1e-7, "ring"),
    ("jitter_window", 2e4, "[0, 10000]"),
    ("dip_return_fraction", 1.5, "[0, 1]"),
    ("guard_reserve", -0.1, "[0, 1]"),
    ("max_shaper_duration", -1.0, "[0, 1e+07]"),
    ("max_command", -1.0, "[0, 1e+100]"),
    ("max_velocity", -1.0, "> 0"),
    ("max_acceleration", math.nan, "> 0"),
    ("clamp", True, "drive limit"),
    ("policy", "fast", "balanced or paper"),
    ("accel", inshape.Shaper([0.5, 0.4], [0.0, 1.0]), "sum"),
    ("decel", inshape.Shaper([0.5, 0.4], [0.0, 1.0]), "sum"),
])
def test_a_bad_field_names_its_keyword(keyword, value, allowed):
    with pytest.raises(ValueError) as e:
        filt(**{keyword: value})
    message = str(e.value)
    assert message.startswith(keyword + ": "), message
    assert allowed in message, message
    assert "--" not in message, message


def test_estop_with_a_decel_names_decel():
    with pytest.raises(ValueError, match=r"^decel: E-stop"):
        filt(estop=True)


def test_every_field_is_a_keyword():
    """max_command, guard, guard_reserve and predict reach the filter (Python had no max_command)."""
    f = filt(max_command=2.0, guard=False, guard_reserve=0.1, predict=False)
    o = f.update(1.0)
    assert math.isnan(o.predicted_stop)  # predict=False
    assert o.velocity > 0
    assert f.update(3.0).status & int(inshape.Status.COMMAND_OUT_OF_RANGE)  # |3| > max_command 2


def test_the_command_limit_defaults_to_the_max_velocity():
    """Issue 22: without max_command, a command beyond the drive's max speed is held and flagged, as
    `inshape shape` and every export do; without a max velocity the limit is the numeric bound."""
    limited = filt(max_velocity=0.8)
    assert limited.update(0.8).status & int(inshape.Status.COMMAND_OUT_OF_RANGE) == 0
    held = limited.update(0.81)
    assert held.status & int(inshape.Status.COMMAND_OUT_OF_RANGE)
    unlimited = filt()
    assert unlimited.update(5e11).status & int(inshape.Status.COMMAND_OUT_OF_RANGE) == 0
    assert unlimited.update(2e12).status & int(inshape.Status.COMMAND_OUT_OF_RANGE)
    explicit = filt(max_velocity=0.8, max_command=2.0)  # an explicit limit wins
    assert explicit.update(1.5).status & int(inshape.Status.COMMAND_OUT_OF_RANGE) == 0


def test_recommend_names_keywords_not_options():
    for kw, value in [("vtol", 2.0), ("max_overtravel", -1.0)]:
        with pytest.raises(ValueError) as e:
            inshape.recommend(0.3, band=(0.2, 0.4), **{kw: value})
        assert str(e.value).startswith(kw + ": "), str(e.value)
        assert "--" not in str(e.value)


def test_design_spec_keys_are_the_grammars_and_old_files_load_with_a_warning():
    """One key name per concept: `n` (as si-zo:n=3, zvdn:n=1); "impulses"/"derivatives" still load."""
    new = inshape.design_spec({"modes": [{"frequency_hz": 1.0, "n": 1}], "n": 5})
    with pytest.warns(FutureWarning, match='"impulses" is the old name of "n"'):
        old = inshape.design_spec({"modes": [{"frequency_hz": 1.0, "n": 1}], "impulses": 5})
    assert len(old.shaper.times) == len(new.shaper.times)
    assert max(abs(a - b) for a, b in zip(old.shaper.times, new.shaper.times)) < 1e-9
    with pytest.raises(ValueError, match=r'^modes\[0\]\.derivatives: is the old name of "n"'):
        inshape.design_spec({"modes": [{"frequency_hz": 1.0, "n": 1, "derivatives": 1}]})


def test_library_warnings_name_keywords():
    """A library warning names its input by the library's field (`max_smoothing`); the module shows
    it as the keyword, never as a CLI option (Klipper recommend used to say --max-smoothing)."""
    import numpy as np
    f = np.linspace(1.0, 200.0, 400)
    psd = np.exp(-((f - 40.0) / 3.0) ** 2) + 1e-4
    r = inshape.recommend_psd(f, psd, max_smoothing=1e-6)
    assert any("max_smoothing" in w for w in r["warnings"]), r["warnings"]
    assert not any("--" in w for w in r["warnings"]), r["warnings"]
