#include "Segmentation/SurfaceExtraction.h"

#include "Core/Errors.h"

#include <vtkCellArray.h>
#include <vtkFlyingEdges3D.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowedSincPolyDataFilter.h>

#include <cmath>

namespace tubular
{

namespace
{

// Points and triangles only, in double precision, so that later steps see a plain surface.
vtkSmartPointer<vtkPolyData> plainSurface(vtkPolyData* source)
{
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  points->DeepCopy(source->GetPoints());
  auto result = vtkSmartPointer<vtkPolyData>::New();
  result->SetPoints(points);
  auto polys = vtkSmartPointer<vtkCellArray>::New();
  polys->DeepCopy(source->GetPolys());
  result->SetPolys(polys);
  return result;
}

double signedVolume(vtkPolyData* surface)
{
  double volume = 0.0;
  vtkCellArray* polys = surface->GetPolys();
  vtkNew<vtkIdList> cell;
  double a[3], b[3], c[3];
  for (polys->InitTraversal(); polys->GetNextCell(cell);)
  {
    if (cell->GetNumberOfIds() != 3)
    {
      continue;
    }
    surface->GetPoint(cell->GetId(0), a);
    surface->GetPoint(cell->GetId(1), b);
    surface->GetPoint(cell->GetId(2), c);
    volume += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
              a[2] * (b[0] * c[1] - b[1] * c[0]);
  }
  return volume / 6.0;
}

void reverseWinding(vtkPolyData* surface)
{
  auto reversed = vtkSmartPointer<vtkCellArray>::New();
  vtkCellArray* polys = surface->GetPolys();
  vtkNew<vtkIdList> cell;
  for (polys->InitTraversal(); polys->GetNextCell(cell);)
  {
    const vtkIdType ids[3] = {cell->GetId(0), cell->GetId(2), cell->GetId(1)};
    reversed->InsertNextCell(3, ids);
  }
  surface->SetPolys(reversed);
}

} // namespace

vtkSmartPointer<vtkPolyData> extractMaskSurface(const VoxelMask& mask, vtkMatrix4x4* ijkToRas)
{
  if (mask.voxels.empty())
  {
    throw InvalidInputError("the mask is empty: no surface to extract");
  }
  vtkNew<vtkImageData> image;
  image->SetDimensions(mask.size[0], mask.size[1], mask.size[2]);
  image->SetOrigin(mask.offset[0], mask.offset[1], mask.offset[2]);
  image->SetSpacing(1.0, 1.0, 1.0);
  vtkNew<vtkUnsignedCharArray> scalars;
  // Read-only view of the mask (no copy); the filter does not write its input.
  scalars->SetArray(const_cast<std::uint8_t*>(mask.voxels.data()),
                    static_cast<vtkIdType>(mask.voxels.size()), 1);
  image->GetPointData()->SetScalars(scalars);

  vtkNew<vtkFlyingEdges3D> contour;
  contour->SetInputData(image);
  contour->SetValue(0, 0.5);
  contour->ComputeNormalsOff();
  contour->ComputeGradientsOff();
  contour->ComputeScalarsOff();
  contour->Update();
  vtkSmartPointer<vtkPolyData> surface = plainSurface(contour->GetOutput());
  if (surface->GetNumberOfPolys() == 0)
  {
    throw InvalidInputError("the mask gives no surface");
  }
  // Out of the mask in index space (a padded mask gives closed surfaces: positive volume).
  if (signedVolume(surface) < 0.0)
  {
    reverseWinding(surface);
  }
  vtkPoints* points = surface->GetPoints();
  double p[4] = {0, 0, 0, 1}, q[4];
  for (vtkIdType v = 0; v < points->GetNumberOfPoints(); ++v)
  {
    points->GetPoint(v, p);
    p[3] = 1.0;
    ijkToRas->MultiplyPoint(p, q);
    points->SetPoint(v, q);
  }
  if (ijkToRas->Determinant() < 0.0)
  {
    reverseWinding(surface); // a mirroring placement turns the triangles inside out
  }
  return surface;
}

vtkSmartPointer<vtkPolyData> smoothSurface(vtkPolyData* surface, double strength)
{
  if (!(strength > 0.0))
  {
    return surface;
  }
  strength = std::min(strength, 1.0);
  vtkNew<vtkWindowedSincPolyDataFilter> smoother;
  smoother->SetInputData(surface);
  smoother->SetNumberOfIterations(static_cast<int>(std::lround(20 + 40 * strength)));
  smoother->SetPassBand(std::pow(10.0, -4.0 * strength));
  smoother->BoundarySmoothingOff();
  smoother->FeatureEdgeSmoothingOff();
  smoother->NonManifoldSmoothingOn();
  smoother->NormalizeCoordinatesOn();
  smoother->Update();
  return plainSurface(smoother->GetOutput());
}

} // namespace tubular
