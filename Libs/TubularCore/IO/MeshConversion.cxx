#include "IO/MeshConversion.h"

#include "Core/Errors.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdList.h>
#include <vtkIdTypeArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkTriangleFilter.h>

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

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

int segmentCount(vtkPolyData* polyData)
{
  vtkDataArray* segments = polyData ? polyData->GetCellData()->GetArray("Segment") : nullptr;
  if (!segments || segments->GetNumberOfTuples() == 0)
  {
    return 0;
  }
  double range[2];
  segments->GetRange(range, 0);
  return static_cast<int>(std::lround(range[1]));
}

vtkSmartPointer<vtkPolyData> segmentOf(vtkPolyData* polyData, int segment)
{
  const int count = segmentCount(polyData);
  if (count == 0)
  {
    throw InvalidInputError("segment " + std::to_string(segment) +
                            " was asked for, but the surface has no segments (cell array "
                            "Segment)");
  }
  if (segment < 1 || segment > count)
  {
    throw InvalidInputError("segment " + std::to_string(segment) + " was asked for, but the " +
                            "surface has segments 1 to " + std::to_string(count));
  }
  vtkDataArray* segments = polyData->GetCellData()->GetArray("Segment");
  auto out = vtkSmartPointer<vtkPolyData>::New();
  auto points = vtkSmartPointer<vtkPoints>::New();
  auto cells = vtkSmartPointer<vtkCellArray>::New();
  std::vector<vtkIdType> newId(static_cast<size_t>(polyData->GetNumberOfPoints()), -1);
  std::vector<vtkIdType> oldPoint, oldCell;
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < polyData->GetNumberOfCells(); ++c)
  {
    if (std::lround(segments->GetTuple1(c)) != segment ||
        polyData->GetCellType(c) == VTK_EMPTY_CELL)
    {
      continue;
    }
    polyData->GetCellPoints(c, ids);
    vtkNew<vtkIdList> mapped;
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
    {
      vtkIdType& id = newId[static_cast<size_t>(ids->GetId(k))];
      if (id < 0)
      {
        id = points->InsertNextPoint(polyData->GetPoint(ids->GetId(k)));
        oldPoint.push_back(ids->GetId(k));
      }
      mapped->InsertNextId(id);
    }
    cells->InsertNextCell(mapped);
    oldCell.push_back(c);
  }
  out->SetPoints(points);
  out->SetPolys(cells);
  out->GetPointData()->CopyAllocate(polyData->GetPointData(),
                                    static_cast<vtkIdType>(oldPoint.size()));
  for (size_t v = 0; v < oldPoint.size(); ++v)
  {
    out->GetPointData()->CopyData(polyData->GetPointData(), oldPoint[v], static_cast<vtkIdType>(v));
  }
  out->GetCellData()->CopyAllocate(polyData->GetCellData(), static_cast<vtkIdType>(oldCell.size()));
  for (size_t c = 0; c < oldCell.size(); ++c)
  {
    out->GetCellData()->CopyData(polyData->GetCellData(), oldCell[c], static_cast<vtkIdType>(c));
  }
  out->GetFieldData()->ShallowCopy(polyData->GetFieldData());
  return out;
}

vtkSmartPointer<vtkPolyData> chosenSegment(vtkPolyData* polyData, const char* segment)
{
  const std::string text = segment ? segment : "";
  long chosen = 0;
  if (!text.empty())
  {
    char* end = nullptr;
    chosen = std::strtol(text.c_str(), &end, 10);
    if (*end || chosen < 0 || chosen > 1000000)
    {
      throw InvalidInputError("the segment must be a whole number from 1 (0: the whole surface), "
                              "not '" +
                              text + "'");
    }
  }
  if (chosen > 0)
  {
    return segmentOf(polyData, static_cast<int>(chosen));
  }
  const int count = segmentCount(polyData);
  if (count > 1)
  {
    throw InvalidInputError("the surface holds " + std::to_string(count) +
                            " segments (cell array Segment: a colon that collapsed in places); "
                            "take them one at a time with --segment 1 to " +
                            std::to_string(count));
  }
  return polyData;
}

} // namespace tubular
