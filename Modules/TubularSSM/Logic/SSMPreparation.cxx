#include "SSMPreparation.h"

#include "Core/Errors.h"
#include "IO/CoordinateSystem.h"
#include "IO/Digest.h"
#include "IO/ImageIO.h"
#include "IO/MeshConversion.h"
#include "IO/MeshIO.h"
#include "IO/ReportText.h"
#include "Mesh/Decimation.h"
#include "Mesh/MeshConnectivity.h"
#include "Mesh/MeshGeometry.h"
#include "Mesh/MeshTopology.h"
#include "Mesh/TriangleTree.h"
#include "Mesh/Voxelization.h"
#include "Parameterization/TubeParameterization.h"
#include "Scene/ArrayNames.h"
#include "Segmentation/SegmentationPipeline.h"
#include "Segmentation/SurfaceRepair.h"

#include <Eigen/Eigenvalues>
#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkImageData.h>
#include <vtkIntArray.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>

namespace fs = std::filesystem;

namespace tubular::ssm
{

namespace
{

constexpr const char* kCacheFormat =
    "TubularSSM preparation 3"; // 3: repairs decimated, smaller openings
constexpr const char* kKeyArray = "TubularSSMPreparationKey";
constexpr const char* kReportArray = "TubularSSMPreparationReport";
constexpr const char* kMirroredArray = "TubularSSMMirrored";
constexpr const char* kDigestArray = "TubularSSMPreparationDigest";

std::string number(double v)
{
  std::ostringstream out;
  out << std::setprecision(17) << v;
  return out.str();
}

double round3(double v)
{
  return std::round(v * 1000.0) / 1000.0;
}

// The connected component of each vertex (through shared faces), numbered from 0.
TriangleMesh mirrored(const TriangleMesh& mesh)
{
  TriangleMesh out = mesh;
  out.V.col(0) = -out.V.col(0);
  out.F.col(1).swap(out.F.col(2));
  return out;
}

Eigen::Vector3d mirroredPoint(const Eigen::Vector3d& p)
{
  return Eigen::Vector3d(-p(0), p(1), p(2));
}

bool isIntegerType(int type)
{
  switch (type)
  {
  case VTK_CHAR:
  case VTK_SIGNED_CHAR:
  case VTK_UNSIGNED_CHAR:
  case VTK_SHORT:
  case VTK_UNSIGNED_SHORT:
  case VTK_INT:
  case VTK_UNSIGNED_INT:
  case VTK_LONG:
  case VTK_UNSIGNED_LONG:
  case VTK_LONG_LONG:
  case VTK_UNSIGNED_LONG_LONG:
    return true;
  default:
    return false;
  }
}

// Voxel counts of the non-zero values of an integer image with values in [0, 65535].
std::map<long, size_t> labelCounts(vtkDataArray* scalars)
{
  std::vector<size_t> counts(65536, 0);
  const vtkIdType n = scalars->GetNumberOfTuples();
  for (vtkIdType i = 0; i < n; ++i)
  {
    const long v = static_cast<long>(scalars->GetComponent(i, 0));
    if (v > 0 && v < 65536)
    {
      ++counts[v];
    }
  }
  std::map<long, size_t> out;
  for (long v = 1; v < 65536; ++v)
  {
    if (counts[v])
    {
      out[v] = counts[v];
    }
  }
  return out;
}

// The surface of an image: a label map's label (its largest by default) or CT bone.
TriangleMesh surfaceOfImage(const SubjectRecord& subject, const PreparationSettings& settings,
                            nlohmann::json& report)
{
  vtkNew<vtkMatrix4x4> ijkToRas;
  ImageFileInfo info;
  vtkSmartPointer<vtkImageData> image = readImage(subject.path, ijkToRas, &info);
  report["image"] = info.description;
  vtkDataArray* scalars = image->GetPointData()->GetScalars();
  double range[2];
  scalars->GetRange(range, 0);
  std::string kind = settings.inputKind;
  if (kind == "auto")
  {
    kind = isIntegerType(scalars->GetDataType()) && range[0] >= 0.0 && range[1] <= 255.0
               ? "labelmap"
               : "ct";
  }
  report["kind"] = kind;
  SegmentationSettings segmentation;
  if (kind == "labelmap")
  {
    if (!(range[0] >= 0.0 && range[1] <= 65535.0) || !isIntegerType(scalars->GetDataType()))
    {
      throw InvalidInputError("'" + subject.path +
                              "' is not a label map (its values are not small integers); "
                              "set the input kind to ct");
    }
    int label = settings.label;
    const auto counts = labelCounts(scalars);
    if (label == 0)
    {
      if (counts.empty())
      {
        throw InvalidInputError("label map '" + subject.path +
                                "' holds no label (every voxel is 0)");
      }
      size_t most = 0;
      for (const auto& [value, count] : counts)
      {
        if (count > most)
        {
          most = count;
          label = static_cast<int>(value);
        }
      }
    }
    else if (!counts.count(label))
    {
      throw InvalidInputError("label map '" + subject.path + "' has no voxel with label " +
                              std::to_string(label));
    }
    report["label"] = label;
    segmentation = labelMapSettings({label});
  }
  else
  {
    segmentation = boneSettings();
    segmentation.lower = settings.threshold;
    segmentation.opening = SegmentationSettings::Opening::None;
    report["threshold"] = settings.threshold;
  }
  const SegmentationResult result = segmentImage(image, ijkToRas, segmentation);
  report["segmentedVoxels"] = result.voxels;
  for (const std::string& warning : result.warnings)
  {
    report["warnings"].push_back(warning);
  }
  return toTriangleMesh(trianglesOnly(result.surface));
}

} // namespace

TriangleMesh repairClosedSurface(const TriangleMesh& mesh, double resolution,
                                 nlohmann::json& report, bool decimate)
{
  SurfaceRepairOptions options;
  // The voxel repair, as the population's cache entries were made with (it also mends the
  // touching sheets and cavities of label maps).
  options.method = SurfaceRepairOptions::Method::Voxel;
  options.resolution = resolution;
  options.decimate = decimate;
  SurfaceRepairReport repair;
  TriangleMesh out = repairSurface(mesh, options, repair);
  report["repair"] = {{"voxelSize", round3(repair.voxelSize)},
                      {"meanDistance", round3(repair.meanDistance)},
                      {"maxDistance", round3(repair.maxDistance)},
                      {"inputToRepairedMeanDistance", round3(repair.inputToRepairedMeanDistance)},
                      {"inputToRepairedMaxDistance", round3(repair.inputToRepairedMaxDistance)},
                      {"inputComponents", repair.inputComponents},
                      {"droppedComponents", repair.droppedComponents},
                      {"vertices", repair.vertices},
                      {"verticesExtracted", repair.verticesExtracted}};
  for (const std::string& warning : repair.warnings)
  {
    report["warnings"].push_back(warning);
  }
  return out;
}

namespace
{

// What the openings took from a closed surface, per end: the area removed and how deep (the
// farthest removed vertex from the plane of that end's boundary loop), mm.
nlohmann::json openingLoss(const TriangleMesh& closed, const PreparedTube& tube)
{
  nlohmann::json ends = nlohmann::json::array();
  if (!tube.opening || tube.inputVertex.empty())
  {
    return ends;
  }
  std::vector<char> kept(closed.vertexCount(), 0);
  for (int v : tube.inputVertex)
  {
    if (v >= 0 && v < closed.vertexCount())
    {
      kept[v] = 1;
    }
  }
  const MeshConnectivity connectivity = buildConnectivity(tube.mesh);
  const std::vector<std::vector<int>> loops = boundaryLoops(tube.mesh, connectivity);
  const Eigen::VectorXd areas = faceAreas(closed);
  for (int e = 0; e < 2; ++e)
  {
    const Eigen::Vector3d centre = tube.opening->centres[e];
    const Eigen::Vector3d other = tube.opening->centres[1 - e];
    // The loop nearest this end's centre, its centroid and normal (least-squares plane).
    double nearest = std::numeric_limits<double>::infinity();
    Eigen::Vector3d loopCentre = centre, normal = (centre - other).normalized();
    for (const auto& loop : loops)
    {
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (int v : loop)
      {
        c += tube.mesh.V.row(v).transpose() / static_cast<double>(loop.size());
      }
      if ((c - centre).norm() < nearest && loop.size() >= 3)
      {
        nearest = (c - centre).norm();
        loopCentre = c;
        Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
        for (int v : loop)
        {
          const Eigen::Vector3d d = tube.mesh.V.row(v).transpose() - c;
          scatter += d * d.transpose();
        }
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
        normal = eig.eigenvectors().col(0);
      }
    }
    double depth = 0.0, area = 0.0;
    for (int v = 0; v < closed.vertexCount(); ++v)
    {
      const Eigen::Vector3d p = closed.V.row(v).transpose();
      if (!kept[v] && (p - centre).norm() <= (p - other).norm())
      {
        depth = std::max(depth, std::abs((p - loopCentre).dot(normal)));
      }
    }
    for (int f = 0; f < closed.faceCount(); ++f)
    {
      const int a = closed.F(f, 0), b = closed.F(f, 1), c = closed.F(f, 2);
      if (kept[a] && kept[b] && kept[c])
      {
        continue;
      }
      const Eigen::Vector3d m =
          (closed.V.row(a) + closed.V.row(b) + closed.V.row(c)).transpose() / 3.0;
      if ((m - centre).norm() <= (m - other).norm())
      {
        area += areas(f);
      }
    }
    ends.push_back({{"depthMm", round3(depth)}, {"areaMm2", round3(area)}});
  }
  return ends;
}

// Why a closed surface is repaired, in a few words ("genus 2", "4 degenerate triangles").
std::string repairReason(const TopologyReport& t)
{
  std::vector<std::string> parts;
  const auto count = [&](int n, const char* what)
  {
    if (n > 0)
    {
      parts.push_back(std::to_string(n) + " " + what);
    }
  };
  if (t.genus > 0)
  {
    parts.push_back("genus " + std::to_string(t.genus));
  }
  count(t.nonManifoldEdgeCount, "non-manifold edges");
  count(t.nonManifoldVertexCount, "non-manifold vertices");
  count(t.degenerateFaceCount, "degenerate triangles");
  count(t.componentCount > 1 ? t.componentCount : 0, "components");
  count(t.orientable ? 0 : 1, "non-orientable surface");
  std::string text;
  for (const std::string& part : parts)
  {
    text += (text.empty() ? "" : ", ") + part;
  }
  return text.empty() ? "not a clean manifold" : text;
}

// A digest of what a cache entry holds (the mesh, the map, the key, the report, the side), so that
// damage the file format cannot see (VTK's compressed blocks carry no checksum) is found.
std::string entryDigest(const PreparedSubject& s)
{
  std::ostringstream text;
  text << std::setprecision(17) << s.key << "|" << s.report.dump() << "|" << s.mirrored << "|"
       << s.map.length << "|";
  for (Eigen::Index k = 0; k < s.mesh.V.size(); ++k)
  {
    text << s.mesh.V.data()[k] << ",";
  }
  for (Eigen::Index k = 0; k < s.mesh.F.size(); ++k)
  {
    text << s.mesh.F.data()[k] << ",";
  }
  for (Eigen::Index k = 0; k < s.map.uv.size(); ++k)
  {
    text << s.map.uv.data()[k] << ",";
  }
  return textDigest(text.str());
}

std::string failureDigest(const std::string& key, const std::string& problem,
                          const nlohmann::json& report)
{
  return textDigest(key + "|" + problem + "|" + report.dump());
}

std::string cachePath(const std::string& folder, const std::string& id, bool failed)
{
  return (fs::path(folder) / (id + (failed ? ".failed.json" : ".vtp"))).string();
}

bool readCache(const std::string& folder, const std::string& key, PreparedSubject& out)
{
  std::error_code error;
  const std::string failed = cachePath(folder, out.id, true);
  if (fs::is_regular_file(failed, error))
  {
    try
    {
      std::ifstream in(failed);
      const nlohmann::json j = nlohmann::json::parse(in);
      if (j.value("key", "") == key &&
          j.value("digest", "") == failureDigest(key, j.value("problem", ""),
                                                 j.value("report", nlohmann::json::object())))
      {
        out.ok = false;
        out.problem = j.value("problem", "");
        out.report = j.value("report", nlohmann::json::object());
        out.fromCache = true;
        return true;
      }
    }
    catch (const std::exception&)
    {
    }
  }
  const std::string path = cachePath(folder, out.id, false);
  if (!fs::is_regular_file(path, error))
  {
    return false;
  }
  try
  {
    vtkSmartPointer<vtkPolyData> poly = readSurface(path);
    vtkFieldData* field = poly->GetFieldData();
    auto* keys = vtkStringArray::SafeDownCast(field->GetAbstractArray(kKeyArray));
    auto* reports = vtkStringArray::SafeDownCast(field->GetAbstractArray(kReportArray));
    auto* uv = poly->GetPointData()->GetArray(arrays::CylindricalCoordinates);
    auto* length = field->GetArray(arrays::CylinderLength);
    auto* mirror = field->GetArray(kMirroredArray);
    auto* digest = vtkStringArray::SafeDownCast(field->GetAbstractArray(kDigestArray));
    if (!keys || keys->GetNumberOfValues() != 1 || keys->GetValue(0) != key || !reports || !uv ||
        uv->GetNumberOfComponents() != 2 || !length || !mirror || !digest ||
        digest->GetNumberOfValues() != 1 || uv->GetNumberOfTuples() != poly->GetNumberOfPoints())
    {
      return false;
    }
    out.mesh = toTriangleMesh(poly);
    out.map.uv.resize(out.mesh.vertexCount(), 2);
    for (int v = 0; v < out.mesh.vertexCount(); ++v)
    {
      out.map.uv(v, 0) = uv->GetComponent(v, 0);
      out.map.uv(v, 1) = uv->GetComponent(v, 1);
    }
    out.map.length = length->GetComponent(0, 0);
    out.mirrored = mirror->GetComponent(0, 0) != 0.0;
    out.report = nlohmann::json::parse(reports->GetValue(0));
    out.map.method = out.report.value("method", "");
    out.key = key;
    if (entryDigest(out) != digest->GetValue(0))
    {
      return false; // damaged: prepared again
    }
    out.ok = true;
    out.fromCache = true;
    return true;
  }
  catch (const std::exception&)
  {
    return false; // an unreadable entry is prepared again
  }
}

void writeCache(const std::string& folder, const PreparedSubject& s)
{
  std::error_code error;
  fs::create_directories(folder, error);
  if (!s.ok)
  {
    const nlohmann::json j = {{"format", kCacheFormat},
                              {"key", s.key},
                              {"problem", s.problem},
                              {"report", s.report},
                              {"digest", failureDigest(s.key, s.problem, s.report)}};
    const std::string path = cachePath(folder, s.id, true);
    const std::string temporary = path + ".partial";
    {
      std::ofstream out(temporary);
      out << j.dump(2) << "\n";
    }
    fs::rename(temporary, path, error);
    fs::remove(cachePath(folder, s.id, false), error);
    return;
  }
  vtkSmartPointer<vtkPolyData> poly = toPolyData(s.mesh);
  vtkNew<vtkDoubleArray> uv;
  uv->SetName(arrays::CylindricalCoordinates);
  uv->SetNumberOfComponents(2);
  uv->SetNumberOfTuples(s.mesh.vertexCount());
  for (int v = 0; v < s.mesh.vertexCount(); ++v)
  {
    uv->SetTuple2(v, s.map.uv(v, 0), s.map.uv(v, 1));
  }
  poly->GetPointData()->AddArray(uv);
  const auto addString = [&](const char* name, const std::string& value)
  {
    vtkNew<vtkStringArray> a;
    a->SetName(name);
    a->InsertNextValue(value);
    poly->GetFieldData()->AddArray(a);
  };
  addString(kKeyArray, s.key);
  addString(kReportArray, s.report.dump());
  addString(kDigestArray, entryDigest(s));
  vtkNew<vtkDoubleArray> length;
  length->SetName(arrays::CylinderLength);
  length->InsertNextValue(s.map.length);
  poly->GetFieldData()->AddArray(length);
  vtkNew<vtkIntArray> mirror;
  mirror->SetName(kMirroredArray);
  mirror->InsertNextValue(s.mirrored ? 1 : 0);
  poly->GetFieldData()->AddArray(mirror);
  writeSurface(poly, cachePath(folder, s.id, false), CoordinateSystem::RAS);
  fs::remove(cachePath(folder, s.id, true), error);
}

} // namespace

std::string PreparationSettings::text() const
{
  std::ostringstream out;
  out << "method=" << method << ";label=" << label << ";inputKind=" << inputKind
      << ";threshold=" << number(threshold) << ";openingRadius=" << number(openingRadius)
      << ";repairResolution=" << number(repairResolution);
  return out.str();
}

std::string preparationKey(const SubjectRecord& subject, const PreparationSettings& settings)
{
  std::ostringstream text;
  text << kCacheFormat << "|" << contentDigest(subject.path) << "|side=" << subject.side;
  for (const auto& p : {subject.firstEnd, subject.secondEnd})
  {
    text << "|end=";
    if (p)
    {
      text << number((*p)(0)) << "," << number((*p)(1)) << "," << number((*p)(2));
    }
  }
  text << "|" << settings.text();
  return textDigest(text.str());
}

PreparedSubject prepareSubject(const SubjectRecord& subject, const PreparationSettings& settings,
                               const std::string& cacheFolder, int threads)
{
  (void)threads;
  PreparedSubject out;
  out.id = subject.id;
  const auto start = std::chrono::steady_clock::now();
  try
  {
    out.key = preparationKey(subject, settings);
  }
  catch (const Error& error)
  {
    out.problem = error.what();
    return out;
  }
  if (!cacheFolder.empty() && readCache(cacheFolder, out.key, out))
  {
    return out;
  }
  nlohmann::json& report = out.report;
  report["source"] = fs::path(subject.path).filename().string();
  report["side"] = std::string(1, subject.side);
  try
  {
    TriangleMesh mesh;
    if (subject.image)
    {
      mesh = surfaceOfImage(subject, settings, report);
    }
    else
    {
      mesh = toTriangleMesh(trianglesOnly(readSurface(subject.path)));
      report["kind"] = "surface";
    }
    report["inputVertices"] = mesh.vertexCount();
    out.mirrored = subject.side == 'L';
    if (out.mirrored)
    {
      mesh = mirrored(mesh);
    }
    TopologyReport topology = analyzeTopology(mesh);
    // Closed up to segmentation defects: handles, or sheets that touch at an edge (which
    // leaves boundary "loops" of two or three edges around it).
    const bool nearlyClosed =
        topology.faceCount > 0 &&
        std::all_of(topology.boundaryLoopSizes.begin(), topology.boundaryLoopSizes.end(),
                    [](int size) { return size <= 3; }) &&
        (topology.isClosed() ||
         topology.nonManifoldEdgeCount + topology.nonManifoldVertexCount > 0);
    if (nearlyClosed && (topology.genus != 0 || !topology.isCleanManifold()))
    {
      // Small handles (or pinches) from segmentation: voxelize and extract again.
      report["repairReason"] = repairReason(topology);
      mesh = repairClosedSurface(mesh, settings.repairResolution, report);
      topology = analyzeTopology(mesh);
      if (!(topology.isClosed() && topology.genus == 0 && topology.isCleanManifold()))
      {
        throw TopologyError("'" + subject.path +
                            "' is still not a closed genus-0 surface after repair (" +
                            (topology.genus >= 0 ? "genus " + std::to_string(topology.genus)
                                                 : std::string("not manifold")) +
                            ")");
      }
    }
    TubeParameterizationOptions options;
    options.method = methodFromName(settings.method);
    options.preparation.openClosedSurface = true;
    options.preparation.opening.radius = settings.openingRadius;
    const auto modelling = [&](const Eigen::Vector3d& p)
    { return out.mirrored ? mirroredPoint(p) : p; };
    if (subject.firstEnd)
    {
      options.preparation.firstEndPoint = modelling(*subject.firstEnd);
      if (subject.secondEnd && topology.isClosed())
      {
        options.preparation.opening.centres = std::array<Eigen::Vector3d, 2>{
            modelling(*subject.firstEnd), modelling(*subject.secondEnd)};
      }
    }
    const TubeParameterization result = parameterizeTube(mesh, options);
    out.mesh = result.tube.mesh;
    out.map = result.map;
    report["opened"] = result.tube.opened;
    if (result.tube.opening)
    {
      report["openingRadius"] = round3(result.tube.opening->radius);
      report["openingLoss"] = openingLoss(mesh, result.tube);
    }
    report["vertices"] = out.mesh.vertexCount();
    report["faces"] = out.mesh.faceCount();
    report["method"] = result.map.method;
    report["length"] = result.map.length;
    report["stretch"] = result.distortion.totalStretch;
    report["flippedTriangles"] = static_cast<int>(result.distortion.flippedFaces.size());
    report["flippedEars"] = result.tube.flippedEarCount;
    out.ok = true;
  }
  catch (const Error& error)
  {
    std::string message = error.what();
    if (message.find(subject.path) == std::string::npos &&
        message.find(subject.id) == std::string::npos)
    {
      message = "'" + subject.path + "': " + message;
    }
    out.problem = message;
  }
  catch (const std::bad_alloc&)
  {
    out.problem = "'" + subject.path + "': not enough memory to prepare it";
  }
  report["seconds"] =
      round3(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  if (!cacheFolder.empty())
  {
    try
    {
      writeCache(cacheFolder, out);
    }
    catch (const std::exception& error)
    {
      // The subject is prepared all the same; only the next run cannot reuse it.
      out.report["warnings"].push_back(std::string("its cache entry could not be written (") +
                                       error.what() + "): it is prepared again on every run");
    }
  }
  return out;
}

TriangleMesh inputCoordinates(const PreparedSubject& subject)
{
  return subject.mirrored ? mirrored(subject.mesh) : subject.mesh;
}

} // namespace tubular::ssm
