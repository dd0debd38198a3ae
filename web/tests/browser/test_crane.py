"""The drive-the-crane page (web/pages/crane.html) in headless Chromium: scripted key presses drive the
crane through the real OperatorFilter; the seed's stop-now claims for ZV-ZO against the unshaped ghost
crane; the predicted-stop marker; the task score; bad input; a screenshot."""
import time
from urllib.parse import urlencode

import pytest
from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.common.by import By
from selenium.webdriver.common.keys import Keys
from selenium.webdriver.support.ui import Select

from conftest import app_state, console_errors, open_page, screenshot_path, wait_for

VMAX, RAMP, CABLE = 0.35, 0.5, 5.0


def crane_url(server, manual=True, **params):
    q = {"clock": "manual"} if manual else {}
    q.update({"cable": CABLE, "vmax": VMAX, "ramp": RAMP, **params})
    return f"{server}/crane.html?" + urlencode(q)


def keys(driver):
    return ActionChains(driver)


def advance(driver, seconds):
    assert driver.execute_script(f"return window.inshapeApp.advance({seconds})")
    return app_state(driver)


def stop_now_run(driver, server, preset, cruise=12.0, settle=25.0):
    """Hold -> for `cruise` s of simulated time, release (stop now), let both cranes come to rest."""
    open_page(driver, crane_url(server, preset=preset))
    s = app_state(driver)
    assert s["error"] is None, s["error"]
    driver.find_element(By.ID, "scene").click()
    keys(driver).key_down(Keys.ARROW_RIGHT).perform()
    moving = advance(driver, cruise)
    keys(driver).key_up(Keys.ARROW_RIGHT).perform()
    stopped = advance(driver, 0.001)
    rest = advance(driver, settle)
    return moving, stopped, rest


def test_crane_loads_without_console_errors(driver, server):
    open_page(driver, f"{server}/crane.html")
    s = app_state(driver)
    assert s["page"] == "crane" and s["clock"] == "real" and s["crane"] is not None
    assert s["design"]["accel_spec"] == "zv" and s["design"]["decel_spec"] == "zv-zo"
    time.sleep(0.5)
    assert console_errors(driver) == []
    assert driver.find_element(By.ID, "nav-designer").get_attribute("href").endswith("index.html")


def test_real_key_presses_drive_the_crane_in_real_time(driver, server):
    open_page(driver, crane_url(server, manual=False))
    driver.find_element(By.ID, "scene").click()
    t0 = app_state(driver)["crane"]["t"]
    keys(driver).key_down(Keys.ARROW_RIGHT).perform()
    s = wait_for(driver, lambda s: s["crane"]["trolley_x"] > 0.3, timeout=20, what="the crane to move right")
    assert s["keys"]["right"] and s["crane"]["command"] == VMAX
    keys(driver).key_up(Keys.ARROW_RIGHT).perform()
    s = wait_for(driver, lambda s: s["crane"]["command"] == 0 and s["crane"]["rest"]["since"] is not None,
                 timeout=20, what="the crane to stop")
    assert s["crane"]["t"] > t0 + 1.0  # the simulation ran on the page's own clock
    x_stop = s["crane"]["trolley_x"]
    # Left drives back; Space stops while the key is still held.
    keys(driver).key_down(Keys.ARROW_LEFT).perform()
    wait_for(driver, lambda s: s["crane"]["trolley_x"] < x_stop - 0.1, timeout=20, what="the crane to move left")
    keys(driver).send_keys(Keys.SPACE).perform()
    s = wait_for(driver, lambda s: s["stop_latch"] and s["crane"]["command"] == 0, what="Space to stop")
    keys(driver).key_up(Keys.ARROW_LEFT).perform()
    assert console_errors(driver) == []


def test_zv_zo_stop_overtravel_equals_unshaped_and_sway_vanishes(driver, server):
    moving, stopped, rest = stop_now_run(driver, server, "zv/zv-zo")
    assert moving["crane"]["command"] == VMAX and abs(moving["crane"]["trolley_v"] - VMAX) < 1e-9
    ref = stopped["crane"]["stop_ref"]
    assert ref is not None, "the release was not seen as a stop-now command"
    c, g = rest["crane"], rest["ghost"]
    assert c["rest"]["since"] is not None and g["rest"]["since"] is not None
    over = c["trolley_x"] - ref["x"]
    ghost_over = g["trolley_x"] - ref["ghost_x"]
    # The unshaped crane with the drive's ramp stops V Tr / 2 beyond the stop-now position (seed
    # Section III), less half a sample of the discrete ramp.
    assert ghost_over == pytest.approx(VMAX * RAMP / 2, abs=VMAX * 0.002)
    # Seed Section IV-A: the ZV-ZO deceleration stops where the unshaped crane stops, within 1 mm ...
    assert abs(over - ghost_over) < 1e-3, (over, ghost_over)
    # ... and leaves (almost) no sway: below 1 % of the unshaped residual (measured at rest, >= 20 s).
    assert rest["crane"]["t"] - c["rest"]["since"] > 15
    assert g["rest"]["residual_sway"] > 0.01
    assert c["rest"]["residual_sway"] < 0.01 * g["rest"]["residual_sway"], (c["rest"], g["rest"])
    # The predicted-stop marker said where it would stop, at the stop command and at rest.
    assert abs(ref["predicted_stop"] - c["trolley_x"]) < 1e-3
    assert abs(c["marker_x"] - c["trolley_x"]) < 1e-3
    assert abs(ref["ghost_predicted_stop"] - g["trolley_x"]) < 1e-3
    assert abs(c["overtravel_vs_unshaped"]) < 1e-3
    assert console_errors(driver) == []


def test_zv_decel_overtravels_where_zv_zo_does_not(driver, server):
    # The contrast that makes the test above meaningful: a ZV deceleration overtravels the unshaped
    # stop by V * tau/4 (seed eq 1: the ZV's sum A_i t_i = T/4), which the marker also predicts.
    _, stopped, rest = stop_now_run(driver, server, "zv/zv", settle=15.0)
    ref = stopped["crane"]["stop_ref"]
    over = (rest["crane"]["trolley_x"] - ref["x"]) - (rest["ghost"]["trolley_x"] - ref["ghost_x"])
    period = 2 * 3.141592653589793 * (CABLE / 9.80665) ** 0.5
    assert over == pytest.approx(VMAX * period / 4, abs=1e-3)
    assert abs(ref["predicted_stop"] - rest["crane"]["trolley_x"]) < 1e-3
    assert console_errors(driver) == []


def drive_to_target(driver, target):
    """Hold -> and let go when the marker (where it stops if released now) reaches the target."""
    driver.find_element(By.ID, "scene").click()
    keys(driver).key_down(Keys.ARROW_RIGHT).perform()
    for _ in range(4000):
        s = app_state(driver)
        gap = target - s["crane"]["predicted_stop"]
        if gap <= 0:
            break
        advance(driver, 0.02 if gap < 0.2 else 0.25)
    keys(driver).key_up(Keys.ARROW_RIGHT).perform()


def test_task_run_is_scored(driver, server):
    target = 3.0
    open_page(driver, crane_url(server, preset="zv/zv-zo", target=target, tol=0.1))
    drive_to_target(driver, target)
    s = advance(driver, 20)
    assert len(s["results"]) == 1, s["run"]
    r = s["results"][0]
    assert r["shaping"] == "zv / zv-zo"
    assert 5 < r["settle_time_s"] < 30
    # Stopped on the target, the payload still swings ahead during the ZV-ZO stop (seed Fig. 8:
    # less than unshaped, not zero): up to about V / w = 0.25 m at 5 m.
    assert 0.02 < r["overshoot_m"] < 0.4 and 0.5 < r["peak_sway_deg"] < 5
    assert abs(s["crane"]["payload_x"] - target) < 0.1
    rows = driver.find_elements(By.CSS_SELECTOR, "#results tbody tr")
    assert len(rows) == 1 and "zv-zo" in rows[0].text
    # A second run with another shaping adds a row.
    Select(driver.find_element(By.ID, "preset")).select_by_value("unshaped")
    s = app_state(driver)
    assert s["run"]["n"] == 2 and s["crane"]["trolley_x"] == 0
    assert console_errors(driver) == []


def test_hoisting_retunes_the_filter(driver, server):
    open_page(driver, crane_url(server, preset="zv/zv-zo"))
    driver.find_element(By.ID, "scene").click()
    keys(driver).key_down(Keys.ARROW_RIGHT).perform()
    advance(driver, 5.0)                     # the ZV acceleration is over: no sway while cruising
    keys(driver).key_down(Keys.ARROW_DOWN).perform()
    advance(driver, 2.0)                     # lower the payload 1 m at 0.5 m/s
    keys(driver).key_up(Keys.ARROW_DOWN).perform()
    s = advance(driver, 2.0)
    assert s["crane"]["cable_length_m"] == pytest.approx(CABLE + 1.0, abs=0.01)
    assert s["design"]["mode"]["cable_length_m"] == pytest.approx(CABLE + 1.0, abs=0.01)
    assert s["run"]["retuned"] and s["error"] is None, s["error"]
    keys(driver).key_up(Keys.ARROW_RIGHT).perform()
    s = advance(driver, 20)
    # Retuned for the longer cable, the ZV-ZO stop still leaves almost no sway next to the ghost's.
    assert s["ghost"]["rest"]["residual_sway"] > 0.01
    assert s["crane"]["rest"]["residual_sway"] < 0.02 * s["ghost"]["rest"]["residual_sway"]
    assert console_errors(driver) == []


def test_estop_stops_and_the_crane_drives_again(driver, server):
    open_page(driver, crane_url(server, preset="zv/zv-zo"))
    driver.find_element(By.ID, "scene").click()
    keys(driver).key_down(Keys.ARROW_RIGHT).perform()
    advance(driver, 6)
    keys(driver).send_keys("e").perform()
    s = advance(driver, 0.01)
    assert s["estop_latch"] and s["crane"]["command"] == 0  # the held key no longer drives
    assert "E-STOP" in driver.find_element(By.ID, "r-status").text
    s = advance(driver, 10)
    assert s["crane"]["rest"]["since"] is not None
    x = s["crane"]["trolley_x"]
    keys(driver).key_up(Keys.ARROW_RIGHT).perform()
    keys(driver).key_down(Keys.ARROW_RIGHT).perform()  # a new press after the E-stop, at rest
    s = advance(driver, 3)
    keys(driver).key_up(Keys.ARROW_RIGHT).perform()
    assert not s["estop_latch"] and s["crane"]["trolley_x"] > x + 0.3
    assert s["run"]["estop"]
    assert console_errors(driver) == []


@pytest.mark.parametrize("field,text,expect", [
    ("cable", "", "cable length: enter a number"),
    ("cable", "0", "cable length: 0 is out of range"),
    ("zeta", "-0.2", "damping: -0.2 is out of range"),
    ("decel-spec", "zv-zo:foo=1", "foo"),
])
def test_crane_bad_input_shows_a_message(driver, server, field, text, expect):
    open_page(driver, crane_url(server))
    box = driver.find_element(By.ID, field)
    box.send_keys(Keys.CONTROL, "a")
    box.send_keys(Keys.DELETE)
    box.send_keys(text, Keys.ENTER)
    s = wait_for(driver, lambda s: s["error"] is not None, what="the error")
    assert expect in s["error"]
    shown = driver.find_element(By.ID, "crane-msg").text + driver.find_element(By.ID, "shaping-msg").text
    assert expect in shown
    # Issue 25: the previous run does not keep going under settings the page rejected: the run
    # stops, the page says so (not blank), and nothing drives until a valid setting starts a new run.
    assert not s["running"] and s["crane"] is None and s["phase"] == "stopped"
    assert "Stopped" in driver.find_element(By.ID, "task-line").text
    assert driver.execute_script("return window.inshapeApp.advance(1)") is False
    assert console_errors(driver) == []


def test_crane_screenshot(driver, server):
    driver.set_window_size(1400, 960)
    open_page(driver, crane_url(server, preset="zv/zv-zo", target=4))
    drive_to_target(driver, 4)
    advance(driver, 20)
    # Second run to a farther target, caught just after the stop: the ZV-ZO crane is still on its
    # target while the unshaped ghost, stopped 0.39 m on, swings.
    box = driver.find_element(By.ID, "target")
    box.send_keys(Keys.CONTROL, "a")
    box.send_keys("9", Keys.ENTER)
    drive_to_target(driver, 9)
    s = advance(driver, 3.2)
    assert len(s["results"]) == 1 and s["run"]["n"] == 2
    time.sleep(0.2)
    driver.save_screenshot(screenshot_path("web_crane.png"))
    driver.set_window_size(1400, 1000)
    assert console_errors(driver) == []
