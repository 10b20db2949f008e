"""granpack.cycle and granpack.prepare against the CLI (the same bits), a cycle stopped
from its progress callback and resumed by the same call, and a preparation stopped with
the state it reached."""
import subprocess

import numpy as np
import pytest

import granpack
from conftest import run_json
from test_api import same_values

PMAX = "31622.776601683795"  # one sqrt(10) step: levels 0, 1 up and 2 down


def level_states(directory):
    return [granpack.load(str(p)) for p in sorted((directory / "states").glob("level-*.gps"))]


def test_cycle_matches_cli_and_resumes_after_an_interruption(cli, d150, tmp_path):
    cli_dir = tmp_path / "cli"
    subprocess.run([cli, "cycle", d150, "--pmax", PMAX, "--out", str(cli_dir), "-q"], check=True)
    py_dir = tmp_path / "py"

    def stop_in_level_1(p):
        if (py_dir / "states" / "level-000.gps").exists():  # level 0 done: stop level 1
            raise KeyboardInterrupt

    s = granpack.load(d150)
    with pytest.raises(KeyboardInterrupt):
        granpack.cycle(s, str(py_dir), pmax=float(PMAX), vtu=True, progress=stop_in_level_1,
                       progress_seconds=0.0)
    done = level_states(py_dir)
    assert 1 <= len(done) < 3
    summary = granpack.cycle(s, str(py_dir), pmax=float(PMAX), vtu=True)  # resumes
    assert summary["complete"] is True
    py, ref = level_states(py_dir), level_states(cli_dir)
    assert len(py) == len(ref) == 3
    for a, b in zip(py, ref):
        assert np.array_equal(a.positions, b.positions)
        assert np.array_equal(a.cell_lengths, b.cell_lengths)
    same_values({k: v for k, v in summary["final"].items() if k != "wall_seconds"},
                {k: v for k, v in run_json(cli, "cycle", d150, "--pmax", PMAX, "--out",
                                           str(cli_dir), "-q")["final"].items()
                 if k != "wall_seconds"})
    assert (py_dir / "vtu" / "cycle.pvd").read_text().count("<DataSet") == 6


def test_prepare_matches_cli_bit_for_bit(cli, tmp_path):
    out = tmp_path / "d.gps"
    c = run_json(cli, "prepare", "--protocol", "D", "--n", "60", "--seed", "2", "--pressure",
                 "1e4", "-o", str(out), "-q")
    state, p = granpack.prepare(protocol="D", n=60, seed=2, pressure=1e4)
    same_values({k: v for k, v in p.items() if k != "steps"},
                {k: v for k, v in c.items() if k != "steps"})
    assert np.array_equal(state.positions, granpack.load(str(out)).positions)


def test_prepare_interrupted_keeps_the_state_reached():
    def stop(p):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt) as stopped:  # at the first report, after 0.1 s
        granpack.prepare(protocol="D", n=400, seed=2, progress=stop, progress_seconds=0.0)
    state = stopped.value.state
    assert state.n == 400
    assert granpack.analyze(state, pressure=1e4)["equilibrium"] is False
