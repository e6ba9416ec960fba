"""tursiops.Simulation: the library's stepping API from Python."""

import math

import numpy as np
import pytest

import tursiops


def test_stepping_without_commands_is_simulate():
    kw = dict(pattern="IV", head_deg=30, duration=30)
    sim = tursiops.Simulation(**kw)
    steps = 0
    while sim.step():
        steps += 1
    assert sim.finished and sim.time_s == pytest.approx(30.0)
    assert steps + 1 == round(30 * 50)  # 50 Hz control intervals by default
    # Stepping takes 1 ms over the whole duration (no tolerance check): simulate with that
    # step, in full.
    result = sim.result()
    assert result["dt_s"] == 0.001
    assert result == tursiops.simulate(**kw, dt=0.001, full_duration=True)


def test_a_head_command_turns_the_robot_and_its_mirror_turns_it_back():
    rates = []
    for sign in (1, -1):
        sim = tursiops.Simulation(pattern="straight", duration=30, control_rate=10)
        sim.command("head_yaw", sign * 0.3)
        while sim.step():
            pass
        assert sim.joints["head_yaw"][0] == pytest.approx(sign * 0.3)
        rates.append(sim.result()["yaw_rate_rad_s"])
    assert rates[0] > 0.05
    assert rates[1] == pytest.approx(-rates[0], rel=1e-9)


def test_commands_are_clipped_to_the_urdf_limits():
    sim = tursiops.Simulation(duration=5, control_rate=10)
    lo, hi = sim.joint_limits["head_yaw"]
    sim.command("head_yaw", 10.0)
    for _ in range(20):
        sim.step()
    assert sim.joints["head_yaw"][0] == pytest.approx(hi)
    assert lo == -hi


def test_state_joints_forces_and_reset():
    sim = tursiops.Simulation(pattern="I", duration=5)
    s0 = sim.state
    assert set(s0) == {"x_m", "y_m", "z_m", "roll_rad", "pitch_rad", "yaw_rad",
                       "u_m_s", "v_m_s", "w_m_s", "p_rad_s", "q_rad_s", "r_rad_s"}
    assert set(sim.joints) == set(sim.joint_names)
    for _ in range(50):
        sim.step()
    assert sim.time_s == pytest.approx(1.0)
    f = sim.forces()
    assert f and all(len(w) == 6 and all(math.isfinite(x) for x in w) for w in f.values())
    first = sim.trajectory()
    sim.reset()
    assert sim.time_s == 0.0 and sim.state == s0
    for _ in range(50):
        sim.step()
    again = sim.trajectory()
    for k in first:
        np.testing.assert_array_equal(first[k], again[k])


def test_release_gives_the_joint_back_to_the_gait():
    kw = dict(pattern="III", head_deg=20, duration=10, control_rate=10)
    sim = tursiops.Simulation(**kw)
    sim.command("head_yaw", -0.5)
    sim.step()
    sim.release("head_yaw")
    for _ in range(30):
        sim.step()
    assert sim.joints["head_yaw"][0] == pytest.approx(math.radians(20), abs=1e-6)


def test_bad_use_raises():
    sim = tursiops.Simulation(duration=2)
    with pytest.raises(ValueError, match="no_such_joint"):
        sim.command("no_such_joint", 0.1)
    with pytest.raises(ValueError, match="head_yaw"):
        sim.command("head_yaw", math.nan)
    with pytest.raises(ValueError, match="^heading_deg: a stepped simulation"):
        tursiops.Simulation(heading_deg=30)
    with pytest.raises(ValueError, match="^control_rate=0: must be finite and positive"):
        tursiops.Simulation(control_rate=0)
    with pytest.raises(ValueError, match="^duration=-2: must be a finite positive number"):
        tursiops.Simulation(duration=-2)


def test_clipped_commands_are_counted_and_reset():
    sim = tursiops.Simulation(duration=2, control_rate=10)
    assert sim.clipped_commands == 0
    sim.command("head_yaw", 2.0)  # beyond the head's 40 deg limit
    sim.step()
    assert sim.clipped_commands >= 1
    sim.reset()
    assert sim.clipped_commands == 0
