"""Issue 25: both pages at phone, tablet and desktop sizes (Chromium's mobile emulation, touch on),
the crane driven by touch alone, every crane preset running (by URL and by menu), a rejected setting
stopping the run, the redesign latency measured by the designer's own hook, the compressed transfer,
the crane's URL state, "drive this shaper", copy link, case-insensitive names, accessible names,
negative zeros, a status that follows the crane, and a retune at rest that takes effect at once."""
import gzip
import re
import statistics
import time
from pathlib import Path
from urllib.parse import parse_qs, urlencode, urlparse

import pytest
from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.common.by import By
from selenium.webdriver.common.keys import Keys

from conftest import (PHONE, SIZES, app_state, center_of, clear_emulation, console_errors, emulate,
                      horizontal_overflow, open_page, screenshot_path, touches, wait_for)

PRESETS = {"unshaped": ("unshaped", None), "zv/zv": ("zv", "zv"), "zv/zv-zo": ("zv", "zv-zo"),
           "ei/si-zo": ("ei", "si-zo:insensitivity=0.4")}
NEG_ZERO = re.compile(r"-0(\.0+)?(?![0-9.]*[1-9])\b")


def crane_url(server, **params):
    q = {"clock": "manual", "cable": 5, "vmax": 0.35, "ramp": 0.5, **params}
    return f"{server}/crane.html?" + urlencode(q)


def advance(driver, seconds):
    assert driver.execute_script(f"return window.inshapeApp.advance({seconds})")
    return app_state(driver)


@pytest.fixture
def phone(driver):
    emulate(driver, *PHONE)
    yield driver
    clear_emulation(driver)


@pytest.fixture
def phone_tab(driver):
    """A phone in a tab of its own, closed afterwards: after a two-finger sequence, Chromium 156's
    CDP touch emulation delivers no touches to the next page loaded in that tab."""
    main = driver.current_window_handle
    driver.switch_to.new_window("tab")
    emulate(driver, *PHONE)
    try:
        yield driver
    finally:
        driver.close()
        driver.switch_to.window(main)


def overflow_at_every_size(driver, page, check):
    """Each size in turn on the loaded page (the layout follows a resize, as on a rotated phone)."""
    for size, (w, h) in SIZES.items():
        emulate(driver, w, h, touch=size != "desktop")
        time.sleep(0.15)  # the resize event, uPlot's setSize
        assert horizontal_overflow(driver) <= 0, f"{page} at {w} px scrolls sideways"
        check(size, w)


def test_no_horizontal_scroll(driver, server):
    def designer_check(size, w):
        # Every plot, card and panel lies within the viewport.
        right = driver.execute_script("return Math.max(...[...document.querySelectorAll('.plot, .card, .panel')]"
                                      ".map(e => e.getBoundingClientRect().right))")
        assert right <= w + 0.5, (size, right)

    def crane_check(size, w):
        pad = driver.execute_script("return [...document.querySelectorAll('#touch-pad button')]"
                                    ".map(b => {const r = b.getBoundingClientRect(); return [r.width, r.height, r.right];})")
        assert len(pad) == 6
        for bw, bh, br in pad:
            assert br <= w + 0.5
            if size.startswith("phone"):
                assert bw >= 44 and bh >= 44, "touch targets below 44 px"

    try:
        # The designer with four shapers (the widest view), loaded at phone size.
        emulate(driver, *PHONE)
        open_page(driver, f"{server}/index.html#" + urlencode(
            [("by", "cable"), ("value", "5"), *[("s", s) for s in ("zv", "ei", "zv-zo", "si-zo:insensitivity=0.3")]]))
        wait_for(driver, lambda s: not s["pending"], what="the designs")
        overflow_at_every_size(driver, "designer", designer_check)
        emulate(driver, *PHONE)
        open_page(driver, crane_url(server))
        overflow_at_every_size(driver, "crane page", crane_check)
    finally:
        clear_emulation(driver)
    assert console_errors(driver) == []


def test_crane_driven_to_a_target_by_touch_alone(phone_tab, server):
    driver = phone_tab
    target = 3.0
    open_page(driver, crane_url(server, preset="zv/zv-zo", target=target, tol=0.1))
    assert driver.execute_script("return navigator.maxTouchPoints") >= 1
    right = center_of(driver, "#touch-pad [data-control=right]")
    touches(driver, "touchStart", [(0, *right)])
    s = app_state(driver)
    assert s["touch"]["right"] == 1 and not s["keys"]["right"]
    for _ in range(2000):
        gap = target - s["crane"]["predicted_stop"]
        if gap <= 0:
            break
        s = advance(driver, 0.02 if gap < 0.2 else 0.25)
    assert s["crane"]["command"] == pytest.approx(0.35)  # the finger drives at full speed
    touches(driver, "touchEnd", [(0, *right)])
    s = advance(driver, 0.01)
    assert s["touch"]["right"] == 0 and s["crane"]["command"] == 0
    assert s["phase"] == "stopping"
    assert "Driving" not in driver.find_element(By.ID, "task-line").text
    advance(driver, 2.5)
    driver.execute_script("window.scrollTo(0, 0)")
    driver.save_screenshot(screenshot_path("web_crane_phone.png"))   # the README's phone picture
    s = advance(driver, 17.5)
    assert len(s["results"]) == 1, s["run"]
    assert abs(s["crane"]["payload_x"] - target) < 0.1
    assert s["phase"] == "settled"
    # Two fingers: drive right and lower the payload at once; lifting one keeps the other.
    open_page(driver, crane_url(server, preset="zv/zv-zo"))
    right, down = center_of(driver, "#touch-pad [data-control=right]"), center_of(driver, "#touch-pad [data-control=down]")
    touches(driver, "touchStart", [(0, *right)])
    touches(driver, "touchStart", [(0, *right), (1, *down)])
    s = advance(driver, 2.0)
    assert s["touch"] == {"left": 0, "right": 1, "up": 0, "down": 1}
    assert s["crane"]["cable_length_m"] == pytest.approx(6.0, abs=0.02) and s["crane"]["trolley_x"] > 0.3
    touches(driver, "touchEnd", [(1, *down)])   # the second finger lifts, the first stays
    s = advance(driver, 0.5)
    assert s["touch"]["down"] == 0 and s["touch"]["right"] == 1 and s["crane"]["command"] > 0
    touches(driver, "touchEnd", [(0, *right)])
    s = advance(driver, 0.01)
    assert s["touch"]["right"] == 0 and s["crane"]["command"] == 0
    # The stop button (a tap) latches a stop while a finger still holds drive.
    touches(driver, "touchStart", [(0, *right)])
    advance(driver, 1)
    stop = center_of(driver, "#touch-pad [data-control=stop]")
    touches(driver, "touchStart", [(0, *right), (1, *stop)])
    touches(driver, "touchEnd", [(1, *stop)])
    s = advance(driver, 0.01)
    assert s["stop_latch"] and s["crane"]["command"] == 0
    touches(driver, "touchEnd", [(0, *right)])
    assert console_errors(driver) == []


@pytest.mark.parametrize("preset", list(PRESETS))
def test_every_preset_runs_by_url(driver, server, preset):
    accel, decel = PRESETS[preset]
    # Upper case in the URL too: names are case-insensitive.
    open_page(driver, crane_url(server, preset=preset.upper()))
    s = app_state(driver)
    assert s["running"] and s["error"] is None, s["error"]
    assert s["preset"] == preset
    assert s["design"]["accel_spec"] == accel and s["design"]["decel_spec"] == decel
    ActionChains(driver).key_down(Keys.ARROW_RIGHT).perform()
    advance(driver, 8)
    ActionChains(driver).key_up(Keys.ARROW_RIGHT).perform()
    s = advance(driver, 20)
    ref = s["crane"]["stop_ref"]
    over = s["crane"]["overtravel_vs_unshaped"]
    assert s["crane"]["rest"]["since"] is not None and s["crane"]["trolley_x"] > 2
    if decel and "zo" in decel:
        # Zero overtravel, where the maneuver guard leaves the stop to the ZO shaper (ZV-ZO here). The
        # page's release is ramped; on EI / SI-ZO the guard moves part of that ramp's ZO share to the
        # acceleration shaper so the output does not cross below 0 while the command is still
        # positive: measured 0.36 m further than the unshaped stop (docs/operator-input.md, the guard's cost).
        assert abs(over) < (1e-3 if decel == "zv-zo" else 0.5), (preset, over)
        print(f"\n{preset}: overtravel vs the unshaped stop {over:+.4f} m")
        # ZV-ZO vanishes at the design frequency; SI-ZO keeps V <= Vtol (5 %) over its band.
        vtol = 0.01 if decel == "zv-zo" else 0.05
        assert s["crane"]["rest"]["residual_sway"] < vtol * s["ghost"]["rest"]["residual_sway"]
    elif preset == "zv/zv":
        assert over > 0.05
    else:
        assert abs(over) < 1e-9 and ref is not None                    # unshaped: it is the ghost
    assert console_errors(driver) == []


def touch_hold(driver, control, seconds):
    """Hold a drive-pad button with one finger for `seconds` of simulated time."""
    p = center_of(driver, f"#touch-pad [data-control={control}]")
    touches(driver, "touchStart", [(0, *p)])
    assert app_state(driver)["touch"][control] == 1, f"the touch on {control} did not reach the button"
    s = advance(driver, seconds)
    touches(driver, "touchEnd", [(0, *p)])
    return s


def test_every_preset_runs_by_menu_and_a_bad_setting_stops_the_run(phone, server):
    driver = phone
    open_page(driver, crane_url(server))
    for preset, (accel, decel) in PRESETS.items():
        # Picked from the menu as a phone does (its picker is native UI that WebDriver cannot
        # tap: the value and the change event it sends; Select() on the desktop in test_crane.py).
        driver.execute_script("const m = document.getElementById('preset'); m.value = arguments[0];"
                              "m.dispatchEvent(new Event('change', {bubbles: true}));", preset)
        s = app_state(driver)
        assert s["running"] and s["error"] is None, (preset, s["error"])
        assert s["design"]["accel_spec"] == accel and s["design"]["decel_spec"] == decel
        assert parse_qs(urlparse(s["url"]).query)["preset"] == [preset]
        s = touch_hold(driver, "right", 1.5)
        assert s["crane"]["trolley_x"] > 0.1, preset
    # SI-ZO without its insensitivity: the run stops (no old shaper keeps running) and says why.
    box = driver.find_element(By.ID, "decel-spec")
    box.send_keys(Keys.CONTROL, "a")
    box.send_keys("si-zo", Keys.ENTER)
    s = wait_for(driver, lambda s: not s["running"], what="the run to stop")
    assert "insensitivity" in s["error"] and s["phase"] == "stopped" and s["crane"] is None
    assert s["preset"] == "custom"
    assert "insensitivity" in driver.find_element(By.ID, "shaping-msg").text
    assert "Stopped" in driver.find_element(By.ID, "task-line").text
    p = center_of(driver, "#touch-pad [data-control=right]")
    touches(driver, "touchStart", [(0, *p)])
    assert driver.execute_script("return window.inshapeApp.advance(1)") is False  # nothing drives
    touches(driver, "touchEnd", [(0, *p)])
    # A valid spec starts a new run with it.
    box.send_keys(Keys.CONTROL, "a")
    box.send_keys("SI-ZO:insensitivity=0.3", Keys.ENTER)
    s = wait_for(driver, lambda s: s["running"], what="the new run")
    assert s["design"]["decel_spec"] == "si-zo:insensitivity=0.3" and s["error"] is None
    # A bad number stops the run too.
    box = driver.find_element(By.ID, "cable")
    box.send_keys(Keys.CONTROL, "a")
    box.send_keys("40", Keys.ENTER)
    s = wait_for(driver, lambda s: not s["running"], what="the run to stop")
    assert "cable length: 40 is out of range" in s["error"]
    assert "cable length" in driver.find_element(By.ID, "crane-msg").text
    open_page(driver, crane_url(server, preset="nonsense"))
    s = app_state(driver)
    assert not s["running"] and "preset" in s["error"]
    assert console_errors(driver) == []


def test_crane_settings_live_in_the_url_and_copy_link(driver, server):
    open_page(driver, crane_url(server, preset="zv/zv"))
    for field, value in (("cable", "7"), ("target", "6")):
        box = driver.find_element(By.ID, field)
        box.send_keys(Keys.CONTROL, "a")
        box.send_keys(value, Keys.ENTER)
    url = app_state(driver)["url"]
    q = parse_qs(urlparse(url).query)
    assert q["cable"] == ["7"] and q["target"] == ["6"] and q["preset"] == ["zv/zv"]
    open_page(driver, url)
    s = app_state(driver)
    assert s["params"]["cable"] == 7 and s["params"]["target"] == 6 and s["design"]["decel_spec"] == "zv"
    # Copy link: "copied" where the clipboard works (or execCommand does) ...
    driver.find_element(By.ID, "copy-link").click()
    wait_for(driver, lambda s: driver.find_element(By.ID, "copy-msg").text != "", what="copy feedback")
    msg = driver.find_element(By.ID, "copy-msg")
    if msg.text == "copied":
        assert msg.get_attribute("data-copied") == driver.current_url
    # ... and with neither (plain http off localhost), the link to copy by hand, selected.
    driver.execute_script("Object.defineProperty(navigator, 'clipboard', {value: undefined});"
                          "document.execCommand = () => false;")
    driver.find_element(By.ID, "copy-link").click()
    box = driver.find_element(By.ID, "copy-link-fallback")
    assert box.get_attribute("value") == driver.current_url
    assert "by hand" in driver.find_element(By.ID, "copy-msg").text
    assert console_errors(driver) == []


def test_status_follows_the_crane_and_readouts_have_no_negative_zero(phone, server):
    driver = phone
    open_page(driver, crane_url(server, preset="zv/zv-zo"))
    assert app_state(driver)["phase"] == "ready"
    p = center_of(driver, "#touch-pad [data-control=left]")
    touches(driver, "touchStart", [(0, *p)])                   # leftwards: negative positions
    s = advance(driver, 3)
    assert s["phase"] == "driving" and "Driving" in driver.find_element(By.ID, "task-line").text
    touches(driver, "touchEnd", [(0, *p)])
    s = advance(driver, 0.2)
    assert s["phase"] == "stopping" and "Stopping" in driver.find_element(By.ID, "task-line").text
    s = advance(driver, 25)
    assert s["phase"] == "at_rest"
    line = driver.find_element(By.ID, "task-line").text
    assert "At rest" in line and "Driving" not in line
    # The release explained: where each trolley was, how far each went after it.
    ref = s["crane"]["stop_ref"]
    rel = driver.find_element(By.ID, "release-line").text
    assert f"{ref['x']:.3f}" in rel and f"{ref['ghost_x']:.3f}" in rel
    texts = [e.text for e in driver.find_elements(By.CSS_SELECTOR, ".readout .v")] + [rel]
    for t in texts:
        assert not NEG_ZERO.search(t), texts
    assert console_errors(driver) == []


def test_retune_at_rest_takes_effect_at_once(phone, server):
    driver = phone
    open_page(driver, crane_url(server, preset="zv/zv-zo"))
    advance(driver, 5)                                      # at rest, nothing in flight
    touch_hold(driver, "down", 2)                           # lower 1 m at rest, by touch
    s = advance(driver, 0.01)
    assert s["design"]["mode"]["cable_length_m"] == pytest.approx(6.0, abs=0.01)
    assert s["filter_rebuilt_at_rest"] > 0 and s["crane"]["filter"]["status"] == "ok"
    touch_hold(driver, "right", 8)                          # drive at once
    s = advance(driver, 25)
    assert s["ghost"]["rest"]["residual_sway"] > 0.05
    # Issue 25: 28 mm when the retune waited behind the last switch; tuned at once it is ~0.1 mm.
    assert s["crane"]["rest"]["residual_sway"] < 0.003, s["crane"]["rest"]
    assert abs(s["crane"]["overtravel_vs_unshaped"]) < 1e-3
    assert console_errors(driver) == []


def designer(driver, server, specs, **fields):
    f = {"by": "cable", "value": "5", "damping": "0", **fields}
    open_page(driver, f"{server}/index.html#" + urlencode([*f.items(), *[("s", s) for s in specs]]))
    return wait_for(driver, lambda s: not s["pending"], what="the designs")


def test_redesign_latency_zv_zo(driver, server):
    designer(driver, server, ["zv-zo"])
    box = driver.find_element(By.ID, "mode-value")
    box.send_keys(Keys.CONTROL, "a")
    box.send_keys("4")
    wait_for(driver, lambda s: not s["pending"], what="4 m")
    driver.execute_script("window.inshapeApp.clearLatency()")
    # One keystroke at a time, each a new cable length: a new ZV-ZO solve per keystroke.
    for ch in ".1234567891" + "3579":
        box.send_keys(ch)
        time.sleep(0.03)
    s = wait_for(driver, lambda s: not s["pending"], what="the last design")
    lat = driver.execute_script("return window.inshapeApp.latency()")
    solved = [x for x in lat if x["solves"] == 1]
    assert len(solved) >= 10, lat
    med = statistics.median(x["update_ms"] for x in solved)
    paint = statistics.median(x["paint_ms"] for x in solved if x["paint_ms"] is not None)
    print(f"\nZV-ZO redesign: median {med:.1f} ms to the page updated, {paint:.1f} ms to the next frame "
          f"({len(solved)} solves; max {max(x['update_ms'] for x in solved):.1f} ms)")
    # The figure (median 18 ms on this machine, docs/performance.md) is measured and printed, not
    # asserted: speed goals are benchmarks, never timed assertions (a loaded CI machine is not slow code).
    # The page shows the last value typed, solved (not a stale result).
    assert s["inputs"]["value"] == "4.12345678913579"
    assert s["designs"][0]["result"]["frequency_hz"] == pytest.approx((9.80665 / 4.12345678913579) ** 0.5 / (2 * 3.141592653589793), rel=1e-12)
    assert console_errors(driver) == []


def test_slow_designs_run_in_the_worker_and_skip_stale_inputs(driver, server, cli_design):
    designer(driver, server, ["zv", "si-zo:insensitivity=0.3"])
    t0 = time.time()
    while not driver.execute_script("return window.inshapeApp.solver().ready") and time.time() - t0 < 30:
        time.sleep(0.05)
    before = driver.execute_script("return window.inshapeApp.solver()")
    assert before["worker"] and before["ready"]
    box = driver.find_element(By.CSS_SELECTOR, ".shaper[data-index='1'] input[data-key=insensitivity]")
    box.send_keys(Keys.CONTROL, "a")
    box.send_keys("0.417")                       # five values in a row: "", 0, 0., 0.4, 0.41, 0.417
    s = wait_for(driver, lambda s: not s["pending"], timeout=60, what="the last SI-ZO")
    after = driver.execute_script("return window.inshapeApp.solver()")
    d = s["designs"][1]
    assert d["spec"] == "si-zo:insensitivity=0.417" and d["error"] is None, d
    # Solved off the main thread, and not every intermediate value: a solve takes >= 20 ms, the
    # keystrokes come ~1 ms apart, so the worker got the latest inputs, never the queue of them.
    assert 1 <= after["solved"] - before["solved"] < 5, (before, after)
    ref = cli_design("si-zo:insensitivity=0.417", "--cable-length", "5")
    for a, b in zip(d["result"]["amplitudes"] + d["result"]["times"], ref["amplitudes"] + ref["times"]):
        assert abs(a - b) <= 1e-8 * max(1, abs(b))
    assert console_errors(driver) == []


def test_transfer_is_compressed_and_small(driver, server, web_dir):
    designer(driver, server, ["zv"])
    res = driver.execute_script(
        "return performance.getEntriesByType('resource').map(e => [e.name, e.transferSize, e.encodedBodySize, e.decodedBodySize])")
    js = [r for r in res if re.search(r"\.(js|wasm)$", urlparse(r[0]).path)]
    names = {Path(urlparse(r[0]).path).name for r in js}
    assert {"inshape.wasm", "inshape.js", "common.js", "designer.js", "uPlot.iife.min.js"} <= names, names
    encoded = sum(r[2] for r in js)
    decoded = sum(r[3] for r in js)
    wasm = next(r for r in js if r[0].endswith("inshape.wasm"))
    module = [r for r in js if Path(urlparse(r[0]).path).name in ("inshape.wasm", "inshape.js")]
    assert wasm[2] < wasm[3]  # sent compressed
    sent = sum(r[2] for r in module)
    print(f"\nthe module (inshape.wasm + inshape.js): {sent / 1000:.1f} kB sent gzip-encoded, "
          f"{sum(r[3] for r in module) / 1000:.1f} kB decoded; the designer's wasm + every script: "
          f"{encoded / 1000:.1f} kB sent, {decoded / 1000:.1f} kB decoded")
    # Issue 25: the wasm + js transfer at most 450 kB gzipped (636 kB before: 603 wasm + 33 js).
    # It had grown to 477.6 kB, std::regex in the C export's state size the most of it; without it,
    # libc++'s streams and locales (the file reader, fmt's {:L}) left out: 416.8 kB, 425.3 kB on main 7e8a600 (2026-12-25,
    # docs/performance.md "Web module size").
    assert sent <= 450_000, sent
    # The .gz files are the files (the server would otherwise send stale bytes).
    for name in ("inshape.wasm", "inshape.js"):
        assert gzip.decompress((web_dir / (name + ".gz")).read_bytes()) == (web_dir / name).read_bytes()
    load = app_state(driver)["load"]
    assert load["wasm_bytes"] == (web_dir / "inshape.wasm").stat().st_size


def test_loading_shows_progress(driver, server):
    # A slow link (about 3 Mbit/s): the loading line counts what has arrived.
    driver.execute_cdp_cmd("Network.enable", {})
    driver.execute_cdp_cmd("Network.emulateNetworkConditions",
                           {"offline": False, "latency": 20, "downloadThroughput": 400000, "uploadThroughput": 400000})
    try:
        driver.get("about:blank")
        driver.execute_cdp_cmd("Network.setCacheDisabled", {"cacheDisabled": True})
        driver.get(f"{server}/crane.html")
        seen = set()
        t0 = time.time()
        while time.time() - t0 < 30:
            txt = driver.execute_script("const l = document.querySelector('.loading'); return l ? l.innerText : null")
            if txt is None:
                break
            if "KB" in txt:
                seen.add(txt)
            time.sleep(0.05)
        assert len(seen) >= 2, seen   # the count moved while loading
    finally:
        driver.execute_cdp_cmd("Network.setCacheDisabled", {"cacheDisabled": False})
        driver.execute_cdp_cmd("Network.emulateNetworkConditions",
                               {"offline": False, "latency": 0, "downloadThroughput": -1, "uploadThroughput": -1})
        driver.execute_cdp_cmd("Network.disable", {})


def test_designer_names_links_and_axis(phone, server):
    driver = phone
    s = designer(driver, server, ["ZV", "Zv-Zo", "ei", "si-zo:insensitivity=0.3"], speed="0.35")
    # Case-insensitive names: ZV is zv.
    assert all(d["error"] is None for d in s["designs"]), [d["error"] for d in s["designs"]]
    assert s["designs"][0]["result"]["amplitudes"] == [0.5, 0.5]
    # Distinct accessible names for every shaper row's controls.
    names = [e.accessible_name for e in driver.find_elements(By.CSS_SELECTOR, "#shaper-list select, #shaper-list input, #shaper-list button")]
    assert len(names) == len(set(names)), names
    assert "shaper 2: spec string" in names and "shaper 4: insensitivity" in " ".join(names)
    # No negative zeros on the cards (ZV-ZO's overtravel is ~-1e-17).
    for card in driver.find_elements(By.CSS_SELECTOR, ".card"):
        assert not NEG_ZERO.search(card.text), card.text
    # The sensitivity plot has the frequency-ratio axis.
    assert "frequency ratio f / f₀" in s["plots"]["freq"]["axes"]
    assert s["plots"]["freq"]["ratio_axis"]["f0_hz"] == pytest.approx(s["designs"][0]["result"]["frequency_hz"])
    # "drive this shaper": a zero-overtravel shaper decelerates behind ZV; the crane page runs it.
    link = driver.find_element(By.CSS_SELECTOR, ".card[data-index='1'] a.drive-link")
    q = parse_qs(urlparse(link.get_attribute("href")).query)
    assert q["accel"] == ["zv"] and q["decel"] == ["zv-zo"] and float(q["cable"][0]) == 5
    ei = parse_qs(urlparse(driver.find_element(By.CSS_SELECTOR, ".card[data-index='2'] a.drive-link").get_attribute("href")).query)
    assert ei["accel"] == ["ei"] and ei.get("decel", [""]) == [""]
    driver.execute_script("arguments[0].scrollIntoView({block: 'center'})", link)
    link.click()
    t0 = time.time()
    while time.time() - t0 < 30 and not driver.execute_script("return !!(window.inshapeApp && window.inshapeApp.state().page === 'crane')"):
        time.sleep(0.05)
    s = app_state(driver)
    assert s["running"] and s["design"]["accel_spec"] == "zv" and s["design"]["decel_spec"] == "zv-zo"
    assert s["params"]["cable"] == 5
    # Copy link in the designer, with no clipboard at all: the link by hand, selected.
    designer(driver, server, ["zv"])
    driver.execute_script("Object.defineProperty(navigator, 'clipboard', {value: undefined});"
                          "document.execCommand = () => false;")
    btn = driver.find_element(By.ID, "copy-link")
    driver.execute_script("arguments[0].scrollIntoView({block: 'center'})", btn)
    btn.click()
    box = driver.find_element(By.ID, "copy-link-fallback")
    assert box.get_attribute("value") == driver.current_url and "#" in box.get_attribute("value")
    assert console_errors(driver) == []
