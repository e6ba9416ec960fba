"""tursiops.sweep: the CLI's sweep, from Python, on Rust threads."""

import pytest

import tursiops

FREQS = (0.5, 1, 1.5, 2)
HEADS = (10, 30)
CASES = [dict(pattern="IV", freq=f, head_deg=h, duration=30) for f in FREQS for h in HEADS]


def test_sweep_is_the_cli_sweep_bit_for_bit(cli_sweep):
    rows = tursiops.sweep(CASES)
    assert len(rows) == 8
    pairs = [(f, h) for f in FREQS for h in HEADS]
    assert rows == cli_sweep(pairs, "--pattern", "IV", "--duration", "30")
    assert [(r["pectoral_frequency_hz"], r["head_offset_deg"]) for r in rows] == [
        (f, h) for f in FREQS for h in HEADS
    ]


def test_sweep_does_not_depend_on_the_thread_count():
    assert tursiops.sweep(CASES[:4], threads=1) == tursiops.sweep(CASES[:4], threads=3)


def test_each_row_is_what_simulate_returns():
    assert tursiops.sweep([CASES[5]])[0] == tursiops.simulate(**CASES[5])


def test_a_refused_case_is_named_before_anything_runs():
    calls = []
    with pytest.raises(ValueError, match=r"^case 2: duration=-3: must be a finite positive number$"):
        tursiops.sweep([CASES[0], CASES[1], dict(duration=-3)], progress=lambda d, n: calls.append(d))
    assert calls == []
    with pytest.raises(TypeError, match="^case 0: sweep.. got an unexpected keyword argument 'frequency'"):
        tursiops.sweep([dict(frequency=1)])
    with pytest.raises(TypeError, match="^case 0: expected a dict"):
        tursiops.sweep([1, 2])


def test_a_failed_run_gives_an_error_row_and_the_others_go_on():
    rows = tursiops.sweep([CASES[0], dict(duration=0.5), CASES[1]])
    assert rows[0] == tursiops.simulate(**CASES[0])
    assert "error" in rows[1] and rows[1]["duration_s"] == 0.5 and "yaw_rate_rad_s" not in rows[1]
    assert rows[2]["head_offset_deg"] == 30


def test_progress_reports_every_case_in_order():
    seen = []
    tursiops.sweep(CASES[:3], threads=2, progress=lambda done, total: seen.append((done, total)))
    assert seen == [(1, 3), (2, 3), (3, 3)]


def test_threads_and_empty_sweeps():
    assert tursiops.sweep([]) == []
    for bad in (0, -1, 1.5, True):
        with pytest.raises(ValueError, match="threads"):
            tursiops.sweep(CASES[:1], threads=bad)
