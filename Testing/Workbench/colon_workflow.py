"""The radiologist's path in TubularWorkbench, driven through its panels and real mouse clicks:
start with no data, load the colon phantom, run CylParam and VirtualDissection from their panels,
click the flat view at the pixel of a known polyp; the 3D camera looks at the polyp from the
centreline (focal point within 2 mm) and the marker shows at it in both views (read from the
grabbed window's pixels); then a click on the 3D surface places the marker in the flat view.

Run as: TubularWorkbench --testing --python-script colon_workflow.py <output folder>
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from wbtest import check, finish, image, lps, output_folder  # noqa: E402

import numpy as np  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402

import tubularshape.workbench as wb  # noqa: E402

out = output_folder()
app = wb.app()


def marker_near(pixels, x, y, radius=3):
    """Whether the navigation marker's green shows within `radius` pixels of (x, y)."""
    patch = pixels[max(0, y - radius):y + radius + 1, max(0, x - radius):x + radius + 1, :3].astype(int)
    green = (patch[..., 1] > 200) & (patch[..., 0] < 90) & (patch[..., 2] < 90)
    return bool(green.any())


check(wb.scene().GetNumberOfNodes() == 0, "the application starts with an empty scene")
wb.loadDemo("colon")
colon = wb.scene().GetFirstNodeByName("Colon phantom")
check(colon is not None, "File > Load Demo Data gives the colon phantom")

# CylParam from its panel.
wb.selectModule("CylParam")
app.setPanelNode("Input model", colon)
app.setPanelParameter("Method", "stretch")
app.pressButton("Apply")
app.waitForIdle(600)
check(app.panelStatus().startswith("Completed ("), "CylParam's panel: " + app.panelStatus())
param = wb.scene().GetFirstNodeByName("Colon phantom parameterized")
check(param is not None and param.GetPolyData().GetPointData().GetArray("CylindricalCoordinates")
      is not None, "the parameterized model is in the scene with its coordinates")

# VirtualDissection from its panel.
wb.selectModule("VirtualDissection")
app.setPanelNode("Input model", param)
app.pressButton("Apply")
app.waitForIdle(600)
check(app.panelStatus().startswith("Completed ("), "VirtualDissection's panel: " + app.panelStatus())
check(app.currentLayout() == "3D + flat", "the layout switched to 3D + flat")
wb.processEvents()

# A known polyp: the surface point of polyp 1 nearest its centroid (the top of its dome).
poly = colon.GetPolyData()
labels = vtk_to_numpy(poly.GetCellData().GetArray("PolypLabel"))
points = vtk_to_numpy(poly.GetPoints().GetData())
cells = vtk_to_numpy(poly.GetPolys().GetData()).reshape(-1, 4)[:, 1:]
polyp_vertices = np.unique(cells[labels == 1].ravel())
centroid = points[polyp_vertices].mean(axis=0)
polyp = points[polyp_vertices[np.argmin(np.linalg.norm(points[polyp_vertices] - centroid, axis=1))]]
print("polyp (RAS):", polyp)

flat = wb.flatView()
x, y = flat.displayPositionOf(lps(polyp))
print("flat view pixel of the polyp:", x, y, "of", flat.size())
flat.click(x, y)
camera = wb.threeDView().camera()
focal = np.array(camera.GetFocalPoint())
distance = float(np.linalg.norm(focal - polyp))
check(distance < 2.0, "the 3D camera's focal point is %.2f mm from the polyp" % distance)
position = np.array(camera.GetPosition())
check(np.linalg.norm(position - focal) > 2.0, "the camera stands off the wall (%.1f mm)"
      % np.linalg.norm(position - focal))
# A virtual colonoscopy view: wide, inside the lumen (off the wall everywhere), 10-80 mm from the
# spot, the spot in the middle of the view.
check(camera.GetViewAngle() >= 60.0, "the view is wide (%.0f degrees high)" % camera.GetViewAngle())
check(10.0 <= np.linalg.norm(position - focal) <= 80.0,
      "the camera is %.1f mm from the spot" % np.linalg.norm(position - focal))
import vtk  # noqa: E402
locator = vtk.vtkCellLocator()
locator.SetDataSet(poly)
locator.BuildLocator()
nearest, cell, sub, d2 = [0.0] * 3, vtk.reference(0), vtk.reference(0), vtk.reference(0.0)
locator.FindClosestPoint(list(position), nearest, cell, sub, d2)
check(d2.get() ** 0.5 > 2.0, "the camera is inside the lumen, %.1f mm from the wall" % d2.get() ** 0.5)
view_w, view_h = wb.threeDView().size()
px, py = wb.threeDView().displayPositionOf(lps(polyp))
check(abs(px - view_w / 2) < 0.1 * view_w and abs(py - view_h / 2) < 0.1 * view_h,
      "the polyp is in the middle of the 3D view (%d, %d of %d x %d)" % (px, py, view_w, view_h))
check(np.linalg.norm(np.array(wb.marker()) - np.array(lps(polyp))) < 2.0,
      "the marker is at the polyp")
check(np.linalg.norm(np.array(wb.crosshair()) - np.array(lps(polyp))) < 2.0,
      "the slice views' crosshair moved to the spot")

shot = os.path.join(out, "workflow-flat-click.png")
wb.grabWindow(shot)
pixels = image(shot)
wx, wy = flat.windowPositionOf((x, y))
check(marker_near(pixels, wx, wy), "the marker shows in the flat view at the clicked pixel")
tx, ty = wb.threeDView().displayPositionOf(lps(polyp))
t3x, t3y = wb.threeDView().windowPositionOf((tx, ty))
check(marker_near(pixels, t3x, t3y, radius=6), "the marker shows in the 3D view at the polyp")
size3d = wb.threeDView().size()
check(abs(tx - size3d[0] / 2) < 0.1 * size3d[0] and abs(ty - size3d[1] / 2) < 0.1 * size3d[1],
      "the polyp is in the middle of the 3D view (%d, %d of %s)" % (tx, ty, size3d))

# A click on the 3D surface: the marker moves there in both views.
wb.threeDView().camera().Zoom(0.6)
wb.processEvents()
cx, cy = size3d[0] // 2 + 60, size3d[1] // 2 + 160
wb.threeDView().click(cx, cy)
picked = np.array(wb.marker())
check(np.linalg.norm(picked - np.array(lps(polyp))) > 2.0, "a 3D click moved the marker (%.1f mm)" % np.linalg.norm(picked - np.array(lps(polyp))))
fx, fy = flat.displayPositionOf(picked)
shot2 = os.path.join(out, "workflow-3d-click.png")
wb.grabWindow(shot2)
pixels = image(shot2)
wfx, wfy = flat.windowPositionOf((fx, fy))
check(marker_near(pixels, wfx, wfy), "the marker from the 3D click shows in the flat view")

# Findings: n and p in a view go from one to the next; the 3D camera comes to each.
other_polyp = np.unique(cells[labels == 2].ravel())
second = points[other_polyp[np.argmin(np.linalg.norm(points[other_polyp] - points[other_polyp].mean(axis=0), axis=1))]]
wb.addFinding(lps(polyp), "polyp 1")
wb.addFinding(lps(second), "polyp 2")
wb.processEvents()
three = wb.threeDView()
visits = []
for key in ("n", "n", "n", "p"):
    three.key(key)
    focal = np.array(three.camera().GetFocalPoint())
    visits.append(1 if np.linalg.norm(focal - polyp) < 2.0 else 2 if np.linalg.norm(focal - second) < 2.0 else 0)
print("  findings visited:", visits)
check(visits == [1, 2, 1, 2], "n and p step through the findings, the 3D camera on each: %s" % visits)

# The distortion overlay is switchable.
wb.setOverlay("DistortionArea")
wb.grabWindow(os.path.join(out, "workflow-overlay.png"))
wb.setOverlay("")

finish()
