#include "IO/MeshConversion.h"

#include "Core/Errors.h"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkIdTypeArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkTriangleFilter.h>

namespace tubular
{

TriangleMesh toTriangleMesh(vtkPolyData* polyData)
{
  TriangleMesh mesh;
  const vtkIdType n = polyData->GetNumberOfPoints();
  mesh.V.resize(n, 3);
  for (vtkIdType v = 0; v < n; ++v)
  {
    double x[3];
    polyData->GetPoint(v, x);
    mesh.V.row(v) << x[0], x[1], x[2];
  }
  vtkCellArray* polys = polyData->GetPolys();
  const vtkIdType count = polys ? polys->GetNumberOfCells() : 0;
  mesh.F.resize(count, 3);
  if (count == 0)
  {
    return mesh;
  }
  vtkIdType f = 0;
  const vtkIdType* ids = nullptr;
  vtkIdType size = 0;
  for (polys->InitTraversal(); polys->GetNextCell(size, ids); ++f)
  {
    if (size != 3)
    {
      throw InvalidInputError("polygon " + std::to_string(f) + " has " + std::to_string(size) +
                              " corners; only triangles are supported");
    }
    mesh.F.row(f) << static_cast<int>(ids[0]), static_cast<int>(ids[1]), static_cast<int>(ids[2]);
  }
  return mesh;
}

bool isTriangleSurface(vtkPolyData* polyData)
{
  const auto empty = [](vtkCellArray* cells) { return !cells || cells->GetNumberOfCells() == 0; };
  vtkCellArray* polys = polyData->GetPolys();
  return empty(polyData->GetVerts()) && empty(polyData->GetLines()) &&
         empty(polyData->GetStrips()) && (empty(polys) || polys->IsHomogeneous() == 3);
}

vtkSmartPointer<vtkPolyData> trianglesOnly(vtkPolyData* polyData)
{
  if (isTriangleSurface(polyData))
  {
    return polyData;
  }
  vtkNew<vtkTriangleFilter> filter;
  filter->SetInputData(polyData);
  filter->PassVertsOff();
  filter->PassLinesOff();
  filter->Update();
  auto output = vtkSmartPointer<vtkPolyData>::New();
  output->ShallowCopy(filter->GetOutput());
  return output;
}

vtkSmartPointer<vtkPolyData> toPolyData(const TriangleMesh& mesh)
{
  auto coordinates = vtkSmartPointer<vtkDoubleArray>::New();
  coordinates->SetNumberOfComponents(3);
  coordinates->SetNumberOfTuples(mesh.vertexCount());
  std::copy(mesh.V.data(), mesh.V.data() + mesh.V.size(), coordinates->GetPointer(0));
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetData(coordinates);

  auto offsets = vtkSmartPointer<vtkIdTypeArray>::New();
  auto connectivity = vtkSmartPointer<vtkIdTypeArray>::New();
  offsets->SetNumberOfValues(mesh.faceCount() + 1);
  connectivity->SetNumberOfValues(3 * static_cast<vtkIdType>(mesh.faceCount()));
  for (int f = 0; f <= mesh.faceCount(); ++f)
  {
    offsets->SetValue(f, 3 * static_cast<vtkIdType>(f));
  }
  for (int f = 0; f < mesh.faceCount(); ++f)
  {
    for (int k = 0; k < 3; ++k)
    {
      connectivity->SetValue(3 * static_cast<vtkIdType>(f) + k, mesh.F(f, k));
    }
  }
  auto triangles = vtkSmartPointer<vtkCellArray>::New();
  triangles->SetData(offsets, connectivity);

  auto polyData = vtkSmartPointer<vtkPolyData>::New();
  polyData->SetPoints(points);
  polyData->SetPolys(triangles);
  return polyData;
}

} // namespace tubular
