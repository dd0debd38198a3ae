"""`inshape export --format st`: the Structured Text is checked against the IEC 61131-3 subset it uses
(st_check.py: grammar, declarations, strong typing) and then *run* (st_check translates the checked
block to Python, IEEE doubles) against the C++ filter through the C API, sample by sample; the
PLCopen XML must carry the same block."""

import os
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

import inshape_ctypes as ic
import st_check

lib = ic.load()


def cli_path():
    env = os.environ.get("INSHAPE_CLI")
    if env:
        return env
    lp = ic.library_path()
    if lp:
        cand = Path(lp).resolve().parent.parent / "bin" / "inshape"
        if cand.exists():
            return str(cand)
    return None


CLI = cli_path()
pytestmark = pytest.mark.skipif(lib is None or CLI is None, reason="inshape CLI / libinshape.so not found")

CASES = {
    "DualBalanced": (["--accel-shaper", "zv", "--decel-shaper", "zv-zo", "--frequency", "0.5", "--damping", "0.02"],
                     dict(accel="zv", decel="zv-zo", frequency=0.5, damping=0.02)),
    "DualPaper": (["--accel-shaper", "zvd", "--decel-shaper", "zv-zo", "--frequency", "0.4", "--policy", "paper"],
                  dict(accel="zvd", decel="zv-zo", frequency=0.4, policy="paper")),
    "SingleEi": (["--accel-shaper", "ei", "--frequency", "0.6"], dict(accel="ei", frequency=0.6)),
    "Estop": (["--accel-shaper", "zv", "--estop", "--frequency", "0.5"], dict(accel="zv", frequency=0.5, estop=True)),
    # Drive limits: clamped (status bits 1, 2 and the prediction estimate 128), and flagged only.
    "Clamped": (["--accel-shaper", "zv", "--decel-shaper", "zv-zo", "--frequency", "0.5", "--max-velocity", "0.7",
                 "--max-acceleration", "0.9", "--clamp"],
                dict(accel="zv", decel="zv-zo", frequency=0.5, max_velocity=0.7, max_acceleration=0.9, clamp=True)),
    "Flagged": (["--accel-shaper", "ei", "--frequency", "0.6", "--max-velocity", "0.5"],
                dict(accel="ei", frequency=0.6, max_velocity=0.5)),
}
TS = 0.02


def export(tmp_path, name, args, fmt="st"):
    r = subprocess.run([CLI, "export", "--format", fmt, "--name", name, "--sample-time", str(TS), "--output",
                        str(tmp_path)] + args, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return tmp_path


def operator_input(n, seed):
    rng = np.random.default_rng(seed)
    u, level = [], 0.0
    while len(u) < n:
        r = rng.uniform()
        hold = int(rng.integers(2, 150))
        jitter = False
        if r < 0.25:
            level, hold = 0.0, hold + 100
        elif r < 0.45:
            level = -level
        elif r < 0.7:
            level = round(rng.uniform(-1, 1), 2)
        else:
            jitter = True
        for _ in range(hold):
            u.append(level + (0.01 * rng.choice([-1, 1]) if jitter and rng.uniform() < 0.3 else 0.0))
    u = u[:n]
    u[n // 3] = float("nan")
    u[n // 2] = 1e13
    return u


@pytest.mark.parametrize("name", sorted(CASES))
def test_structured_text_checks_and_runs_like_the_cpp_filter(tmp_path, name):
    args, cfg = CASES[name]
    export(tmp_path, name, args)
    text = (tmp_path / f"{name}.st").read_text()
    block = st_check.Checker(text)
    assert block.name == name
    assert block.counts["for"] >= 3 and block.counts["if"] >= 5

    mode_f, z = cfg["frequency"], cfg.get("damping", 0.0)
    accel = ic.design(lib, cfg["accel"], mode_f, z)
    decel = ic.design(lib, cfg["decel"], mode_f, z) if "decel" in cfg else None
    ref = ic.Filter(lib, TS, mode_f, accel, decel, damping=z, estop=cfg.get("estop", False),
                    policy=cfg.get("policy", "balanced"), max_velocity=cfg.get("max_velocity"),
                    max_acceleration=cfg.get("max_acceleration"), clamp=cfg.get("clamp", False))
    flagged = 0
    fb = block.instance()
    worst = 0.0
    u = operator_input(3000, seed=len(name))
    for k, cmd in enumerate(u):
        fb.Command, fb.Reset = cmd, False
        fb.run()
        o = ref.update(cmd)
        assert fb.Status == o.status, f"sample {k}"
        flagged += (o.status & 0x83) != 0
        for got, want in ((fb.Velocity, o.velocity), (fb.Position, o.position), (fb.PredictedStop, o.predicted_stop)):
            worst = max(worst, abs(got - want) / max(1.0, abs(want)))
        assert worst <= 1e-12, f"{name}: sample {k} differs by {worst}"
    if "max_velocity" in cfg:
        assert flagged > 100, f"{name}: the drive limits were not exercised ({flagged} samples)"
    # Reset brings the block back to rest at 0.
    fb.Reset = True
    fb.run()
    fb.Reset, fb.Command = False, 0.0
    fb.run()
    assert (fb.Velocity, fb.Position, fb.PredictedStop) == (0.0, 0.0, 0.0)


def test_plcopen_xml_carries_the_same_block(tmp_path):
    export(tmp_path, "DualBalanced", CASES["DualBalanced"][0])
    st = (tmp_path / "DualBalanced.st").read_text()
    root = ET.parse(tmp_path / "DualBalanced.xml").getroot()
    ns = {"p": "http://www.plcopen.org/xml/tc6_0201"}
    pou = root.find("p:types/p:pous/p:pou", ns)
    assert pou.get("name") == "DualBalanced" and pou.get("pouType") == "functionBlock"
    block = st_check.Checker(st)
    iface = pou.find("p:interface", ns)
    declared = {}
    for section, kind in (("inputVars", "input"), ("outputVars", "output"), ("localVars", None)):
        for vs in iface.findall(f"p:{section}", ns):
            for v in vs.findall("p:variable", ns):
                declared[v.get("name")] = (kind or ("constant" if vs.get("constant") == "true" else "local"), v)
    assert set(declared) == set(block.vars)
    for name, (kind, v) in declared.items():
        assert kind == block.vars[name]["kind"], name
        init = block.vars[name]["init"]
        if isinstance(init, list):
            vals = [float(x.get("value")) for x in v.findall("p:initialValue/p:arrayValue/p:value/p:simpleValue", ns)]
            assert vals == [float(x) for x in init], name
    body = pou.find("p:body/p:ST", ns)[0].text
    assert body.strip() in st and "PredictedStop :=" in body


@pytest.mark.parametrize("mutation,error", [
    (("MAX_COMMAND : LREAL := ", "MAX_COMMAND : LREAL := 1 + "), "decimal point"),
    (("Pos := T;", "Pos := K;"), "LINT where LREAL"),            # strong typing
    (("Pos := T;", "TS := T;"), "assignment to constant"),
    (("Pos := T;", "Pos := T2;"), "not declared"),
    (("ABS(Cmd)", "SQRT(Cmd)"), "not a function"),
    (("DLevel := 0.0;", "DLevel := 0;"), "INT where LREAL"),
    (("END_IF;\n  Settled", "END_IF\n  Settled"), "expected ;"),
])
def test_checker_rejects_what_a_compiler_would(tmp_path, mutation, error):
    export(tmp_path, "DualBalanced", CASES["DualBalanced"][0])
    text = (tmp_path / "DualBalanced.st").read_text()
    old, new = mutation
    assert old in text
    with pytest.raises(st_check.STError, match=error):
        st_check.Checker(text.replace(old, new, 1))


@pytest.mark.parametrize("name", ["DualBalanced", "Estop"])
def test_structured_text_bench_passes_and_catches_a_wrong_value(tmp_path, name):
    export(tmp_path, name, CASES[name][0])
    block = st_check.Checker((tmp_path / f"{name}.st").read_text())
    bench_text = (tmp_path / f"{name}_test.st").read_text()
    bench = st_check.Checker(bench_text, blocks=[block])
    assert bench.pou == "PROGRAM" and bench.name == f"{name}_TEST"

    def run(checker):
        prog = checker.instance()
        cycles = 0
        while not prog.Done:
            prog.run()
            cycles += 1
            assert cycles < 100000
        return prog

    prog = run(bench)
    assert prog.Failures == 0 and prog.FirstFailure == -1
    assert prog.Check == len(bench.vars["CHECK_SAMPLE"]["init"])
    # One golden value off by 1e-6: the bench must say so.
    values = bench.vars["CHECK_POSITION"]["init"]
    i = len(values) // 2
    wrong = st_check.Checker(bench_text, blocks=[block])
    wrong.vars["CHECK_POSITION"]["init"][i] += 1e-6
    bad = run(wrong)
    assert bad.Failures == 1 and bad.FirstFailure == bench.vars["CHECK_SAMPLE"]["init"][i]
