#include "Rendering/ParameterizationDisplay.h"

#include "Core/Errors.h"
#include "Parameterization/CylindricalMap.h"
#include "Scene/ArrayNames.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataNormals.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

namespace tubular
{

vtkSmartPointer<vtkPolyData> texturedDisplayCopy(vtkPolyData* parameterized)
{
  vtkDataArray* uv = parameterized->GetPointData()->GetArray(arrays::CylindricalCoordinates);
  if (!uv || uv->GetNumberOfComponents() != 2)
  {
    throw InvalidInputError(std::string("the model has no '") + arrays::CylindricalCoordinates +
                            "' point array; parameterize it first");
  }
  vtkNew<vtkPolyDataNormals> normalFilter;
  normalFilter->SetInputData(parameterized);
  normalFilter->SplittingOff();
  normalFilter->ConsistencyOff();
  normalFilter->AutoOrientNormalsOff();
  normalFilter->ComputeCellNormalsOff();
  normalFilter->Update();
  vtkDataArray* normals = normalFilter->GetOutput()->GetPointData()->GetNormals();

  const vtkIdType n = parameterized->GetNumberOfPoints();
  vtkNew<vtkPoints> points;
  points->DeepCopy(parameterized->GetPoints());
  vtkNew<vtkFloatArray> outNormals;
  outNormals->SetName("Normals");
  outNormals->SetNumberOfComponents(3);
  vtkNew<vtkFloatArray> coordinates;
  coordinates->SetName(arrays::CylindricalCoordinates);
  coordinates->SetNumberOfComponents(2);
  vtkNew<vtkFloatArray> tcoords;
  tcoords->SetName(arrays::TextureCoordinates);
  tcoords->SetNumberOfComponents(2);
  for (vtkIdType v = 0; v < n; ++v)
  {
    outNormals->InsertNextTuple(normals->GetTuple3(v));
    coordinates->InsertNextTuple2(uv->GetComponent(v, 0), uv->GetComponent(v, 1));
    tcoords->InsertNextTuple2(uv->GetComponent(v, 0) / kTwoPi, uv->GetComponent(v, 1) / kTwoPi);
  }

  // One duplicate per vertex that some straddling triangle needs one turn further on.
  std::map<vtkIdType, vtkIdType> shifted;
  vtkNew<vtkCellArray> triangles;
  vtkCellArray* polys = parameterized->GetPolys();
  const vtkIdType* ids = nullptr;
  vtkIdType size = 0;
  for (polys->InitTraversal(); polys->GetNextCell(size, ids);)
  {
    double angle[3] = {0.0, 0.0, 0.0};
    double largest = -1.0, smallest = 10.0;
    for (vtkIdType k = 0; k < size && k < 3; ++k)
    {
      angle[k] = uv->GetComponent(ids[k], 0);
      largest = std::max(largest, angle[k]);
      smallest = std::min(smallest, angle[k]);
    }
    std::vector<vtkIdType> corners(ids, ids + size);
    if (size == 3 && largest - smallest > M_PI)
    {
      for (int k = 0; k < 3; ++k)
      {
        if (angle[k] < M_PI)
        {
          auto found = shifted.find(ids[k]);
          if (found == shifted.end())
          {
            const vtkIdType copy = points->InsertNextPoint(points->GetPoint(ids[k]));
            outNormals->InsertNextTuple(normals->GetTuple3(ids[k]));
            coordinates->InsertNextTuple2(angle[k] + kTwoPi, uv->GetComponent(ids[k], 1));
            tcoords->InsertNextTuple2(angle[k] / kTwoPi + 1.0,
                                      uv->GetComponent(ids[k], 1) / kTwoPi);
            found = shifted.emplace(ids[k], copy).first;
          }
          corners[k] = found->second;
        }
      }
    }
    triangles->InsertNextCell(size, corners.data());
  }

  auto display = vtkSmartPointer<vtkPolyData>::New();
  display->SetPoints(points);
  display->SetPolys(triangles);
  display->GetPointData()->SetNormals(outNormals);
  display->GetPointData()->AddArray(coordinates);
  display->GetPointData()->SetTCoords(tcoords);
  display->GetCellData()->ShallowCopy(parameterized->GetCellData());
  display->GetFieldData()->ShallowCopy(parameterized->GetFieldData());
  return display;
}

vtkSmartPointer<vtkImageData> isoLineTexture(int lines, int size)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(size, size, 1);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto* pixels = static_cast<unsigned char*>(image->GetScalarPointer());
  const double period = static_cast<double>(size) / lines;
  const double halfWidth = std::max(1.5, 0.06 * period);
  // Anti-aliased coverage of a line of half-width w at distance d (in pixels).
  const auto coverage = [halfWidth](double d) { return std::clamp(halfWidth + 0.5 - d, 0.0, 1.0); };
  for (int y = 0; y < size; ++y)
  {
    const double dy = std::abs(std::remainder(y + 0.5, period));
    for (int x = 0; x < size; ++x)
    {
      const double dx = std::abs(std::remainder(x + 0.5, period));
      const double blue = coverage(dx), red = coverage(dy);
      double rgb[3] = {245.0, 243.0, 235.0};
      const double blueColour[3] = {30.0, 70.0, 200.0}, redColour[3] = {205.0, 35.0, 35.0};
      for (int c = 0; c < 3; ++c)
      {
        rgb[c] = rgb[c] * (1.0 - blue) + blueColour[c] * blue;
        rgb[c] = rgb[c] * (1.0 - red) + redColour[c] * red;
      }
      unsigned char* p = pixels + 3 * (static_cast<size_t>(y) * size + x);
      for (int c = 0; c < 3; ++c)
      {
        p[c] = static_cast<unsigned char>(std::lround(rgb[c]));
      }
    }
  }
  return image;
}

} // namespace tubular
