"""The second new-user tester's findings 29, 33, 36, 42, 44 (a review round), from
Python: bounded shaper files, repeated CSV columns, Python's own hints, one filter shared by
threads, a simulation bounded in memory."""
import math
import threading
import time

import numpy as np
import pytest

import inshape


# --- 29: @FILE is read by chunks up to 16 MiB ---------------------------------------------------

def test_shaper_file_from_dev_zero_is_refused_at_once():
    m = inshape.mode(cable_length=5)
    t0 = time.monotonic()
    with pytest.raises(ValueError, match=r"@/dev/zero: larger than 16 MiB, not a shaper file"):
        inshape.shaper("@/dev/zero", m)
    assert time.monotonic() - t0 < 10  # read 16 MiB, not until memory runs out


def test_shaper_file_still_reads(tmp_path):
    m = inshape.mode(cable_length=5)
    zv = inshape.shaper("zv", m)
    path = tmp_path / "zv.json"
    path.write_text('{"amplitudes": %s, "times": %s, "times_unit": "s"}' % (list(zv.amplitudes), list(zv.times)))
    back = inshape.shaper("@" + str(path), m)
    np.testing.assert_array_equal(back.amplitudes, zv.amplitudes)
    np.testing.assert_array_equal(back.times, zv.times)


# --- 33: a header naming a column twice ---------------------------------------------------------

def _write_two_modes(path, header):
    with open(path, "w") as f:
        f.write(header + "\n")
        for i in range(400):
            t = i * 0.05
            f.write(f"{t},{0.05 * math.exp(-0.01 * t) * math.cos(2 * math.pi * 0.21 * t)},"
                    f"{0.03 * math.exp(-0.05 * t) * math.cos(2 * math.pi * 0.5 * t)}\n")


def test_read_csv_refuses_a_repeated_column(tmp_path):
    path = tmp_path / "r6.csv"
    _write_two_modes(path, "time,x,x")
    with pytest.raises(ValueError, match=r"r6.csv: line 1: column 'x' appears twice \(columns 2 and 3\)"):
        inshape.read_csv(str(path))
    _write_two_modes(path, "time,x,y")  # distinct names: both columns, each its own mode
    d = inshape.read_csv(str(path))
    assert sorted(d) == ["t", "x", "y"] and d["x"].size == 400
    fx = inshape.identify(d["t"], d["x"], method="free-decay").modes[0].frequency_hz
    fy = inshape.identify(d["t"], d["y"], method="free-decay").modes[0].frequency_hz
    assert fx == pytest.approx(0.21, rel=1e-3) and fy == pytest.approx(0.5, rel=1e-3)


def test_read_csv_refuses_a_signal_named_t(tmp_path):
    path = tmp_path / "tt.csv"
    _write_two_modes(path, "time,t,x")
    with pytest.raises(ValueError, match=r"signal column 2 is named 't'"):
        inshape.read_csv(str(path))


# --- 36: Python's hint, not the CLI's -----------------------------------------------------------

def test_read_csv_bad_row_names_the_python_keyword(tmp_path):
    path = tmp_path / "r3.csv"
    path.write_text("t,angle\n0,0.1\n0.02,nan\n0.04,0.08\n")
    with pytest.raises(ValueError) as e:
        inshape.read_csv(str(path))
    msg = str(e.value)
    assert "line 3: column 'angle' is not finite ('nan')" in msg
    assert "skip_bad_rows=True" in msg and "--skip-bad-rows" not in msg
    path.write_text("t,angle\n" + "".join(f"{i * 0.02},{math.cos(i * 0.1)}\n" for i in range(20)) + "0.5,nan\n")
    d = inshape.read_csv(str(path), skip_bad_rows=True)
    assert d["t"].size == 20


def test_identification_counts_rows():
    t = np.arange(400) * 0.05
    x = 0.05 * np.exp(-0.01 * t) * np.cos(2 * np.pi * 0.21 * t)
    r = inshape.identify(t, x, method="free-decay")
    assert r.rows == 400 and 16 <= r.samples <= 400  # samples: fitted, from the decay's start
    assert r.to_dict()["rows"] == 400
    assert r.modes[0].frequency_hz == pytest.approx(0.21, rel=1e-3)


# --- 42: one filter, two threads ----------------------------------------------------------------

def _filter():
    m = inshape.mode(cable_length=5)
    return inshape.OperatorFilter(0.001, m, inshape.shaper("zv", m), inshape.shaper("zv-zo", m))


def test_filter_shared_by_threads_equals_the_serial_run():
    rng = np.random.default_rng(4)
    cmd = rng.choice([0.0, 0.35, -0.35, 0.1], size=50_000)
    blocks = 4  # per thread; every block is the same command, so any order of whole blocks is one result
    serial = _filter()
    for _ in range(2 * blocks):
        serial.update_block(cmd)
    want = serial.update_block(np.zeros(10_000)).position[-1]
    shared = _filter()
    errors = []

    def work():
        try:
            for _ in range(blocks):
                shared.update_block(cmd)
        except Exception as e:  # pragma: no cover - reported below
            errors.append(e)

    threads = [threading.Thread(target=work) for _ in range(2)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert not errors
    got = shared.update_block(np.zeros(10_000)).position[-1]
    assert got == want  # bitwise: whole blocks one after another, never interleaved


def test_single_updates_and_reset_wait_for_a_running_block():
    f = _filter()
    cmd = np.full(200_000, 0.35)
    done = threading.Event()

    def block():
        f.update_block(cmd)
        done.set()

    th = threading.Thread(target=block)
    th.start()
    out = [f.update(0.35) for _ in range(100)]  # interleaved with the block's samples: serialized
    th.join()
    assert done.is_set() and all(math.isfinite(o.velocity) for o in out)
    f.reset()
    assert f.update(0.0).position == 0.0


# --- 44: a simulation is bounded in memory ------------------------------------------------------

def test_simulate_output_samples_bounded_in_memory():
    crane = inshape.CraneParameters()
    cmd = inshape.VelocityProfile.trapezoid(0, 0.35, 1, 5)
    t0 = time.monotonic()
    with pytest.raises(ValueError) as e:
        inshape.simulate(crane, cmd, output_period=1e-7)
    assert time.monotonic() - t0 < 5  # refused before allocating
    msg = str(e.value)
    assert "end_time 80 s / output_period 1e-07 s = 8e+08 output samples to store, at most 1e+07" in msg
    assert "an output_period >= 8e-06 s" in msg
    traj = inshape.simulate(crane, cmd, end_time=10.0, output_period=1e-5)  # 1e6 samples: fine
    assert len(traj) == pytest.approx(1e6, abs=2)
