"""granpack.moduli, relax's strained cell and cycle's moduli table against the CLI: the
same JSON numbers and the same moduli.csv to the last bit, on a D state at n = 100; and
the errors and warnings of bad input."""
import subprocess

import numpy as np
import pytest

import granpack
from conftest import run_json
from test_api import same_values

STRAIN = (1e-6, -1e-6, 0.0)  # a pure shear at a fixed cell (issue 25)


@pytest.mark.parametrize("contacts", ["stick", "sliding", "frictionless"])
def test_moduli_match_cli_bit_for_bit(cli, d100, contacts):
    c = run_json(cli, "moduli", d100, "--contacts", contacts, statuses=(0, 3))
    p = granpack.moduli(granpack.load(d100), contacts=contacts)
    same_values(p, c)
    assert p["contacts"] == contacts
    if contacts == "stick":  # rigid: the tensor, with K <= K_V and G <= G_V (paper III)
        assert p["rigid"] is True and p["positive_definite"] is True
        C = np.array(p["stiffness_tensor"])
        assert C.shape == (6, 6) and np.all(np.diag(C) > 0)
        assert 0 < p["bulk_modulus"] <= p["bulk_modulus_voigt"]
        assert 0 < p["shear_modulus"] <= p["shear_modulus_voigt"]
    else:  # sliding: unstable loading response; frictionless: no backbone. Not an error.
        assert p["rigid"] is False and p["message"].startswith("not rigid")
        assert p["stiffness_tensor"] is None and p["bulk_modulus"] is None


def test_moduli_bad_input(d100, cli, tmp_path):
    s = granpack.load(d100)
    with pytest.raises(ValueError, match=r"^moduli\(\): contacts = 'glue'\. Violated "
                                         r"constraint: one of stick, sliding, frictionless\.$"):
        granpack.moduli(s, contacts="glue")
    with pytest.raises(ValueError, match=r"eigenvalues = 65\. Violated constraint"):
        granpack.moduli(s, eigenvalues=65)
    with pytest.raises(TypeError, match="moduli\\(\\) got an unexpected keyword argument 'mu'"):
        granpack.moduli(s, mu=0.3)
    # Ten DEM steps after a pressure jump: out of equilibrium, warned with the residual as
    # the CLI warns on stderr, and a result all the same.
    off = str(tmp_path / "off.gps")
    subprocess.run([cli, "relax", d100, "-p", "2e4", "--max-steps", "10", "-o", off, "-q"],
                   capture_output=True)
    with pytest.warns(RuntimeWarning, match=r"not in equilibrium \(force residual"):
        r = granpack.moduli(granpack.load(off))
    assert "rigid" in r


@pytest.mark.parametrize("solver,stick", [("newton", True), ("dem", False)])
def test_relax_strain_matches_cli_bit_for_bit(cli, d100, tmp_path, solver, stick):
    out = str(tmp_path / "cli.gps")
    words = ["-p", "1e4", "--strain", ",".join(repr(e) for e in STRAIN), "--solver", solver,
             "-o", out, "-q"] + (["--strain-stick"] if stick else [])
    c = run_json(cli, "relax", d100, *words)
    s = granpack.load(d100)
    p = granpack.relax(s, pressure=1e4, strain=STRAIN, solver=solver, strain_stick=stick)
    same_values(p, c)
    assert p["strain"] == list(STRAIN) and p["termination"] == "converged", p["message"]
    # Extension along x, compression along y: sigma_xx < P < sigma_yy (compressive positive).
    assert p["stress_voigt"][0] < 1e4 < p["stress_voigt"][1]
    written = granpack.load(out)
    assert np.array_equal(s.positions, written.positions)
    assert np.array_equal(s.cell_lengths, written.cell_lengths)
    strain = s.cell_lengths / granpack.load(d100).cell_lengths - 1  # the cell held there
    assert np.allclose(strain, STRAIN, rtol=0, atol=1e-15), strain


def test_relax_strain_bad_input(d100):
    s = granpack.load(d100)
    with pytest.raises(ValueError, match="strain-stick: needs --solver newton"):
        granpack.relax(s, pressure=1e4, strain=STRAIN, strain_stick=True, solver="dem")
    with pytest.raises(ValueError, match="needs mu = 0"):
        granpack.relax(s, pressure=1e4, strain=STRAIN, solver="fire")
    with pytest.raises(ValueError, match=r"strain has 2 values\. Violated constraint: three"):
        granpack.relax(s, pressure=1e4, strain=(1e-6, 0.0))
    with pytest.raises(ValueError, match=r"strain = 0\.5\. Violated constraint: "
                                         r"-0\.0999999 <= strain <= 0\.0999999"):
        granpack.relax(s, pressure=1e4, strain=[0.5, 0, 0])
    with pytest.raises(TypeError, match="strain takes three numbers, not str"):
        granpack.relax(s, pressure=1e4, strain="1e-6,0,0")


PMAX = "31622.776601683795"  # one sqrt(10) step: levels 0, 1 up and 2 down


@pytest.mark.parametrize("contacts", ["stick", "sliding"])
def test_cycle_moduli_csv_equals_cli(cli, d100, tmp_path, contacts):
    cli_dir, py_dir = tmp_path / "cli", tmp_path / "py"
    subprocess.run([cli, "cycle", d100, "--pmax", PMAX, "--out", str(cli_dir), "--moduli",
                    "--contacts", contacts, "-q"], check=True, capture_output=True)
    granpack.cycle(granpack.load(d100), str(py_dir), pmax=float(PMAX), moduli=True,
                   contacts=contacts)
    table = (py_dir / "moduli.csv").read_text()
    assert table == (cli_dir / "moduli.csv").read_text()
    rows = [r.split(",") for r in table.splitlines()[1:]]
    assert [r[0] for r in rows] == ["0", "1", "2"]
    if contacts == "stick":  # every level rigid, K and G up with P
        assert all(r[-1] == "1" for r in rows)
        assert float(rows[0][2]) < float(rows[1][2]) and float(rows[0][3]) < float(rows[1][3])
    else:  # at 10 kPa the loading response is unstable at this n (test_moduli_match_cli)
        assert rows[0][-1] == "0" and rows[0][2] == ""
