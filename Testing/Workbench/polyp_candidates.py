"""Polyp candidates in TubularWorkbench, driven through the panels: the detection phantom colon
unfolded by VirtualDissection, then PolypCandidates from its panel; the list gives the
candidates in rank order; choosing one brings the 3D camera (through the dissection) to it;
Accept makes it a finding, Reject hides it from the list and the views; the flat view shows the
candidates as rings (read from the grabbed window's pixels).

Run as: TubularWorkbench --testing --python-script polyp_candidates.py <output folder> <tubular>
"""

import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from wbtest import check, finish, image, lps, output_folder  # noqa: E402

import numpy as np  # noqa: E402

import tubularshape.workbench as wb  # noqa: E402

out = output_folder()
tubular = sys.argv[2]
app = wb.app()
colon_path = os.path.join(out, "polyp-colon.vtp")
made = subprocess.run([tubular, "phantom", "polyp-colon", colon_path, "90000"], capture_output=True,
                      text=True)
check(made.returncode == 0, "the detection phantom is written: " + made.stderr.strip())
colon = wb.loadModel(colon_path)
check(colon is not None, "the colon is loaded")

wb.selectModule("VirtualDissection")
app.setPanelNode("Input model", colon)
app.pressButton("Apply")
app.waitForIdle(600)
check(app.panelStatus().startswith("Completed ("), "VirtualDissection: " + app.panelStatus())

wb.selectModule("PolypCandidates")
app.setPanelNode("Colon model", colon)
app.pressButton("Apply")
app.waitForIdle(600)
check(app.panelStatus().startswith("Completed ("), "PolypCandidates: " + app.panelStatus())
wb.processEvents()
candidates = None
for i in range(wb.scene().GetNumberOfNodes()):
    node = wb.scene().GetNthNode(i)
    if node.GetName().endswith("polyp candidates"):
        candidates = node
check(candidates is not None and candidates.GetNumberOfControlPoints() >= 3,
      "the candidates are in the scene (%d)" % (candidates.GetNumberOfControlPoints() if candidates else 0))
n = candidates.GetNumberOfControlPoints()
labels = [candidates.GetNthControlPointLabel(i) for i in range(n)]
check(labels == [str(i + 1) for i in range(n)], "labelled in rank order: %s" % labels)

# Choosing candidate 2 brings the 3D camera to it (through the linked dissection).
app.setPanelParameter("ChooseCandidate", "2")
wb.processEvents()

position = [0.0, 0.0, 0.0]
candidates.GetNthControlPointPosition(1, position)
focal = np.array(wb.threeDView().camera().GetFocalPoint())
check(np.linalg.norm(focal - np.array(position)) < 2.0,
      "choosing candidate 2 brings the 3D camera to it (%.2f mm)" % np.linalg.norm(focal - np.array(position)))
check(np.linalg.norm(np.array(wb.marker()) - np.array(lps(position))) < 2.0, "and the marker")

# The flat view shows candidate 2 as a ring (looked at with the marker on candidate 1: the
# marker covers the ring of the candidate it is on).
app.setPanelParameter("ChooseCandidate", "1")
wb.processEvents()
flat = wb.flatView()
shot = os.path.join(out, "candidates.png")
wb.grabWindow(shot)
pixels = image(shot)
x, y = flat.displayPositionOf(lps(position))
wx, wy = flat.windowPositionOf((x, y))
patch = pixels[wy - 12:wy + 13, wx - 12:wx + 13, :3].astype(int)
yellow = (patch[..., 0] > 200) & (patch[..., 1] > 160) & (patch[..., 2] < 90)
check(yellow.any(), "a yellow ring shows around candidate 2 in the flat view")

# Accept candidate 1: a finding; reject candidate 2: it leaves the list and the flat view.
app.setPanelParameter("ChooseCandidate", "1")
app.setPanelParameter("ReviewCandidate", "accept")
wb.processEvents()
findings = wb.scene().GetFirstNodeByName("Findings")
check(findings is not None and findings.GetNumberOfControlPoints() == 1
      and findings.GetNthControlPointLabel(0) == "Candidate 1",
      "accepting candidate 1 makes it a finding")
app.setPanelParameter("ChooseCandidate", "2")
app.setPanelParameter("ReviewCandidate", "reject")
wb.processEvents()
moved = [0.0, 0.0, 0.0]
candidates.GetNthControlPointPosition(2, moved)
check(np.linalg.norm(np.array(wb.marker()) - np.array(lps(moved))) < 2.0,
      "after a rejection the next candidate is chosen (3), the marker on it")
check(candidates.GetNthControlPointDescription(1).startswith("rejected: "),
      "rejecting candidate 2 marks it rejected")
try:
    app.setPanelParameter("ChooseCandidate", "2")
    listed = True
except Exception:
    listed = False
check(not listed, "a rejected candidate is no longer in the list")
shot = os.path.join(out, "candidates-reviewed.png")
wb.grabWindow(shot)
pixels = image(shot)
patch = pixels[wy - 12:wy + 13, wx - 12:wx + 13, :3].astype(int)
yellow = (patch[..., 0] > 200) & (patch[..., 1] > 160) & (patch[..., 2] < 90)
check(not yellow.any(), "nor in the flat view")
finish()
