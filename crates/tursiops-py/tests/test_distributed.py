"""tursiops.distributed.sweep on a local Ray of 2 CPUs."""

import pytest

import tursiops
import tursiops.distributed

ray = pytest.importorskip("ray")

CASES = [dict(pattern="IV", freq=f, head_deg=h, duration=30) for f in (0.5, 1, 1.5, 2) for h in (10, 30)]


# These two run before the module's Ray starts.


def test_bad_cases_are_refused_before_ray_starts():
    assert not ray.is_initialized()
    with pytest.raises(ValueError, match="^case 1: pattern=\"VI\": expected one of straight"):
        tursiops.distributed.sweep([CASES[0], dict(pattern="VI")])
    with pytest.raises(ValueError, match="cases_per_task"):
        tursiops.distributed.sweep(CASES, cases_per_task=0)
    assert not ray.is_initialized()


def test_a_sweep_starts_and_stops_its_own_ray_when_none_runs():
    assert not ray.is_initialized()
    rows = tursiops.distributed.sweep(CASES[:2], progress=False,
                                      init={"num_cpus": 2, "include_dashboard": False})
    assert rows == tursiops.sweep(CASES[:2])
    assert not ray.is_initialized()


@pytest.fixture(scope="module")
def local_ray():
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield
    ray.shutdown()


def test_ray_sweep_is_the_local_sweep_and_the_cli_sweep_bit_for_bit(local_ray, cli_sweep):
    seen = []
    rows = tursiops.distributed.sweep(CASES, progress=lambda d, n: seen.append(d))
    assert rows == tursiops.sweep(CASES)
    pairs = [(c["freq"], c["head_deg"]) for c in CASES]
    assert rows == cli_sweep(pairs, "--pattern", "IV", "--duration", "30")
    assert sorted(seen) == list(range(1, 9))


def test_chunked_tasks_and_failed_cases_keep_the_order(local_ray):
    cases = [CASES[0], dict(duration=0.5), CASES[3], CASES[6]]
    rows = tursiops.distributed.sweep(cases, cases_per_task=3, progress=False)
    assert rows == tursiops.sweep(cases)
    assert "error" in rows[1]
