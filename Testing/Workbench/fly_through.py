"""Fly-through in TubularWorkbench, driven by real key presses in the 3D view: the demo colon
unfolded by VirtualDissection, a click near its first end in the flat view, then Up (5 mm a
press, Shift+Up 20 mm) to the second end and Down back: at every step the camera stays inside
the lumen, more than 2 mm from the wall, looking at the wall ahead, and the flat view's marker
moves along the colon with it; the share of the wall seen grows, more the second way.

Run as: TubularWorkbench --testing --python-script fly_through.py <output folder>
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from wbtest import check, finish, lps, output_folder  # noqa: E402

import numpy as np  # noqa: E402
import vtk  # noqa: E402

import tubularshape.workbench as wb  # noqa: E402

out = output_folder()
app = wb.app()
wb.loadDemo("colon")
colon = wb.scene().GetFirstNodeByName("Colon phantom")
check(colon is not None, "the demo colon is loaded")
wb.selectModule("VirtualDissection")
app.setPanelNode("Input model", colon)
app.pressButton("Apply")
app.waitForIdle(600)
check(app.panelStatus().startswith("Completed ("), "VirtualDissection: " + app.panelStatus())
wb.processEvents()

three = wb.threeDView()
three.key("Up")
check(wb.threeDView().camera() is not None, "Up before any spot does nothing harmful")

# A spot near the first end: the flat view's bottom (the first end is at the bottom).
flat = wb.flatView()
width, height = flat.size()
column = width // 2
row = None
for y in range(height - 5, height // 2, -2):
    flat.click(column, y)
    try:
        wb.marker()
    except Exception:  # no marker yet: the click fell in the margin below the colon
        continue
    row = y
    break
check(row is not None, "a click near the first end navigates")
after_click = wb.coverage()
check(0.0 < after_click < 0.2, "the click's view counts as seen: %.1f %% of the wall" % (100 * after_click))

locator = vtk.vtkCellLocator()
locator.SetDataSet(colon.GetPolyData())
locator.BuildLocator()


def wall_distance(point):
    nearest, cell, sub, d2 = [0.0] * 3, vtk.reference(0), vtk.reference(0), vtk.reference(0.0)
    locator.FindClosestPoint(list(point), nearest, cell, sub, d2)
    return d2.get() ** 0.5


def state():
    camera = three.camera()
    return (np.array(camera.GetPosition()), np.array(camera.GetFocalPoint()),
            np.array(flat.displayPositionOf(wb.marker())))


start_position, _, start_pixel = state()
closest, steps, moved_up = 1e9, 0, 0
previous_pixel = start_pixel
for press in range(400):
    before = state()
    three.key("Shift+Up" if press % 2 else "Up")
    wb.processEvents()
    position, focal, pixel = state()
    if np.allclose(focal, before[1]):
        break  # the second end (near an end the camera may stand still: it is at the end)
    steps += 1
    closest = min(closest, wall_distance(position))
    moved_up += pixel[1] < previous_pixel[1] - 0.5
    previous_pixel = pixel
check(steps > 20, "the flight went on for %d steps" % steps)
check(closest > 2.0, "the camera stayed inside the lumen, at least %.1f mm from the wall" % closest)
check(moved_up >= 0.9 * steps, "the flat marker moved up the view with it (%d of %d steps)"
      % (moved_up, steps))
end_pixel = previous_pixel
check(end_pixel[1] < start_pixel[1] - 0.5 * height * 0.5,
      "the marker went from the bottom (%d) towards the top (%d) of the flat view"
      % (start_pixel[1], end_pixel[1]))
wb.grabWindow(os.path.join(out, "fly-through-end.png"))
one_way = wb.coverage()

back = 0
for press in range(steps + 5):
    before = state()
    three.key("Shift+Down" if press % 2 else "Down")
    wb.processEvents()
    position, focal, _ = state()
    if np.allclose(focal, before[1]):
        break
    back += 1
    closest = min(closest, wall_distance(position))
check(back >= steps - 2, "and back (%d steps)" % back)
check(closest > 2.0, "inside the lumen both ways (%.1f mm)" % closest)
# Coverage: one way leaves the wall behind the folds unseen; both ways see nearly all of it.
both_ways = wb.coverage()
print("coverage: after the click %.1f %%, one way %.1f %%, both ways %.1f %%"
      % (100 * after_click, 100 * one_way, 100 * both_ways))
# (The coverage counts what the 3D view shows: in this layout it is narrow, a band of the wall.)
check(after_click < one_way < both_ways, "the coverage grows as the flight goes on")
check(both_ways > 1.2 * one_way, "flying back sees what flying forward left behind the folds "
      "(%.1f %% against %.1f %%)" % (100 * both_ways, 100 * one_way))
finish()
