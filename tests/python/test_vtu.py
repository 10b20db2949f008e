"""The .vtu files of convert, relax -o and cycle --vtu read back with VTK's own reader:
point and cell counts and array values against the state."""
import pathlib
import subprocess

import numpy as np
import pytest

import granpack

vtk = pytest.importorskip("vtkmodules.vtkIOXML")
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402


def read(path):
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(str(path))
    r.Update()
    assert r.GetErrorCode() == 0, path
    return r.GetOutput()


def point_array(grid, name):
    return vtk_to_numpy(grid.GetPointData().GetArray(name))


def cell_array(grid, name):
    return vtk_to_numpy(grid.GetCellData().GetArray(name))


def test_convert_writes_grains_and_contacts(cli, d150, tmp_path):
    out = tmp_path / "d.vtu"
    subprocess.run([cli, "convert", d150, str(out), "-q"], check=True)
    s = granpack.load(d150)
    grains = read(out)
    assert grains.GetNumberOfPoints() == s.n and grains.GetNumberOfCells() == s.n
    assert np.array_equal(vtk_to_numpy(grains.GetPoints().GetData()), s.positions)
    assert np.array_equal(point_array(grains, "radius"), s.radii)
    assert np.array_equal(point_array(grains, "velocity"), s.velocities)
    c = s.contacts
    z = np.bincount(np.concatenate([c["i"][c["N"] > 0], c["j"][c["N"] > 0]]), minlength=s.n)
    assert np.array_equal(point_array(grains, "coordination"), z)
    rattlers = point_array(grains, "rattler")
    assert rattlers.sum() == round(granpack.analyze(s)["x0"] * s.n)
    assert np.all(point_array(grains, "net_force") < 1e-3 * c["N"].mean())  # equilibrium

    net = read(tmp_path / "d-contacts.vtu")
    m = len(c["i"])
    assert net.GetNumberOfCells() == m and net.GetNumberOfPoints() == 2 * m
    assert net.GetCellType(0) == 3  # VTK_LINE
    assert np.array_equal(cell_array(net, "i"), c["i"])
    assert np.array_equal(cell_array(net, "N"), c["N"])
    assert np.array_equal(cell_array(net, "T"), np.linalg.norm(c["T"], axis=1))
    mob = cell_array(net, "mobilization")
    assert np.all((mob >= 0) & (mob <= 1 + 1e-9))
    assert np.array_equal(cell_array(net, "sliding").astype(bool), c["sliding"])
    # Each line joins i to the image of j in contact with it: its length is |r_ij|.
    ends = vtk_to_numpy(net.GetPoints().GetData()).reshape(m, 2, 3)
    length = np.linalg.norm(ends[:, 1] - ends[:, 0], axis=1)
    assert np.allclose(length, s.radii[c["i"]] + s.radii[c["j"]] - c["overlap"], rtol=1e-12)


def test_relax_output_and_cycle_collection(cli, d150, tmp_path):
    out = tmp_path / "r.vtu"
    subprocess.run([cli, "relax", d150, "-p", "1e4", "-o", str(out), "-q"], check=True)
    assert read(out).GetNumberOfPoints() == 150
    assert (tmp_path / "r-contacts.vtu").exists()
    with pytest.raises(subprocess.CalledProcessError):
        subprocess.run([cli, "analyze", str(out)], check=True, capture_output=True)

    d = tmp_path / "cycle"
    subprocess.run([cli, "cycle", d150, "--pmax", "31622.776601683795", "--out", str(d), "--vtu", "-q"],
                   check=True)
    pvd = (d / "vtu" / "cycle.pvd").read_text()
    levels = sorted((d / "states").glob("level-*.gps"))
    assert pvd.count("<DataSet") == 2 * len(levels) == 6  # levels 0, 1 up and 2 down
    for k, level in enumerate(levels):
        grid = read(d / "vtu" / f"level-{k:03d}.vtu")
        s = granpack.load(str(level))
        assert np.array_equal(point_array(grid, "radius"), s.radii)
        assert read(d / "vtu" / f"level-{k:03d}-contacts.vtu").GetNumberOfCells() == len(s.contacts["i"])
