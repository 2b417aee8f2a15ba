"""Shared fixtures: the command line (`whirlbench reference ...`) whose JSON the Python results are
compared with, bit for bit (JSON numbers are printed round-trip and parsed back exactly)."""
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

SOURCE_DIR = Path(os.environ.get("WHIRLBENCH_SOURCE_DIR", Path(__file__).resolve().parents[2]))


def _executable():
    exe = os.environ.get("WHIRLBENCH_EXECUTABLE")
    if not exe:
        import whirlbench
        exe = whirlbench.executable()
    return exe


@pytest.fixture(scope="session")
def exe():
    path = _executable()
    if not Path(path).exists():
        pytest.fail(f"the whirlbench executable is missing: {path} (build the `whirlbench` target)")
    return path


class Cli:
    def __init__(self, exe):
        self.exe = exe

    def run(self, *args, check=True):
        proc = subprocess.run([self.exe, *map(str, args)], capture_output=True, text=True)
        if check and proc.returncode != 0:
            raise AssertionError(f"whirlbench {' '.join(map(str, args))}: exit {proc.returncode}: "
                                 f"{proc.stderr}")
        return proc

    def json(self, *args):
        return json.loads(self.run(*args).stdout)

    def lines(self, *args):
        return [json.loads(l) for l in self.run(*args).stdout.splitlines() if l.strip()]


@pytest.fixture(scope="session")
def cli(exe):
    return Cli(exe)


def nan_if_none(x):
    return float("nan") if x is None else x


def same_bits(a, b):
    """Equal as IEEE doubles, NaN equal to NaN (the command line prints NaN/inf as null)."""
    import math
    a, b = float(a), float(b)
    if math.isnan(a) and math.isnan(b):
        return True
    return a == b and math.copysign(1.0, a) == math.copysign(1.0, b)


@pytest.fixture(scope="session")
def python_exe():
    return sys.executable
