"""A saved reading comes back as it was: after CylParam and VirtualDissection on the colon
phantom, a layout, a 3D camera and a window/level are chosen and the scene is saved; the scene is
loaded into a fresh scene; the layout, the 3D camera and the window/level are those saved, and a
click on the flat view at a known polyp moves the 3D camera to it at once (no "Show in flat view"
pressed).

Run as: TubularWorkbench --testing --python-script scene_reading.py <output folder>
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

wb.loadDemo("colon")
colon = wb.scene().GetFirstNodeByName("Colon phantom")
wb.selectModule("CylParam")
app.setPanelNode("Input model", colon)
app.pressButton("Apply")
app.waitForIdle(600)
param = wb.scene().GetFirstNodeByName("Colon phantom parameterized")
wb.selectModule("VirtualDissection")
app.setPanelNode("Input model", param)
app.pressButton("Apply")
app.waitForIdle(600)
check(app.panelStatus().startswith("Completed ("), "VirtualDissection's panel: " + app.panelStatus())

# The reading to keep: the Four-Up layout... the flat view needs a layout that shows it.
wb.setLayout("3D + flat")
wb.setWindowLevelPreset("CT-Bone")
wb.processEvents()
camera = wb.threeDView().camera()
camera.SetPosition(400.0, -250.0, 180.0)
camera.SetFocalPoint(10.0, 20.0, 30.0)
camera.SetViewUp(0.0, 0.0, 1.0)
camera.SetViewAngle(42.0)
wb.processEvents()
saved_position = np.array(camera.GetPosition())
folder = os.path.join(out, "reading")
wb.saveScene(folder)

# A known polyp, as in the colon workflow.
poly = colon.GetPolyData()
labels = vtk_to_numpy(poly.GetCellData().GetArray("PolypLabel"))
points = vtk_to_numpy(poly.GetPoints().GetData())
cells = vtk_to_numpy(poly.GetPolys().GetData()).reshape(-1, 4)[:, 1:]
polyp_vertices = np.unique(cells[labels == 1].ravel())
centroid = points[polyp_vertices].mean(axis=0)
polyp = points[polyp_vertices[np.argmin(np.linalg.norm(points[polyp_vertices] - centroid, axis=1))]]

# Something else in between: another layout and camera, then the scene again.
wb.setLayout("Four-Up")
wb.setWindowLevelPreset("CT-Lung")
wb.threeDView().camera().SetPosition(-100.0, 100.0, -100.0)
wb.processEvents()
wb.loadScene(folder)
wb.processEvents()
check(app.currentLayout() == "3D + flat", "the saved layout is back: " + app.currentLayout())
restored = wb.threeDView().camera()
moved = float(np.linalg.norm(np.array(restored.GetPosition()) - saved_position))
check(moved < 1e-6, "the saved 3D camera is back (%.3g mm away)" % moved)
check(abs(restored.GetViewAngle() - 42.0) < 1e-9, "and its view angle (%.2f)" % restored.GetViewAngle())
check(app.currentWindowLevel() == "CT-Bone", "the window/level is back: " + app.currentWindowLevel())

flat = wb.flatView()
x, y = flat.displayPositionOf(lps(polyp))
flat.click(x, y)
focal = np.array(wb.threeDView().camera().GetFocalPoint())
distance = float(np.linalg.norm(focal - polyp))
check(distance < 2.0, "a flat click in the reopened scene moves the 3D camera to the polyp "
      "(focal point %.2f mm from it)" % distance)
finish()
