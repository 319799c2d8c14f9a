"""CLI modules get panels from their XML: groups as collapsible sections, node selectors, and a
run through the executable with its progress, its outputs read back into the scene."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from wbtest import check, finish  # noqa: E402

import tubularshape.workbench as wb  # noqa: E402

app = wb.app()
names = app.moduleNames()
for cli in ("CylParam (CLI)", "VirtualDissection (CLI)", "TubularSegment", "TubularSSM (CLI)",
            "PlateDesign", "TubularSSMAnalysis"):
    check(cli in names, "the CLI module %s has a panel" % cli)
wb.selectModule("CylParam (CLI)")
wb.loadDemo("colon")
colon = wb.scene().GetFirstNodeByName("Colon phantom")
app.setPanelNode("Input model", colon)
app.setPanelParameter("method", "conformal")
app.pressButton("Apply")
app.waitForIdle(300)
check(app.panelStatus().startswith("Completed ("), "the CLI's panel: " + app.panelStatus())
made = wb.scene().GetFirstNodeByName("Parameterized model")
check(made is not None and made.GetPolyData().GetPointData().GetArray("CylindricalCoordinates")
      is not None, "the CLI's output model is in the scene with its coordinates")
# A CLI run cancelled from its panel: the process is stopped, the scene stays as it was.
names_before = sorted(wb.scene().GetNthNode(i).GetName() for i in range(wb.scene().GetNumberOfNodes()))
app.setPanelParameter("method", "stretch")
app.pressButton("Apply")
# Cancelled at once, whatever the machine's speed: the panel is busy until the process ends.
check(app.isBusy(), "the CLI is running")
app.pressButton("Cancel")
app.waitForIdle(60)
check(app.panelStatus().startswith("Cancelled"), "the CLI's panel after Cancel: " + app.panelStatus())
names_after = sorted(wb.scene().GetNthNode(i).GetName() for i in range(wb.scene().GetNumberOfNodes()))
check(names_after == names_before, "the cancelled CLI added nothing: %s" % names_after)

# Scripted, with a bad setting: the CLI's own refusal is the error.
try:
    wb.runModule("CylParam (CLI)", {"method": "magic"}, [colon])
    check(False, "a bad value is refused")
except Exception as error:
    check("magic" in str(error), "the CLI's refusal comes back: %s" % str(error)[:200])
try:
    wb.runModule("CylParam (CLI)", {"nonsense": "1"}, [colon])
    check(False, "an unknown setting is refused")
except Exception as error:
    check("method" in str(error), "an unknown setting is refused with the names")
finish()
