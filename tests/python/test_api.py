"""The Python module against the CLI: the same numbers to the last bit, numpy round trips,
interruption from a progress callback, and the exceptions of bad arguments."""
import json
import os
import subprocess

import numpy as np
import pytest

import granpack
from conftest import run_json

# Keys that measure wall time: the only ones allowed to differ between two runs.
TIMINGS = {"wall_seconds", "solver_seconds", "seconds"}


def same_values(a, b):
    """Every key but the timings, with equal values (NaN and None as themselves)."""
    assert set(a) == set(b), set(a) ^ set(b)
    for k in a:
        if k in TIMINGS:
            continue
        if isinstance(a[k], dict):
            same_values(a[k], b[k])
        else:
            assert a[k] == b[k], (k, a[k], b[k])


def test_analyze_matches_cli_bit_for_bit(cli, d150):
    same_values(granpack.analyze(granpack.load(d150)), run_json(cli, "analyze", d150))
    same_values(granpack.analyze(granpack.load(d150), pressure=2e4, rigidity=True),
                run_json(cli, "analyze", d150, "--pressure", "2e4", "--rigidity"))


def test_relax_matches_cli_bit_for_bit(cli, d150, tmp_path):
    out = str(tmp_path / "cli.gps")
    options = {"pressure": 31622.776601683792, "solver": "auto", "imax": 1e-3, "newton_tol": 1e-9}
    words = ["--pressure", repr(options["pressure"]), "--solver", "auto", "--imax", "1e-3",
             "--newton-tol", "1e-9", "-o", out, "--quiet"]
    c = run_json(cli, "relax", d150, *words)
    state = granpack.load(d150)
    p = granpack.relax(state, **options)
    same_values(p, c)
    assert p["equilibrium"] is True
    # The state relaxed in place is the one the CLI wrote, every bit.
    written = granpack.load(out)
    assert np.array_equal(state.positions, written.positions)
    assert np.array_equal(state.cell_lengths, written.cell_lengths)


def csv_text(x):
    """x as the CLI's tables print it (std::ostream, precision 10: %.10g; flags as 0/1)."""
    if isinstance(x, (bool, np.bool_)):
        return str(int(x))
    if isinstance(x, (int, np.integer)):
        return str(x)
    return f"{x:.10g}"


def test_analyze_tables_match_cli(cli, d100, tmp_path):
    """pf, gr, zh and bond_order: the JSON keys the CLI prints with them, and the arrays
    equal to the columns of its CSV files as it prints them (10 significant digits)."""
    import csv
    files = {t: str(tmp_path / (t + ".csv")) for t in ("pf", "gr", "zh", "bond_order_grains")}
    c = run_json(cli, "analyze", d100, "--pf", files["pf"], "--gr", files["gr"], "--gr-rmax", "2",
                 "--zh", files["zh"], "--phi0", "0.6", "--push-seed", "3", "--bond-order",
                 "--bond-order-csv", files["bond_order_grains"], "--force-threshold", "1e-3")
    p = granpack.analyze(granpack.load(d100), pf=True, gr=True, gr_rmax=2, zh=True, phi0=0.6,
                         push_seed=3, bond_order=True, force_threshold=1e-3)
    same_values({k: v for k, v in p.items() if k not in files}, c)
    assert c["pushed_rattlers"] > 0 and "bond_order" in c
    for table, path in files.items():
        rows = list(csv.DictReader(open(path)))
        columns = {k: v for k, v in p[table].items()}
        if table == "bond_order_grains":
            columns["grain"] = np.arange(len(rows))
        assert set(columns) == set(rows[0]), (table, set(columns), set(rows[0]))
        for name, values in columns.items():
            assert len(values) == len(rows), (table, name)
            assert [csv_text(x) for x in values] == [r[name] for r in rows], (table, name)
    assert abs(np.sum(p["pf"]["density"] * 0.1) - 1) < 0.1  # P(f) integrates to ~1 (bins 0.1)
    z1, z2 = p["zh"]["zI"], p["zh"]["zII"]
    assert np.all(np.diff(z1) >= 0) and np.all(np.diff(z2) >= 0)  # pairs with gap <= h
    assert z2[0] > z1[0]  # the pushed rattlers touch the backbone: more contacts at h = 0


def test_push_rattlers_matches_cli(cli, d100, tmp_path):
    """The pushed state of analyze --push-rattlers, every bit, and its counts."""
    out = str(tmp_path / "pushed.gps")
    c = run_json(cli, "analyze", d100, "--push-rattlers", out, "--push-seed", "5")
    s = granpack.load(d100)
    pushed, counts = granpack.push_rattlers(s, push_seed=5)
    for k in ("pushed_rattlers", "pushed_stable", "pushed_unsettled"):
        assert counts[k] == c[k], (k, counts, c)
    assert counts["pushed_rattlers"] > 0
    written = granpack.load(out)
    assert np.array_equal(pushed.positions, written.positions)
    assert not np.array_equal(pushed.positions, s.positions)  # the input is left as it was


def test_force_networks_match_cli(cli, tmp_path):
    """force_bounds and min_energy (Ipopt) on a frictionless A state at n = 60: the CLI's
    JSON objects bit for bit, the network per contact equal to --min-energy-csv as printed,
    each N inside its bounds and the minimum energy below the state's own."""
    import csv
    a60, table = str(tmp_path / "a60.gps"), str(tmp_path / "me.csv")
    subprocess.run([cli, "prepare", "--protocol", "A", "--n", "60", "--seed", "1", "-o", a60,
                    "-q"], check=True, capture_output=True)
    c = run_json(cli, "analyze", a60, "--force-bounds", "2", "--min-energy", "--min-energy-csv",
                 table, "-q")
    p = granpack.analyze(granpack.load(a60), force_bounds=2, min_energy=True)
    same_values({k: v for k, v in p.items() if k != "min_energy_contacts"}, c)
    rows = list(csv.DictReader(open(table)))
    assert set(p["min_energy_contacts"]) == set(rows[0])
    for name, values in p["min_energy_contacts"].items():
        assert [csv_text(x) for x in values] == [r[name] for r in rows], name
    for b in p["force_bounds"]["contacts"]:
        assert b["solved"] and b["N_min"] <= b["N"] <= b["N_max"], b
    assert 0 < p["min_energy"]["energy"] <= p["min_energy"]["actual_energy"]


def test_arrays_round_trip(d150, tmp_path):
    s = granpack.load(d150)
    x, r, v, w = s.positions, s.radii, s.velocities, s.angular_velocities
    assert x.shape == (s.n, 3) and r.shape == (s.n,) and v.shape == (s.n, 3)
    x[0, 0] = -1.0  # a copy: the state does not change
    assert s.positions[0, 0] != -1.0
    moved = s.copy()
    shifted = (s.positions + 0.25 * s.radii.mean()) % s.cell_lengths
    moved.set_positions(shifted)
    moved.set_velocities(2.0 * v + 1.0)
    moved.set_angular_velocities(w - 3.0)
    moved.set_radii(r * 1.001)
    moved.set_cell_lengths(s.cell_lengths * 1.01)
    moved.set_strain_rate(np.array([1.0, -2.0, 0.5]))
    path = str(tmp_path / "moved.gps")
    moved.save(path)
    back = granpack.load(path)
    assert np.array_equal(back.positions, shifted)
    assert np.array_equal(back.velocities, 2.0 * v + 1.0)
    assert np.array_equal(back.angular_velocities, w - 3.0)
    assert np.array_equal(back.radii, r * 1.001)
    assert np.array_equal(back.cell_lengths, s.cell_lengths * 1.01)
    assert np.array_equal(back.strain_rate, [1.0, -2.0, 0.5])
    # Every format the CLI writes reads back with the same grain count and radii.
    for ext in ("xyz", "data", "dump"):
        other = str(tmp_path / ("moved." + ext))
        moved.save(other)
        assert np.allclose(granpack.load(other).radii, back.radii, rtol=1e-12)


def test_contacts_are_the_analysis_contacts(d150):
    s = granpack.load(d150)
    c = s.contacts
    a = granpack.analyze(s)
    assert c["T"].shape == (len(c["i"]), 3)
    assert np.all(c["N"] >= 0) and np.all(c["overlap"] > 0)
    # |T| <= mu N (Coulomb), and the sliding ones at the limit.
    t = np.linalg.norm(c["T"], axis=1)
    assert np.all(t <= s.mu * c["N"] * (1 + 1e-9))
    assert np.all(t[c["sliding"]] >= (1 - 1e-6) * s.mu * c["N"][c["sliding"]])
    assert len(c["i"]) >= a["contacts"]  # touching pairs include the rattlers'


def test_progress_callback_interrupts_and_keeps_the_state(d150):
    s = granpack.load(d150)
    before = s.positions
    calls = []

    def stop(progress):
        calls.append(progress["iteration"])
        assert progress["source"] == "dem"
        if len(calls) == 2:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt) as stopped:
        granpack.relax(s, pressure=1e6, imax=1e-4, progress=stop, progress_seconds=0.0)
    assert stopped.value.state is s
    assert len(calls) == 2 and calls[1] > calls[0] > 0
    # The state at the interruption: the grains moved toward 1 MPa, not back to the input.
    assert not np.array_equal(s.positions, before)
    assert granpack.analyze(s)["pressure"] > 1e4


def test_bad_arguments_raise(d150, tmp_path):
    s = granpack.load(d150)
    with pytest.raises(TypeError, match="granpack.State, not str"):
        granpack.relax("state.gps", pressure=1e4)
    with pytest.raises(TypeError, match="no_such_option"):
        granpack.relax(s, pressure=1e4, no_such_option=1)
    # Ranges and messages are the field lists': keyword, value, constraint.
    with pytest.raises(ValueError, match=r"imax = 5\. Violated constraint: 0 < imax < 1"):
        granpack.relax(s, pressure=1e4, imax=5.0)
    with pytest.raises(ValueError, match="newton_tol"):
        granpack.relax(s, pressure=1e4, newton_tol=0.0)
    with pytest.raises(ValueError, match="pressure is required"):
        granpack.relax(s)
    with pytest.raises(ValueError, match="solver = 'magic'.*dem, newton, auto"):
        granpack.relax(s, pressure=1e4, solver="magic")
    with pytest.raises(ValueError, match="n = 1"):
        granpack.prepare(n=1)
    with pytest.raises(ValueError, match="cycle\\(\\): collapse_ratio"):
        granpack.cycle(s, str(tmp_path / "c"), collapse_ratio=2.0)
    # Types: a number for a flag, a string for a number, a fraction for a count.
    with pytest.raises(TypeError, match="flag"):
        granpack.relax(s, pressure=1e4, auto_dem_first=1)
    with pytest.raises(TypeError, match="imax takes a number"):
        granpack.relax(s, pressure=1e4, imax="small")
    with pytest.raises(TypeError, match="whole number"):
        granpack.relax(s, pressure=1e4, threads=1.5)
    with pytest.raises(FileNotFoundError):
        granpack.load(str(tmp_path / "missing.gps"))
    bad = tmp_path / "bad.gps"
    bad.write_text("not a state\n")
    with pytest.raises(OSError, match="bad.gps"):
        granpack.load(str(bad))
    with pytest.raises(OSError, match="cannot write"):
        s.save(str(tmp_path / "no" / "such" / "dir" / "s.gps"))
    with pytest.raises(ValueError, match="set_positions"):
        s.set_positions(np.zeros((3, 3)))
    (tmp_path / "x.vtu").write_text("<VTKFile/>\n")
    with pytest.raises(ValueError, match="output format only"):
        granpack.load(str(tmp_path / "x.vtu"))


def cli_options(cli, command):
    """The --options of `granpack COMMAND --help`, as keywords (_ for -)."""
    import re
    import subprocess
    text = subprocess.run([cli, command, "--help"], check=True, capture_output=True,
                          text=True).stdout
    return {m.replace("-", "_") for m in re.findall(r"^\s+(?:-\w,)?--([a-z0-9-]+)", text, re.M)}


# CLI options that are no keyword: files, output switches, diagnostics of the CLI's own.
NOT_KEYWORDS = {"help", "output", "json", "quiet", "newton_log", "check_stiffness",
                "checkpoint_seconds", "elastic_limit", "out"}
# analyze's options that write files the module returns otherwise (--bond-order-csv:
# "bond_order_grains", --min-energy-csv: "min_energy_contacts", --push-rattlers FILE: the
# State of granpack.push_rattlers), and the Ipopt log of --bounds-log (docs/python.md).
ANALYZE_CLI_ONLY = {"bond_order_csv", "min_energy_csv", "push_rattlers", "bounds_log"}


@pytest.mark.parametrize("command", ["relax", "prepare", "cycle", "analyze", "moduli"])
def test_every_cli_field_is_a_keyword(cli, command):
    """The keywords are the CLI's options (from the same field lists), and the fields the
    CLI leaves to programs (FieldInfo::programmatic) besides."""
    keywords = {k["name"] for k in granpack.keywords(command)}
    cli = cli_options(cli, command) - NOT_KEYWORDS
    if command == "analyze":
        cli -= ANALYZE_CLI_ONLY
    assert cli - keywords == set()
    assert "newton_max_iterations" in keywords or command in ("prepare", "analyze", "moduli")
    for k in granpack.keywords(command):
        assert k["meaning"], k


def test_keywords_say_default_and_range():
    relax = {k["name"]: k for k in granpack.keywords("relax")}
    assert relax["imax"]["default"] == "0.001"  # relax's own default, as the CLI's
    assert relax["imax"]["range"] == "0 < imax < 1"
    assert relax["solver"]["default"] == "dem"
    prepare = {k["name"]: k for k in granpack.keywords("prepare")}
    assert prepare["imax"]["default"] == "0.01"
    assert prepare["n"]["range"] == "2 <= n < 1e+09, a whole number"


def test_prepare_and_predict():
    state, result = granpack.prepare(protocol="D", n=60, seed=2, pressure=1e4)
    assert state.n == 60 and result["n"] == 60
    assert result["equilibrium"] is True, result
    p = granpack.predict(state, phi=[result["phi"] * 1.001], pressure=[3e4])
    assert p["target"] == ["phi", "pressure"]
    assert abs(p["pressure"][1] / 3e4 - 1) < 1e-6
    assert p["phi"][1] > result["phi"]  # compressed to a higher pressure: denser


def test_ctrl_c_stops_relax_and_keeps_the_state(d150):
    import signal
    import threading
    s = granpack.load(d150)
    before = s.positions
    signal.signal(signal.SIGINT, signal.default_int_handler)
    timer = threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        granpack.relax(s, pressure=1e7, imax=1e-5)  # tens of seconds to equilibrium
    timer.join()
    assert not np.array_equal(s.positions, before)
