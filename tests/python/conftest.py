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


@pytest.fixture(scope="session")
def d100(cli, tmp_path_factory):
    """A D state at 10 kPa, n = 100, seed 1, made by `granpack prepare` (about 2 s): rigid
    with every contact sticking, not rigid with the sliding ones free (granpack moduli)."""
    path = tmp_path_factory.mktemp("d100") / "d100.gps"
    subprocess.run([cli, "prepare", "--protocol", "D", "--n", "100", "--seed", "1",
                    "--pressure", "1e4", "-o", str(path), "-q"], check=True, capture_output=True)
    return str(path)


def run_json(cli, *args, statuses=(0,)):
    """Runs the CLI with --json and returns the parsed object; an exit status outside
    `statuses` fails."""
    import json
    out = subprocess.run([cli, *args, "--json"], capture_output=True, text=True)
    assert out.returncode in statuses, (args, out.returncode, out.stderr)
    return json.loads(out.stdout)
