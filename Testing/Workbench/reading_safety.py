"""Keys act where the focus is and only the documented ones: Del typed in a view deletes nothing,
VTK's own keys ("3" stereo, "w" wireframe, "e" quit) change nothing; a failed run leaves Apply
enabled; a model opened from a file is framed in 3D and a volume alone shows its box there."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from wbtest import check, finish, image, output_folder  # noqa: E402

import numpy as np  # noqa: E402
from vtkmodules.vtkFiltersSources import vtkSphereSource  # noqa: E402
from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter  # noqa: E402

import tubularshape as ts  # noqa: E402
import tubularshape.workbench as wb  # noqa: E402

app = wb.app()
scene = wb.scene()
out = output_folder()


def view_pixels(view, path):
    """The view's pixels in the grabbed window."""
    wb.grabWindow(path)
    picture = image(path)
    w, h = view.size()
    x0, y0 = view.windowPositionOf((0, 0))
    return picture[y0:y0 + h, x0:x0 + w, :3].astype(int)


# The colon selected in the data panel, then Del typed in the 3D and the flat view: nothing is
# deleted. Del typed in the data panel deletes it (tests are not asked; a user is).
wb.loadDemo("colon")
wb.setLayout("3D + flat")
names = app.dataPanelNames()
check("Colon phantom" in names, "the demo is in the data panel: %s" % names)
wb.selectInDataPanel("Colon phantom")
for name in ("3D", "flat"):
    wb.View(name).key("Delete")
check(app.dataPanelNames() == names, "Del typed in the views deletes nothing: %s" % app.dataPanelNames())
check(scene.GetFirstNodeByName("Colon phantom") is not None, "the colon is still in the scene")
spare = ts.vtkTubularModelNode()
spare.SetName("spare")
scene.AddNode(spare)
wb.processEvents()
wb.selectInDataPanel("spare", "Delete")
check(scene.GetFirstNodeByName("spare") is None, "Del typed in the data panel deletes its selection")
check(scene.GetFirstNodeByName("Colon phantom") is not None, "... and only that")

# VTK's own keys: the 3D view looks the same after "3", "w", "s", "e" and "f" as before.
three = wb.threeDView()
before = view_pixels(three, os.path.join(out, "keys-before.png"))
for key in ("3", "w", "s", "e", "f"):  # p is the previous finding now
    three.key(key)
after = view_pixels(three, os.path.join(out, "keys-after.png"))
changed = np.mean(np.abs(after - before).sum(axis=2) > 30)
check(changed < 0.01, "VTK's keys change nothing in the 3D view (%.1f %% of pixels changed)"
      % (100 * changed))
wb.View("flat").key("3")
wb.View("flat").key("w")
flat = wb.View("flat")
flat_before = view_pixels(flat, os.path.join(out, "flat-before.png"))
flat.key("3")
flat_after = view_pixels(flat, os.path.join(out, "flat-after.png"))
check(np.mean(np.abs(flat_after - flat_before).sum(axis=2) > 30) < 0.01,
      "\"3\" in the flat view turns it into no stereo picture")

# A failed run leaves Apply enabled (it used to say "A module is running").
sphere = vtkSphereSource()
sphere.SetThetaResolution(30)
sphere.SetPhiResolution(30)
sphere.Update()
node = ts.vtkTubularModelNode()
node.SetName("sphere")
node.SetAndObservePolyData(sphere.GetOutput())
scene.AddNode(node)
wb.selectModule("CylParam")
app.setPanelNode("Input model", node)
app.setPanelParameter("Method", "conformal")
app.pressButton("Apply")
app.waitForIdle(120)
check(app.panelStatus().startswith("Completed with errors"), "the run failed: " + app.panelStatus())
app.closeMessageBoxes()
try:
    app.pressButton("Apply")
    enabled = True
except ts.TubularShapeError as error:
    enabled = False
    print("  " + str(error))
check(enabled, "Apply is enabled again after the failed run")
app.waitForIdle(120)
app.closeMessageBoxes()

# A model opened from a file, far from the demo, is framed; the key C centres the 3D view.
far = vtkSphereSource()
far.SetCenter(400.0, -300.0, 250.0)
far.SetRadius(20.0)
far.Update()
path = os.path.join(out, "far-sphere.vtp")
writer = vtkXMLPolyDataWriter()
writer.SetFileName(path)
writer.SetInputData(far.GetOutput())
writer.Write()
scene.Clear()
wb.processEvents()
wb.openFile(path)
# The file's points are LPS (as Slicer writes models): the sphere's centre is RAS (-400, 300, 250).
centre = np.array([-400.0, 300.0, 250.0])
focal = three.camera().GetFocalPoint()
distance = np.linalg.norm(np.array(focal) - centre)
check(distance < 1.0, "the opened model is framed: focal point %.1f mm from its centre" % distance)
three.camera().SetFocalPoint(0.0, 0.0, 0.0)
three.camera().SetPosition(0.0, -1000.0, 0.0)
three.key("c")
focal = three.camera().GetFocalPoint()
distance = np.linalg.norm(np.array(focal) - centre)
check(distance < 1.0, "C in the 3D view centres it on the data (%.1f mm)" % distance)

# Rows that can be told apart: the tooltip gives the whole name, the kind and the file.
tip = wb.dataPanelTooltip("far-sphere.vtp")
check(tip.startswith("far-sphere.vtp\nModel, from ") and ("from " + os.path.abspath(path)) in tip,
      "the opened model's row tells its file: %r" % tip)
made = ts.vtkTubularModelNode()
made.SetName("made here")
scene.AddNode(made)
wb.processEvents()
tip = wb.dataPanelTooltip("made here")
check(tip == "made here\nModel, made in this session", "a node made here says so: %r" % tip)
scene.RemoveNode(made)

# The wheel scrolls slices (it used to zoom); Ctrl+wheel zooms.
wb.loadDemo("ct-colon")
wb.setLayout("Four-Up")
wb.processEvents()
wb.processEvents()
red = wb.sliceView("Red")
red.key("r")  # the slice reset onto the volume, as a user starts
camera = red.camera()
z0, scale0 = camera.GetFocalPoint()[2], camera.GetParallelScale()
red.wheel(3)
z1, scale1 = camera.GetFocalPoint()[2], camera.GetParallelScale()
print("  slice %.3f -> %.3f, scale %.4f -> %.4f" % (z0, z1, scale0, scale1))
check(abs(z1 - z0) > 0.1 and abs(scale1 - scale0) < 1e-9,
      "three wheel notches move the axial slice by %.2f mm and do not zoom" % (z1 - z0))
red.wheel(-3)
print("  back: slice %.3f, scale %.4f" % (camera.GetFocalPoint()[2], camera.GetParallelScale()))
check(abs(camera.GetFocalPoint()[2] - z0) < 1e-6, "three back return to the first slice")
red.wheel(2, control=True)
check(abs(camera.GetParallelScale() - scale0) > 1e-3 and
      abs(camera.GetFocalPoint()[2] - z0) < 1e-6, "Ctrl+wheel zooms and stays on the slice")

# Orientation letters at the edges of the axial view, radiological: R on the left, L on the
# right, A at the top, P at the bottom (light text over the black air around the body).
pixels = view_pixels(red, os.path.join(out, "axial-letters.png"))
h, w = pixels.shape[:2]


def light(region):
    return bool(np.any(np.all(region[..., :3] > 170, axis=-1) & (region[..., 2] > 200)))


check(light(pixels[h // 2 - 12:h // 2 + 12, 0:18]) and light(pixels[h // 2 - 12:h // 2 + 12, w - 18:w])
      and light(pixels[0:20, w // 2 - 10:w // 2 + 10]) and light(pixels[h - 20:h, w // 2 - 10:w // 2 + 10]),
      "the axial view shows a letter at each edge")

# A spot chosen on a surface (a 3D click) brings the slices to it: centred, 80 mm across.
three = wb.threeDView()
three.key("c")
wb.processEvents()
centre = np.array(three.camera().GetFocalPoint()) + np.array([1.5, -2.25, 3.0])  # in the CT
sphere = vtkSphereSource()
sphere.SetCenter(*centre)
sphere.SetRadius(12.0)
sphere.SetThetaResolution(48)
sphere.SetPhiResolution(48)
sphere.Update()
spot = ts.vtkTubularModelNode()
spot.SetName("spot")
spot.SetAndObservePolyData(sphere.GetOutput())
scene.AddNode(spot)
wb.processEvents()
three.key("c")
wb.processEvents()
w3, h3 = three.size()
three.click(w3 // 2, h3 // 2)
wb.processEvents()
marker = np.array(wb.marker())  # LPS
ras = np.array([-marker[0], -marker[1], marker[2]])
print("  3D click at", ras, "on the sphere around", centre)
ok = abs(np.linalg.norm(ras - centre) - 12.0) < 0.5
for name in ("Red", "Green", "Yellow"):
    cam = wb.sliceView(name).camera()
    focal = np.array(cam.GetFocalPoint())
    ok = ok and np.linalg.norm(focal - ras) < 1e-6 and abs(cam.GetParallelScale() - 40.0) < 1e-9
check(ok, "a spot chosen in 3D centres every slice view on it, 80 mm across")
scene.RemoveNode(spot)

# A double-click shows a view alone; another brings the layout back, slices as they were.
before = sorted(wb.app().visibleViews())
scale = red.camera().GetParallelScale()
rw, rh = red.size()
red.doubleClick(rw // 2, rh // 2)
alone = wb.app().visibleViews()
big = red.size()
red.doubleClick(big[0] // 2, big[1] // 2)
back = sorted(wb.app().visibleViews())
print("  views", before, "->", alone, "->", back)
check(len(before) == 4 and alone == [red.name] and big[0] > rw and big[1] > rh and back == before
      and abs(red.camera().GetParallelScale() - scale) < 1e-9,
      "a double-click maximizes the axial view (%dx%d -> %dx%d) and another restores Four-Up"
      % (rw, rh, big[0], big[1]))

# W in a slice view switches between the abdomen and lung windows.
red.key("w")
first = wb.app().currentWindowLevel()
red.key("w")
second = wb.app().currentWindowLevel()
red.key("W")
check(sorted((first, second)) == ["CT-Abdomen", "CT-Lung"] and
      wb.app().currentWindowLevel() == first,
      "W toggles the window: %s, %s, %s" % (first, second, wb.app().currentWindowLevel()))

# A volume alone shows its box in 3D (white lines over the lavender background).
wb.setLayout("3D only")
volume_only = [scene.GetNthNode(i) for i in range(scene.GetNumberOfNodes())]
for n in volume_only:
    if not isinstance(n, ts.vtkTubularVolumeNode) and not isinstance(n, ts.vtkTubularParameterNode):
        scene.RemoveNode(n)
wb.processEvents()
three.key("c")
pixels = view_pixels(three, os.path.join(out, "volume-box.png"))
white = np.mean(np.all(pixels > 240, axis=2))
check(white > 0.0005, "a volume alone shows its box in 3D (%.2f %% white pixels)" % (100 * white))

finish()
