"""tubularshape.workbench from a plain python3: every function says it needs the application."""

import sys

import tubularshape
import tubularshape.workbench as wb

failures = 0
for call in (wb.scene, wb.app, lambda: wb.loadModel("x.vtp"), lambda: wb.setLayout("3D only"),
             lambda: wb.flatView().click(1, 1)):
    try:
        call()
        print("FAIL a call outside the application returned")
        failures += 1
    except tubularshape.TubularShapeError as error:
        if "not running inside TubularWorkbench" not in str(error):
            print("FAIL unexpected message: %s" % error)
            failures += 1
print("ok" if not failures else "%d failures" % failures)
sys.exit(1 if failures else 0)
