"""The Python examples run."""

import subprocess
import sys

from conftest import ROOT

EXAMPLES = ROOT / "examples" / "python"


def run(*args):
    p = subprocess.run([sys.executable, *map(str, args)], capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    return p.stdout


def test_quickstart():
    out = run(EXAMPLES / "quickstart.py")
    assert "Ray sweep equals the local one: True" in out
    assert out.count("Pattern IV, head") == 4


def test_vector_throughput_runs():
    out = run(EXAMPLES / "vector_throughput.py", "--envs", "4", "--rounds", "2", "--block", "3")
    assert "ratio:" in out
