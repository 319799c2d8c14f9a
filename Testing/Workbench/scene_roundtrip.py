"""A scene saved by the scene storage (outside the application), loaded into the Workbench and
saved again, gives identical files (scene.xml adds only the view: layout, cameras,
window/level); the load marks the scene unmodified."""

import filecmp
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from wbtest import check, finish, output_folder  # noqa: E402

from vtkmodules.vtkCommonCore import vtkDoubleArray  # noqa: E402
from vtkmodules.vtkCommonDataModel import vtkImageData, vtkTable  # noqa: E402
from vtkmodules.vtkFiltersCore import vtkTriangleFilter  # noqa: E402
from vtkmodules.vtkFiltersSources import vtkCylinderSource  # noqa: E402

import tubularshape as ts  # noqa: E402
import tubularshape.workbench as wb  # noqa: E402

out = output_folder()
first, second = os.path.join(out, "saved-by-storage"), os.path.join(out, "saved-by-workbench")

scene = ts.vtkTubularScene()
cylinder = vtkCylinderSource()
cylinder.SetResolution(24)
triangles = vtkTriangleFilter()  # the scene's models are triangle meshes (loading triangulates)
triangles.SetInputConnection(cylinder.GetOutputPort())
triangles.Update()
model = ts.vtkTubularModelNode()
model.SetName("tube")
model.SetAndObservePolyData(triangles.GetOutput())
model.SetAttribute("Display.Color", "0.2,0.4,0.6")
scene.AddNode(model)
image = vtkImageData()
image.SetDimensions(8, 6, 4)
image.AllocateScalars(10, 1)  # float
for i in range(8 * 6 * 4):
    image.GetPointData().GetScalars().SetValue(i, (i * 37) % 101 - 50.0)
volume = ts.vtkTubularVolumeNode()
volume.SetName("ct")
volume.SetAndObserveImageData(image)
scene.AddNode(volume)
markups = ts.vtkTubularMarkupsNode()
markups.SetName("Findings")
markups.AddControlPoint(1.5, -2.0, 3.25, "polyp")
markups.SetNthControlPointDescription(0, "6 mm, sessile")
scene.AddNode(markups)
table = vtkTable()
column = vtkDoubleArray()
column.SetName("value")
for v in (1.0, 2.5, -3.0):
    column.InsertNextValue(v)
table.AddColumn(column)
table_node = ts.vtkTubularTableNode()
table_node.SetName("measurements")
table_node.SetAndObserveTable(table)
scene.AddNode(table_node)
parameters = ts.vtkTubularParameterNode()
parameters.SetModuleName("CylParam")
parameters.SetParameter("Method", "conformal")
scene.AddNode(parameters)
model.SetNodeReferenceID("CylParam.Parameters", parameters.GetID())
check(scene.Save(first), "the scene storage saves the scene: " + scene.GetErrorMessage())

wb.loadScene(first)
check(wb.scene().GetNumberOfNodes() == 5, "the Workbench loads its 5 nodes")
check(not wb.app().isSceneModified(), "a freshly loaded scene is not modified")
check(sorted(wb.app().dataPanelNames()) == ["Findings", "ct", "measurements", "tube"],
      "the data panel lists the nodes (parameter nodes are the modules' own): %s"
      % wb.app().dataPanelNames())
wb.processEvents()
wb.saveScene(second)
names = sorted(os.listdir(first))
check(names == sorted(os.listdir(second)), "the same files: %s" % names)
view = re.compile(r'\s*<Parameter id="[^"]+"\s+name="Workbench view">.*?</Parameter>', re.S)
for name in names:
    if name == "scene.xml":
        # The Workbench adds how the scene was being read (layout, cameras, window/level).
        with open(os.path.join(first, name)) as a, open(os.path.join(second, name)) as b:
            stored, written = a.read(), b.read()
        check(view.search(written) is not None, "the Workbench saves the view in scene.xml")
        check(view.sub("", written) == stored, "scene.xml is identical but for the view")
        continue
    check(filecmp.cmp(os.path.join(first, name), os.path.join(second, name), shallow=False),
          "%s is identical" % name)
finish()
