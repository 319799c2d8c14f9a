"""The README's pictures of TubularWorkbench: the colon workflow and each layout with data in it.

Run as: TubularWorkbench --testing --python-script screenshots.py <folder> --exit-after-script
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from wbtest import check, finish, lps, output_folder  # noqa: E402

import numpy as np  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402

import tubularshape.workbench as wb  # noqa: E402

out = output_folder()
app = wb.app()


def shot(name):
    path = os.path.join(out, name + ".png")
    wb.grabWindow(path)
    check(os.path.getsize(path) > 20000, "wrote " + path)


def overview(model, direction=(0.0, -1.0, 0.35)):
    bounds = model.GetPolyData().GetBounds()
    centre = np.array([(bounds[0] + bounds[1]) / 2, (bounds[2] + bounds[3]) / 2,
                       (bounds[4] + bounds[5]) / 2])
    size = max(bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4])
    camera = wb.threeDView().camera()
    camera.SetViewAngle(30)
    camera.SetFocalPoint(*centre)
    camera.SetPosition(*(centre + 2.2 * size * np.array(direction) / np.linalg.norm(direction)))
    camera.SetViewUp(0, 0, 1)
    wb.processEvents()


# The colon workflow.
wb.loadDemo("colon")
colon = wb.scene().GetFirstNodeByName("Colon phantom")
wb.selectModule("CylParam")
app.setPanelNode("Input model", colon)
app.pressButton("Apply")
app.waitForIdle(600)
param = wb.scene().GetFirstNodeByName("Colon phantom parameterized")
colon.SetAttribute("Display.Visible", "0")
wb.selectModule("VirtualDissection")
app.setPanelNode("Input model", param)
app.pressButton("Apply")
app.waitForIdle(600)
overview(param)
shot("workbench-3d-flat")

poly = colon.GetPolyData()
labels = vtk_to_numpy(poly.GetCellData().GetArray("PolypLabel"))
points = vtk_to_numpy(poly.GetPoints().GetData())
cells = vtk_to_numpy(poly.GetPolys().GetData()).reshape(-1, 4)[:, 1:]
vertices = np.unique(cells[labels == 3].ravel())
centroid = points[vertices].mean(axis=0)
polyp = points[vertices[np.argmin(np.linalg.norm(points[vertices] - centroid, axis=1))]]
x, y = wb.flatView().displayPositionOf(lps(polyp))
wb.flatView().click(x, y)
shot("workbench-colon-navigation")
wb.addFinding(lps(polyp), "Polyp 1", "sessile")

wb.setOverlay("DistortionArea")
shot("workbench-flat-overlay")
wb.setOverlay("")

# The CT workflow: a CT colonography volume, its lumen segmented, parameterized and unfolded.
wb.loadDemo("ct-colon")
ct = wb.scene().GetFirstNodeByName("CT colon phantom")
wb.setWindowLevelPreset("CT-Abdomen")
surface = wb.runModule("Segmentation", {"Preset": "colon", "TargetTriangles": "60000"}, [ct])[0]
ct_param = wb.runModule("CylParam", {}, [surface])[0]
surface.SetAttribute("Display.Visible", "0")
param.SetAttribute("Display.Visible", "0")
wb.runModule("VirtualDissection", {}, [ct_param])
wb.setLayout("3D + flat + slices")
w, h = wb.flatView().size()
wb.flatView().click(w // 2, h // 3)
check(ct_param.GetPolyData().GetPointData().GetArray("CylindricalCoordinates") is not None,
      "the CT's lumen is segmented and parameterized")
surface_points = vtk_to_numpy(ct_param.GetPolyData().GetPoints().GetData())
spot = np.array(lps(wb.marker()))  # back to RAS
gap = float(np.min(np.linalg.norm(surface_points - spot, axis=1)))
check(gap < 2.0, "the flat-view click marks a point of the CT's colon surface (%.2f mm from a vertex)" % gap)
focal = np.array(wb.threeDView().camera().GetFocalPoint())
check(np.linalg.norm(focal - spot) < 1e-6, "and the 3D camera looks at it")
shot("workbench-ct-dissection")
for layout in ("Four-Up", "Conventional"):
    wb.setLayout(layout)
    overview(ct_param, (0.3, -1.0, 0.5))
    shot("workbench-" + layout.replace(" ", "-").lower())

wb.setLayout("3D only")
overview(ct_param)
app.consoleType("flat = wb.scene().GetFirstNodeByName('CT colon phantom surface parameterized flat')")
app.consoleType("for i in range(3):")
app.consoleType("    print(i, flat.GetPolyData().GetCellData().GetArrayName(i))")
app.consoleType("")
app.consoleType("wb.crosshair()")
shot("workbench-console")

wb.selectModule("PlateDesign")
shot("workbench-cli-panel")
finish()
