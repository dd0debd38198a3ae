"""The crane page's experiment mode (issue 23, part 3) in headless Chromium: scripted key presses run a
short experiment (2 practice trials + one trial per shaper), the JSON the page offers for download is
checked against the file format, and its metrics are recomputed three ways: by `inshape study
--human` (C++, from the file), in Python from the positions the page simulated, and from the recorded
command alone (the native `inshape shape` filter and a Python integration of the nonlinear pendulum). A phone
runs a trial by touch alone. The file of the run is left in the build tree (EXPERIMENT_FIXTURE) for the
C++ side's cross-check."""
import json
import math
import os
import re
import subprocess
import time
from pathlib import Path
from urllib.parse import urlencode

import pytest
from selenium.webdriver.common.action_chains import ActionChains
from selenium.common.exceptions import TimeoutException
from selenium.webdriver.common.by import By
from selenium.webdriver.support.ui import WebDriverWait
from selenium.webdriver.common.keys import Keys

from conftest import (PHONE, app_state, center_of, console_errors, emulate, horizontal_overflow, open_page,
                      screenshot_path, touches)

GRAVITY = 9.80665
CABLE, VMAX, RAMP = 5.0, 0.35, 0.5
TS = 0.001
TAIL = 10000                     # 10 s of zero command after each trial, at Ts
SHAPERS = {"unshaped": ("none", "same"), "ZV": ("zv", "zv"), "EI": ("ei", "ei"), "ZV/ZV-ZO": ("zv", "zv-zo"),
           "EI/SI-ZO": ("ei", "si-zo:insensitivity=0.4")}
METRICS = ["time_to_place_s", "overshoot_trolley_m", "overshoot_payload_m", "corrections", "residual_sway_m",
           "distance_driven_m", "final_error_m"]
SETTINGS = {"practice": 2, "trials": 5, "limit": 15, "hold": 1, "dmin": 1, "dmax": 1.5}
# Anything that names a shaper or the shaping: the person must not see it.
REVEALING = re.compile(r"\b(ZV|EI|ZO|SI-ZO|unshaped|shaper|shaped|shaping|ghost|overtravel)\b", re.I)


def exp_url(server, **extra):
    q = {"experiment": 1, "clock": "manual", "cable": CABLE, "vmax": VMAX, "ramp": RAMP, **SETTINGS, **extra}
    return f"{server}/crane.html?" + urlencode(q)


def advance(driver, seconds):
    driver.execute_script(f"window.inshapeApp.advance({seconds})")
    return app_state(driver)


def exp_state(driver):
    return app_state(driver)["experiment"]


def start(driver, person):
    box = driver.find_element(By.ID, "exp-person")
    box.clear()
    box.send_keys(person)
    if not driver.find_element(By.ID, "exp-consent").is_selected():
        driver.find_element(By.ID, "exp-consent").click()
    driver.find_element(By.ID, "exp-start").click()
    e = exp_state(driver)
    assert e["phase"] == "trial", driver.find_element(By.ID, "exp-msg").text
    return e


def visible_text(driver):
    return driver.find_element(By.TAG_NAME, "body").text


# Simulated time runs in the page until a condition on inshapeApp.state() holds (or the trial ends):
# one WebDriver round trip instead of one per step (the machine is shared; each costs ~0.1 s).
ADVANCE_UNTIL = """
const cond = new Function('s', 'return ' + arguments[0]), max = arguments[1], step = arguments[2];
let s = window.inshapeApp.state();
for (let t = 0; t < max - 1e-9 && s.experiment.phase === 'trial' && !cond(s); t += step) {
  window.inshapeApp.advance(step);
  s = window.inshapeApp.state();
}
return s;"""


def advance_until(driver, cond, max_s, step=0.02):
    return driver.execute_script(ADVANCE_UNTIL, cond, max_s, step)


def drive(driver, key, cond, max_s=30):
    """Hold `key` (a real key press) until cond (JS, on the state `s`) holds, then let go."""
    ActionChains(driver).key_down(key).perform()
    s = advance_until(driver, cond, max_s)
    ActionChains(driver).key_up(key).perform()
    return s


def run_trial(driver, kind):
    """One scripted trial. "release": hold toward the target and let go when the page's predicted
    stop (a test hook, not shown to the person) reaches it, then wait for the trial to end by itself;
    "taps": stop 0.25 m short, wait, tap twice toward it, press Enter (done); "back": run 0.2 m past,
    wait, tap back once, wait for the end (placed or the time limit)."""
    e = exp_state(driver)["current"]
    target, sgn = e["target_m"], (1 if e["target_m"] > e["start_m"] else -1)
    fwd, back = (Keys.ARROW_RIGHT, Keys.ARROW_LEFT) if sgn > 0 else (Keys.ARROW_LEFT, Keys.ARROW_RIGHT)
    assert app_state(driver)["crane"]["trolley_x"] == e["start_m"]
    aim = {"release": 0.0, "taps": -0.25, "back": 0.2}[kind]
    s = drive(driver, fwd, f"{sgn} * (s.crane.predicted_stop - {target}) >= {aim}")
    assert s["experiment"]["current"]["recording"], s["keys"]
    if kind == "taps":
        advance(driver, 4)
        for _ in range(2):
            drive(driver, fwd, f"s.crane.t >= {app_state(driver)['crane']['t'] + 0.3}")
            advance(driver, 1.5)
        assert exp_state(driver)["phase"] == "trial"   # within the time limit
        ActionChains(driver).send_keys(Keys.ENTER).perform()
    elif kind == "back":
        advance(driver, 6)
        drive(driver, back, f"s.crane.t >= {app_state(driver)['crane']['t'] + 0.5}")
    e = advance_until(driver, "false", 30, 0.5)["experiment"]
    assert e["phase"] in ("between", "finished"), e["current"]
    return e["done"][-1]


def shape_native(cli, tmp_path, command, accel, decel, policy):
    """The recorded command and the 10 s tail through the native filter (`inshape shape`)."""
    src = tmp_path / "command.csv"
    src.write_text("t,v\n" + "".join(f"{k * TS!r},{v!r}\n" for k, v in enumerate(list(command) + [0.0] * TAIL)))
    out = subprocess.run([cli, "shape", "--input", str(src), "--output", "-", "--input-kind", "samples",
                          "--sample-time", str(TS), "--cable-length", str(CABLE), "--damping", "0",
                          "--accel-shaper", "unshaped" if accel == "none" else accel,
                          "--decel-shaper", "unshaped" if decel == "none" else decel, "--policy", policy],
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    rows = out.stdout.strip().splitlines()
    assert rows[0].split(",")[:2] == ["t", "v"]
    return [float(r.split(",")[1]) for r in rows[1:]]


def pendulum(velocity, start, L=CABLE, zeta=0.0, g=GRAVITY):
    """The nonlinear crane (a velocity-driven trolley, the full pendulum L th'' + g sin th = -a cos th
    - 2 zeta w L th'), written here again: the velocity held over each Ts, a change between samples an
    impulse dth' = -dv cos(th) / L, classic RK4 over the sample. Returns trolley and payload positions
    after each sample."""
    th = om = v_prev = 0.0
    x = start
    w2 = 2 * zeta * math.sqrt(g / L)
    f = lambda a, b: -g * math.sin(a) / L - w2 * b  # noqa: E731
    xs, ps = [], []
    h = TS
    for v in velocity:
        om -= (v - v_prev) * math.cos(th) / L
        k1a, k1b = om, f(th, om)
        k2a, k2b = om + h / 2 * k1b, f(th + h / 2 * k1a, om + h / 2 * k1b)
        k3a, k3b = om + h / 2 * k2b, f(th + h / 2 * k2a, om + h / 2 * k2b)
        k4a, k4b = om + h * k3b, f(th + h * k3a, om + h * k3b)
        th += h / 6 * (k1a + 2 * k2a + 2 * k3a + k4a)
        om += h / 6 * (k1b + 2 * k2b + 2 * k3b + k4b)
        x += v * h
        v_prev = v
        xs.append(x)
        ps.append(x + L * math.sin(th))
    return xs, ps


def metrics(command, xs, ps, start, target, tol, settle):
    """The study's metric definitions (docs/web.md "Experiment mode"), implemented again in Python."""
    n = len(xs)
    s = 1 if target >= start else -1
    cmd = list(command) + [0.0] * (n - len(command))
    placed = [abs(ps[k] - target) <= tol and abs(xs[k] - target) <= tol and abs(ps[k] - xs[k]) <= settle
              and abs(cmd[k]) <= 1e-9 for k in range(n)]
    k0 = n
    while k0 > 0 and placed[k0 - 1]:
        k0 -= 1
    moves = sum(1 for k in range(len(command)) if abs(command[k]) > 1e-9 and (k == 0 or abs(command[k - 1]) <= 1e-9))
    last = range(max(0, n - round(2 / TS)), n)
    return {
        "time_to_place_s": k0 * TS if k0 < n else None,
        "overshoot_trolley_m": max(0.0, max(s * (x - target) for x in xs)),
        "overshoot_payload_m": max(0.0, max(s * (p - target) for p in ps)),
        "corrections": max(0, moves - 1),
        "residual_sway_m": max(abs(ps[k] - xs[k]) for k in last),
        "distance_driven_m": sum(abs(xs[k + 1] - xs[k]) for k in range(n - 1)),
        "final_error_m": s * (ps[-1] - target),
    }


def assert_metrics(got, want, where, place_slack=0.0, tol=1e-12):
    for k in METRICS:
        if k == "time_to_place_s":
            if want[k] is None or got[k] is None:
                assert got[k] == want[k], (where, k, got[k], want[k])
            else:
                assert abs(got[k] - want[k]) <= place_slack + 1e-12, (where, k, got[k], want[k])
        elif k == "corrections":
            assert got[k] == want[k], (where, k, got[k], want[k])
        else:
            assert got[k] == pytest.approx(want[k], abs=tol), (where, k, got[k], want[k])


def validate(f, plan):
    """The experiment file format (issue 23): every key, its type and its range."""
    assert set(f) == {"format", "version", "person", "created", "crane", "filter", "tolerance_m", "settle_sway_m", "trials"}
    assert f["format"] == "inshape-experiment" and f["version"] == 1
    assert re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d(\.\d+)?Z", f["created"])
    assert f["crane"] == {"cable_length_m": CABLE, "damping_ratio": 0, "max_speed_mps": VMAX}
    assert f["filter"] == {"sample_time_s": TS, "policy": "balanced"}
    assert f["tolerance_m"] == 0.05 and f["settle_sway_m"] == 0.05
    assert len(f["trials"]) == len(plan) == SETTINGS["practice"] + SETTINGS["trials"]
    for i, (t, p) in enumerate(zip(f["trials"], plan)):
        assert set(t) == {"trial", "practice", "shaper", "start_m", "target_m", "command", "metrics"}
        assert t["trial"] == i + 1 and t["practice"] is (i < SETTINGS["practice"]) and t["practice"] is p["practice"]
        label = t["shaper"]["label"]
        assert label == p["shaper"] and (t["shaper"]["accel"], t["shaper"]["decel"]) == SHAPERS[label]
        assert set(t["shaper"]) == {"label", "accel", "decel"}
        assert t["start_m"] == p["start_m"] and t["target_m"] == p["target_m"]
        d = abs(t["target_m"] - t["start_m"])
        assert SETTINGS["dmin"] - 1e-9 <= d <= SETTINGS["dmax"] + 1e-9
        c = t["command"]
        assert 1 <= len(c) <= SETTINGS["limit"] / TS + 1 and all(isinstance(v, (int, float)) for v in c)
        assert max(abs(v) for v in c) <= VMAX and abs(c[0]) > 0   # the clock starts at the first move
        m = t["metrics"]
        assert list(m) == METRICS
        assert m["time_to_place_s"] is None or 0 < m["time_to_place_s"] <= len(c) * TS + 10
        assert isinstance(m["corrections"], int) and m["corrections"] >= 0


def test_experiment_runs_scores_and_downloads(driver, server, cli, tmp_path):
    open_page(driver, exp_url(server))
    assert app_state(driver)["experiment"]["phase"] == "intro"
    # The intro names what is wrong, and nothing starts without a valid id and consent.
    driver.find_element(By.ID, "exp-start").click()
    assert "person id" in driver.find_element(By.ID, "exp-msg").text
    driver.find_element(By.ID, "exp-person").send_keys("P 01")
    driver.find_element(By.ID, "exp-start").click()
    assert "person id" in driver.find_element(By.ID, "exp-msg").text
    driver.find_element(By.ID, "exp-person").clear()
    driver.find_element(By.ID, "exp-person").send_keys("P01")
    driver.find_element(By.ID, "exp-start").click()
    assert "consent" in driver.find_element(By.ID, "exp-msg").text
    assert exp_state(driver)["phase"] == "intro"
    e = start(driver, "P01")
    plan = e["plan"]
    # Two practice trials first, then every shaper once, in an order only the file tells.
    assert [p["practice"] for p in plan] == [True, True] + [False] * 5
    assert sorted(p["shaper"] for p in plan[2:]) == sorted(SHAPERS)
    assert not REVEALING.search(visible_text(driver)), visible_text(driver)
    kinds = ["taps", "back"] + ["release"] * 5
    seen = []
    for i, kind in enumerate(kinds):
        want = "Practice 1 of 2" if i == 0 else "Practice 2 of 2" if i == 1 else f"Trial {i - 1} of 5"
        # The line is redrawn on the page's next frame after Enter: wait for it (up to 5 s), then check.
        try:
            WebDriverWait(driver, 5).until(lambda d: d.find_element(By.ID, "task-line").text.startswith(want))
        except TimeoutException:
            pass
        line = driver.find_element(By.ID, "task-line").text
        assert line.startswith(want), line
        d = run_trial(driver, kind)
        seen.append(d)
        text = visible_text(driver)
        assert not REVEALING.search(text), text            # not during, nor between trials
        ActionChains(driver).send_keys(Keys.ENTER).perform()  # next trial (the last: finish)
    e = exp_state(driver)
    assert e["phase"] == "finished" and len(e["done"]) == 7
    assert not REVEALING.search(visible_text(driver))
    # The download: a link with a file name and a blob of exactly the text the page exposes.
    link = driver.find_element(By.ID, "exp-download")
    assert link.is_displayed() and link.get_attribute("download").startswith("inshape-experiment-P01-")
    assert link.get_attribute("download").endswith(".json") and link.get_attribute("href").startswith("blob:")
    text = driver.execute_script("return window.inshapeExperiment")
    blob = driver.execute_async_script(
        "const done = arguments[0]; fetch(document.getElementById('exp-download').href).then(r => r.text()).then(done)")
    assert blob == text
    f = json.loads(text)
    validate(f, plan)
    assert f["person"] == "P01"
    fixture = os.environ.get("EXPERIMENT_FIXTURE") or str(Path(os.environ["INSHAPE_WEB_DIR"]).parent / "experiment-P01.json")
    Path(fixture).write_text(text)
    # 0. The library reads the file back (`inshape study --human`): it re-simulates every trial in
    # C++ from the command and finds the page's metrics (no metric differs by more than 1e-6).
    out = subprocess.run([cli, "study", "--human", fixture, "--json"], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    study = json.loads(out.stdout)
    assert study["mismatches"] == [] and "warning" not in out.stderr, out.stderr
    assert study["people"] == ["P01"] and study["trials"] == 7 and study["practice_trials"] == 2, study

    t0 = time.time()
    for i, t in enumerate(f["trials"]):
        where = f"trial {t['trial']} ({t['shaper']['label']}, {seen[i]['ended']})"
        tr = driver.execute_script(f"return window.inshapeApp.experimentTrace({i})")
        assert tr["command"] == t["command"] and len(tr["x"]) == len(t["command"]) + TAIL
        # 1. The metric definitions again, in Python, on the positions the page simulated: equal.
        assert_metrics(t["metrics"], metrics(t["command"], tr["x"], tr["p"], t["start_m"], t["target_m"], 0.05, 0.05), where)
        # 2. The file alone reproduces the trial: its command through the native filter and a
        # pendulum integrated here gives the page's positions, hence its metrics (the first trial,
        # with its corrections: 3-8 s in Python on the loaded machine; step 0 replayed them all).
        if i > 0:
            continue
        accel, decel = t["shaper"]["accel"], t["shaper"]["decel"]
        v = shape_native(cli, tmp_path, t["command"], accel, decel, "balanced")
        xs, ps = pendulum(v, t["start_m"])
        assert max(abs(a - b) for a, b in zip(xs, tr["x"])) < 1e-9, where
        assert max(abs(a - b) for a, b in zip(ps, tr["p"])) < 1e-9, where
        assert_metrics(t["metrics"], metrics(t["command"], xs, ps, t["start_m"], t["target_m"], 0.05, 0.05), where,
                       place_slack=TS, tol=1e-9)

    print(f"\nPython replay of trial 1 from the file: {time.time() - t0:.1f} s")
    # What the scripted operator did shows in the scores.
    by = {t["shaper"]["label"]: t["metrics"] for t in f["trials"] if not t["practice"]}
    taps, back = f["trials"][0]["metrics"], f["trials"][1]["metrics"]
    assert taps["corrections"] == 2 and back["corrections"] == 1 and seen[0]["ended"] == "done"
    for label, m in by.items():
        assert m["corrections"] == 0, label
        # Released when the trolley would stop on the target, it does, to the resolution of the release;
        # not on EI / SI-ZO, whose ramped release on a short move pays the maneuver guard's cost
        # (docs/operator-input.md): about 0.4 m past the marker. Positive shapers never reverse the
        # trolley, so its largest overshoot is where it stops; a ZO deceleration (negative impulses)
        # may run past and come back, so there only the end is on the target.
        if label in ("unshaped", "ZV", "EI"):
            assert m["overshoot_trolley_m"] < 0.01, (label, m)
        if label in ("ZV", "EI", "ZV/ZV-ZO"):        # unshaped, the payload's error is its swing
            assert abs(m["final_error_m"]) < 0.05 + 1e-9, (label, m)
    # Unshaped, the payload swings on past the target and never settles (seed Section III): never
    # placed. Shaped, the sway is gone at the end; placed where the trolley stopped on the target.
    assert by["unshaped"]["time_to_place_s"] is None and by["unshaped"]["residual_sway_m"] > 0.05
    for label in ("ZV/ZV-ZO", "EI/SI-ZO", "ZV", "EI"):
        assert by[label]["residual_sway_m"] < by["unshaped"]["residual_sway_m"] / 4, (label, by[label])
        if label != "EI/SI-ZO":
            assert by[label]["residual_sway_m"] < 0.01, (label, by[label])
            assert by[label]["time_to_place_s"] is not None, (label, by[label])
    print("\n" + "\n".join(f"{k:9s} {json.dumps(m)}" for k, m in by.items()))
    assert console_errors(driver) == []


def hash32(text):
    h = 0x811C9DC5
    for b in text.encode():
        h = ((h ^ b) * 0x01000193) & 0xFFFFFFFF
    return h


def mulberry32(seed):
    a = seed

    def imul(x, y):
        return (x * y) & 0xFFFFFFFF

    def rand():
        nonlocal a
        a = (a + 0x6D2B79F5) & 0xFFFFFFFF
        t = imul(a ^ (a >> 15), a | 1)
        t ^= (t + imul(t ^ (t >> 7), t | 61)) & 0xFFFFFFFF
        return (t ^ (t >> 14)) / 4294967296
    return rand


def plan_py(person, practice, trials, dmin, dmax, shapers=tuple(SHAPERS)):
    """The page's plan (js/experiment.js), again: FNV-1a of the id seeds mulberry32."""
    rand = mulberry32(hash32("inshape-experiment:" + person))

    def target():
        d = dmin + (dmax - dmin) * rand()
        start = 0 if rand() < 0.5 else 12
        return start, round((start + d if start == 0 else start - d) * 1000) / 1000
    out = []
    for _ in range(practice):
        st, tg = target()
        out.append({"practice": True, "shaper": shapers[math.floor(rand() * len(shapers))], "start_m": st, "target_m": tg})
    n = 0
    while n < trials:
        st, tg = target()
        order = list(shapers)
        for i in range(len(order) - 1, 0, -1):
            j = math.floor(rand() * (i + 1))
            order[i], order[j] = order[j], order[i]
        for sh in order:
            if n >= trials:
                break
            n += 1
            out.append({"practice": False, "shaper": sh, "start_m": st, "target_m": tg})
    return out


def test_the_order_is_reproducible_per_person(driver, server):
    # The person's plan is a function of the id and the settings only: the page's equals the one
    # recomputed here, and another id gives another order.
    open_page(driver, exp_url(server, practice=1, trials=10))
    plan = start(driver, "P01")["plan"]
    assert plan == plan_py("P01", 1, 10, SETTINGS["dmin"], SETTINGS["dmax"])
    other = plan_py("P02", 1, 10, SETTINGS["dmin"], SETTINGS["dmax"])
    assert [p["shaper"] for p in other] != [p["shaper"] for p in plan]
    # Blocks: every shaper once per block of five, to one target per block.
    for pl in (plan, other):
        for blk in (pl[1:6], pl[6:]):
            assert sorted(p["shaper"] for p in blk) == sorted(SHAPERS)
            assert len({(p["start_m"], p["target_m"]) for p in blk}) == 1
    assert console_errors(driver) == []


def test_bad_experiment_settings_are_named(driver, server):
    open_page(driver, exp_url(server, shapers="zv,zvd"))
    assert 'shapers: unknown "zvd"' in driver.find_element(By.ID, "exp-msg").text
    open_page(driver, exp_url(server, limit=0))
    assert "time limit: 0 is out of range ([1, 600] s)" in driver.find_element(By.ID, "exp-msg").text
    driver.find_element(By.ID, "exp-person").send_keys("P01")
    driver.find_element(By.ID, "exp-consent").click()
    driver.find_element(By.ID, "exp-start").click()
    assert exp_state(driver)["phase"] == "intro"
    assert console_errors(driver) == []


@pytest.fixture
def phone_tab(driver):
    """A phone in a tab of its own (see test_screens.py: Chromium's CDP touch emulation and new pages)."""
    main = driver.current_window_handle
    driver.switch_to.new_window("tab")
    emulate(driver, *PHONE)
    try:
        yield driver
    finally:
        driver.close()
        driver.switch_to.window(main)


def test_a_trial_by_touch_on_a_phone(phone_tab, server):
    driver = phone_tab
    open_page(driver, exp_url(server, practice=0, trials=1, shapers="ZV/ZV-ZO", dmin=2, dmax=2))
    assert horizontal_overflow(driver) <= 0
    start(driver, "phone-1")
    e = exp_state(driver)["current"]
    sgn = 1 if e["target_m"] > e["start_m"] else -1
    btn = center_of(driver, f"#touch-pad [data-control={'right' if sgn > 0 else 'left'}]")
    assert horizontal_overflow(driver) <= 0
    touches(driver, "touchStart", [(0, *btn)])
    advance_until(driver, f"{sgn} * (s.crane.predicted_stop - {e['target_m']}) >= 0", 30)
    touches(driver, "touchEnd", [(0, *btn)])
    advance(driver, 1.5)
    driver.execute_script("window.scrollTo(0, 0)")
    driver.save_screenshot(screenshot_path("web_crane_experiment_phone.png"))
    done = center_of(driver, "#exp-done")
    touches(driver, "touchStart", [(0, *done)])
    touches(driver, "touchEnd", [(0, *done)])
    advance(driver, 0.01)
    e = exp_state(driver)
    assert e["phase"] == "between" and e["done"][0]["ended"] == "done", e
    assert e["done"][0]["metrics"]["corrections"] == 0
    assert e["done"][0]["samples"] > 2 / VMAX / TS   # driven 2 m by the finger
    driver.find_element(By.ID, "exp-next").click()
    assert exp_state(driver)["phase"] == "finished" and driver.find_element(By.ID, "exp-download").is_displayed()
    assert horizontal_overflow(driver) <= 0
    assert console_errors(driver) == []
