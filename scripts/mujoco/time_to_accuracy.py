"""MuJoCo's cost and self-convergence on the work-precision standard case.

The standard case of `tursiops bench --work-precision`: the dolphin, Pattern IV (head
yawed 30 deg, the inner pectoral fin flapping at 1 Hz, both fins upright, the fluke
beating), 60 s, planar. This script builds MuJoCo's own model of the same robot from
robots/dolphin.urdf (links, joints, inertias), robots/dolphin.hydro.toml (the hull as an
ellipsoid of the body's length, width and height) and the default model's gait amplitudes
(models/paper-quasi-steady.toml, [gait_defaults]), with MuJoCo's ellipsoid fluid model
(added mass, viscous and quadratic drag, Kutta lift, Magnus force; MuJoCo documentation,
"Fluid forces") in water, the joints driven by position servos, and the body held to the
plane by two slide joints and a hinge.

MuJoCo's fluid model is not tursiops' quasi-steady hydrofoil model, so MuJoCo's error
cannot be measured against tursiops' reference. What it reports instead is MuJoCo's own
step-halving error: the final position at dt 1 ms against the final position at
dt 0.125 ms, both with MuJoCo's RK4 and the same servo targets (updated every 1 ms).

    python3 -m venv .venv && .venv/bin/pip install -r scripts/mujoco/requirements.txt
    .venv/bin/python scripts/mujoco/time_to_accuracy.py [--duration 60] [--json]
"""

import argparse
import json
import math
import sys
import time
import tomllib
import xml.etree.ElementTree as ET
from pathlib import Path

import mujoco

ROOT = Path(__file__).resolve().parents[2]
URDF = ROOT / "robots" / "dolphin.urdf"
HYDRO = ROOT / "robots" / "dolphin.hydro.toml"
MODEL = ROOT / "models" / "paper-quasi-steady.toml"

# Water: density kg/m^3 and dynamic viscosity Pa s (tursiops' 1e-6 m^2/s times the density).
DENSITY = 1000.0
VISCOSITY = 1e-3
# Position servos: stiffness N m/rad per joint family, critically damped for the inertia
# each drives (kv = 2 sqrt(kp I)); stiff enough to track a 1 Hz beat within a degree.
SERVO = {"head": (50.0, 1.1), "caudal": (50.0, 1.9), "pectoral": (5.0, 0.15)}


def vec(text, default="0 0 0"):
    return [float(v) for v in (text or default).split()]


def fmt(values):
    return " ".join(f"{v:.9g}" for v in values)


def mjcf(dt):
    """The MJCF text of the dolphin at time step `dt`."""
    urdf = ET.parse(URDF).getroot()
    hydro = tomllib.loads(HYDRO.read_text())
    body = hydro["body"]
    links = {link.get("name"): link for link in urdf.findall("link")}
    children = {}
    for joint in urdf.findall("joint"):
        children.setdefault(joint.find("parent").get("link"), []).append(joint)
    root = hydro["body"]["link"]

    def inertial(link):
        i = link.find("inertial")
        o = i.find("origin")
        if o is not None and any(vec(o.get("rpy"))):
            sys.exit(f"{URDF}: link {link.get('name')}: a rotated inertial is not handled")
        m = float(i.find("mass").get("value"))
        t = i.find("inertia").attrib
        full = [float(t[k]) for k in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz")]
        pos = vec(o.get("xyz") if o is not None else None)
        return f'<inertial pos="{fmt(pos)}" mass="{m:.9g}" fullinertia="{fmt(full)}"/>'

    def geoms(link):
        out = []
        if link.get("name") == root:
            half = [body["length_m"] / 2, body["width_m"] / 2, body["height_m"] / 2]
            return [f'<geom type="ellipsoid" size="{fmt(half)}" {FLUID}/>']
        for c in link.findall("collision"):
            o = c.find("origin")
            pos = fmt(vec(o.get("xyz") if o is not None else None))
            euler = fmt(vec(o.get("rpy") if o is not None else None))
            g = c.find("geometry")[0]
            if g.tag == "box":
                size = fmt([s / 2 for s in vec(g.get("size"))])
                out.append(f'<geom type="box" size="{size}" pos="{pos}" euler="{euler}" {FLUID}/>')
            elif g.tag == "sphere":
                out.append(f'<geom type="sphere" size="{g.get("radius")}" pos="{pos}" {FLUID}/>')
            elif g.tag == "cylinder":
                size = f'{g.get("radius")} {float(g.get("length")) / 2:.9g}'
                out.append(f'<geom type="cylinder" size="{size}" pos="{pos}" euler="{euler}" {FLUID}/>')
        return out

    def subtree(name, indent):
        pad = " " * indent
        lines = []
        for joint in children.get(name, []):
            child = joint.find("child").get("link")
            o = joint.find("origin")
            pos = fmt(vec(o.get("xyz") if o is not None else None))
            euler = fmt(vec(o.get("rpy") if o is not None else None))
            lines.append(f'{pad}<body name="{child}" pos="{pos}" euler="{euler}">')
            lines.append(f"{pad}  {inertial(links[child])}")
            if joint.get("type") in ("revolute", "continuous"):
                axis = fmt(vec(joint.find("axis").get("xyz"), "1 0 0"))
                limit = joint.find("limit")
                rng = ""
                if joint.get("type") == "revolute" and limit is not None:
                    rng = f' limited="true" range="{limit.get("lower")} {limit.get("upper")}"'
                lines.append(f'{pad}  <joint name="{joint.get("name")}" type="hinge" axis="{axis}"{rng}/>')
            lines += [f"{pad}  {g}" for g in geoms(links[child])]
            lines += subtree(child, indent + 2)
            lines.append(f"{pad}</body>")
        return lines

    servos = []
    for joint in urdf.findall("joint"):
        if joint.get("type") != "revolute":
            continue
        name = joint.get("name")
        family = "head" if name.startswith("head") else "caudal" if name == "caudal" else "pectoral"
        kp, kv = SERVO[family]
        servos.append(f'<position name="{name}" joint="{name}" kp="{kp}" kv="{kv}"/>')
    tree = "\n".join(subtree(root, 6))
    return f"""<mujoco model="dolphin">
  <compiler angle="radian" eulerseq="XYZ" autolimits="true"/>
  <option timestep="{dt}" integrator="RK4" density="{DENSITY}" viscosity="{VISCOSITY}" gravity="0 0 0"/>
  <worldbody>
    <body name="{root}">
      <joint name="surge" type="slide" axis="1 0 0"/>
      <joint name="sway" type="slide" axis="0 1 0"/>
      <joint name="yaw" type="hinge" axis="0 0 1"/>
      {inertial(links[root])}
      {"".join(geoms(links[root]))}
{tree}
    </body>
  </worldbody>
  <actuator>
    {chr(10).join("    " + s for s in servos).strip()}
  </actuator>
</mujoco>
"""


FLUID = 'fluidshape="ellipsoid" contype="0" conaffinity="0" mass="0"'


def smootherstep(t, ramp_s=2.0):
    if t >= ramp_s:
        return 1.0
    if t <= 0.0:
        return 0.0
    x = t / ramp_s
    return x * x * x * (x * (6.0 * x - 15.0) + 10.0)


def targets(t, gait):
    """Pattern IV to the left at time t: joint name -> angle (rad), ramped in over 2 s."""
    s = smootherstep(t)
    deg = math.radians
    return {
        "head_yaw": s * deg(30.0),
        "caudal": s * deg(gait["caudal_amplitude_deg"]) * math.sin(2 * math.pi * gait["caudal_frequency_hz"] * t),
        "pectoral_left_swing": s * deg(gait["pectoral_posture_deg"]),
        "pectoral_right_swing": s * deg(gait["pectoral_posture_deg"]),
        "pectoral_left_flap": s * deg(gait["flap_amplitude_deg"]) * math.sin(2 * math.pi * 1.0 * t),
        "pectoral_right_flap": 0.0,
        "head_pitch": 0.0,
    }


def run(dt, duration, gait):
    """Final (x, y, yaw), wall seconds and steps of a run at step dt; the servo targets
    change every 1 ms whatever the step."""
    model = mujoco.MjModel.from_xml_string(mjcf(dt))
    data = mujoco.MjData(model)
    ids = {model.actuator(i).name: i for i in range(model.nu)}
    sub = max(1, round(1e-3 / dt))
    n = round(duration / 1e-3)
    t0 = time.perf_counter()
    for k in range(n):
        for name, angle in targets(k * 1e-3, gait).items():
            if name in ids:
                data.ctrl[ids[name]] = angle
        mujoco.mj_step(model, data, nstep=sub)
    seconds = time.perf_counter() - t0
    q = data.qpos
    return (float(q[0]), float(q[1]), float(q[2])), seconds, n * sub


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--duration", type=float, default=60.0, help="simulated seconds (default 60)")
    p.add_argument("--json", action="store_true", help="print JSON")
    a = p.parse_args()
    if not (math.isfinite(a.duration) and a.duration > 0):
        sys.exit(f"--duration {a.duration}: must be positive and finite")
    gait = tomllib.loads(MODEL.read_text())["gait_defaults"]
    coarse, seconds, steps = run(1e-3, a.duration, gait)
    fine, fine_seconds, fine_steps = run(1.25e-4, a.duration, gait)
    error = math.hypot(coarse[0] - fine[0], coarse[1] - fine[1])
    path_m = math.hypot(coarse[0], coarse[1])
    out = {
        "mujoco": mujoco.__version__,
        "case": f"dolphin, Pattern IV, pectoral 1 Hz, head 30 deg, {a.duration:g} s, MuJoCo ellipsoid fluid model",
        "integrator": "RK4",
        "dt_s": 1e-3,
        "steps": steps,
        "seconds": seconds,
        "final_position_m": coarse[:2],
        "final_heading_rad": coarse[2],
        "step_halving_reference": {"dt_s": 1.25e-4, "steps": fine_steps, "seconds": fine_seconds},
        "position_error_against_dt_0.125ms_m": error,
        "distance_from_start_m": path_m,
    }
    if a.json:
        print(json.dumps(out, indent=2))
        return
    print(f"MuJoCo {out['mujoco']}: {out['case']}")
    print(f"RK4 at dt 1 ms: {steps} steps in {seconds:.2f} s; ends at ({coarse[0]:.3f}, {coarse[1]:.3f}) m, heading {coarse[2]:.3f} rad")
    print(f"RK4 at dt 0.125 ms: {fine_steps} steps in {fine_seconds:.2f} s")
    print(f"step-halving error of the 1 ms run's final position: {error:.3e} m")


if __name__ == "__main__":
    main()
