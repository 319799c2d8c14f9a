#include "Scene/ParameterizedModel.h"

#include "IO/MeshConversion.h"
#include "Scene/ArrayNames.h"

#include <vtkAbstractArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdTypeArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>

namespace tubular
{

namespace
{

vtkSmartPointer<vtkDoubleArray> cellArray(const char* name, const Eigen::VectorXd& values)
{
  auto array = vtkSmartPointer<vtkDoubleArray>::New();
  array->SetName(name);
  array->SetNumberOfValues(values.size());
  for (Eigen::Index i = 0; i < values.size(); ++i)
  {
    array->SetValue(i, values[i]);
  }
  return array;
}

void addFieldValue(vtkFieldData* fields, const char* name, double value)
{
  vtkNew<vtkDoubleArray> array;
  array->SetName(name);
  array->InsertNextValue(value);
  fields->AddArray(array);
}

} // namespace

vtkSmartPointer<vtkPolyData> parameterizedPolyData(const TubeParameterization& result,
                                                   vtkPolyData* input)
{
  vtkSmartPointer<vtkPolyData> output = toPolyData(result.tube.mesh);
  const auto& inputVertex = result.tube.inputVertex;
  vtkPointData* in = input->GetPointData();
  vtkPointData* out = output->GetPointData();
  out->CopyAllocate(in, static_cast<vtkIdType>(inputVertex.size()));
  for (size_t v = 0; v < inputVertex.size(); ++v)
  {
    out->CopyData(in, inputVertex[v], static_cast<vtkIdType>(v));
  }
  // Normals of the input may face the other way now; the display copy recomputes them.
  out->SetNormals(nullptr);

  vtkNew<vtkDoubleArray> uv;
  uv->SetName(arrays::CylindricalCoordinates);
  uv->SetNumberOfComponents(2);
  uv->SetNumberOfTuples(result.map.uv.rows());
  std::copy(result.map.uv.data(), result.map.uv.data() + result.map.uv.size(), uv->GetPointer(0));
  out->AddArray(uv);
  vtkNew<vtkIdTypeArray> ids;
  ids->SetName(arrays::InputVertexId);
  ids->SetNumberOfValues(static_cast<vtkIdType>(inputVertex.size()));
  for (size_t v = 0; v < inputVertex.size(); ++v)
  {
    ids->SetValue(static_cast<vtkIdType>(v), inputVertex[v]);
  }
  out->AddArray(ids);

  // Cell data of the input follows the faces (a flipped ear keeps its face's values).
  vtkCellData* inCells = input->GetCellData();
  vtkCellData* outCells = output->GetCellData();
  outCells->CopyAllocate(inCells, result.tube.mesh.faceCount());
  for (int f = 0; f < result.tube.mesh.faceCount(); ++f)
  {
    outCells->CopyData(inCells, result.tube.inputFace[f], f);
  }

  const DistortionReport& d = result.distortion;
  output->GetCellData()->AddArray(cellArray(arrays::DistortionDirichlet, d.dirichlet));
  output->GetCellData()->AddArray(cellArray(arrays::DistortionStretch, d.stretch));
  output->GetCellData()->AddArray(cellArray(arrays::DistortionArea, d.area));
  output->GetCellData()->AddArray(cellArray(arrays::DistortionAngle, d.angle));

  vtkFieldData* fields = output->GetFieldData();
  addFieldValue(fields, arrays::CylinderLength, result.map.length);
  vtkNew<vtkStringArray> method;
  method->SetName(arrays::ParameterizationMethod);
  method->InsertNextValue(result.map.method);
  fields->AddArray(method);
  addFieldValue(fields, arrays::DistortionDirichlet, d.totalDirichlet);
  addFieldValue(fields, arrays::DistortionStretch, d.totalStretch);
  addFieldValue(fields, arrays::DistortionArea, d.totalArea);
  addFieldValue(fields, arrays::DistortionAngle, d.totalAngle);
  addFieldValue(fields, arrays::FlippedTriangleCount, static_cast<double>(d.flippedFaces.size()));
  addFieldValue(fields, arrays::FlippedEarCount, result.tube.flippedEarCount);
  return output;
}

bool readParameterizedModel(vtkPolyData* model, TriangleMesh& mesh, CylindricalMap& map,
                            std::string& problem)
{
  vtkDataArray* uv =
      model ? model->GetPointData()->GetArray(arrays::CylindricalCoordinates) : nullptr;
  vtkDataArray* length = model ? model->GetFieldData()->GetArray(arrays::CylinderLength) : nullptr;
  if (!uv || uv->GetNumberOfComponents() != 2 ||
      uv->GetNumberOfTuples() != model->GetNumberOfPoints())
  {
    problem = std::string("the model has no cylindrical coordinates (point array ") +
              arrays::CylindricalCoordinates + ")";
    return false;
  }
  if (!length || length->GetNumberOfTuples() < 1 || !(length->GetComponent(0, 0) > 0.0))
  {
    problem =
        std::string("the model has no cylinder length (field ") + arrays::CylinderLength + ")";
    return false;
  }
  mesh = toTriangleMesh(model);
  map.length = length->GetComponent(0, 0);
  map.uv.resize(model->GetNumberOfPoints(), 2);
  for (vtkIdType v = 0; v < model->GetNumberOfPoints(); ++v)
  {
    map.uv(v, 0) = wrapAngle(uv->GetComponent(v, 0));
    map.uv(v, 1) = uv->GetComponent(v, 1);
  }
  auto* method = vtkStringArray::SafeDownCast(
      model->GetFieldData()->GetAbstractArray(arrays::ParameterizationMethod));
  map.method = method && method->GetNumberOfValues() > 0 ? method->GetValue(0) : "unknown";
  return true;
}

} // namespace tubular
