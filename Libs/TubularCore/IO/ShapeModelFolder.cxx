#include "IO/ShapeModelFolder.h"

#include "Core/Errors.h"
#include "IO/MeshConversion.h"
#include "IO/MeshIO.h"
#include "IO/OutputFolder.h"
#include "Scene/ArrayNames.h"

#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>

#include <Eigen/LU>

#include <cmath>
#include <filesystem>
#include <optional>

namespace fs = std::filesystem;

namespace tubular
{

namespace
{

constexpr const char* kMarker = ".tubularssm";

std::vector<std::string> strings(vtkPolyData* poly, const char* name, size_t count)
{
  std::vector<std::string> values(count);
  auto* a = vtkStringArray::SafeDownCast(poly->GetFieldData()->GetAbstractArray(name));
  for (size_t i = 0; a && i < count && static_cast<vtkIdType>(i) < a->GetNumberOfValues(); ++i)
  {
    values[i] = a->GetValue(static_cast<vtkIdType>(i));
  }
  return values;
}

// A subject id names files of the folder: a plain name, nothing that leaves it.
bool plainName(const std::string& id)
{
  return !id.empty() && id != "." && id != ".." && id.find('/') == std::string::npos &&
         id.find('\\') == std::string::npos && id.find('\0') == std::string::npos;
}

// A rotation, or a rotation with a mirror (left subjects), and a finite translation.
bool rigidOrMirrored(const Eigen::Matrix4d& m)
{
  if (!m.allFinite() || (m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9)
  {
    return false;
  }
  const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
  return (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-6 &&
         std::abs(std::abs(R.determinant()) - 1.0) < 1e-6;
}

} // namespace

bool isShapeModelFolder(const std::string& folder)
{
  std::error_code error;
  return fs::is_directory(folder, error) && fs::exists(fs::path(folder) / kMarker, error);
}

ShapeModelFolder readShapeModelFolder(const std::string& folder, bool withSubjects)
{
  // A model folder that a killed TubularSSM run had moved aside comes back first.
  removeDeadRunsDebris(folder);
  const fs::path path(folder);
  std::error_code error;
  if (!fs::is_directory(path, error))
  {
    throw InvalidInputError("model folder '" + folder + "' does not exist or is not a folder");
  }
  if (!fs::exists(path / kMarker, error) || !fs::exists(path / "model.vtp", error))
  {
    throw InvalidInputError("model folder '" + folder + "' is not a TubularSSM output (it has no " +
                            (fs::exists(path / kMarker, error) ? "model.vtp" : kMarker) +
                            "); build a model with TubularSSM first");
  }
  // A folder of this version says whether it is complete and what its files hold.
  const std::optional<FolderManifest> manifest = readFolderManifest(folder, kMarker);
  if (manifest && manifest->format >= 2)
  {
    if (!manifest->complete)
    {
      throw InvalidInputError("model folder '" + folder +
                              "' is incomplete: its TubularSSM run did not finish (run it again)");
    }
    requireListedFiles(folder, *manifest);
    verifyFolder(folder, *manifest, {"model.vtp"});
  }
  else if (!fs::exists(path / "summary.json", error))
  {
    throw InvalidInputError("model folder '" + folder +
                            "' is incomplete (it has no summary.json): its TubularSSM run did "
                            "not finish (run it again)");
  }
  ShapeModelFolder m;
  m.folder = folder;
  const std::string modelFile = (path / "model.vtp").string();
  m.model = readSurface(modelFile);
  m.mean = toTriangleMesh(m.model);
  const int np = m.mean.vertexCount();
  vtkDataArray* uv = m.model->GetPointData()->GetArray(arrays::CylindricalCoordinates);
  auto* idArray =
      vtkStringArray::SafeDownCast(m.model->GetFieldData()->GetAbstractArray(arrays::SubjectIds));
  vtkDataArray* coefficients = m.model->GetFieldData()->GetArray(arrays::SubjectCoefficients);
  vtkDataArray* variances = m.model->GetFieldData()->GetArray(arrays::Variances);
  vtkDataArray* length = m.model->GetFieldData()->GetArray(arrays::CylinderLength);
  if (!uv || uv->GetNumberOfComponents() != 2 || uv->GetNumberOfTuples() != np || !idArray ||
      !coefficients || !variances || !length || length->GetNumberOfTuples() < 1)
  {
    throw InvalidInputError("'" + modelFile + "' is not a TubularSSM model (it lacks the arrays " +
                            std::string(arrays::CylindricalCoordinates) + ", " +
                            arrays::SubjectIds + ", " + arrays::SubjectCoefficients + ", " +
                            arrays::Variances + " or " + arrays::CylinderLength + ")");
  }
  m.length = length->GetComponent(0, 0);
  m.parameters.resize(np, 2);
  for (int k = 0; k < np; ++k)
  {
    m.parameters(k, 0) = uv->GetComponent(k, 0);
    m.parameters(k, 1) = uv->GetComponent(k, 1);
  }
  const size_t ns = static_cast<size_t>(idArray->GetNumberOfValues());
  m.ids = strings(m.model, arrays::SubjectIds, ns);
  for (const std::string& id : m.ids)
  {
    if (!plainName(id))
    {
      throw InvalidInputError("'" + modelFile + "': its array " + arrays::SubjectIds + " holds '" +
                              id + "', which is not a plain file name");
    }
  }
  if (!m.mean.V.allFinite())
  {
    throw InvalidInputError("'" + modelFile + "': the mean holds non-finite points");
  }
  m.groups = strings(m.model, arrays::Groups, ns);
  m.sides = strings(m.model, arrays::Sides, ns);
  m.pairs = strings(m.model, arrays::Pairs, ns);
  m.variances.resize(variances->GetNumberOfTuples() * variances->GetNumberOfComponents());
  for (Eigen::Index j = 0; j < m.variances.size(); ++j)
  {
    m.variances(j) =
        variances->GetComponent(j / variances->GetNumberOfComponents(),
                                static_cast<int>(j % variances->GetNumberOfComponents()));
  }
  for (Eigen::Index j = 0; j < m.variances.size(); ++j)
  {
    if (!std::isfinite(m.variances(j)) || !(m.variances(j) > 0.0) ||
        (j > 0 && m.variances(j) > m.variances(j - 1) * (1.0 + 1e-9)))
    {
      throw InvalidInputError("'" + modelFile + "': its array " + arrays::Variances +
                              " is not positive and non-increasing (value " +
                              std::to_string(j + 1) + " is " + std::to_string(m.variances(j)) +
                              ")");
    }
  }
  // Mode<j> is sqrt(variance j) times a unit vector: finite, one 3-vector per landmark, and of
  // squared length variance j (the model is written in single precision).
  for (Eigen::Index j = 0; j < m.variances.size(); ++j)
  {
    const std::string name = std::string(arrays::ModePrefix) + std::to_string(j + 1);
    vtkDataArray* mode = m.model->GetPointData()->GetArray(name.c_str());
    if (!mode || mode->GetNumberOfComponents() != 3 || mode->GetNumberOfTuples() != np)
    {
      throw InvalidInputError("'" + modelFile + "': its array " + name +
                              " is missing or does not hold one 3-vector per landmark");
    }
    double squared = 0.0;
    for (vtkIdType k = 0; k < np; ++k)
    {
      for (int c = 0; c < 3; ++c)
      {
        const double v = mode->GetComponent(k, c);
        if (!std::isfinite(v))
        {
          throw InvalidInputError("'" + modelFile + "': its array " + name +
                                  " holds non-finite values");
        }
        squared += v * v;
      }
    }
    if (std::abs(squared - m.variances(j)) > 1e-3 * m.variances(j))
    {
      throw InvalidInputError("'" + modelFile + "': its array " + name + " has squared length " +
                              std::to_string(squared) + " but " + arrays::Variances + " says " +
                              std::to_string(m.variances(j)) + " (the file is damaged)");
    }
  }
  for (int k = 0; k < np; ++k)
  {
    if (!std::isfinite(m.parameters(k, 0)) || !std::isfinite(m.parameters(k, 1)))
    {
      throw InvalidInputError("'" + modelFile + "': its array " + arrays::CylindricalCoordinates +
                              " holds non-finite values");
    }
  }
  if (coefficients->GetNumberOfTuples() != static_cast<vtkIdType>(ns))
  {
    throw InvalidInputError("'" + modelFile + "': " + std::to_string(ns) + " subject ids but " +
                            std::to_string(coefficients->GetNumberOfTuples()) +
                            " rows of coefficients");
  }
  m.coefficients.resize(static_cast<Eigen::Index>(ns), coefficients->GetNumberOfComponents());
  for (size_t i = 0; i < ns; ++i)
  {
    for (int j = 0; j < coefficients->GetNumberOfComponents(); ++j)
    {
      m.coefficients(static_cast<Eigen::Index>(i), j) =
          coefficients->GetComponent(static_cast<vtkIdType>(i), j);
    }
  }
  if (!m.coefficients.allFinite())
  {
    throw InvalidInputError("'" + modelFile + "': its array " + arrays::SubjectCoefficients +
                            " holds non-finite values");
  }
  if (vtkDataArray* scales = m.model->GetFieldData()->GetArray(arrays::SubjectScales))
  {
    const vtkIdType n = scales->GetNumberOfTuples() * scales->GetNumberOfComponents();
    if (n != static_cast<vtkIdType>(ns))
    {
      throw InvalidInputError("'" + modelFile + "': its array " + arrays::SubjectScales + " has " +
                              std::to_string(n) + " values for " + std::to_string(ns) +
                              " subjects");
    }
    m.scales.resize(static_cast<Eigen::Index>(ns));
    for (vtkIdType j = 0; j < n; ++j)
    {
      m.scales(j) = scales->GetComponent(j / scales->GetNumberOfComponents(),
                                         static_cast<int>(j % scales->GetNumberOfComponents()));
    }
    if (!m.scales.allFinite() || (m.scales.array() <= 0.0).any())
    {
      throw InvalidInputError("'" + modelFile + "': its array " + arrays::SubjectScales +
                              " holds values that are not positive numbers");
    }
  }
  if (!withSubjects)
  {
    return m;
  }
  for (const std::string& id : m.ids)
  {
    const std::string file = (path / "corresponded" / (id + ".vtp")).string();
    if (!fs::exists(file, error))
    {
      throw InvalidInputError("model folder '" + folder + "' lacks corresponded/" + id +
                              ".vtp (subject " + id + " of model.vtp)");
    }
    if (manifest && manifest->format >= 2)
    {
      verifyFolder(folder, *manifest, {"corresponded/" + id + ".vtp"});
    }
    vtkSmartPointer<vtkPolyData> poly = readSurface(file);
    if (poly->GetNumberOfPoints() != np)
    {
      throw InvalidInputError("'" + file + "' has " + std::to_string(poly->GetNumberOfPoints()) +
                              " landmarks, the model " + std::to_string(np));
    }
    vtkDataArray* matrix = poly->GetFieldData()->GetArray(arrays::SubjectToModel);
    if (!matrix || matrix->GetNumberOfComponents() != 16)
    {
      throw InvalidInputError("'" + file + "' lacks its " + std::string(arrays::SubjectToModel) +
                              " matrix");
    }
    // The matrix maps the file's LPS coordinates into the model frame (LPS); the points were
    // read into RAS.
    Eigen::Matrix4d lps;
    for (int r = 0; r < 4; ++r)
    {
      for (int c = 0; c < 4; ++c)
      {
        lps(r, c) = matrix->GetComponent(0, 4 * r + c);
      }
    }
    if (!rigidOrMirrored(lps))
    {
      throw InvalidInputError("'" + file + "': its " + std::string(arrays::SubjectToModel) +
                              " matrix is not a rotation (with or without a mirror) and a "
                              "translation");
    }
    const Eigen::Matrix4d flip = Eigen::Vector4d(-1, -1, 1, 1).asDiagonal();
    const Eigen::Matrix4d ras = flip * lps * flip;
    Eigen::Matrix<double, Eigen::Dynamic, 3> points(np, 3);
    for (int k = 0; k < np; ++k)
    {
      double p[3];
      poly->GetPoint(k, p);
      points.row(k) = (ras.topLeftCorner<3, 3>() * Eigen::Vector3d(p[0], p[1], p[2]) +
                       ras.topRightCorner<3, 1>())
                          .transpose();
    }
    if (!points.allFinite())
    {
      throw InvalidInputError("'" + file + "' holds non-finite landmarks");
    }
    m.subjects.push_back(std::move(points));
    m.toModel.push_back(ras);
  }
  return m;
}

Eigen::Matrix<double, Eigen::Dynamic, 3> shapeOf(const ShapeModelFolder& model, int i)
{
  Eigen::Matrix<double, Eigen::Dynamic, 3> points = model.subjects.at(i);
  if (model.scales.size() == model.subjectCount())
  {
    const Eigen::RowVector3d centre = points.colwise().mean();
    points = ((points.rowwise() - centre) * model.scales(i)).rowwise() + centre;
  }
  return points;
}

TriangleMesh subjectSurface(const ShapeModelFolder& model, int i)
{
  const std::string file =
      (fs::path(model.folder) / "subjects" / (model.ids.at(i) + ".vtp")).string();
  std::error_code error;
  if (!fs::exists(file, error))
  {
    throw InvalidInputError("model folder '" + model.folder + "' lacks subjects/" +
                            model.ids.at(i) + ".vtp (the subject's surface)");
  }
  const std::optional<FolderManifest> manifest = readFolderManifest(model.folder, kMarker);
  if (manifest && manifest->format >= 2)
  {
    verifyFolder(model.folder, *manifest, {"subjects/" + model.ids.at(i) + ".vtp"});
  }
  TriangleMesh mesh = toTriangleMesh(readSurface(file));
  const Eigen::Matrix4d& T = model.toModel.at(i);
  mesh.V = (mesh.V * T.topLeftCorner<3, 3>().transpose()).rowwise() +
           T.topRightCorner<3, 1>().transpose();
  return mesh;
}

namespace
{

// The anatomical name of a direction of the model frame (RAS): its largest component.
std::string anatomicalDirection(const Eigen::Vector3d& v)
{
  Eigen::Index axis = 0;
  v.cwiseAbs().maxCoeff(&axis);
  static const char* names[3][2] = {
      {"left", "right"}, {"posterior", "anterior"}, {"inferior", "superior"}};
  return names[axis][v(axis) > 0.0 ? 1 : 0];
}

} // namespace

ModelOrientation modelOrientation(const ShapeModelFolder& model)
{
  ModelOrientation o;
  const int np = model.landmarkCount();
  int around = 1;
  while (around < np && model.parameters(around, 1) == model.parameters(0, 1))
  {
    ++around;
  }
  const int along = np / around;
  if (around < 4 || along < 3 || around * along != np)
  {
    return o;
  }
  const auto ring = [&](int j)
  {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int i = 0; i < around; ++i)
    {
      c += model.mean.V.row(j * around + i).transpose() / around;
    }
    return c;
  };
  const Eigen::Vector3d first = ring(0), last = ring(along - 1), middle = ring(along / 2);
  const Eigen::Vector3d centre = 0.5 * (first + last);
  o.bottomEnd = "axial 0: the " + anatomicalDirection(first - centre) + " end";
  o.topEnd = "axial 1: the " + anatomicalDirection(last - centre) + " end";
  const Eigen::Vector3d tangent = (ring(along / 2 + 1) - ring(along / 2 - 1)).normalized();
  const auto facing = [&](int i)
  {
    Eigen::Vector3d v = model.mean.V.row((along / 2) * around + i).transpose() - middle;
    v -= tangent * tangent.dot(v);
    return anatomicalDirection(v);
  };
  o.angleZero = "0 faces " + facing(0) + ", pi/2 " + facing(around / 4);
  return o;
}

} // namespace tubular
