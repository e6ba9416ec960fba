"""tursiops from Python: one run, a sweep, a stepped run, the gym task and a Ray sweep.

    pip install ./crates/tursiops-py[gym,ray]     # from a clone, in a virtual environment
    python examples/python/quickstart.py
"""

import math

import gymnasium as gym
import numpy as np

import tursiops
import tursiops.distributed
import tursiops.gym  # registers tursiops/DolphinHeading-v0


def main():
    # One case: the record `tursiops simulate --json` prints, plus the trajectory.
    r = tursiops.simulate(pattern="III", head_deg=20, duration=60, trajectory=True)
    t = r["trajectory"]
    print(f"Pattern III, head 20 deg: yaw rate {r['yaw_rate_rad_s']:.4f} rad/s, "
          f"radius {r['radius_m']:.3f} m, {len(t['t_s'])} rows, "
          f"ends at ({t['x_m'][-1]:.2f}, {t['y_m'][-1]:.2f}) m")

    # A sweep on Rust threads, the GIL released.
    cases = [dict(pattern="IV", freq=1, head_deg=h, duration=60) for h in (10, 20, 30, 40)]
    for c, row in zip(cases, tursiops.sweep(cases)):
        print(f"Pattern IV, head {c['head_deg']:>2} deg: yaw rate {row['yaw_rate_rad_s']:.4f} rad/s")

    # Stepping: hold the head at 0.3 rad for 10 s, then give it back to the gait.
    sim = tursiops.Simulation(pattern="straight", duration=30, control_rate=10)
    sim.command("head_yaw", 0.3)
    while sim.step():
        if sim.time_s >= 10 and sim.time_s < 10.05:
            sim.release("head_yaw")
    print(f"stepped: heading {math.degrees(sim.state['yaw_rad']):.1f} deg after 30 s")

    # The gymnasium task with a proportional steer on the heading error.
    env = gym.make("tursiops/DolphinHeading-v0")
    obs, info = env.reset(seed=0, options={"target_deg": 120})
    total = 0.0
    done = False
    while not done:
        error = math.atan2(obs[0], obs[1])
        action = np.clip([2 * error - 0.5 * obs[2], 2 * error], -1, 1)
        obs, reward, terminated, truncated, info = env.step(action)
        total += reward
        done = terminated or truncated
    print(f"gym: return {total:.1f}, heading error at the end "
          f"{math.degrees(info['heading_error_rad']):.1f} deg")

    # The same sweep as Ray tasks (a local Ray here; address="auto" on a cluster).
    rows = tursiops.distributed.sweep(cases, progress=False,
                                      init={"num_cpus": 2, "include_dashboard": False})
    print("Ray sweep equals the local one:", rows == tursiops.sweep(cases))


if __name__ == "__main__":
    main()
