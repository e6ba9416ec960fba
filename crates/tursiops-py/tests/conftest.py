"""Shared fixtures: the command-line tool the Python results are compared with."""

import json
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]


def _cli_path():
    env = os.environ.get("TURSIOPS_CLI")
    if env:
        return Path(env)
    for profile in ("debug", "release"):
        p = ROOT / "target" / profile / "tursiops"
        if p.exists():
            return p
    return None


@pytest.fixture
def cli():
    """Runs `tursiops ARGS`; returns (exit code, stdout, stderr)."""
    path = _cli_path()
    if path is None or not path.exists():
        pytest.skip("no tursiops binary: build it (cargo build -p tursiops-cli) or set TURSIOPS_CLI")

    def run(*args):
        p = subprocess.run([str(path), *map(str, args)], capture_output=True, text=True)
        return p.returncode, p.stdout, p.stderr

    return run


@pytest.fixture
def cli_json(cli):
    """Runs `tursiops ARGS` and parses its JSON output."""

    def run(*args):
        code, out, err = cli(*args)
        assert code == 0, err
        return json.loads(out)

    return run


@pytest.fixture
def cli_error(cli):
    """The one-line message `tursiops ARGS` fails with (after `tursiops: error: `)."""

    def run(*args):
        code, _, err = cli(*args)
        assert code == 2, err
        line = err.strip().splitlines()[-1]
        prefix = "tursiops: error: "
        assert line.startswith(prefix), line
        return line[len(prefix):]

    return run


@pytest.fixture
def cli_sweep(cli_json, tmp_path_factory):
    """`tursiops sweep --cases FILE --json FLAGS` over (frequency Hz, head deg) pairs, its
    rows without the `case` index and `settings` the CLI adds."""

    def run(pairs, *flags):
        path = tmp_path_factory.mktemp("sweep") / "cases.csv"
        lines = ["pectoral_frequency_hz,head_offset_deg"] + [f"{f},{h}" for f, h in pairs]
        path.write_text("\n".join(lines) + "\n")
        rows = cli_json("sweep", "--cases", path, "--json", *flags)
        for i, r in enumerate(rows):
            assert r.pop("case") == i
            r.pop("settings")
        return rows

    return run
