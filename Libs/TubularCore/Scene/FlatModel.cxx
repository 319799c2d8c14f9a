#include "Scene/FlatModel.h"

#include "Core/Errors.h"
#include "IO/MeshConversion.h"
#include "Scene/ArrayNames.h"

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include <algorithm>
#include <cmath>
#include <limits>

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
  return flatPolyData(flat, shading, surfaceNormals, std::vector<vtkPolyData*>{parameterized},
                      scale);
}

vtkSmartPointer<vtkPolyData> flatPolyData(const FlatMesh& flat, const Eigen::MatrixX3d& shading,
                                          const Eigen::MatrixX3d& surfaceNormals,
                                          const std::vector<vtkPolyData*>& parameterized,
                                          double scale)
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
    const Eigen::Vector2d local = flat.localOf(v);
    uv->SetTuple2(v, local.x(), local.y());
  }
  points->AddArray(uv);

  // Cell data: each face's from the face it lies in, of its strip's piece; with several pieces,
  // the arrays all of them have.
  std::vector<vtkPolyData*> sources = parameterized;
  sources.erase(std::remove(sources.begin(), sources.end(), nullptr), sources.end());
  if (!sources.empty())
  {
    if (sources.size() != parameterized.size() ||
        parameterized.size() != std::max<size_t>(1, flat.strips.size()))
    {
      throw InvalidInputError("a flat model needs one parameterized piece per strip");
    }
    vtkDataSetAttributes::FieldList list(static_cast<int>(sources.size()));
    list.InitializeFieldList(sources[0]->GetCellData());
    for (size_t i = 1; i < sources.size(); ++i)
    {
      list.IntersectFieldList(sources[i]->GetCellData());
    }
    vtkCellData* out = output->GetCellData();
    out->CopyAllocate(list, flat.plane.faceCount());
    for (int f = 0; f < flat.plane.faceCount(); ++f)
    {
      const int piece = flat.stripOf(f);
      out->CopyData(list, sources[piece]->GetCellData(), piece, flat.sourceFace[f], f);
    }
  }
  // The pieces' per-vertex scalars (curvature, likelihoods, ...), interpolated along the input
  // edge each flat vertex lies on, so that the flat view can show them.
  if (!sources.empty() && static_cast<int>(flat.surfaceEdge.size()) == flat.plane.vertexCount())
  {
    std::vector<int> pieceOf(flat.plane.vertexCount(), 0);
    for (int f = 0; f < flat.plane.faceCount(); ++f)
    {
      for (int k = 0; k < 3; ++k)
      {
        pieceOf[flat.plane.F(f, k)] = flat.stripOf(f);
      }
    }
    vtkPointData* first = sources[0]->GetPointData();
    for (int a = 0; a < first->GetNumberOfArrays(); ++a)
    {
      vtkDataArray* array = first->GetArray(a);
      // Measurements only (floating point): ids and labels do not interpolate.
      if (!array || !array->GetName() || array->GetNumberOfComponents() != 1 ||
          points->GetArray(array->GetName()) ||
          (!array->IsA("vtkFloatArray") && !array->IsA("vtkDoubleArray")))
      {
        continue;
      }
      std::vector<vtkDataArray*> perPiece;
      for (vtkPolyData* source : sources)
      {
        vtkDataArray* same = source->GetPointData()->GetArray(array->GetName());
        perPiece.push_back(same && same->GetNumberOfComponents() == 1 ? same : nullptr);
      }
      if (std::find(perPiece.begin(), perPiece.end(), nullptr) != perPiece.end())
      {
        continue;
      }
      vtkNew<vtkDoubleArray> carried;
      carried->SetName(array->GetName());
      carried->SetNumberOfTuples(flat.plane.vertexCount());
      bool complete = true;
      for (int v = 0; v < flat.plane.vertexCount() && complete; ++v)
      {
        vtkDataArray* from = perPiece[pieceOf[v]];
        const auto [i, j] = flat.surfaceEdge[v];
        if (i < 0 || j < 0 || i >= from->GetNumberOfTuples() || j >= from->GetNumberOfTuples())
        {
          complete = false;
          break;
        }
        const double w = flat.surfaceWeight[v];
        carried->SetValue(v, (1.0 - w) * from->GetTuple1(i) + w * from->GetTuple1(j));
      }
      if (complete)
      {
        points->AddArray(carried);
      }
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
  if (!flat.strips.empty())
  {
    vtkNew<vtkDoubleArray> table;
    table->SetName(arrays::FlatStrips);
    table->SetNumberOfComponents(9);
    for (const FlatStrip& strip : flat.strips)
    {
      const double row[9] = {double(strip.segment),
                             strip.offset.x(),
                             strip.offset.y(),
                             strip.scale,
                             strip.from,
                             strip.to,
                             strip.length,
                             double(strip.centrelineFirst),
                             double(strip.centrelineCount)};
      table->InsertNextTuple(row);
    }
    fields->AddArray(table);
    vtkNew<vtkIntArray> strips;
    strips->SetName(arrays::Strip);
    strips->SetNumberOfTuples(flat.plane.faceCount());
    for (int f = 0; f < flat.plane.faceCount(); ++f)
    {
      strips->SetValue(f, flat.stripOf(f) + 1);
    }
    output->GetCellData()->AddArray(strips);
  }
  return output;
}

std::vector<FlatStrip> readFlatStrips(vtkPolyData* model)
{
  std::vector<FlatStrip> strips;
  vtkDataArray* table = model ? model->GetFieldData()->GetArray(arrays::FlatStrips) : nullptr;
  if (!table || table->GetNumberOfComponents() != 9)
  {
    return strips;
  }
  for (vtkIdType i = 0; i < table->GetNumberOfTuples(); ++i)
  {
    double row[9];
    table->GetTuple(i, row);
    FlatStrip strip;
    strip.segment = static_cast<int>(row[0]);
    strip.offset = {row[1], row[2]};
    strip.scale = row[3];
    strip.from = row[4];
    strip.to = row[5];
    strip.length = row[6];
    strip.centrelineFirst = static_cast<int>(row[7]);
    strip.centrelineCount = static_cast<int>(row[8]);
    if (!(strip.scale > 0.0) || !(strip.to > strip.from) || !(strip.length > 0.0) ||
        strip.centrelineFirst < 0 || strip.centrelineCount < 0)
    {
      throw InvalidInputError(std::string("the flat model's ") + arrays::FlatStrips +
                              " table is damaged (strip " + std::to_string(i + 1) + ")");
    }
    strips.push_back(strip);
  }
  return strips;
}

std::string stripLabel(const std::vector<FlatStrip>& strips, size_t k)
{
  const FlatStrip& strip = strips.at(k);
  const bool oneSegment = std::all_of(
      strips.begin(), strips.end(), [&](const FlatStrip& s) { return s.segment == strip.segment; });
  if (!oneSegment)
  {
    return "segment " + std::to_string(strip.segment);
  }
  const auto percent = [&](double axial)
  { return std::to_string(static_cast<int>(std::lround(100.0 * axial / strip.length))); };
  return percent(strip.from) + "-" + percent(strip.to) + " %";
}

std::array<Eigen::Vector2d, 2> flatExtent(vtkPolyData* model)
{
  FlatMesh box;
  box.strips = readFlatStrips(model);
  vtkDataArray* length = model ? model->GetFieldData()->GetArray(arrays::CylinderLength) : nullptr;
  box.length = length ? length->GetComponent(0, 0) : 0.0;
  return box.extent();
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
  flat.strips = readFlatStrips(model);
  if (!flat.strips.empty())
  {
    vtkDataArray* uv = model->GetPointData()->GetArray(arrays::CylindricalCoordinates);
    if (!uv || uv->GetNumberOfComponents() != 2)
    {
      problem = std::string("the flat model has strips but no ") + arrays::CylindricalCoordinates;
      return false;
    }
    flat.local.resize(n, 2);
    for (vtkIdType v = 0; v < n; ++v)
    {
      flat.local.row(v) << uv->GetComponent(v, 0), uv->GetComponent(v, 1);
    }
    // Each face's strip: the one whose rectangle holds its centre (the nearest otherwise).
    flat.faceStrip.assign(flat.plane.faceCount(), 0);
    for (int f = 0; f < flat.plane.faceCount(); ++f)
    {
      Eigen::Vector2d centre = Eigen::Vector2d::Zero();
      for (int k = 0; k < 3; ++k)
      {
        centre += flat.plane.V.row(flat.plane.F(f, k)).head<2>().transpose() / 3.0;
      }
      double nearest = std::numeric_limits<double>::infinity();
      for (size_t s = 0; s < flat.strips.size(); ++s)
      {
        const FlatStrip& strip = flat.strips[s];
        const Eigen::Vector2d low = strip.offset;
        const Eigen::Vector2d high =
            low + strip.scale * Eigen::Vector2d(kTwoPi, strip.to - strip.from);
        const double outside = (centre.cwiseMax(low).cwiseMin(high) - centre).norm();
        if (outside < nearest)
        {
          nearest = outside;
          flat.faceStrip[f] = static_cast<int>(s);
        }
      }
    }
  }
  return true;
}

} // namespace tubular
