"""tursiops.simulate against the command line: same records, same messages."""

import csv
import io
import math

import numpy as np
import pytest

import tursiops


def test_simulate_returns_the_cli_record_bit_for_bit(cli_json):
    py = tursiops.simulate(pattern="III", head_deg=20, duration=60)
    assert py == cli_json("simulate", "--pattern", "III", "--head-deg", "20", "--duration", "60", "--json")
    assert py["yaw_rate_rad_s"] > 0.1  # head to the left: a left turn


def test_every_keyword_is_a_cli_option_and_numbers_round_trip(cli_json):
    kw = dict(
        pattern="IV",
        freq=1.25,
        head_deg=-17.5,
        duration=20.0,
        dt=0.002,
        direction="right",
        integrator="dopri5",
        rtol=1e-7,
        caudal_amp_deg=25,
        initial_twist=(0.1, 0.0, 0.0, 0.0, 0.0, 0.01),
    )
    args = ["simulate", "--json", "--pattern", "IV", "--freq", "1.25", "--head-deg=-17.5",
            "--duration", "20", "--dt", "0.002", "--direction", "right",
            "--integrator", "dopri5", "--rtol", "1e-7", "--caudal-amp-deg", "25",
            "--initial-twist", "0.1,0,0,0,0,0.01"]
    assert tursiops.simulate(**kw) == cli_json(*args)


def test_a_held_rudder_turns_the_remus_as_the_cli_does(cli_json):
    from conftest import ROOT

    remus = str(ROOT / "robots" / "remus100.urdf")
    py = tursiops.simulate(robot=remus, hold={"rudder": 10}, six_dof=True, dt=0.01, duration=120)
    assert py == cli_json("simulate", "--robot", remus, "--hold", "rudder=10", "--six-dof",
                          "--dt", "0.01", "--duration", "120", "--json")
    assert py["model"] == "remus100-fossen"
    assert py["yaw_rate_rad_s"] < -0.1  # trailing edge to starboard: a right turn
    assert py["time_to_90_deg_s"] > 10 and py["tactical_diameter_m"] > 40
    slow = tursiops.simulate(robot=remus, hold={"rudder": 10}, hold_rpm={"propeller": 1000},
                             six_dof=True, dt=0.01, duration=120)
    assert slow["speed_m_s"] < py["speed_m_s"]
    with pytest.raises(ValueError, match="outside the joint's limits"):
        tursiops.simulate(robot=remus, hold={"rudder": 20}, six_dof=True, dt=0.01, duration=5)
    with pytest.raises(TypeError, match="dict"):
        tursiops.simulate(robot=remus, hold=10)


def test_heading_control_record_matches_the_cli(cli_json):
    py = tursiops.simulate(heading_deg=60, duration=30)
    assert py == cli_json("simulate", "--heading-deg", "60", "--duration", "30", "--json")
    assert {"heading_error_deg", "settling_time_s", "overshoot_deg"} <= set(py)


@pytest.mark.parametrize(
    "kwargs, args, message",
    [
        (dict(duration=-1), ["--duration=-1"], "duration=-1: must be a finite positive number"),
        (dict(pattern="V"), ["--pattern", "V"], 'pattern="V": expected one of straight, I, II, III, IV'),
        (dict(freq=[1, 2]), ["--freq", "1,2"], "freq: one value per case"),
        (dict(model="no/such/model.toml"), ["--model", "no/such/model.toml"], "no/such/model.toml: cannot read"),
        (dict(integrator="leapfrog"), ["--integrator", "leapfrog"], 'integrator="leapfrog": expected one of rk4'),
        (dict(dt=0.5, duration=10), ["--dt", "0.5", "--duration", "10"], "dt=0.5: too coarse for the gait"),
        (dict(tank="paper"), ["--tank", "paper"], "tank=walls: tank walls need the rapier integrator"),
        (dict(freq=math.nan, pattern="I"), ["--freq", "NaN", "--pattern", "I"], "freq=NaN: must be positive"),
    ],
)
def test_bad_input_raises_value_error_naming_the_keyword_where_the_cli_refuses_it(kwargs, args, message, cli_error):
    with pytest.raises(ValueError) as e:
        tursiops.simulate(**kwargs)
    assert str(e.value).startswith(message), str(e.value)
    assert "\n" not in str(e.value)
    with pytest.raises(ValueError):
        tursiops.check(**kwargs)
    cli_error("simulate", *args)  # refused there too (exit status 2)


def test_python_level_mistakes_are_type_errors():
    with pytest.raises(TypeError, match="unexpected keyword argument 'head'"):
        tursiops.simulate(head=20)
    with pytest.raises(TypeError, match="six_dof"):
        tursiops.simulate(six_dof="yes")
    with pytest.raises(TypeError, match="duration"):
        tursiops.simulate(duration=True)
    with pytest.raises(TypeError, match="dict"):
        tursiops.simulate(freq={"a": 1})


def test_the_keywords_are_the_library_table_and_json_is_not_one():
    assert "json" not in tursiops.options()
    with pytest.raises(TypeError):
        tursiops.simulate(json=True)
    assert "head_deg" in tursiops.options() and tursiops.options()["head_deg"]
    assert set(tursiops.options()) == set(tursiops.Case.__annotations__)
    assert tursiops.__version__ and tursiops.__version__[0].isdigit()


def test_out_writes_the_trajectory_csv_that_analyze_reads(cli_json, tmp_path):
    out = tmp_path / "run.csv"
    r = tursiops.simulate(pattern="III", head_deg=20, duration=20, out=out)
    assert "trajectory" not in r
    a = cli_json("analyze", "--trajectory", out, "--json")
    assert a["yaw_rate_rad_s"] == pytest.approx(r["yaw_rate_rad_s"], rel=1e-3)
    assert not [p for p in tmp_path.iterdir() if p.name.endswith("tursiops-partial")]


def test_a_failed_run_raises_runtime_error():
    # Half a second is shorter than the metrics' averaging needs.
    with pytest.raises(RuntimeError):
        tursiops.simulate(duration=0.5)


def test_trajectory_is_the_cli_csv(cli, tmp_path):
    py = tursiops.simulate(pattern="I", duration=10, trajectory=True, record=["attitude", "joints"])
    out = tmp_path / "run.csv"
    code, _, err = cli("simulate", "--pattern", "I", "--duration", "10", "--out", out, "--record", "attitude,joints")
    assert code == 0, err
    lines = [l for l in out.read_text().splitlines() if not l.startswith("#")]
    rows = list(csv.DictReader(io.StringIO("\n".join(lines))))
    t = py["trajectory"]
    assert set(t) == set(rows[0])
    for k, v in t.items():
        assert isinstance(v, np.ndarray) and v.dtype == np.float64
        assert v.tolist() == [float(r[k]) for r in rows], k
    assert np.all(np.isfinite(np.stack(list(t.values()))))
    assert "trajectory" not in tursiops.simulate(pattern="I", duration=10)


def test_mirror_symmetry_through_the_bindings():
    left = tursiops.simulate(pattern="IV", head_deg=30, duration=30, trajectory=True)
    right = tursiops.simulate(pattern="IV", head_deg=30, duration=30, direction="right", trajectory=True)
    assert right["yaw_rate_rad_s"] == pytest.approx(-left["yaw_rate_rad_s"], rel=1e-9)
    np.testing.assert_allclose(right["trajectory"]["y_m"], -left["trajectory"]["y_m"], atol=1e-9)


def test_the_docstring_examples_hold():
    import doctest

    failed, tried = doctest.testmod(tursiops)
    assert tried >= 6 and failed == 0


def test_robot_model_and_gait_objects_load_inspect_and_drive_a_run(cli_json, tmp_path):
    robot = tursiops.Robot()
    assert robot.source is None and robot.mass_kg == pytest.approx(cli_json("robot", "--json")["mass_kg"])
    assert "head_yaw" in [name for name, _ in robot.joints]
    fish = tursiops.Robot("robots/fish.hydro.toml")
    assert fish.name != robot.name
    hull = tursiops.Model("models/hull.toml")
    assert hull.source is not None and hull.name
    assert "quasi-steady" in tursiops.Model().components
    assert tursiops.Model("none").components == []
    by_object = tursiops.simulate(model=hull, pattern="II", freq=2, duration=40)
    by_path = tursiops.simulate(model="models/hull.toml", pattern="II", freq=2, duration=40)
    assert by_object == by_path
    g = tursiops.Gait(pattern="IV", head_deg=30, freq=1.5)
    assert g.pattern == "IV" and g.settings()["pectoral_frequency_hz"] == 1.5
    with pytest.raises(ValueError, match="no/such.hydro.toml"):
        tursiops.Robot("no/such.hydro.toml")
    with pytest.raises(ValueError, match="beyond the joint limit"):
        tursiops.Gait(pattern="III", head_deg=1000)
