"""The dissection in strips, driven through VirtualDissection's panel and real mouse clicks: the
colon phantom unfolded in three overlapping strips of equal length shows the three side by side
with their parts of the length above them and a millimetre scale bar; a click on each polyp's
spot in the flat view brings the 3D camera to that polyp, whichever strip it lies in.

Run as: TubularWorkbench --testing --python-script strips.py <output folder>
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

wb.loadDemo("colon")
colon = wb.scene().GetFirstNodeByName("Colon phantom")
check(colon is not None, "the colon phantom is loaded")
wb.selectModule("VirtualDissection")
app.setPanelNode("Input model", colon)
app.setPanelParameter("Strips", "3")
app.pressButton("Apply")
app.waitForIdle(600)
check(app.panelStatus().startswith("Completed ("), "VirtualDissection's panel: " + app.panelStatus())
wb.processEvents()
flat_node = wb.scene().GetFirstNodeByName("Colon phantom flat")
check(flat_node is not None, "the flat model is in the scene")
table = flat_node.GetPolyData().GetFieldData().GetArray("FlatStrips")
check(table is not None and table.GetNumberOfTuples() == 3, "the flat model holds three strips")

# Each polyp's top: the vertex of its faces nearest their centroid.
poly = colon.GetPolyData()
labels = vtk_to_numpy(poly.GetCellData().GetArray("PolypLabel"))
points = vtk_to_numpy(poly.GetPoints().GetData())
cells = vtk_to_numpy(poly.GetPolys().GetData()).reshape(-1, 4)[:, 1:]
flat = wb.flatView()
width, height = flat.size()
camera = wb.threeDView().camera()
# A flat pixel in mm of wall (the mean areal scale): a click is good to about a pixel, and twice
# that on a polyp's dome, which the map shrinks about two times.
fp = flat_node.GetPolyData()
surface = vtk_to_numpy(fp.GetPointData().GetArray("SurfacePosition"))
plane = vtk_to_numpy(fp.GetPoints().GetData())
faces = vtk_to_numpy(fp.GetPolys().GetData()).reshape(-1, 4)[:, 1:]
real = np.linalg.norm(np.cross(surface[faces[:, 1]] - surface[faces[:, 0]],
                               surface[faces[:, 2]] - surface[faces[:, 0]]), axis=1).sum()
flat_area = np.abs(np.cross(plane[faces[:, 1]] - plane[faces[:, 0]],
                            plane[faces[:, 2]] - plane[faces[:, 0]])[:, 2]).sum()
mm_per_pixel = np.sqrt(real / flat_area) * 2.0 * flat.camera().GetParallelScale() / height
tolerance = max(2.0, 2.0 * 2.0 * mm_per_pixel)
print("  a flat pixel is %.2f mm of wall; tolerance %.2f mm" % (mm_per_pixel, tolerance))
columns = set()
for label in sorted(set(labels[labels > 0].tolist())):
    vertices = np.unique(cells[labels == label].ravel())
    centroid = points[vertices].mean(axis=0)
    top = points[vertices[np.argmin(np.linalg.norm(points[vertices] - centroid, axis=1))]]
    x, y = flat.displayPositionOf(lps(top))
    flat.click(x, y)
    focal = np.array(camera.GetFocalPoint())
    check(np.linalg.norm(focal - top) < tolerance, "polyp %d: a click on it in the flat view (%d, %d) "
          "brings the 3D camera to it (%.2f mm)" % (label, x, y, np.linalg.norm(focal - top)))
    columns.add(min(2, int(3 * x / width)))
print("  thirds of the flat view holding polyps:", sorted(columns))
check(len(columns) >= 2, "the polyps lie in different strips, side by side")

shot = os.path.join(out, "strips.png")
wb.grabWindow(shot)
pixels = image(shot)
# The scale bar: a light line 14 px above the flat view's bottom, from 16 px from its left.
row = [flat.windowPositionOf((x, height - 15)) for x in range(18, 60)]
light = [int(pixels[wy, wx, :3].min()) > 200 for wx, wy in row]
check(sum(light) > 30, "the millimetre scale bar shows at the bottom left of the flat view")

finish()
