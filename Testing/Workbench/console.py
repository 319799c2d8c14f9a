"""The Python console: a multi-line function typed line by line (through Qt key events), a
traceback, and a node made in Python that the data panel lists (the console's scene is the
window's)."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from wbtest import check, finish  # noqa: E402

import tubularshape.workbench as wb  # noqa: E402

app = wb.app()
for line in ["def twice(x):", "    y = 2 * x", "    return y", "", "print('answer', twice(21))"]:
    app.consoleType(line)
text = app.consoleText()
check("answer 42" in text, "a multi-line definition and its call print 'answer 42'")
check("... " in text, "the console shows the continuation prompt of the block")

# History and completion, through key events.
check(app.consoleKeys("", "Up") == "print('answer', twice(21))", "Up recalls the last line")
check(app.consoleKeys("", "Up") == "    return y", "Up again the one before (blank lines skipped)")
check(app.consoleKeys("", "Down") == "print('answer', twice(21))", "Down goes forward again")
app.consoleKeys("", "Down")
while app.consoleKeys("", "") != "":
    app.consoleKeys("", "Down")
line = app.consoleKeys("twi", "Tab")
check(line == "twice(", "Tab completes a name of the console (a function gets its parenthesis): %r" % line)
app.consoleType("")  # the completed name stays unrun: clear the line
app.consoleKeys("", "Down")
line = app.consoleKeys("wb.loadMod", "Tab")
check(line == "wb.loadModel(", "Tab completes an attribute: %r" % line)
app.consoleType("")

app.consoleType("1 / 0")
text = app.consoleText()
check("Traceback" in text and "ZeroDivisionError" in text, "an error shows its traceback")

app.consoleType("node = tubularshape.vtkTubularModelNode()")
app.consoleType("node.SetName('Made in Python')")
app.consoleType("_ = workbench.scene().AddNode(node)")
check("Made in Python" in app.dataPanelNames(), "a node added in the console is in the data panel")
check(wb.scene().GetFirstNodeByName("Made in Python") is not None,
      "the script and the console hold the same scene")
app.consoleType("wb.scene().GetNumberOfNodes()")
check(app.consoleText().rstrip().endswith(str(wb.scene().GetNumberOfNodes())),
      "an expression's value is echoed")
finish()
