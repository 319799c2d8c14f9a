"""Layouts and slice views: every layout the View menu names, screenshots of each; a volume in
Four-Up shows in the slice views in Slicer's orientations (axial: patient right on the screen's
left, anterior up; coronal: right on the left, superior up; sagittal: anterior on the left) and
colours; the CT presets; a click in a slice view moves the crosshair of the others."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from wbtest import check, finish, output_folder, image, lps  # noqa: E402

import tubularshape.workbench as wb  # noqa: E402

out = output_folder()
app = wb.app()
expected = ["3D only", "3D + flat", "Flat only", "Four-Up", "Conventional", "3D + flat + slices"]
check(app.layoutNames() == expected, "the layouts: %s" % app.layoutNames())

wb.loadDemo("ct-colon")
wb.setLayout("Four-Up")
volume = wb.scene().GetFirstNodeByName("CT colon phantom")
check(volume is not None, "the CT colonography phantom is loaded")
wb.processEvents()
crosshair = wb.crosshair()
centre = [crosshair[0], crosshair[1], crosshair[2]]

def pixel(view, ras):
    return wb.sliceView(view).displayPositionOf(lps(ras))

# Axial (Red): patient right (R+) on the left, anterior (A+) up.
c = [-centre[0], -centre[1], centre[2]]  # RAS
x0, y0 = pixel("Red", c)
xr, _ = pixel("Red", [c[0] + 20, c[1], c[2]])
_, ya = pixel("Red", [c[0], c[1] + 20, c[2]])
check(xr < x0 and ya < y0, "axial: right to the left, anterior up (%d<%d, %d<%d)" % (xr, x0, ya, y0))
x0, y0 = pixel("Green", c)
xr, _ = pixel("Green", [c[0] + 20, c[1], c[2]])
_, ys = pixel("Green", [c[0], c[1], c[2] + 20])
check(xr < x0 and ys < y0, "coronal: right to the left, superior up")
x0, y0 = pixel("Yellow", c)
xa, _ = pixel("Yellow", [c[0], c[1] + 20, c[2]])
_, ys = pixel("Yellow", [c[0], c[1], c[2] + 20])
check(xa < x0 and ys < y0, "sagittal: anterior to the left, superior up")

shot = os.path.join(out, "layout-four-up.png")
wb.grabWindow(shot)
pixels = image(shot)
for view, colour in (("Red", (0xF3, 0x4A, 0x33)), ("Yellow", (0xED, 0xD5, 0x4C)),
                     ("Green", (0x6E, 0xB0, 0x4B))):
    width, _ = wb.sliceView(view).size()
    wx, wy = wb.sliceView(view).windowPositionOf((width - 12, 0))
    bar = pixels[wy - 8, wx, :3].astype(int)  # the header bar, right of its text
    check(max(abs(bar - colour)) < 12, "%s's bar is Slicer's colour (%s)" % (view, bar))

# Presets as Slicer names them.
for name in ("CT-Abdomen", "CT-Lung", "CT-Bone"):
    wb.setWindowLevelPreset(name)
try:
    wb.setWindowLevelPreset("CT-Nonsense")
    check(False, "an unknown preset is refused")
except Exception as error:
    check("CT-Abdomen" in str(error), "an unknown preset is refused with the names: %s" % error)

# A click in the axial view moves the crosshair; the coronal slice follows.
w, h = wb.sliceView("Red").size()
wb.sliceView("Red").click(w // 2 + 30, h // 2 - 40)
moved = wb.crosshair()
check(abs(moved[2] - crosshair[2]) < 1e-6 and (abs(moved[0] - crosshair[0]) > 1 or abs(moved[1] - crosshair[1]) > 1),
      "a click in the axial view moves the crosshair within the slice: %s" % (moved,))
wb.setWindowLevelPreset("CT-Abdomen")
wb.grabWindow(os.path.join(out, "layout-four-up-click.png"))

# Segmentation's seed point from a click in a slice view ("Pick", then click).
wb.selectModule("Segmentation")
app.pressButton("Pick")
wb.sliceView("Red").click(w // 2 - 50, h // 2 + 20)
check(wb.crosshair() == moved, "the picking click does not move the crosshair")
parameters = [wb.scene().GetNthNode(i) for i in range(wb.scene().GetNumberOfNodes())
              if wb.scene().GetNthNode(i).GetName() == "SegmentationParameters"]
seed = parameters[0].GetParameter("SeedPoint") if parameters else None
check(seed is not None and len(seed.split(",")) == 3, "the click gave the seed point %s" % seed)
if seed:
    check(abs(float(seed.split(",")[2]) - moved[2]) < 0.01,
          "the seed lies on the axial slice (S %s vs %.2f)" % (seed.split(",")[2], moved[2]))

for name in expected:
    wb.setLayout(name)
    path = os.path.join(out, "layout-%s.png" % name.replace(" ", "").replace("+", "-"))
    wb.grabWindow(path)
    check(os.path.getsize(path) > 10000, "a screenshot of the layout %s" % name)
try:
    wb.setLayout("Nine-Up")
    check(False, "an unknown layout is refused")
except Exception as error:
    check("Four-Up" in str(error), "an unknown layout is refused with the names")
finish()
