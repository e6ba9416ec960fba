"""tursiops: fin hydrodynamics and turning manoeuvres of bionic underwater robots.

The Python face of the Rust library and command-line tool. Every function takes the
settings of one simulation as keyword arguments (:class:`Case` lists them, with their
types: ``pattern="III"``, ``head_deg=20``, ``duration=60`` ...), which the library puts
onto its simulation spec, checks (a refused value raises :class:`ValueError` naming its
keyword) and runs with the same code as the command line, so the numbers are the same,
bit for bit. Results are :class:`RunSummary` (or :class:`HeadingSummary`) dicts with the
fields of ``tursiops simulate --json``.

>>> import tursiops
>>> r = tursiops.simulate(pattern="III", head_deg=20, duration=60)
>>> r["yaw_rate_rad_s"] > 0  # head to the left: turning left
True
>>> sorted(r)[:3]
['cycles', 'direction', 'dt_s']

* :func:`simulate` runs one case; ``trajectory=True`` adds its trajectory as NumPy arrays,
  ``out=`` writes it as the command line's ``--out`` CSV.
* :func:`sweep` runs many on Rust threads with the GIL released.
* :class:`Simulation` steps one under your own commands.
* :class:`Robot`, :class:`Model` and :class:`Gait` load a robot, a force model and a gait
  for you to inspect (and to pass as ``robot=`` and ``model=``).
* :mod:`tursiops.gym` registers the gymnasium environment ``tursiops/DolphinHeading-v0``.
* :mod:`tursiops.distributed` runs a sweep as Ray tasks, on one machine or a cluster.

>>> tursiops.Robot().mass_kg > 14
True
>>> tursiops.Model().components[0]
'quasi-steady'
>>> tursiops.Gait(pattern="III", head_deg=20).settings()["head_offset_deg"]
20.0
"""

from __future__ import annotations

import csv
import json
import numbers
import os
import sys
from importlib.metadata import PackageNotFoundError, version as _version
from typing import (
    TYPE_CHECKING,
    Any,
    Callable,
    Dict,
    Iterable,
    List,
    Mapping,
    Optional,
    Sequence,
    Tuple,
    TypedDict,
    Union,
)

import numpy as np

from . import _native
from ._native import Gait, Model, Robot

if TYPE_CHECKING:  # the keyword types, for IDEs and type checkers (PEP 692)
    from typing_extensions import Unpack

try:
    __version__: str = _version("tursiops")
except PackageNotFoundError:  # pragma: no cover - a source tree without metadata
    __version__ = "0+unknown"

__all__ = [
    "Case",
    "Gait",
    "Model",
    "Robot",
    "HeadingSummary",
    "RunSummary",
    "Simulation",
    "__version__",
    "check",
    "options",
    "simulate",
    "sweep",
]

PathArg = Union[str, "os.PathLike[str]"]


class Case(TypedDict, total=False):
    """The keyword arguments of one simulation (every one optional; see :func:`options`
    for each one's help)."""

    robot: Union[PathArg, Robot]
    model: Union[PathArg, Model]
    gait: PathArg
    pattern: str
    direction: str
    freq: float
    head_deg: float
    caudal_freq: float
    caudal_amp_deg: float
    caudal_bias_deg: float
    flap_amp_deg: float
    swing_amp_deg: float
    posture_deg: float
    outer_ratio: float
    phase_deg: float
    ramp: float
    duration: float
    dt: float
    tolerance: float
    full_duration: bool
    integrator: str
    rtol: float
    atol: float
    six_dof: bool
    no_munk: bool
    tank: Union[str, Tuple[float, float, float]]
    initial_twist: Sequence[float]
    heading_deg: float
    control_rate: float
    hold: Mapping[str, float]
    hold_rpm: Mapping[str, float]
    record: Sequence[str]


class RunSummary(TypedDict):
    """What an open-loop run reports: the fields of ``tursiops simulate --json``."""

    pattern: str
    direction: str
    model: str
    integrator: str
    pectoral_frequency_hz: float
    head_offset_deg: float
    yaw_rate_rad_s: float
    radius_m: Optional[float]
    radius_bl: Optional[float]
    speed_m_s: float
    surge_m_s: float
    time_to_90_deg_s: Optional[float]
    tactical_diameter_m: Optional[float]
    settled: bool
    transient_s: float
    cycles: int
    period_s: float
    duration_s: float
    dt_s: float
    estimated_error: Optional[float]
    kinetic_energy_start_j: float
    kinetic_energy_end_j: float


class HeadingSummary(TypedDict):
    """What a run under the heading controller (``heading_deg=``) reports."""

    model: str
    integrator: str
    pectoral_frequency_hz: float
    speed_m_s: float
    surge_m_s: float
    duration_s: float
    dt_s: float
    kinetic_energy_start_j: float
    kinetic_energy_end_j: float
    heading_target_deg: float
    heading_error_deg: float
    settling_time_s: Optional[float]
    overshoot_deg: float
    clipped_commands: int
    control_rate_hz: float


#: Keyword -> its help, from the library's own table.
_KEYWORDS: Dict[str, str] = dict(_native.keywords())


def options() -> Dict[str, str]:
    """The keyword arguments every function here takes, with their help."""
    return dict(_KEYWORDS)


def _columns(raw: Mapping[str, bytes]) -> Dict[str, np.ndarray]:
    return {k: np.frombuffer(v, dtype="<f8") for k, v in raw.items()}


def check(**case: "Unpack[Case]") -> None:
    """Checks a case as :func:`simulate` would, without running it.

    Raises:
        ValueError: a refused value, naming its keyword.
        TypeError: an unknown keyword or a value of the wrong type.
    """
    _native.check(**case)


def _write_csv(path: PathArg, columns: Mapping[str, np.ndarray], record: Mapping[str, Any]) -> None:
    """The trajectory's columns as a CSV (the command line's ``--out`` columns, with the
    ``# period_s=`` comment ``tursiops analyze`` reads), written to a temporary file
    beside ``path`` and renamed into place."""
    target = os.fspath(path)
    folder = os.path.dirname(os.path.abspath(target))
    tmp = os.path.join(folder, f".{os.path.basename(target)}.{os.getpid()}.tursiops-partial")
    names = list(columns)
    try:
        with open(tmp, "x", newline="") as f:
            if "period_s" in record:
                f.write(f"# period_s={record['period_s']!r}\n")
            w = csv.writer(f)
            w.writerow(names)
            for row in zip(*(columns[n] for n in names)):
                w.writerow([repr(float(v)) for v in row])
        os.replace(tmp, target)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise


def simulate(
    *, trajectory: bool = False, out: Optional[PathArg] = None, **case: "Unpack[Case]"
) -> Dict[str, Any]:
    """Runs one case; its :class:`RunSummary` (or :class:`HeadingSummary` with
    ``heading_deg``), the record ``tursiops simulate --json`` prints.

    The step is chosen for ``tolerance`` (relative error of the turning metrics, default
    1e-4) by step halving, and the run stops once the metrics have settled, unless
    ``dt=`` fixes the step and ``full_duration=True`` runs the whole ``duration``; the
    record's ``dt_s``, ``duration_s`` and ``estimated_error`` say what was done. With
    ``trajectory`` or ``out`` the run is the whole duration at 1 ms (unless ``dt=``), as
    ``simulate --out`` writes it; so is a run under ``heading_deg``.

    Args:
        trajectory: add ``"trajectory"``: the trajectory's columns (the ``simulate --out``
            CSV's, plus those ``record=["attitude", "joints", "forces"]`` asks for) as
            NumPy arrays.
        out: also write those columns to this CSV file.
        **case: the simulation's settings (:class:`Case`).

    Raises:
        ValueError: a refused value, naming its keyword.
        RuntimeError: the run failed (it diverged; the message says when and what).
        TypeError: an unknown keyword or a value of the wrong type.
    """
    want = bool(trajectory) or out is not None
    text, raw = _native.simulate(want, **case)
    record: Dict[str, Any] = json.loads(text)
    if raw is not None:
        columns = _columns(raw)
        if out is not None:
            _write_csv(out, columns, record)
        if trajectory:
            record["trajectory"] = columns
    return record


def _threads(threads: Optional[int], n: int) -> int:
    if threads is None:
        return max(1, min(os.cpu_count() or 1, n))
    if isinstance(threads, bool) or not isinstance(threads, numbers.Integral) or threads < 1:
        raise ValueError(f"threads {threads!r}: must be a whole number of at least 1")
    return int(threads)


def _progress_printer(label: str) -> Callable[[int, int], None]:
    def show(done: int, total: int) -> None:
        end = "\n" if done == total else ""
        print(f"\r{label}: {done}/{total} cases", end=end, file=sys.stderr, flush=True)

    return show


ProgressArg = Union[bool, Callable[[int, int], None], None]


def _progress(progress: ProgressArg, label: str) -> Optional[Callable[[int, int], None]]:
    if progress is True:
        return _progress_printer(label)
    if progress in (False, None):
        return None
    if callable(progress):
        return progress
    raise TypeError(f"progress: True, False or a callable(done, total), got {progress!r}")


def sweep(
    cases: Iterable["Case"],
    threads: Optional[int] = None,
    progress: ProgressArg = False,
) -> List[Dict[str, Any]]:
    """Runs many cases on Rust threads with the GIL released.

    Args:
        cases: one mapping of :func:`simulate`'s keyword arguments per case.
        threads: worker threads (default: one per core, at most one per case).
        progress: ``True`` for a progress line on stderr, or ``callable(done, total)``
            called as results come in.

    Returns:
        One record per case, in input order, as :func:`simulate` returns it (without
        the trajectory). A case whose run failed gives the row ``tursiops sweep`` writes
        for it: its settings and ``"error"``; the others go on.

    Raises:
        ValueError: a refused case, named by its index, before any case runs.
    """
    dicts = []
    for i, c in enumerate(cases):
        if not isinstance(c, Mapping):
            raise TypeError(f"case {i}: expected a dict of keyword arguments, got {c!r}")
        dicts.append(dict(c))
    if not dicts:
        return []
    rows = _native.sweep(dicts, _threads(threads, len(dicts)), _progress(progress, "sweep"))
    return [json.loads(r) for r in rows]


class Simulation:
    """A simulation stepped one control interval at a time under your commands.

    Takes :func:`simulate`'s keyword arguments (:class:`Case`; ``control_rate`` sets the
    interval, 50 Hz by default; ``heading_deg`` is refused: the commands are yours).

    Properties read the run as it stands (``time_s``, ``state``, ``joints``,
    ``clipped_commands`` ...); methods compute or copy (``forces()`` evaluates the force
    model, ``trajectory()`` copies the columns, ``result()`` computes the metrics).

    >>> import tursiops
    >>> sim = tursiops.Simulation(pattern="straight", duration=10, control_rate=10)
    >>> sim.command("head_yaw", 0.3)       # rad, clipped to the joint's limits
    >>> while sim.step():
    ...     pass
    >>> sim.result()["yaw_rate_rad_s"] > 0  # head to the left: turning left
    True
    """

    def __init__(self, **case: "Unpack[Case]") -> None:
        self._native = _native.Simulation(**case)

    @property
    def time_s(self) -> float:
        """Simulation time, s."""
        return self._native.time_s

    @property
    def finished(self) -> bool:
        """Whether the run has reached its duration."""
        return self._native.finished

    @property
    def period_s(self) -> float:
        """The gait's cycle, s (the metrics' averaging window)."""
        return self._native.period_s

    @property
    def clipped_commands(self) -> int:
        """The commands clipped to the joints' limits so far (since the last reset)."""
        return self._native.clipped_commands

    @property
    def joint_names(self) -> List[str]:
        """The robot's joints, in order."""
        return self._native.joint_names

    @property
    def joint_limits(self) -> Dict[str, Optional[tuple]]:
        """Each joint's ``(lower, upper)`` angle limits, rad, or ``None``."""
        return dict(self._native.joint_limits)

    @property
    def state(self) -> Dict[str, float]:
        """The body now: world position (m) and roll, pitch, yaw (rad); body-frame
        velocities u, v, w (m/s) and p, q, r (rad/s)."""
        return self._native.state

    @property
    def joints(self) -> Dict[str, tuple]:
        """Each joint's ``(angle_rad, rate_rad_s)`` now."""
        return self._native.joints

    def forces(self) -> Dict[str, List[float]]:
        """The force model's components now: body-frame ``[fx, fy, fz, mx, my, mz]``."""
        return {k: list(v) for k, v in self._native.forces()}

    def command(self, joint: str, angle_rad: float, rate_rad_s: float = 0.0) -> None:
        """Drives ``joint`` to ``angle_rad`` (feed-forward ``rate_rad_s``) from the next
        step, through its servo; clipped to the joint's limits."""
        self._native.command(joint, float(angle_rad), float(rate_rad_s))

    def release(self, joint: str) -> None:
        """Gives ``joint`` back to the gait from the next step."""
        self._native.release(joint)

    def step(self) -> bool:
        """Advances one control interval; whether the run goes on."""
        return self._native.step()

    def reset(self) -> None:
        """Back to t = 0, the initial state and every joint on the gait."""
        self._native.reset()

    def result(self) -> Dict[str, Any]:
        """The record :func:`simulate` returns, for the run so far."""
        return json.loads(self._native.record_json())

    def trajectory(self) -> Dict[str, np.ndarray]:
        """The trajectory so far, as :func:`simulate`'s ``trajectory=True`` gives it."""
        return _columns(self._native.trajectory())
