"""`inshape export --format st`: the Structured Text is checked against the IEC 61131-3 subset it uses
(st_check.py: grammar, declarations, strong typing) and then *run* (st_check translates the checked
block to Python, IEEE doubles) against the C++ filter through the C API, sample by sample; the
PLCopen XML must carry the same block."""

import math
import re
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
    "SingleEi": (["--accel-shaper", "ei", "--decel-shaper", "same", "--frequency", "0.6"], dict(accel="ei", frequency=0.6)),
    "Estop": (["--accel-shaper", "zv", "--estop", "--frequency", "0.5"], dict(accel="zv", frequency=0.5, estop=True)),
    # Drive limits: clamped (status bits 1, 2 and the prediction estimate 128), and flagged only.
    # Without --max-command the command limit is --max-velocity (commands beyond it held, 16#40).
    "Clamped": (["--accel-shaper", "zv", "--decel-shaper", "zv-zo", "--frequency", "0.5", "--max-velocity", "0.7",
                 "--max-acceleration", "0.9", "--clamp"],
                dict(accel="zv", decel="zv-zo", frequency=0.5, max_velocity=0.7, max_acceleration=0.9, clamp=True,
                     max_command=0.7)),
    # An explicit --max-command above the drive limit: commands up to 1 pass and the limit is flagged.
    "Flagged": (["--accel-shaper", "ei", "--decel-shaper", "same", "--frequency", "0.6", "--max-velocity", "0.5",
                 "--max-command", "2"],
                dict(accel="ei", frequency=0.6, max_velocity=0.5, max_command=2.0)),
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
                    max_acceleration=cfg.get("max_acceleration"), clamp=cfg.get("clamp", False),
                    max_command=cfg.get("max_command"))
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


@pytest.mark.parametrize("name", ["DualBalanced", "HoistDual"])
def test_plcopen_xml_carries_the_same_block(tmp_path, name):
    export(tmp_path, name, CASES[name][0] if name in CASES else HOIST[name][0])
    st = (tmp_path / f"{name}.st").read_text()
    root = ET.parse(tmp_path / f"{name}.xml").getroot()
    ns = {"p": "http://www.plcopen.org/xml/tc6_0201"}
    pou = root.find("p:types/p:pous/p:pou", ns)
    assert pou.get("name") == name and pou.get("pouType") == "functionBlock"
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
        elif init is not None and not isinstance(init, bool):
            assert float(v.find("p:initialValue/p:simpleValue", ns).get("value")) == float(init), name
    body = pou.find("p:body/p:ST", ns)[0].text
    assert body.strip() in st and "PredictedStop :=" in body


@pytest.mark.parametrize("mutation,error", [
    (("CFG_MAX_COMMAND : LREAL := ", "CFG_MAX_COMMAND : LREAL := 1 + "), "decimal point"),
    (("S_POSITION := STEP_T;", "S_POSITION := S_K;"), "LINT where LREAL"),            # strong typing
    (("S_POSITION := STEP_T;", "CFG_TS := STEP_T;"), "assignment to constant"),
    (("S_POSITION := STEP_T;", "S_POSITION := STEP_T2;"), "not declared"),
    (("ABS(STEP_COMMAND)", "TRUNC(STEP_COMMAND)"), "not a function"),
    (("S_DECEL_LEVEL := 0.0;", "S_DECEL_LEVEL := 0;"), "INT where LREAL"),
    (("END_IF;\n  S_BUSY :=", "END_IF\n  S_BUSY :="), "expected ;"),
    (("  Initialized : BOOL;", "  Left : LREAL;\n  Initialized : BOOL;"), "shadows the standard function LEFT"),
])
def test_checker_rejects_what_a_compiler_would(tmp_path, mutation, error):
    export(tmp_path, "DualBalanced", CASES["DualBalanced"][0])
    text = (tmp_path / "DualBalanced.st").read_text()
    old, new = mutation
    assert old in text
    with pytest.raises(st_check.STError, match=error):
        st_check.Checker(text.replace(old, new, 1))


@pytest.mark.parametrize("name", ["DualBalanced", "Estop", "HoistEstop"])
def test_structured_text_bench_passes_and_catches_a_wrong_value(tmp_path, name):
    export(tmp_path, name, CASES[name][0] if name in CASES else HOIST[name][0])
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


# ---- the TcUnit test suite (--st-test tcunit): the same vectors, TcUnit's asserts -------------------
@pytest.mark.parametrize("name", ["DualBalanced", "HoistDual"])
def test_tcunit_bench_carries_the_portable_vectors_and_fails_on_a_wrong_value(tmp_path, name):
    args = CASES[name][0] if name in CASES else HOIST[name][0]
    portable_dir, tc_dir = tmp_path / "portable", tmp_path / "tcunit"
    export(portable_dir, name, args)
    export(tc_dir, name, args + ["--st-test", "tcunit"])
    assert not (tc_dir / f"{name}_test.st").exists()
    assert (tc_dir / f"{name}.st").read_text() == (portable_dir / f"{name}.st").read_text()
    block = st_check.Checker((tc_dir / f"{name}.st").read_text())
    portable = st_check.Checker((portable_dir / f"{name}_test.st").read_text(), blocks=[block])
    tc_text = (tc_dir / f"FB_{name}_Test.st").read_text()
    # Not the portable subset: the plain checker refuses it, TcUnit mode accepts it.
    with pytest.raises(st_check.STError, match="EXTENDS"):
        st_check.Checker(tc_text, blocks=[block])
    tc = st_check.Checker(tc_text, blocks=[block], tcunit=True)
    assert tc.pou == "FUNCTION_BLOCK" and tc.name == f"FB_{name}_Test" and tc.extends == "TcUnit.FB_TestSuite"
    # The same trace and golden numbers, parsed from both files (every constant array, retunes included).
    consts = {n for n, v in portable.vars.items() if v["kind"] == "constant"}
    assert consts == {n for n, v in tc.vars.items() if v["kind"] == "constant"}
    assert {"SEG_LEVEL", "CHECK_SAMPLE", "CHECK_VELOCITY", "CHECK_POSITION", "CHECK_STOP"} <= consts
    if name in HOIST:
        assert {"RETUNE_SAMPLE", "RETUNE_VALUE"} <= consts
    for n in consts:
        assert tc.vars[n]["init"] == portable.vars[n]["init"], n  # exact: the same printed doubles
    checks = len(tc.vars["CHECK_SAMPLE"]["init"])

    def run(checker):
        fb = checker.instance()
        cycles = 0
        while not fb._tcunit["finished"]:
            fb.run()
            cycles += 1
            assert cycles < 100000
        for _ in range(3):  # TcUnit keeps calling a finished suite: nothing more may be asserted
            fb.run()
        return fb, cycles

    fb, cycles = run(tc)
    assert cycles == sum(tc.vars["SEG_SAMPLES"]["init"])
    assert fb._tcunit["finished"] == 1 and set(fb._tcunit["tests"]) == {f"{name}_MatchesInshape"}
    assert fb._tcunit["asserts"] == [("AssertEquals_DINT", fb._tcunit["asserts"][0][1], checks, checks, True)]
    # One golden value off by 1e-6: the three LREAL asserts at that checkpoint (only the position fails),
    # then the count assert fails with the failing checkpoint's index; the suite finishes there.
    i = checks // 2
    wrong = st_check.Checker(tc_text, blocks=[block], tcunit=True)
    wrong.vars["CHECK_POSITION"]["init"][i] += 1e-6
    bad, bad_cycles = run(wrong)
    kinds = [(a[0], a[4]) for a in bad._tcunit["asserts"]]
    assert kinds == [("AssertEquals_LREAL", True), ("AssertEquals_LREAL", False), ("AssertEquals_LREAL", True),
                     ("AssertEquals_DINT", False)]
    assert bad._tcunit["asserts"][1][2] == wrong.vars["CHECK_POSITION"]["init"][i]
    assert bad._tcunit["asserts"][3][2:4] == (checks, i)
    assert bad.FirstFailure == tc.vars["CHECK_SAMPLE"]["init"][i] and bad_cycles == bad.FirstFailure + 1


# ---- hoisting: the block retunes when its CableLength / Frequency input changes ----------------------
G = 9.80665  # kStandardGravity
HOIST = {
    # name: (export args, config, range kind, (lo, hi), initial value)
    "HoistDual": (["--accel-shaper", "zv", "--decel-shaper", "zv-zo", "--cable-length", "4", "--cable-length-range", "2:8"],
                  dict(accel="zv", decel="zv-zo"), "length", (2.0, 8.0), 4.0),
    "HoistPaper": (["--accel-shaper", "zvd", "--decel-shaper", "zv-zo", "--frequency", "0.4", "--frequency-range", "0.25:0.6",
                    "--policy", "paper"], dict(accel="zvd", decel="zv-zo", policy="paper"), "frequency", (0.25, 0.6), 0.4),
    "HoistEstop": (["--accel-shaper", "zv", "--estop", "--frequency", "0.5", "--frequency-range", "0.3:0.8"],
                   dict(accel="zv", estop=True), "frequency", (0.3, 0.8), 0.5),
    "HoistClamped": (["--accel-shaper", "ei", "--decel-shaper", "same", "--cable-length", "5", "--cable-length-range", "3:10", "--damping", "0.03",
                      "--max-velocity", "0.7", "--max-acceleration", "0.9", "--clamp"],
                     dict(accel="ei", damping=0.03, max_velocity=0.7, max_acceleration=0.9, clamp=True, max_command=0.7),
                     "length",
                     (3.0, 10.0), 5.0),
}


def hoist_frequency(kind, value):
    return math.sqrt(G / value) / (2.0 * math.pi) if kind == "length" else value


def hoist_grid(kind, lo, hi):
    """The export's retune grid (inshape's hoist_grid): geometric from lo to hi, neighbours within 1 % in
    frequency (2.01 % in cable length), the same doubles."""
    ratio = 1.01 * 1.01 if kind == "length" else 1.01
    n = math.ceil(math.log(hi / lo) / math.log(ratio)) + 1 if hi > lo else 1
    return [hi if i + 1 == n else lo * (hi / lo) ** (i / (n - 1)) for i in range(n)]


def hoist_grid_point(grid, value):
    """The grid point a retune to `value` takes: the nearest in ratio (inshape's hoist_grid_index)."""
    lo, hi = 0, len(grid) - 1
    for _ in range(32):
        if lo < hi:
            mid = (lo + hi) // 2
            if value < math.sqrt(grid[mid] * grid[mid + 1]):
                hi = mid
            else:
                lo = mid + 1
    return grid[lo]


def retune_schedule(n, lo, hi, seed):
    """Sample -> new input value: every 40-400 samples (so also while moving and reversing), a fifth
    within 2-20 samples of the last (held while that switch is in flight), some out of range or NaN
    (rejected), the rest uniform in the range."""
    rng = np.random.default_rng(seed)
    out, k = {}, int(rng.integers(5, 50))
    while k < n:
        r = rng.uniform()
        out[k] = float("nan") if r < 0.03 else (hi * 1.5 if r < 0.06 else (lo * 0.5 if r < 0.08 else rng.uniform(lo, hi)))
        k += int(rng.integers(40, 400)) if rng.uniform() > 0.2 else int(rng.integers(2, 20))  # some during a switch
    keys = sorted(out)
    out[keys[2]], out[keys[4]] = float("nan"), hi * 1.5  # at least one of each rejected kind
    return out


class HoistReference:
    """The C++ OperatorFilter (C API) as the hoisting block: created with the capacity of the range's
    slowest mode (hoisting_config), retuned with the export's shapers time-scaled to the new mode
    (hoisting_prepare) whenever the input value changes and lies in the range."""

    def __init__(self, name, n):
        args, cfg, kind, (lo, hi), v0 = HOIST[name]
        self.kind, self.lo, self.hi = kind, lo, hi
        z = cfg.get("damping", 0.0)
        self.f0 = hoist_frequency(kind, v0)
        self.accel = ic.design(lib, cfg["accel"], self.f0, z)
        self.decel = ic.design(lib, cfg["decel"], self.f0, z) if "decel" in cfg else None
        f_lo = hoist_frequency(kind, hi) if kind == "length" else lo
        longest = max(self.accel[1][-1], self.decel[1][-1] if self.decel else 0.0)
        self.filter = ic.Filter(lib, TS, self.f0, self.accel, self.decel, damping=z, estop=cfg.get("estop", False),
                                policy=cfg.get("policy", "balanced"), max_velocity=cfg.get("max_velocity"),
                                max_acceleration=cfg.get("max_acceleration"), clamp=cfg.get("clamp", False),
                                max_shaper_duration=longest * (self.f0 / f_lo), max_command=cfg.get("max_command"))
        self.requested, self.rejected, self.retunes, self.accepted = v0, False, 0, v0
        self.grid = hoist_grid(kind, lo, hi)

    def set(self, value):
        if value == self.requested:
            return
        self.requested = value
        if not (self.lo <= value <= self.hi):
            self.rejected = True
            return
        value = hoist_grid_point(self.grid, value)  # the export retunes to its nearest grid point
        f = hoist_frequency(self.kind, value)
        factor = self.f0 / f
        scaled = [(a, [t * factor for t in ts]) if a else None for a, ts in (self.accel, self.decel or (None, None))]
        self.filter.retune(scaled[0], scaled[1], f)
        self.rejected, self.retunes, self.accepted = False, self.retunes + 1, value


def c_hoist_driver(tmp_path, name, cmds, schedule):
    """The generated C of the same configuration, compiled and run on the same trace (set_* before step)."""
    setter = "_set_cable_length" if HOIST[name][2] == "length" else "_set_frequency"
    (tmp_path / "drive.c").write_text(f"""#include <stdio.h>
#include "{name}.h"
static {name}_state s;
int main(void) {{
  double u, v; int r;
  {name}_init(&s);
  while (scanf("%lf %d %lf", &u, &r, &v) == 3) {{
    double y;
    if (r) (void){name}{setter}(&s, v);
    y = {name}_step(&s, u);
    printf("%.17g %.17g %.17g %u\\n", y, {name}_position(&s), {name}_predicted_stop(&s), {name}_status(&s));
  }}
  return 0;
}}
""")
    exe = tmp_path / "drive"
    subprocess.run(["cc", "-std=c99", "-O2", "-o", str(exe), str(tmp_path / f"{name}.c"), str(tmp_path / "drive.c"), "-lm"],
                   check=True)
    lines = "".join(f"{u!r} {1 if k in schedule else 0} {schedule.get(k, 0.0)!r}\n" for k, u in enumerate(cmds))
    out = subprocess.run([str(exe)], input=lines.replace("nan", "NAN"), capture_output=True, text=True, check=True).stdout
    return [tuple(float(x) for x in line.split()) for line in out.splitlines()]


@pytest.mark.parametrize("name", sorted(HOIST))
def test_hoisting_structured_text_runs_like_the_cpp_filter_and_the_c(tmp_path, name):
    args, cfg, kind, (lo, hi), v0 = HOIST[name]
    export(tmp_path, name, args)
    export(tmp_path, name, args, fmt="c")
    block = st_check.Checker((tmp_path / f"{name}.st").read_text())
    in_name = "CableLength" if kind == "length" else "Frequency"
    assert block.vars[in_name]["kind"] == "input" and block.vars[in_name]["init"] == v0
    n = 20000 if name == "HoistDual" else 3000  # the long trace on one case, CI seconds on the others
    cmds = operator_input(n, seed=7 + len(name))
    schedule = retune_schedule(n, lo, hi, seed=len(name))
    ref = HoistReference(name, n)
    c_out = c_hoist_driver(tmp_path, name, cmds, schedule)
    fb = block.instance()
    worst = worst_c = 0.0
    seen = {"pending": 0, "rejected": 0, "moving_retunes": 0}
    value = v0
    for k, cmd in enumerate(cmds):
        if k in schedule:
            value = schedule[k]
            ref.set(value)
            seen["moving_retunes"] += fb.Velocity != 0.0
        fb.Command, fb.Reset = cmd, False
        setattr(fb, in_name, value)
        fb.run()
        o = ref.filter.update(cmd)
        want_status = o.status | (0x10 if ref.rejected else 0)
        assert fb.Status == want_status, f"{name}: sample {k}: status {fb.Status:#x}, C++ {want_status:#x}"
        seen["pending"] += (o.status & 0x8) != 0
        seen["rejected"] += ref.rejected
        for got, want in ((fb.Velocity, o.velocity), (fb.Position, o.position), (fb.PredictedStop, o.predicted_stop)):
            worst = max(worst, abs(got - want) / max(1.0, abs(want)))
        for got, want in zip((fb.Velocity, fb.Position, fb.PredictedStop), c_out[k][:3]):
            worst_c = max(worst_c, abs(got - want) / max(1.0, abs(want)))
        assert int(c_out[k][3]) == o.status, f"{name}: sample {k}: the C's status"
        assert worst <= 1e-12 and worst_c <= 1e-12, f"{name}: sample {k} differs by {worst} (C++), {worst_c} (C)"
    # The trace exercised what it claims: retunes accepted while moving, held ones, rejected ones.
    assert ref.retunes >= n // 400 and seen["moving_retunes"] >= n // 1000, (ref.retunes, seen)
    # (E-stop: every fall drops the acceleration in flight, which ends its retune switch at once, so a
    # retune is rarely held; the other hoisting blocks cover the held path.)
    assert (seen["pending"] > 0 or name == "HoistEstop") and seen["rejected"] > 0, seen
    assert fb.TunedFrequency == hoist_frequency(kind, ref.accepted)
    # Reset: back to rest at 0 and to the export's tuning; the next cycle retunes to the input.
    fb.Reset = True
    fb.run()
    assert fb.TunedFrequency == hoist_frequency(kind, v0) and fb.Status == 0
    fb.Reset, fb.Command = False, 0.0
    fb.run()
    assert (fb.Velocity, fb.Position, fb.PredictedStop) == (0.0, 0.0, 0.0)


def test_hoisting_block_does_not_depend_on_how_the_runtime_rounds(tmp_path, monkeypatch):
    """LREAL_TO_DINT rounds to nearest in IEC 61131-3; some runtimes truncate. The block converts no
    real to an integer (a retune is a table lookup): the bench passes with both."""
    name = "HoistDual"
    export(tmp_path, name, HOIST[name][0])
    for mode in ("round", "trunc"):
        monkeypatch.setattr(st_check, "REAL_TO_INT_MODE", mode)
        block = st_check.Checker((tmp_path / f"{name}.st").read_text())
        bench = st_check.Checker((tmp_path / f"{name}_test.st").read_text(), blocks=[block])
        prog = bench.instance()
        while not prog.Done:
            prog.run()
        assert prog.Failures == 0 and prog.R == len(bench.vars["RETUNE_SAMPLE"]["init"]), mode


@pytest.mark.parametrize("mutation", [
    ("SHAPED_V := S_ACCEL_U_AT_SWITCH;", "SHAPED_V := S_ACCEL_LEVEL;"),  # the retiring shaper sees the live history
    ("IF CableLength < GRID_EDGE[SHELL_MID] THEN", "IF CableLength < GRID_VALUE[SHELL_MID] THEN"),  # not the nearest point
])
def test_hoisting_bench_catches_a_wrong_retune(tmp_path, mutation):
    name = "HoistDual"
    export(tmp_path, name, HOIST[name][0])
    text = (tmp_path / f"{name}.st").read_text()
    assert mutation[0] in text
    block = st_check.Checker(text.replace(mutation[0], mutation[1]))  # every expansion of the line
    bench = st_check.Checker((tmp_path / f"{name}_test.st").read_text(), blocks=[block])
    prog = bench.instance()
    while not prog.Done:
        prog.run()
    first_retune = bench.vars["RETUNE_SAMPLE"]["init"][0]
    # Caught, and not before the first retune: the retune takes effect in the step of its sample.
    assert prog.Failures > 0 and prog.FirstFailure >= first_retune


# ---- what MatIEC (the compiler of Beremiz and OpenPLC) gets wrong: the checker refuses it ------------
# scripts/plc-check (`make plc-check`, MatIEC built outside the repository) compiles every block
# with the real compiler and compares it with the exported C; these tests keep the constructs out
# without it.
@pytest.mark.parametrize("mutation,error", [
    # MatIEC reads real literals with strtof: beyond single precision's range it rejects the block.
    (("CFG_MAX_COMMAND : LREAL := 1000000000000.0", "CFG_MAX_COMMAND : LREAL := 1.7976931348623157E308"),
     "outside single precision"),
    (("IF ((STEP_COMMAND <> STEP_COMMAND) OR ((STEP_COMMAND - STEP_COMMAND) <> 0.0)) THEN",
      "IF ABS(STEP_COMMAND) > 1.7976931348623157E308 THEN"), "outside single precision"),  # the old NaN/inf guard
    (("CFG_DIP_RETURN_FRACTION : LREAL := 0.25", "CFG_DIP_RETURN_FRACTION : LREAL := 1.0E-40"), "outside single precision"),
    # MatIEC runs FOR J := a TO a zero times.
    (("FOR GUARD_PASS := 0 TO 2 DO", "FOR GUARD_PASS := 0 TO 0 DO"), "single iteration"),
    (("FOR RESET_J := 0 TO CFG_BLOCKS DO", "FOR RESET_J := CFG_BLOCKS TO CFG_BLOCKS DO"), "single iteration"),
    # MatIEC evaluates the end before every pass: the body may not change it.
    (("FOR RESET_N := 0 TO CFG_RING_MASK + 1 DO", "FOR RESET_N := 0 TO S_K DO S_K := S_K + 1;"), "assigns S_K"),
])
def test_checker_rejects_what_matiec_rejects_or_miscomputes(tmp_path, mutation, error):
    export(tmp_path, "DualBalanced", CASES["DualBalanced"][0])
    text = (tmp_path / "DualBalanced.st").read_text()
    old, new = mutation
    assert old in text
    st_check.Checker(text)
    with pytest.raises(st_check.STError, match=error):
        st_check.Checker(text.replace(old, new, 1))


def test_for_modes_run_as_iec_61131_and_as_matiec(monkeypatch):
    """FOR J := 0 TO N: N + 1 passes in IEC 61131-3, also for N = 0; MatIEC's while loop (J := 0;
    while (J < N) ...) runs none for N = 0 (checked with MatIEC's iec2c of 2024-10-16, 6bb2c33)."""
    text = """FUNCTION_BLOCK Loops
VAR_INPUT
  N : DINT;
END_VAR
VAR_OUTPUT
  Passes : DINT;
END_VAR
VAR
  J : DINT;
END_VAR
Passes := 0;
FOR J := 0 TO N DO
  Passes := Passes + 1;
END_FOR;
END_FUNCTION_BLOCK
"""
    for mode, want in (("iec", {0: 1, 1: 2, 5: 6, -1: 0}), ("matiec", {0: 0, 1: 2, 5: 6, -1: 0})):
        monkeypatch.setattr(st_check, "FOR_MODE", mode)
        fb = st_check.Checker(text).instance()
        for n, passes in want.items():
            fb.N = n
            fb.run()
            assert fb.Passes == passes, (mode, n)


@pytest.mark.parametrize("name", sorted(CASES) + sorted(HOIST))
def test_blocks_do_not_depend_on_how_the_compiler_runs_for_loops(tmp_path, monkeypatch, name):
    """Every block runs value for value the same with IEC's FOR and with MatIEC's (which skips a
    loop whose bounds are equal): the generated loops never depend on a single iteration."""
    args = CASES[name][0] if name in CASES else HOIST[name][0]
    export(tmp_path, name, args)
    text = (tmp_path / f"{name}.st").read_text()
    n = 1000  # (CI seconds; scripts/plc-check runs 30 000 samples through MatIEC itself)
    cmds = operator_input(n, seed=3 + len(name))
    schedule = {}
    if name in HOIST:  # a new value every 20-120 samples, some rejected (NaN, out of range)
        lo, hi = HOIST[name][3]
        rng = np.random.default_rng(len(name))
        k = 10
        while k < n:
            r = rng.uniform()
            schedule[k] = float("nan") if r < 0.1 else (hi * 1.5 if r < 0.2 else rng.uniform(lo, hi))
            k += int(rng.integers(20, 120))
    in_name = ("CableLength" if HOIST[name][2] == "length" else "Frequency") if name in HOIST else None
    runs = {}
    block = st_check.Checker(text)
    for mode in ("iec", "matiec"):  # (the translation reads FOR_MODE as it runs)
        monkeypatch.setattr(st_check, "FOR_MODE", mode)
        fb = block.instance()
        out = []
        for k, cmd in enumerate(cmds):
            if k in schedule:
                setattr(fb, in_name, schedule[k])
            fb.Command, fb.Reset = cmd, False
            fb.run()
            out.append((fb.Velocity, fb.Position, fb.PredictedStop, fb.Status))
        runs[mode] = out
    assert runs["iec"] == runs["matiec"]
    assert any(o[0] != 0.0 for o in runs["iec"])


@pytest.mark.parametrize("value,option", [("1e50", "--max-command"), ("1e-40", "--max-velocity")])
def test_structured_text_export_refuses_a_literal_beyond_single_precision(tmp_path, value, option):
    r = subprocess.run([CLI, "export", "--format", "st", "--accel-shaper", "zv", "--frequency", "0.5",
                        "--sample-time", "0.01", option, value, "--output", str(tmp_path / "out")],
                       capture_output=True, text=True)
    assert r.returncode == 2, r.stderr
    assert f"{option}: must be 0 or a magnitude in [1.17549e-38, 3.40282e+38]" in r.stderr and "MatIEC" in r.stderr
    assert not (tmp_path / "out").exists() or not any((tmp_path / "out").iterdir())
    # The C export writes doubles: the same configuration exports (a huge --max-command only).
    if option == "--max-command":
        export(tmp_path / "c", "Big", ["--accel-shaper", "zv", "--frequency", "0.5", option, value], fmt="c")


# ---- the command limit defaults to the drive's max speed (issue 22) --------------------------------
def c_driver(tmp_path, name, cmds):
    """The exported C of `name`, compiled and run on cmds: (velocity, position, stop, status) per sample."""
    (tmp_path / "drive_plain.c").write_text(f"""#include <stdio.h>
#include "{name}.h"
static {name}_state s;
int main(void) {{
  double u;
  {name}_init(&s);
  while (scanf("%lf", &u) == 1) {{
    double y = {name}_step(&s, u);
    printf("%.17g %.17g %.17g %u\\n", y, {name}_position(&s), {name}_predicted_stop(&s), {name}_status(&s));
  }}
  return 0;
}}
""")
    exe = tmp_path / "drive_plain"
    subprocess.run(["cc", "-std=c99", "-O2", "-o", str(exe), str(tmp_path / f"{name}.c"), str(tmp_path / "drive_plain.c"),
                    "-lm"], check=True)
    lines = "".join(f"{u!r}\n" for u in cmds).replace("nan", "NAN")
    out = subprocess.run([str(exe)], input=lines, capture_output=True, text=True, check=True).stdout
    return [tuple(float(x) for x in line.split()) for line in out.splitlines()]


def test_command_limit_defaults_to_max_velocity_in_st_c_and_shape(tmp_path):
    """--max-velocity 0.6 without --max-command: the command limit is 0.6 in the ST block, the C and
    `shape` (the C++ filter): a command beyond it is held and flagged 16#40, value for value alike."""
    name, vmax = "Limited", 0.6
    args = ["--accel-shaper", "zv", "--decel-shaper", "zv-zo", "--frequency", "0.5", "--max-velocity", str(vmax)]
    export(tmp_path, name, args)
    export(tmp_path, name, args, fmt="c")
    text = (tmp_path / f"{name}.st").read_text()
    assert "  CFG_MAX_COMMAND : LREAL := 0.59999999999999998;" in text
    assert "|command| > 0.6: the previous command was held" in (tmp_path / f"{name}.h").read_text()
    n = 2500
    cmds = [c for c in operator_input(n, seed=11) if math.isfinite(c) and abs(c) < 2]  # shape takes finite values
    assert sum(abs(c) > vmax for c in cmds) > 200
    fb = st_check.Checker(text).instance()
    c_out = c_driver(tmp_path, name, cmds)
    ref = ic.Filter(lib, TS, 0.5, ic.design(lib, "zv", 0.5, 0.0), ic.design(lib, "zv-zo", 0.5, 0.0),
                    max_velocity=vmax, max_command=vmax)
    csv = tmp_path / "cmd.csv"
    csv.write_text("t,v\n" + "".join(f"{k * TS!r},{c!r}\n" for k, c in enumerate(cmds)))
    r = subprocess.run([CLI, "shape", "--input", str(csv), "--output", str(tmp_path / "shaped.csv"), "--position",
                        "--input-kind", "samples", "--sample-time", str(TS)] + args, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    shaped = [tuple(float(x) for x in line.split(",")) for line in (tmp_path / "shaped.csv").read_text().splitlines()[1:]]
    held = 0
    for k, cmd in enumerate(cmds):
        fb.Command, fb.Reset = cmd, False
        fb.run()
        o = ref.update(cmd)
        st = (fb.Velocity, fb.Position, fb.PredictedStop, fb.Status)
        assert st == c_out[k] == (o.velocity, o.position, o.predicted_stop, o.status), f"sample {k}"
        assert (fb.Velocity, fb.Position) == shaped[k][1:], f"sample {k}: shape"
        assert bool(fb.Status & 0x40) == (abs(cmd) > vmax), f"sample {k}: command {cmd}"
        held += abs(cmd) > vmax
    assert held > 200
    # An explicit --max-command is the limit; without --max-velocity the default stays 1e12.
    export(tmp_path / "explicit", name, args + ["--max-command", "5"])
    assert "  CFG_MAX_COMMAND : LREAL := 5.0;" in (tmp_path / "explicit" / f"{name}.st").read_text()
    export(tmp_path / "none", name, args[:6])
    assert "  CFG_MAX_COMMAND : LREAL := 1000000000000.0;" in (tmp_path / "none" / f"{name}.st").read_text()


def naive_loops(text):
    """The translator's guarded loops `FOR J := 0 TO N DO IF J < N THEN` rewritten to the plain
    `FOR J := 0 TO N - 1 DO` (the same passes in IEC 61131-3, none in MatIEC when N = 1)."""
    loop = re.compile(r"FOR (\w+) := 0 TO ([\w ()+\-]+?) DO\n(\s*)IF \1 < \2 THEN")
    return loop.subn(lambda m: f"FOR {m.group(1)} := 0 TO {m.group(2)} - 1 DO\n{m.group(3)}IF {m.group(1)} < {m.group(2)} THEN",
                     text)


def test_for_mode_catches_a_loop_that_matiec_runs_differently(tmp_path, monkeypatch):
    """Negative control of the test above: the E-stop block with plain loops (its unshaped
    deceleration has one tap, so `0 TO TAPS - 1` is `0 TO 0`) is right in IEC mode and wrong in
    MatIEC's. (scripts/plc-check PLC_NAIVE_LOOPS=1 shows the same with MatIEC itself, and MatIEC's
    outputs equal this translation's in "matiec" mode bit for bit.)"""
    export(tmp_path, "Estop", CASES["Estop"][0])
    original = (tmp_path / "Estop.st").read_text()
    text, n = naive_loops(original)
    assert n > 20
    cmds = operator_input(1000, seed=5)
    runs = {}
    for mode, block in (("iec", st_check.Checker(text)), ("matiec", st_check.Checker(text)),
                        ("original", st_check.Checker(original))):
        monkeypatch.setattr(st_check, "FOR_MODE", "matiec" if mode == "matiec" else "iec")
        fb = block.instance()
        runs[mode] = []
        for cmd in cmds:
            fb.Command, fb.Reset = cmd, False
            fb.run()
            runs[mode].append((fb.Velocity, fb.Position))
    assert runs["iec"] == runs["original"]
    worst = max(abs(a[0] - b[0]) for a, b in zip(runs["iec"], runs["matiec"]))
    assert worst > 0.1, worst
