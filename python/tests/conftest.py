"""Fixtures for the roughride Python tests: the CLI to compare with.

ROUGHRIDE_BIN (set by CTest) is the roughride executable; ROUGHRIDE_SOURCE_DIR
the repository. Run from the build tree with PYTHONPATH=build/python:
    ROUGHRIDE_BIN=build/roughride PYTHONPATH=build/python /usr/bin/python3 -m pytest -q python/tests
"""

import json
import math
import os
import pathlib
import subprocess

import numpy as np
import pytest

# Dask's connection timeouts (30 s by default) generous enough for a
# LocalCluster that starts while the C++ tests load both cores (CTest runs
# this suite beside them); set before dask is imported, inherited by the CLI
# runs and the worker processes.
os.environ.setdefault("DASK_DISTRIBUTED__COMM__TIMEOUTS__CONNECT", "180s")
os.environ.setdefault("DASK_DISTRIBUTED__COMM__TIMEOUTS__TCP", "180s")

SOURCE_DIR = pathlib.Path(os.environ.get("ROUGHRIDE_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
BIN = os.environ.get("ROUGHRIDE_BIN", str(SOURCE_DIR / "build" / "roughride"))


class Cli:
    def __init__(self, binary: str):
        self.binary = binary

    def run(self, *args, check=True, cwd=None) -> subprocess.CompletedProcess:
        p = subprocess.run([self.binary, *map(str, args)], capture_output=True, text=True, cwd=cwd)
        if check and p.returncode != 0:
            raise AssertionError(f"roughride {' '.join(map(str, args))} failed ({p.returncode}): {p.stderr}")
        return p

    def json(self, *args, cwd=None):
        return json.loads(self.run(*args, "--json", cwd=cwd).stdout)

    def csv(self, path):
        """A CSV written by the CLI: (header names, 2-D array of rows)."""
        with open(path) as f:
            names = f.readline().strip().split(",")
        return names, np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)


@pytest.fixture(scope="session")
def cli():
    if not os.path.exists(BIN):
        pytest.skip(f"no roughride CLI at {BIN} (set ROUGHRIDE_BIN)")
    return Cli(BIN)


def same_json(python_value, cli_value, path="", rel=0.0, skip=()):
    """Asserts that a result from Python equals the CLI's JSON: the same keys
    and values (floats exactly, or within `rel`); numpy arrays compared with
    JSON lists; NaN in Python is null in the CLI's JSON. Keys in `skip` are
    left out."""
    if isinstance(cli_value, dict):
        assert isinstance(python_value, dict), f"{path}: {type(python_value)} is not a dict"
        keys = set(cli_value) - set(skip)
        assert keys <= set(python_value), f"{path}: missing keys {keys - set(python_value)}"
        for k in keys:
            same_json(python_value[k], cli_value[k], f"{path}.{k}", rel, skip)
    elif isinstance(cli_value, list):
        pv = list(python_value) if isinstance(python_value, (list, tuple, np.ndarray)) else python_value
        assert len(pv) == len(cli_value), f"{path}: length {len(pv)} != {len(cli_value)}"
        for i, (a, b) in enumerate(zip(pv, cli_value)):
            same_json(a, b, f"{path}[{i}]", rel, skip)
    elif cli_value is None:
        assert python_value is None or (isinstance(python_value, float) and math.isnan(python_value)), \
            f"{path}: {python_value!r} is not null"
    elif isinstance(cli_value, bool) or isinstance(cli_value, str):
        assert python_value == cli_value, f"{path}: {python_value!r} != {cli_value!r}"
    else:
        if rel == 0:
            assert float(python_value) == float(cli_value), f"{path}: {python_value!r} != {cli_value!r}"
        else:
            assert float(python_value) == pytest.approx(float(cli_value), rel=rel, abs=1e-300), path
