"""Sweeps as Ray tasks: on this machine, or on a cluster you already run.

:func:`sweep` takes the cases :func:`tursiops.sweep` takes and returns exactly what it
returns, in input order: each case runs in a Ray task through the same Rust code as a
local sweep, so the results are the same, bit for bit. Every case is checked on the
calling machine before anything is sent.

::

    import tursiops.distributed
    cases = [dict(pattern="IV", freq=f, head_deg=h) for f in (0.5, 1) for h in (10, 30)]
    rows = tursiops.distributed.sweep(cases)                  # a local Ray
    rows = tursiops.distributed.sweep(cases, address="auto")  # the cluster this node is in

The cluster's nodes need the same ``tursiops`` installed (the same wheel), which is what
makes their results those of the local run. See docs/CLUSTER.md for Slurm and
Kubernetes (KubeRay).
"""

from __future__ import annotations

import json
import sys
from typing import Any, Dict, Iterable, List, Mapping, Optional

from . import _native, _progress

__all__ = ["sweep"]


def _run(cases: List[Dict[str, Any]]) -> List[str]:
    """A Ray task's work: its cases' JSON rows, as the local sweep makes them."""
    return _native.sweep(cases, 1, None)


def sweep(
    cases: Iterable[Mapping[str, Any]],
    address: Optional[str] = None,
    *,
    cases_per_task: int = 1,
    progress: Any = True,
    init: Optional[Mapping[str, Any]] = None,
) -> List[Dict[str, Any]]:
    """Runs ``cases`` as Ray tasks; what :func:`tursiops.sweep` returns for them.

    Args:
        cases: one mapping of :func:`tursiops.simulate`'s keyword arguments per case.
        address: the Ray cluster to join (``"auto"``, ``"ray://head:10001"``, ...).
            ``None`` joins the Ray already initialised in this process, or starts a local
            one for the sweep (stopped at the end).
        cases_per_task: cases each task runs in turn (more cuts the scheduling cost of
            many short cases).
        progress: ``True`` for a progress line on stderr as results come in,
            ``callable(done, total)``, or ``False``.
        init: further keyword arguments of ``ray.init`` when this call starts Ray
            (``num_cpus``, ``runtime_env`` ...).

    Raises:
        ValueError: a refused case, named by its index, before anything runs.
    """
    import ray

    argvs = [dict(c) for c in cases]
    for i, case in enumerate(argvs):
        try:
            _native.check(**case)
        except (ValueError, TypeError) as e:
            raise type(e)(f"case {i}: {e}") from None
    if isinstance(cases_per_task, bool) or not isinstance(cases_per_task, int) or cases_per_task < 1:
        raise ValueError(f"cases_per_task {cases_per_task!r}: must be a whole number of at least 1")
    report = _progress(progress, "distributed sweep")
    total = len(argvs)
    if total == 0:
        return []
    started = False
    if not ray.is_initialized():
        ray.init(address=address, **dict(init or {}))
        started = True
    try:
        task = ray.remote(_run)
        chunks = [argvs[i : i + cases_per_task] for i in range(0, total, cases_per_task)]
        refs = [task.remote(c) for c in chunks]
        first = {ref: k * cases_per_task for k, ref in enumerate(refs)}
        rows: List[Optional[Dict[str, Any]]] = [None] * total
        pending = list(refs)
        done = 0
        while pending:
            ready, pending = ray.wait(pending, num_returns=1)
            for ref in ready:
                start = first[ref]
                for j, row in enumerate(ray.get(ref)):
                    rows[start + j] = json.loads(row)
                    done += 1
                if report is not None:
                    report(done, total)
        return [r for r in rows if r is not None]
    finally:
        if started:
            ray.shutdown()
