"""A logic's error reaches the user as a message box with the logic's own text, and a long run
cancelled from the panel leaves the scene as it was."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from wbtest import check, finish  # noqa: E402

from vtkmodules.vtkFiltersSources import vtkSphereSource  # noqa: E402

import tubularshape as ts  # noqa: E402
import tubularshape.workbench as wb  # noqa: E402

app = wb.app()
scene = wb.scene()

# A closed surface given to CylParam without "Open ends" fails in the logic.
sphere = vtkSphereSource()
sphere.SetThetaResolution(40)
sphere.SetPhiResolution(40)
sphere.Update()
node = ts.vtkTubularModelNode()
node.SetName("sphere")
node.SetAndObservePolyData(sphere.GetOutput())
scene.AddNode(node)
logic = ts.vtkCylParamLogic()
parameters = ts.vtkTubularParameterNode()
parameters.SetParameter("Method", "conformal")
expected_ok = logic.Parameterize(node, parameters, ts.vtkTubularModelNode())
expected = logic.GetErrorMessage()
check(not expected_ok and expected, "the logic refuses the sphere: " + expected)

wb.selectModule("CylParam")
app.setPanelNode("Input model", node)
app.setPanelParameter("Method", "conformal")
count = scene.GetNumberOfNodes()
app.pressButton("Apply")
app.waitForIdle(120)
shown = app.messageBoxText()
check(shown == expected, "the message box shows the logic's message: %r" % shown)
check(app.panelStatus().startswith("Completed with errors"), "status: " + app.panelStatus())
check(scene.GetNumberOfNodes() == count, "a failed run adds no node")
app.closeMessageBoxes()
check(app.messageBoxText() == "", "the message box closes")
try:
    wb.runModule("CylParam", {"Method": "conformal"}, [node])
    check(False, "runModule raises on the sphere")
except ts.TubularShapeError as error:
    check(str(error) == expected, "runModule raises TubularShapeError with the logic's message")
check(app.messageBoxText() == "", "a scripted run opens no message box")

# A long run, cancelled.
wb.loadDemo("colon")
colon = scene.GetFirstNodeByName("Colon phantom")
names = sorted(scene.GetNthNode(i).GetName() for i in range(scene.GetNumberOfNodes()))
before = colon.GetPolyData().GetMTime()
app.setPanelNode("Input model", colon)
app.setPanelParameter("Method", "stretch")
app.pressButton("Apply")
# Cancelled at once, whatever the machine's speed (a Cancel before the worker reaches the logic
# is kept for it).
check(app.isBusy(), "the stretch map is running")
app.pressButton("Cancel")
app.waitForIdle(120)
check(not app.isBusy(), "the run stopped")
check(app.panelStatus().startswith("Cancelled"), "status: " + app.panelStatus())
after = sorted(scene.GetNthNode(i).GetName() for i in range(scene.GetNumberOfNodes()))
check(after == names, "the scene holds the same nodes: %s" % after)
check(colon.GetPolyData().GetMTime() == before, "the input is untouched")
check(app.messageBoxText() == "", "a cancelled run shows no error")

# The chosen output node deleted while the run goes on: the result goes to a new node.
target = ts.vtkTubularModelNode()
target.SetName("chosen output")
scene.AddNode(target)
app.setPanelNode("Parameterized model", target)
app.setPanelParameter("Method", "conformal")
app.pressButton("Apply")
scene.RemoveNode(target)
del target
app.waitForIdle(120)
check(app.panelStatus().startswith("Completed ("), "the run completes: " + app.panelStatus())
check(scene.GetFirstNodeByName("chosen output") is None and
      scene.GetFirstNodeByName("Colon phantom parameterized") is not None,
      "its result is a new node")
finish()
