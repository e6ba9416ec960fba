#!/usr/bin/env python3
"""The REMUS 100 turning circle in Fossen's Python Vehicle Simulator, the reference that
tursiops' REMUS model is compared with (reference/remus100-fossen.toml).

    git clone https://github.com/cybergalactic/PythonVehicleSimulator /tmp/pvs
    python3 -m venv .venv && .venv/bin/pip install numpy matplotlib   # the simulator imports both
    .venv/bin/python scripts/fossen/remus_turning_circle.py /tmp/pvs > reference/remus100-fossen.toml

The simulator is not a dependency of tursiops or of its tests: this script drives its
`remus100` class with a held rudder, the stern planes at zero and the propeller at
1525 rpm, integrating as its own main loop does (`remus100.dynamics`, then
`gnc.attitudeEuler`, Euler's method), at two sample times to show that the steady turn
no longer depends on the step. The steady turn is the mean over the last 60 s of a 300 s
run: yaw rate, speed over ground, radius (speed over yaw rate), pitch; and, from the
start, the time to 90 deg of heading change and the tactical diameter (the largest
lateral excursion at the point 180 deg from the start heading).
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

RPM = 1525.0
RUDDERS_DEG = (5.0, 10.0, 15.0)
DURATION_S = 300.0
STEADY_S = 60.0
SAMPLE_TIMES_S = (0.02, 0.005)


def turning_circle(remus100, attitude_euler, rudder_deg: float, h: float) -> dict:
    vehicle = remus100()
    eta = np.zeros(6)
    nu = np.array(vehicle.nu, float)
    u_actual = np.array(vehicle.u_actual, float)
    u_control = np.array([math.radians(rudder_deg), 0.0, RPM])
    n = int(round(DURATION_S / h))
    t = np.arange(n + 1) * h
    x = np.empty(n + 1)
    y = np.empty(n + 1)
    psi = np.empty(n + 1)
    theta = np.empty(n + 1)
    r = np.empty(n + 1)
    speed = np.empty(n + 1)
    for i in range(n + 1):
        x[i], y[i], theta[i], psi[i] = eta[0], eta[1], eta[4], eta[5]
        r[i] = nu[5]
        speed[i] = math.sqrt(nu[0] ** 2 + nu[1] ** 2 + nu[2] ** 2)
        if i == n:
            break
        nu, u_actual = vehicle.dynamics(eta, nu, u_actual, u_control, h)
        eta = attitude_euler(eta, nu, h)
    steady = t >= DURATION_S - STEADY_S
    yaw_rate = float(np.mean(r[steady]))
    mean_speed = float(np.mean(speed[steady]))
    heading = np.unwrap(psi) - psi[0]
    turned = np.abs(heading)
    i90 = int(np.argmax(turned >= math.pi / 2)) if np.any(turned >= math.pi / 2) else None
    i180 = int(np.argmax(turned >= math.pi)) if np.any(turned >= math.pi) else None
    return {
        "yaw_rate_rad_s": yaw_rate,
        "speed_m_s": mean_speed,
        "radius_m": mean_speed / abs(yaw_rate),
        "pitch_deg": math.degrees(float(np.mean(theta[steady]))),
        "time_to_90_deg_s": None if i90 is None else float(t[i90]),
        "tactical_diameter_m": None if i180 is None else float(abs(y[i180])),
    }


def main() -> None:
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    sys.path.insert(0, str(Path(sys.argv[1]) / "src"))
    from python_vehicle_simulator.lib.gnc import attitudeEuler
    from python_vehicle_simulator.vehicles.remus100 import remus100

    runs = {
        (d, h): turning_circle(remus100, attitudeEuler, d, h)
        for d in RUDDERS_DEG
        for h in SAMPLE_TIMES_S
    }
    fine = SAMPLE_TIMES_S[-1]
    import subprocess

    version = subprocess.run(
        ["git", "-C", sys.argv[1], "rev-parse", "--short", "HEAD"],
        capture_output=True, text=True,
    ).stdout.strip() or "unknown"
    print("# The REMUS 100 turning circle in Fossen's Python Vehicle Simulator")
    print(f"# (cybergalactic/PythonVehicleSimulator at upstream {version}, vehicles/remus100.py), made by")
    print("# scripts/fossen/remus_turning_circle.py: rudder held, stern planes 0,")
    print(f"# propeller {RPM:.0f} rpm, {DURATION_S:.0f} s from the class's initial state, Euler")
    print(f"# at {fine} s; the steady values are means over the last {STEADY_S:.0f} s.")
    print(f"# `step_change` is the largest relative change of a value from a run at {SAMPLE_TIMES_S[0]} s.")
    print("# Fossen's frames: NED world, body x forward, y starboard, z down; a positive rudder")
    print("# angle gives a positive yaw rate (clockwise seen from above), pitch positive nose up.")
    for d in RUDDERS_DEG:
        a, b = runs[(d, fine)], runs[(d, SAMPLE_TIMES_S[0])]
        print()
        print("[[turn]]")
        print(f"rudder_deg = {d}")
        print(f"propeller_rpm = {RPM:.0f}")
        print(f"sample_time_s = {fine}")
        for k, v in a.items():
            print(f"{k} = {'nan' if v is None else repr(v)}")
        changes = {
            k: abs(a[k] - b[k]) / abs(a[k])
            for k in a
            if a[k] is not None and b[k] is not None and a[k] != 0
        }
        print(f"step_change = {max(changes.values()):.2e}")


if __name__ == "__main__":
    main()
