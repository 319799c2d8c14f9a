"""Started with CylParam's library taken out of the modules folder: the others load and work."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from wbtest import check, finish  # noqa: E402

import tubularshape.workbench as wb  # noqa: E402

names = wb.app().moduleNames()
check("CylParam" not in names, "CylParam's panel is gone: %s" % names)
check("VirtualDissection" in names and "Segmentation" in names and "TubularSSM" in names,
      "the other modules are there")
wb.loadDemo("colon")
colon = wb.scene().GetFirstNodeByName("Colon phantom")
flat, centreline = wb.runModule("VirtualDissection", {"Method": "conformal"}, [colon])
check(flat.GetPolyData().GetNumberOfPoints() > 0, "VirtualDissection still unfolds the colon")
try:
    wb.selectModule("CylParam")
    check(False, "selecting the missing module fails")
except Exception as error:
    check("no module named 'CylParam'" in str(error), "selecting it says so: %s" % error)
finish()
