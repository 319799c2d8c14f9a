#include "Scene/FlatModel.h"

#include "IO/MeshConversion.h"
#include "Scene/ArrayNames.h"

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

namespace tubular
{

namespace
{

vtkSmartPointer<vtkDoubleArray> vectors(const char* name, const Eigen::MatrixX3d& rows)
{
  auto array = vtkSmartPointer<vtkDoubleArray>::New();
  array->SetName(name);
  array->SetNumberOfComponents(3);
  array->SetNumberOfTuples(rows.rows());
  for (Eigen::Index i = 0; i < rows.rows(); ++i)
  {
    array->SetTuple3(i, rows(i, 0), rows(i, 1), rows(i, 2));
  }
  return array;
}

} // namespace

vtkSmartPointer<vtkPolyData> flatPolyData(const FlatMesh& flat, const Eigen::MatrixX3d& shading,
                                          const Eigen::MatrixX3d& surfaceNormals,
                                          vtkPolyData* parameterized, double scale)
{
  TriangleMesh scaled = flat.plane;
  scaled.V *= scale;
  vtkSmartPointer<vtkPolyData> output = toPolyData(scaled);
  vtkPointData* points = output->GetPointData();
  vtkNew<vtkFloatArray> normals;
  normals->SetName("Normals");
  normals->SetNumberOfComponents(3);
  normals->SetNumberOfTuples(shading.rows());
  for (Eigen::Index i = 0; i < shading.rows(); ++i)
  {
    normals->SetTuple3(i, shading(i, 0), shading(i, 1), shading(i, 2));
  }
  points->SetNormals(normals);
  points->AddArray(vectors(arrays::SurfacePosition, flat.surface));
  points->AddArray(vectors(arrays::SurfaceNormal, surfaceNormals));
  vtkNew<vtkDoubleArray> uv;
  uv->SetName(arrays::CylindricalCoordinates);
  uv->SetNumberOfComponents(2);
  uv->SetNumberOfTuples(flat.plane.vertexCount());
  for (int v = 0; v < flat.plane.vertexCount(); ++v)
  {
    uv->SetTuple2(v, flat.plane.V(v, 0), flat.plane.V(v, 1));
  }
  points->AddArray(uv);

  if (parameterized)
  {
    vtkCellData* in = parameterized->GetCellData();
    vtkCellData* out = output->GetCellData();
    out->CopyAllocate(in, flat.plane.faceCount());
    for (int f = 0; f < flat.plane.faceCount(); ++f)
    {
      out->CopyData(in, flat.sourceFace[f], f);
    }
  }
  vtkFieldData* fields = output->GetFieldData();
  for (const auto& [name, value] :
       {std::pair<const char*, double>{arrays::CylinderLength, flat.length},
        std::pair<const char*, double>{arrays::FlatScale, scale}})
  {
    vtkNew<vtkDoubleArray> array;
    array->SetName(name);
    array->InsertNextValue(value);
    fields->AddArray(array);
  }
  return output;
}

bool readFlatModel(vtkPolyData* model, FlatMesh& flat, Eigen::MatrixX3d& surfaceNormals,
                   double& scale, std::string& problem)
{
  vtkDataArray* surface =
      model ? model->GetPointData()->GetArray(arrays::SurfacePosition) : nullptr;
  vtkDataArray* normals = model ? model->GetPointData()->GetArray(arrays::SurfaceNormal) : nullptr;
  vtkDataArray* length = model ? model->GetFieldData()->GetArray(arrays::CylinderLength) : nullptr;
  vtkDataArray* factor = model ? model->GetFieldData()->GetArray(arrays::FlatScale) : nullptr;
  if (!surface || !normals || !length || !factor)
  {
    problem = std::string("the model is not a flat model (it lacks ") + arrays::SurfacePosition +
              ", " + arrays::SurfaceNormal + ", " + arrays::CylinderLength + " or " +
              arrays::FlatScale + ")";
    return false;
  }
  scale = factor->GetComponent(0, 0);
  flat.plane = toTriangleMesh(model);
  flat.plane.V /= scale;
  flat.length = length->GetComponent(0, 0);
  const vtkIdType n = model->GetNumberOfPoints();
  flat.surface.resize(n, 3);
  surfaceNormals.resize(n, 3);
  for (vtkIdType v = 0; v < n; ++v)
  {
    for (int k = 0; k < 3; ++k)
    {
      flat.surface(v, k) = surface->GetComponent(v, k);
      surfaceNormals(v, k) = normals->GetComponent(v, k);
    }
  }
  flat.surfaceVertex.assign(n, -1);
  flat.surfaceEdge.assign(n, {-1, -1});
  flat.surfaceWeight.assign(n, 0.0);
  flat.sourceFace.assign(flat.plane.faceCount(), -1);
  return true;
}

} // namespace tubular
