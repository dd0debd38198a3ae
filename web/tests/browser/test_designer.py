"""The designer page (web/pages/index.html) in headless Chromium: its numbers against the native
`inshape design --json`, plots that follow the inputs, the URL hash, bad input, a screenshot."""
import math
import time
from urllib.parse import urlencode

import pytest
from selenium.webdriver.common.by import By
from selenium.webdriver.common.keys import Keys

from conftest import app_state, console_errors, open_page, screenshot_path, wait_for

# (mode flags for the CLI, the page's hash fields, specs): closed forms and numerical designs,
# undamped and damped, the mode given each of the three ways.
CASES = [
    (("--cable-length", "5"), {"by": "cable", "value": "5", "damping": "0"},
     ["zv", "zv-zo", "ei:vtol=0.03", "si-zo:insensitivity=0.3"]),
    (("--frequency", "0.8", "--damping", "0.05"), {"by": "frequency", "value": "0.8", "damping": "0.05"},
     ["zvd", "zvdn:n=3", "sna:negative=0.5", "zv-zo"]),
    (("--period", "3"), {"by": "period", "value": "3", "damping": "0"},
     ["mzv", "ei2", "um-zvd", "ro:max_overtravel=0.1"]),
]
SCALARS = ["duration", "duration_periods", "normalized_overtravel", "residual_vibration_at_design",
           "frequency_hz", "period_s", "damping"]


def designer_url(server, fields, specs):
    return f"{server}/index.html#" + urlencode([*fields.items(), *[("s", s) for s in specs]])


def settled(driver):
    return wait_for(driver, lambda s: not s["pending"], what="the numerical designs")


# SI-ZO is solved to the solver's tolerance, and the wasm build's libm (musl) differs from glibc in
# the last bits of sin/cos/exp: SLSQP then takes another path (745 against 539 evaluations for
# si-zo:insensitivity=0.3 at 5 m) and stops 1.8e-9 away, both certified. Every other spec here,
# closed forms, ZV-ZO and RO included, agrees to 1e-9 (most to the last bit).
TOLERANCE = {"si-zo": 1e-8}


def close(a, b, tol=1e-9):
    return abs(a - b) <= tol * max(1.0, abs(b))


def test_designer_loads_without_console_errors(driver, server):
    open_page(driver, f"{server}/index.html")
    s = settled(driver)
    assert s["page"] == "designer"
    assert len(s["designs"]) >= 1 and all(d["result"] for d in s["designs"])
    # The first plot canvas exists and has been drawn.
    assert s["plot_canvas"]["freq"] is not None
    assert console_errors(driver) == []
    # The navigation link leads to the crane page.
    assert driver.find_element(By.ID, "nav-crane").get_attribute("href").endswith("crane.html")


@pytest.mark.parametrize("flags,fields,specs", CASES, ids=[c[1]["by"] for c in CASES])
def test_designer_numbers_equal_cli(driver, server, cli_design, flags, fields, specs):
    open_page(driver, designer_url(server, fields, specs))
    s = settled(driver)
    assert [d["spec"] for d in s["designs"]] == specs
    for d, spec in zip(s["designs"], specs):
        assert d["error"] is None, f"{spec}: {d['error']}"
        ref = cli_design(spec, *flags)
        got = d["result"]
        tol = TOLERANCE.get(spec.split(":")[0], 1e-9)
        assert len(got["amplitudes"]) == len(ref["amplitudes"]), spec
        for a, b in zip(got["amplitudes"], ref["amplitudes"]):
            assert close(a, b, tol), f"{spec}: amplitude {a} != {b}"
        for a, b in zip(got["times"], ref["times"]):
            assert close(a, b, tol), f"{spec}: time {a} != {b}"
        for k in SCALARS:
            assert close(got[k], ref[k], tol), f"{spec}: {k} {got[k]} != {ref[k]}"
        for k in ("lower_hz", "upper_hz", "width", "vtol"):
            assert close(got["insensitivity"][k], ref["insensitivity"][k], tol), f"{spec}: I.{k}"
        if "certification" in ref:
            assert got["certification"]["certified"] == ref["certification"]["certified"] is True, spec
        assert got["insensitivity"]["upper_capped"] == ref["insensitivity"]["upper_capped"]
    # What the page shows is those numbers: each card's impulse table, printed like the CLI.
    for i, spec in enumerate(specs):
        ref = cli_design(spec, *flags)
        card = driver.find_element(By.CSS_SELECTOR, f".card[data-index='{i}']")
        rows = card.find_elements(By.CSS_SELECTOR, "table.impulses tr")[1:]
        assert len(rows) == len(ref["amplitudes"])
        tol = TOLERANCE.get(spec.split(":")[0], 1e-9)
        for row, a, t in zip(rows, ref["amplitudes"], ref["times"]):
            cells = [c.text for c in row.find_elements(By.TAG_NAME, "td")]
            if tol <= 1e-9:  # printed with 10 decimals like the CLI: the same digits
                assert cells[1] == f"{a:.10f}" and cells[2] == f"{t:.10f}", (spec, cells)
                assert cells[3] == f"{t / ref['period_s']:.6f}", (spec, cells)
            else:
                assert abs(float(cells[1]) - a) <= tol + 5e-11 and abs(float(cells[2]) - t) <= tol + 5e-11, (spec, cells)
    assert console_errors(driver) == []


def test_designer_inputs_update_plots(driver, server):
    open_page(driver, designer_url(server, {"by": "frequency", "value": "0.5", "damping": "0"}, ["zv"]))
    s0 = settled(driver)
    assert math.isclose(s0["designs"][0]["result"]["times"][1], 1.0, rel_tol=1e-12)  # ZV: half a period
    # Type a new frequency as a user would.
    box = driver.find_element(By.ID, "mode-value")
    box.send_keys(Keys.CONTROL, "a")
    box.send_keys("0.8")
    s1 = wait_for(driver, lambda s: s["inputs"]["value"] == "0.8" and not s["pending"], what="the new frequency")
    assert math.isclose(s1["designs"][0]["result"]["times"][1], 0.625, rel_tol=1e-12)
    for name in ("impulses", "freq", "trap"):
        assert s1["plot_canvas"][name] != s0["plot_canvas"][name], f"the {name} plot did not change"
    assert math.isclose(s1["plots"]["freq"]["x1"], 2.5 * 0.8, rel_tol=1e-12)
    # Damping moves the damping plot and the design.
    z = driver.find_element(By.ID, "damping")
    z.send_keys(Keys.CONTROL, "a")
    z.send_keys("0.1")
    s2 = wait_for(driver, lambda s: s["inputs"]["damping"] == "0.1" and not s["pending"], what="the damping")
    assert s2["designs"][0]["result"]["damping"] == 0.1
    assert s2["plot_canvas"]["damping"] != s1["plot_canvas"]["damping"]
    # A second shaper (a numerical design) adds a series to every plot once solved.
    driver.find_element(By.ID, "add-shaper").click()
    s3 = wait_for(driver, lambda s: len(s["designs"]) == 2 and not s["pending"], what="the second shaper")
    assert s3["designs"][1]["result"] is not None
    assert s3["plots"]["impulses"]["series"] == 2 and s3["plots"]["freq"]["series"] == 2
    assert s3["plots"]["trap"]["series"] == 4  # trolley and payload per shaper
    # The numerical design shows its solve time.
    assert "ms" in driver.find_elements(By.CSS_SELECTOR, ".shaper .solve")[1].text
    assert console_errors(driver) == []


def test_designer_hash_reproduces_the_view(driver, server):
    open_page(driver, f"{server}/index.html")
    settled(driver)
    # Build a view through the controls: cable mode 7 m, a second shaper with a key changed.
    driver.find_element(By.CSS_SELECTOR, "input[name=by][value=cable]").click()
    box = driver.find_element(By.ID, "mode-value")
    box.send_keys(Keys.CONTROL, "a")
    box.send_keys("7")
    driver.find_element(By.ID, "add-shaper").click()
    wait_for(driver, lambda s: len(s["designs"]) == 3 and not s["pending"], what="three shapers")
    spec_box = driver.find_elements(By.CSS_SELECTOR, ".shaper input.spec")[2]
    spec_box.send_keys(Keys.CONTROL, "a")
    spec_box.send_keys("ei:vtol=0.02", Keys.TAB)
    before = wait_for(driver, lambda s: s["inputs"]["shapers"][2] == "ei:vtol=0.02" and not s["pending"],
                      what="the typed spec")
    url = driver.current_url
    assert "#" in url and "ei%3Avtol%3D0.02" in url
    open_page(driver, url)
    after = settled(driver)
    assert after["inputs"] == before["inputs"]
    assert after["mode"] == before["mode"] == {"cable_length_m": 7, "damping": 0}
    for a, b in zip(after["designs"], before["designs"]):
        assert a["spec"] == b["spec"] and a["result"]["amplitudes"] == b["result"]["amplitudes"]
        assert a["result"]["times"] == b["result"]["times"]
    assert after["plot_canvas"] == before["plot_canvas"]
    assert console_errors(driver) == []


@pytest.mark.parametrize("field,text,expect", [
    ("mode-value", "", "frequency: enter a number"),
    ("mode-value", "0", "frequency: 0 is out of range (> 0 Hz)"),
    ("mode-value", "abc", "is not a number"),
    ("damping", "-0.1", "damping: -0.1 is out of range"),
])
def test_designer_bad_mode_shows_a_message(driver, server, field, text, expect):
    open_page(driver, designer_url(server, {"by": "frequency", "value": "0.5", "damping": "0"}, ["zv", "zv-zo"]))
    settled(driver)
    box = driver.find_element(By.ID, field)
    box.send_keys(Keys.CONTROL, "a")
    box.send_keys(Keys.DELETE)
    if text:
        box.send_keys(text)
    s = wait_for(driver, lambda s: s["mode_error"] is not None, what="the mode error")
    assert expect in s["mode_error"]
    msg = driver.find_element(By.ID, "mode-msg")
    assert msg.is_displayed() and expect in msg.text
    # The page stays: the cards say why there is no design, the plots say why they wait.
    assert "mode" in driver.find_element(By.ID, "plot-msg").text
    assert len(driver.find_elements(By.CSS_SELECTOR, ".card")) == 2
    assert console_errors(driver) == []


@pytest.mark.parametrize("spec,expect", [
    ("zv:foo=1", "foo"),
    ("nosuchshaper", "nosuchshaper"),
    ("ei:vtol=2", "vtol"),
    ("", "empty spec"),
])
def test_designer_bad_spec_shows_the_library_message(driver, server, spec, expect):
    open_page(driver, designer_url(server, {"by": "cable", "value": "5", "damping": "0"}, ["zv", "ei"]))
    settled(driver)
    box = driver.find_elements(By.CSS_SELECTOR, ".shaper input.spec")[1]
    box.send_keys(Keys.CONTROL, "a")
    box.send_keys(Keys.DELETE)
    if spec:
        box.send_keys(spec)
    s = wait_for(driver, lambda s: s["designs"][1]["spec"] == spec and not s["pending"], what="the typed spec")
    err = s["designs"][1]["error"]
    assert err and expect in err
    assert expect in driver.find_elements(By.CSS_SELECTOR, ".shaper .msg")[1].text
    # The valid shaper is still designed and plotted.
    assert s["designs"][0]["result"] is not None and s["plots"]["freq"]["series"] == 1
    assert console_errors(driver) == []


def test_designer_exports(driver, server, cli_design):
    open_page(driver, designer_url(server, {"by": "cable", "value": "5", "damping": "0"}, ["zv-zo"]))
    s = settled(driver)
    assert driver.find_element(By.ID, "export-spec").get_attribute("value") == "zv-zo"
    cmd = driver.find_element(By.ID, "export-cli").get_attribute("value")
    assert cmd == "inshape design zv-zo --cable-length 5 --json"
    ref = cli_design("zv-zo", "--cable-length", "5")
    assert s["designs"][0]["result"]["amplitudes"] == pytest.approx(ref["amplitudes"], abs=1e-9)
    # The operator filter as C and Structured Text (issue 14's exporter in the module).
    if driver.find_element(By.ID, "filter-export").is_displayed():
        for button, ext in (("dl-c", ".c"), ("dl-st", ".st")):
            driver.find_element(By.ID, button).click()
            names = [a.text for a in driver.find_elements(By.CSS_SELECTOR, "#export-files a")]
            assert any(n.endswith(ext) for n in names), (button, names)
            assert driver.find_element(By.ID, "export-msg").text == ""
    assert console_errors(driver) == []


def test_designer_screenshot(driver, server):
    driver.set_window_size(1400, 1560)
    open_page(driver, designer_url(server, {"by": "cable", "value": "5", "damping": "0", "speed": "0.35"},
                                   ["zv", "ei", "zv-zo", "si-zo:insensitivity=0.3"]))
    settled(driver)
    time.sleep(0.3)
    driver.save_screenshot(screenshot_path("web_designer.png"))
    driver.set_window_size(1400, 1000)
    assert console_errors(driver) == []
