"""Issue 23: the placement study from Python (the report's source), small and fast."""
import json

import pytest

from inshape import _inshape


def test_study_json_small():
    j = json.loads(_inshape.study_json(operators=3, models=["release"], shapers=["ZV", "ZV/ZV-ZO"], seed=4))
    assert j["format"] == "inshape-study" and j["runs"] == 6
    s = {x["shaper"]: x for x in j["summaries"]}
    assert set(s) == {"ZV", "ZV/ZV-ZO"}
    # A releasing operator: the ZO stop ends where the trolley was, ZV's carries on by V T/4.
    assert s["ZV/ZV-ZO"]["metrics"]["final_error_m"]["median"] < s["ZV"]["metrics"]["final_error_m"]["median"]
    again = json.loads(_inshape.study_json(operators=3, models=["release"], shapers=["ZV", "ZV/ZV-ZO"], seed=4))
    assert again["summaries"] == j["summaries"]  # a seed is a study


def test_study_json_bad_input():
    with pytest.raises(ValueError, match="unknown operator model 'sleepy'"):
        _inshape.study_json(operators=2, models=["sleepy"])
    with pytest.raises(ValueError, match="operators"):
        _inshape.study_json(operators=0)
