"""The scripting surface: runModule as the panel's Apply, outputs=None makes nodes, the main
output first, errors as TubularShapeError with the logic's message; after VirtualDissection the
flat view shows the result; the shape-model panel's sliders move the shape by +-3 sqrt(lambda)."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from wbtest import check, finish, output_folder  # noqa: E402

import numpy as np  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402

import tubularshape as ts  # noqa: E402
import tubularshape.workbench as wb  # noqa: E402

app = wb.app()
wb.loadDemo("colon")
colon = wb.scene().GetFirstNodeByName("Colon phantom")
results = wb.runModule("CylParam", {"Method": "conformal"}, [colon])
check(len(results) == 1 and results[0].GetPolyData().GetPointData().GetArray("CylindricalCoordinates")
      is not None, "CylParam returns its parameterized model")
flat, centreline = wb.runModule("VirtualDissection", {"Method": "conformal"}, [results[0]])
check(flat.GetPolyData().GetPointData().GetArray("SurfacePosition") is not None,
      "VirtualDissection returns the flat model first")
check(centreline.GetNumberOfControlPoints() > 10, "and the centreline")
check(app.currentLayout() == "3D + flat", "the flat view is shown")
size = wb.flatView().size()
w, h = size
wb.flatView().click(w // 2, h // 2)
check(np.linalg.norm(np.array(wb.threeDView().camera().GetFocalPoint()) -
                     np.array(wb.marker()) * np.array([-1, -1, 1])) < 1e-6,
      "a click in the middle of the flat view looks at the marked spot")
try:
    wb.runModule("CylParam", {"Metod": "stretch"}, [colon])
    check(False, "a misspelled parameter is refused")
except ts.TubularShapeError as error:
    check("Method" in str(error), "a misspelled parameter is refused: %s" % error)
try:
    wb.runModule("CylParam", {}, [centreline])
    check(False, "a markups node is no model")
except ts.TubularShapeError as error:
    check("Markups" in str(error), "a node of the wrong type is refused: %s" % error)

# The centreline deleted: a click in the flat view says so, nothing breaks.
before = wb.marker()
wb.scene().RemoveNode(centreline)
del centreline
wb.flatView().click(w // 2, h // 3)
check(np.linalg.norm(np.array(wb.marker()) - np.array(before)) < 1e-9,
      "with its centreline deleted the flat view's click moves nothing")

# A corrupt file: a clear error naming it, nothing added, the file untouched.
broken = os.path.join(output_folder(), "broken.vtp")
with open(broken, "wb") as f:
    f.write(b"<VTKFile type='PolyData'>\x00\x01 truncated")
count = wb.scene().GetNumberOfNodes()
try:
    wb.loadModel(broken)
    check(False, "a corrupt model is refused")
except ts.TubularShapeError as error:
    check("broken.vtp" in str(error), "a corrupt model is refused naming it: %s" % str(error)[:160])
check(wb.scene().GetNumberOfNodes() == count, "and nothing is added to the scene")
check(open(broken, "rb").read() == b"<VTKFile type='PolyData'>\x00\x01 truncated", "the file is untouched")
try:
    wb.loadVolume(os.path.join(output_folder(), "missing.nrrd"))
    check(False, "a missing volume is refused")
except ts.TubularShapeError as error:
    check("missing.nrrd" in str(error), "a missing volume is refused naming it")

# Findings and the ruler.
marked = wb.marker()
finding = wb.addFinding(marked, "polyp 1", "sessile, about 6 mm")
check(finding.GetNumberOfControlPoints() == 1 and finding.GetNthControlPointDescription(0) ==
      "sessile, about 6 mm", "a finding keeps its name and note")
path = os.path.join(output_folder(), "findings.mrk.json")
wb.exportFindings(path)
read = ts.vtkTubularScene()
check("sessile, about 6 mm" in open(path).read() and "polyp 1" in open(path).read(),
      "the findings export as Slicer markups with the note")
length = wb.measure([0, 0, 0], [3, 4, 12])
check(abs(length - 13.0) < 1e-9, "the ruler measures 13 mm between (0,0,0) and (3,4,12)")

# A shape model: the mean +-3 SD along the first mode.
model = ts.vtkTubularShapeModelNode()
model.SetName("toy")
from vtkmodules.vtkFiltersSources import vtkSphereSource  # noqa: E402
from vtkmodules.vtkCommonCore import vtkDoubleArray  # noqa: E402
sphere = vtkSphereSource()
sphere.Update()
mean = sphere.GetOutput()
mode = vtkDoubleArray()
mode.SetName("Mode1")
mode.SetNumberOfComponents(3)
for i in range(mean.GetNumberOfPoints()):
    mode.InsertNextTuple3(0.0, 0.0, 2.0)
mean.GetPointData().AddArray(mode)
variances = vtkDoubleArray()
variances.SetName("Variances")
variances.InsertNextValue(4.0)
mean.GetFieldData().AddArray(variances)
model.SetAndObservePolyData(mean)
wb.scene().AddNode(model)
wb.selectModule("TubularSSM")
app.setPanelParameter("ShapeModel", model.GetID())
app.setPanelParameter("Mode1", "3")
shape = wb.scene().GetFirstNodeByName("toy shape")
moved = vtk_to_numpy(shape.GetPolyData().GetPoints().GetData()) - vtk_to_numpy(mean.GetPoints().GetData())
check(np.allclose(moved, [0.0, 0.0, 6.0]), "+3 SD moves every landmark by 3 x its mode (6 mm)")
app.setPanelParameter("Mode1", "-1.5")
moved = vtk_to_numpy(shape.GetPolyData().GetPoints().GetData()) - vtk_to_numpy(mean.GetPoints().GetData())
check(np.allclose(moved, [0.0, 0.0, -3.0]), "-1.5 SD moves it by -3 mm")
finish()
