"""Fixtures of the Python tests: the CLI binary, the test states, the module."""
import os
import pathlib
import subprocess

import pytest

DATA = pathlib.Path(__file__).resolve().parent.parent / "data"


@pytest.fixture(scope="session")
def cli():
    """Path of build/granpack, given by ctest as GRANPACK_CLI."""
    path = os.environ.get("GRANPACK_CLI")
    if not path:
        pytest.fail("GRANPACK_CLI is not set (run through ctest)")
    return path


@pytest.fixture(scope="session")
def d150():
    """A D state at 10 kPa, n = 150 (tests/data)."""
    return str(DATA / "D-n150-seed4-10kPa.gps")


def run_json(cli, *args):
    """Runs the CLI with --json and returns the parsed object."""
    import json
    out = subprocess.run([cli, *args, "--json"], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)
