"""Prone-supine registration in TubularWorkbench, driven through its panel: the supine-prone
phantom (two scans of one colon, the polyps of each with the same labels: the known answer);
ColonRegistration runs in the background with progress (Cancel stops it, the scene as it was);
the prone's polyps are found on the supine where the supine's own lie; choosing one brings the
marker and the 3D camera to it; "Add as findings" proposes them as findings.

Run as: TubularWorkbench --testing --python-script colon_registration.py <output folder> <tubular>
"""

import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from wbtest import check, finish, lps, output_folder  # noqa: E402

import numpy as np  # noqa: E402

import tubularshape.workbench as wb  # noqa: E402

out = output_folder()
tubular = sys.argv[2]
app = wb.app()
made = subprocess.run([tubular, "phantom", "supine-prone", out, "24000"], capture_output=True,
                      text=True)
check(made.returncode == 0, "the supine-prone phantom is written: " + made.stderr.strip())
supine = wb.loadModel(os.path.join(out, "supine.vtk"))
prone = wb.loadModel(os.path.join(out, "prone.vtk"))
prone_polyps = wb.loadData(os.path.join(out, "prone-polyps.mrk.json"), "markups")
supine_polyps = wb.loadData(os.path.join(out, "supine-polyps.mrk.json"), "markups")
check(None not in (supine, prone, prone_polyps, supine_polyps), "both scans and their polyps load")
scene = wb.scene()

wb.selectModule("ColonRegistration")
check(wb.app().currentModule() == "ColonRegistration", "the module is listed")
app.setPanelNode("Source colon", prone)
app.setPanelNode("Target colon", supine)
app.setPanelNode("Source points", prone_polyps)
names = sorted(scene.GetNthNode(i).GetName() for i in range(scene.GetNumberOfNodes()))
app.pressButton("Apply")
check(app.isBusy(), "the registration is running")
app.pressButton("Cancel")
app.waitForIdle(120)
check(app.panelStatus().startswith("Cancelled"), "after Cancel: " + app.panelStatus())
after = sorted(scene.GetNthNode(i).GetName() for i in range(scene.GetNumberOfNodes()))
# The panel's own parameter node may appear at the first Apply; nothing else.
check([a for a in after if a != "ColonRegistrationParameters"] ==
      [a for a in names if a != "ColonRegistrationParameters"],
      "a cancelled run leaves the scene as it was: %s" % after)

app.pressButton("Apply")
app.waitForIdle(600)
check(app.panelStatus().startswith("Completed ("), "ColonRegistration: " + app.panelStatus())
wb.processEvents()
found = None
for i in range(scene.GetNumberOfNodes()):
    node = scene.GetNthNode(i)
    if node.GetName() == "prone-polyps.mrk.json on supine.vtk":
        found = node
check(found is not None, "the points on the target are in the scene: %s" %
      [scene.GetNthNode(i).GetName() for i in range(scene.GetNumberOfNodes())])
n = found.GetNumberOfControlPoints()
check(n == supine_polyps.GetNumberOfControlPoints() and n >= 6, "every polyp is mapped (%d)" % n)
errors = []
for k in range(n):
    p, q = [0.0] * 3, [0.0] * 3
    found.GetNthControlPointPosition(k, p)
    supine_polyps.GetNthControlPointPosition(k, q)
    check(found.GetNthControlPointLabel(k) == supine_polyps.GetNthControlPointLabel(k),
          "point %d keeps its label" % k)
    errors.append(np.linalg.norm(np.subtract(p, q)))
check(np.median(errors) <= 6.0, "the prone's polyps land on the supine's: median %.2f mm, worst "
      "%.2f mm" % (np.median(errors), max(errors)))

label = found.GetNthControlPointLabel(2)
app.setPanelParameter("ChoosePoint", label)
wb.processEvents()
position = [0.0] * 3
found.GetNthControlPointPosition(2, position)
check(np.linalg.norm(np.array(wb.marker()) - np.array(lps(position))) < 2.0,
      "choosing %s puts the marker on it" % label)
focal = np.array(wb.threeDView().camera().GetFocalPoint())
check(np.linalg.norm(focal - np.array(position)) < 2.0,
      "and the 3D camera looks at it (%.2f mm)" % np.linalg.norm(focal - np.array(position)))

app.setPanelParameter("AddFindings", "1")
wb.processEvents()
findings = scene.GetFirstNodeByName("Findings")
check(findings is not None and findings.GetNumberOfControlPoints() == n,
      "Add as findings proposes every point as a finding")
check("from the other scan" in findings.GetNthControlPointDescription(0),
      "a proposed finding says where it came from")
wb.grabWindow(os.path.join(out, "registration.png"))
finish()
