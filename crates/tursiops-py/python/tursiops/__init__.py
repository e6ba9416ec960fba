"""tursiops: fin hydrodynamics and turning manoeuvres of bionic underwater robots.

The Python face of the Rust library and command-line tool. Every function takes the
options of ``tursiops simulate`` as keyword arguments, with underscores for dashes
(``head_deg=20`` is ``--head-deg 20``), and goes through the command line's own parser and
checks: it accepts what the command line accepts, refuses what it refuses with the same
one-line message (as :class:`ValueError`), and returns the record ``simulate --json``
prints, bit for bit.

>>> import tursiops
>>> r = tursiops.simulate(pattern="III", head_deg=20, duration=60)
>>> sorted(r)[:3]
['cycles', 'direction', 'dt_s']

* :func:`simulate` runs one case; ``trajectory=True`` adds its trajectory as NumPy arrays.
* :func:`sweep` runs many on Rust threads with the GIL released.
* :class:`Simulation` steps one under your own commands.
* :mod:`tursiops.gym` registers the gymnasium environment ``tursiops/DolphinHeading-v0``.
* :mod:`tursiops.distributed` runs a sweep as Ray tasks, on one machine or a cluster.
"""

from __future__ import annotations

import json
import numbers
import os
import sys
from typing import Any, Callable, Dict, Iterable, List, Mapping, Optional, Sequence, Union

import numpy as np

from . import _native

__all__ = [
    "Simulation",
    "check",
    "options",
    "simulate",
    "sweep",
]

#: Keyword name -> (flag, takes a value, help), from the command line's own parser.
_OPTIONS: Dict[str, tuple] = {
    name.replace("-", "_"): (name, takes_value, help_)
    for name, takes_value, help_ in _native.options()
}


def options() -> Dict[str, str]:
    """The keyword arguments every function here takes, with their help."""
    return {k: v[2] for k, v in _OPTIONS.items()}


def _value(key: str, value: Any) -> str:
    """One keyword's value as the command line would have it typed."""
    if isinstance(value, bool):
        raise TypeError(f"{key}: expected a value, got {value!r}")
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        # repr() is the shortest text that reads back as the same float.
        return repr(float(value))
    if isinstance(value, (str, os.PathLike)):
        return os.fspath(value)
    if isinstance(value, (list, tuple, np.ndarray)):
        items = list(value)
        if not items:
            raise ValueError(f"{key}: an empty list")
        return ",".join(_value(key, v) for v in items)
    raise TypeError(f"{key}: cannot pass a {type(value).__name__} ({value!r})")


def _argv(kwargs: Mapping[str, Any], caller: str = "simulate") -> List[str]:
    """Keyword arguments as the arguments of ``tursiops simulate``."""
    argv: List[str] = []
    for key, value in kwargs.items():
        if key not in _OPTIONS:
            raise TypeError(f"{caller}() got an unexpected keyword argument {key!r}")
        flag, takes_value, _ = _OPTIONS[key]
        if value is None:
            continue
        if not takes_value:
            if not isinstance(value, (bool, np.bool_)):
                raise TypeError(f"{key}: a switch takes True or False, got {value!r}")
            if value:
                argv.append(f"--{flag}")
            continue
        # `--flag=value`: a negative number is never taken for a flag.
        argv.append(f"--{flag}={_value(key, value)}")
    return argv


def _columns(raw: Mapping[str, bytes]) -> Dict[str, np.ndarray]:
    return {k: np.frombuffer(v, dtype="<f8") for k, v in raw.items()}


def check(**kwargs: Any) -> None:
    """Checks a case as :func:`simulate` would, without running it.

    Raises:
        ValueError: with the command line's message.
    """
    _native.check(_argv(kwargs, "check"))


def simulate(*, trajectory: bool = False, **kwargs: Any) -> Dict[str, Any]:
    """Runs one case; the record of ``tursiops simulate --json``.

    Keyword arguments are the options of ``tursiops simulate`` (see :func:`options`):
    ``pattern``, ``freq``, ``head_deg``, ``duration``, ``dt``, ``model``, ``robot``,
    ``integrator``, ``heading_deg`` and the rest. With ``trajectory=True`` the record
    gains ``"trajectory"``: the trajectory's columns (the ``simulate --out`` CSV's, plus
    those ``record=["attitude", "joints", "forces"]`` asks for) as NumPy arrays.

    Raises:
        ValueError: refused input, with the command line's one-line message.
        RuntimeError: the run failed (it diverged; the message says when and what).
        TypeError: an unknown keyword or a value of the wrong type.
    """
    text, raw = _native.simulate(_argv(kwargs), bool(trajectory))
    record = json.loads(text)
    if raw is not None:
        record["trajectory"] = _columns(raw)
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
    cases: Iterable[Mapping[str, Any]],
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
    argvs = [_argv(c, "sweep") for c in cases]
    if not argvs:
        return []
    rows = _native.sweep(argvs, _threads(threads, len(argvs)), _progress(progress, "sweep"))
    return [json.loads(r) for r in rows]


class Simulation:
    """A simulation stepped one control interval at a time under your commands.

    Takes :func:`simulate`'s keyword arguments (``control_rate`` sets the interval, 50 Hz
    by default; ``heading_deg`` is refused: the commands are yours).

    >>> import tursiops
    >>> sim = tursiops.Simulation(pattern="straight", duration=10, control_rate=10)
    >>> sim.command("head_yaw", 0.3)       # rad, clipped to the joint's limits
    >>> while sim.step():
    ...     pass
    >>> sim.result()["yaw_rate_rad_s"] > 0  # head to the left: turning left
    True
    """

    def __init__(self, **kwargs: Any) -> None:
        self._native = _native.Simulation(_argv(kwargs, "Simulation"))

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
