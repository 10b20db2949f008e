"""Renders the force network of a state's STEM-contacts.vtu (written by `granpack convert
STATE STEM.vtu`) with VTK off-screen: one tube per contact, radius and colour scaled by its
normal force N / <N>, the grains as faint spheres. docs/python.md cites the figures made so.

    xvfb-run -a python3 tools/plot/force_network_render.py STEM.vtu OUT.png [TITLE]

(VTK's X render window needs a display: xvfb-run gives it one, Debian's `xvfb`.)
"""
import sys

import vtkmodules.vtkRenderingFreeType  # noqa: F401  (the text of the title)
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401  (the OpenGL back-end)
from vtkmodules.vtkCommonCore import vtkLookupTable
from vtkmodules.vtkFiltersCore import vtkCellDataToPointData, vtkTubeFilter
from vtkmodules.vtkFiltersCore import vtkGlyph3D
from vtkmodules.vtkFiltersSources import vtkSphereSource
from vtkmodules.vtkIOImage import vtkPNGWriter
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader
from vtkmodules.vtkFiltersGeometry import vtkGeometryFilter
from vtkmodules.vtkRenderingCore import (vtkActor, vtkPolyDataMapper, vtkRenderer,
                                         vtkRenderWindow, vtkTextActor, vtkWindowToImageFilter)
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy


def read(path):
    r = vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    return r.GetOutput()


def contact_tubes(net):
    """Lines as tubes of radius ~ N / max N, coloured by N / <N>."""
    n = vtk_to_numpy(net.GetCellData().GetArray("N"))
    f = numpy_to_vtk(n / n.mean())
    f.SetName("f")
    net.GetCellData().AddArray(f)
    net.GetCellData().SetActiveScalars("f")
    lines = vtkGeometryFilter()
    lines.SetInputData(net)
    points = vtkCellDataToPointData()
    points.SetInputConnection(lines.GetOutputPort())
    tubes = vtkTubeFilter()
    tubes.SetInputConnection(points.GetOutputPort())
    diameter = 2 * vtk_to_numpy(net.GetPoints().GetData()).std() / 12  # ~ a / 6 at n ~ 500
    tubes.SetRadius(0.02 * diameter)
    tubes.SetVaryRadiusToVaryRadiusByScalar()
    tubes.SetRadiusFactor(12.0)
    tubes.SetNumberOfSides(10)
    lut = vtkLookupTable()
    lut.SetHueRange(0.66, 0.0)
    lut.SetTableRange(0.0, 3.0)
    lut.Build()
    mapper = vtkPolyDataMapper()
    mapper.SetInputConnection(tubes.GetOutputPort())
    mapper.SetLookupTable(lut)
    mapper.SetScalarRange(0.0, 3.0)
    actor = vtkActor()
    actor.SetMapper(mapper)
    return actor


def grain_spheres(grains):
    sphere = vtkSphereSource()
    sphere.SetThetaResolution(16)
    sphere.SetPhiResolution(12)
    grains.GetPointData().SetActiveScalars("radius")
    glyphs = vtkGlyph3D()
    glyphs.SetInputData(grains)
    glyphs.SetSourceConnection(sphere.GetOutputPort())
    glyphs.SetScaleModeToScaleByScalar()
    glyphs.SetScaleFactor(2.0)  # the source has diameter 1
    mapper = vtkPolyDataMapper()
    mapper.SetInputConnection(glyphs.GetOutputPort())
    mapper.ScalarVisibilityOff()
    actor = vtkActor()
    actor.SetMapper(mapper)
    actor.GetProperty().SetOpacity(0.08)
    actor.GetProperty().SetColor(0.6, 0.6, 0.6)
    return actor


def main(stem_vtu, out_png, title=""):
    net = read(stem_vtu[:-4] + "-contacts.vtu")
    grains = read(stem_vtu)
    renderer = vtkRenderer()
    renderer.SetBackground(1, 1, 1)
    renderer.AddActor(grain_spheres(grains))
    renderer.AddActor(contact_tubes(net))
    text = vtkTextActor()
    text.SetInput(title + "   colour and width: N / <N> (0 blue ... 3 red)")
    text.GetTextProperty().SetColor(0, 0, 0)
    text.GetTextProperty().SetFontSize(18)
    renderer.AddActor2D(text)
    renderer.ResetCamera()
    renderer.GetActiveCamera().Azimuth(30)
    renderer.GetActiveCamera().Elevation(20)
    renderer.GetActiveCamera().Zoom(1.3)
    window = vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.AddRenderer(renderer)
    window.SetSize(900, 900)
    window.Render()
    image = vtkWindowToImageFilter()
    image.SetInput(window)
    image.Update()
    png = vtkPNGWriter()
    png.SetFileName(out_png)
    png.SetInputConnection(image.GetOutputPort())
    png.Write()


if __name__ == "__main__":
    main(*sys.argv[1:4])
