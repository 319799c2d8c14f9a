#include "Segmentation/SurfaceRepair.h"

#include "Core/Errors.h"
#include "IO/MeshConversion.h"
#include "IO/ReportText.h"
#include "Mesh/Decimation.h"
#include "Mesh/Handles.h"
#include "Mesh/MeshConnectivity.h"
#include "Mesh/MeshGeometry.h"
#include "Mesh/SurfaceOpening.h"
#include "Mesh/TriangleTree.h"
#include "Mesh/Voxelization.h"
#include "Scene/ArrayNames.h"
#include "Scene/ParameterValues.h"
#include "Segmentation/SegmentationPipeline.h"

#include <vtkFieldData.h>
#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

namespace tubular
{

namespace
{

// Loops of up to this many edges are left where sheets touch; longer ones are openings.
constexpr int kTouchingLoopEdges = 3;
// Each handle cut costs some fifty shortest-path trees of the whole surface: more handles than
// this (a sponge, not a tube with a few touching folds) go to the voxel repair.
constexpr int kMostHandlesToCut = 16;

std::string plural(int n, const char* one, const char* many)
{
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

std::string pointText(const Eigen::Vector3d& p)
{
  std::ostringstream out;
  out << std::fixed << std::setprecision(1) << "(" << p.x() << ", " << p.y() << ", " << p.z()
      << ")";
  return out.str();
}

int openingCount(const TopologyReport& t)
{
  return static_cast<int>(std::count_if(t.boundaryLoopSizes.begin(), t.boundaryLoopSizes.end(),
                                        [](int size) { return size > kTouchingLoopEdges; }));
}

// The surface with every boundary loop closed by a fan around its centroid (its faces after
// the input's); `capOf` (#F of the result) is -1 for an input face, the opening index (0, 1)
// for a cap of a loop of more than three edges and -2 for the cap of a small loop.
TriangleMesh cappedSurface(const TriangleMesh& mesh, std::vector<int>& capOf)
{
  const MeshConnectivity c = buildConnectivity(mesh);
  const auto loops = boundaryLoops(mesh, c);
  int vertices = mesh.vertexCount(), faces = mesh.faceCount();
  for (const auto& loop : loops)
  {
    vertices += 1;
    faces += static_cast<int>(loop.size());
  }
  TriangleMesh capped;
  capped.V.resize(vertices, 3);
  capped.F.resize(faces, 3);
  capped.V.topRows(mesh.vertexCount()) = mesh.V;
  capped.F.topRows(mesh.faceCount()) = mesh.F;
  capOf.assign(faces, -1);
  int v = mesh.vertexCount(), f = mesh.faceCount(), opening = 0;
  for (const auto& loop : loops)
  {
    const int id = static_cast<int>(loop.size()) > kTouchingLoopEdges ? opening++ : -2;
    capped.V.row(v) = loopCentroid(mesh, loop).transpose();
    for (size_t i = 0; i < loop.size(); ++i)
    {
      // The loop runs along its edges as their faces do: the cap runs against it.
      capped.F.row(f) << loop[(i + 1) % loop.size()], loop[i], v;
      capOf[f++] = id;
    }
    ++v;
  }
  return capped;
}

std::vector<HandleLoop> handlesOf(const TriangleMesh& mesh)
{
  std::vector<int> capOf;
  const TriangleMesh capped = cappedSurface(mesh, capOf);
  const TopologyReport t = analyzeTopology(capped);
  if (!t.isCleanManifold() || !t.isClosed() || t.genus <= 0)
  {
    return {};
  }
  if (t.genus > kMostHandlesToCut)
  {
    return findHandleLoops(capped);
  }
  // The loops a cut would take (around each handle's narrowest place) say best where it is.
  try
  {
    std::vector<char> avoid(capped.vertexCount(), 0);
    std::fill(avoid.begin() + mesh.vertexCount(), avoid.end(), 1);
    return cutHandles(capped, avoid).cuts;
  }
  catch (const TopologyError&)
  {
    return findHandleLoops(capped);
  }
}

std::string handlePhrase(const std::vector<HandleLoop>& handles)
{
  std::ostringstream out;
  for (size_t h = 0; h < handles.size(); ++h)
  {
    out << (h ? "; " : "") << "near " << pointText(handles[h].location) << " RAS (a loop of "
        << std::fixed << std::setprecision(1) << handles[h].length << " mm around it)";
  }
  return out.str();
}

double seconds(std::chrono::steady_clock::time_point since)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// The voxel repair: the capped surface's inside voxelized, extracted again, decimated, and the
// ends opened again.
TriangleMesh voxelRepair(const TriangleMesh& mesh, const TriangleMesh& capped,
                         const std::vector<int>& capOf, int openings,
                         const SurfaceRepairOptions& options, SurfaceRepairReport& report,
                         const ProgressRange& range)
{
  const Eigen::Vector3d extent = mesh.V.colwise().maxCoeff() - mesh.V.colwise().minCoeff();
  const double spacing =
      options.resolution > 0.0 ? options.resolution : std::min(0.5, extent.minCoeff() / 10.0);
  const VoxelGrid grid = voxelizeClosedSurface(capped, spacing);
  vtkNew<vtkImageData> image;
  image->SetDimensions(grid.size[0], grid.size[1], grid.size[2]);
  vtkNew<vtkUnsignedCharArray> values;
  values->SetNumberOfTuples(static_cast<vtkIdType>(grid.inside.size()));
  std::copy(grid.inside.begin(), grid.inside.end(), values->GetPointer(0));
  image->GetPointData()->SetScalars(values);
  vtkNew<vtkMatrix4x4> ijkToRas;
  for (int d = 0; d < 3; ++d)
  {
    ijkToRas->SetElement(d, d, grid.spacing);
    ijkToRas->SetElement(d, 3, grid.origin(d));
  }
  range.report(0.3, "repair: extracting the surface again");
  SegmentationSettings settings = labelMapSettings({1});
  settings.closingIterations = 1;
  settings.fillCavities = true;
  const SegmentationResult result = segmentImage(image, ijkToRas, settings);
  TriangleMesh out = toTriangleMesh(trianglesOnly(result.surface));
  report.verticesExtracted = out.vertexCount();
  if (options.decimate && out.faceCount() > capped.faceCount())
  {
    range.report(0.6, "repair: decimating");
    out = decimateMesh(out, capped.faceCount());
  }
  if (openings == 2)
  {
    range.report(0.85, "repair: opening the ends again");
    // The faces that stand for a cap of an opening go; what is left is the tube.
    const TriangleTree cappedTree(capped.V, capped.F);
    std::vector<char> keep(out.faceCount(), 1);
    for (int f = 0; f < out.faceCount(); ++f)
    {
      const Eigen::Vector3d centre =
          (out.V.row(out.F(f, 0)) + out.V.row(out.F(f, 1)) + out.V.row(out.F(f, 2))) / 3.0;
      const int nearest = cappedTree.closestPoint(centre).face;
      keep[f] = !(nearest >= 0 && capOf[nearest] >= 0);
    }
    const MeshConnectivity c = buildConnectivity(out);
    out = keepOneSheet(out, c, std::move(keep)).mesh;
    const TopologyReport opened = analyzeTopology(out);
    if (opened.boundaryLoopSizes.size() != 2)
    {
      throw TopologyError("the repaired surface could not be opened again where the input's two "
                          "ends were (" +
                          plural(static_cast<int>(opened.boundaryLoopSizes.size()), "boundary loop",
                                 "boundary loops") +
                          " instead of 2)");
    }
    report.reopened = true;
  }

  report.method = "voxel";
  report.voxelSize = spacing;
  return out;
}

} // namespace

std::string SurfaceRepairReport::defectAndPlace() const
{
  std::ostringstream out;
  out << defect;
  if (!handles.empty())
  {
    out << " (handle" << (handles.size() == 1 ? " near " : "s near ");
    for (size_t h = 0; h < handles.size(); ++h)
    {
      out << (h ? ", " : "") << pointText(handles[h]);
    }
    out << " RAS)";
  }
  return out.str();
}

std::string SurfaceRepairReport::summary() const
{
  std::ostringstream out;
  out << "repaired " << defectAndPlace() << std::fixed << std::setprecision(2) << ": ";
  if (method == "cut")
  {
    out << (cutLengths.size() == 1 ? "the handle was" : "each handle was")
        << " cut along the shortest loop found around it (";
    for (size_t i = 0; i < cutLengths.size(); ++i)
    {
      out << (i ? ", " : "") << std::setprecision(1) << cutLengths[i];
    }
    out << std::setprecision(2) << " mm) and closed on both sides, the rest left as it was";
  }
  else
  {
    out << "voxelized at " << voxelSize << " mm and extracted again"
        << (reopened ? ", opened again at its two ends" : "");
  }
  out << "; the repaired surface lies " << meanDistance << " mm (mean) and " << maxDistance
      << " mm (largest) from the input, the input " << inputToRepairedMeanDistance << " and "
      << inputToRepairedMaxDistance << " mm from it";
  return out.str();
}

std::string repairableDefect(const TopologyReport& t)
{
  if (t.faceCount == 0 || t.nonFiniteVertexCount > 0)
  {
    return "";
  }
  const int openings = openingCount(t);
  if (openings != 0 && openings != 2)
  {
    return "";
  }
  std::vector<std::string> parts;
  if (t.genus > 0)
  {
    parts.push_back("genus " + std::to_string(t.genus) + " (" +
                    plural(t.genus, "handle", "handles") + ")");
  }
  if (t.nonManifoldEdgeCount > 0)
  {
    parts.push_back(plural(t.nonManifoldEdgeCount, "non-manifold edge", "non-manifold edges"));
  }
  if (t.nonManifoldVertexCount > 0)
  {
    parts.push_back(
        plural(t.nonManifoldVertexCount, "non-manifold vertex", "non-manifold vertices"));
  }
  if (t.componentCount > 1)
  {
    parts.push_back(plural(t.componentCount, "separate component", "separate components"));
  }
  if (!t.orientable)
  {
    parts.push_back("not orientable");
  }
  std::string text;
  for (const std::string& part : parts)
  {
    text += (text.empty() ? "" : ", ") + part;
  }
  return text;
}

std::string handleLocations(const TriangleMesh& mesh)
{
  return handlePhrase(handlesOf(mesh));
}

TriangleMesh repairSurface(const TriangleMesh& mesh, const SurfaceRepairOptions& options,
                           SurfaceRepairReport& report, const ProgressCallback& progress)
{
  const auto start = std::chrono::steady_clock::now();
  const ProgressRange range(progress, 0.0, 1.0);
  const TopologyReport topology = analyzeTopology(mesh);
  if (report.defect.empty())
  {
    report.defect = repairableDefect(topology);
  }
  const int openings = openingCount(topology);
  if (openings != 0 && openings != 2)
  {
    throw TopologyError("the repair takes a closed surface or a tube (two boundary loops), not " +
                        plural(openings, "boundary loop", "boundary loops"));
  }
  range.report(0.0, "repair: capping the ends");
  std::vector<int> capOf;
  const TriangleMesh capped = cappedSurface(mesh, capOf);
  report.handles.clear();
  using Method = SurfaceRepairOptions::Method;
  TriangleMesh out;
  bool done = false;
  std::string cutProblem;
  const TopologyReport cappedTopology = analyzeTopology(capped);
  const bool cuttable =
      cappedTopology.isCleanManifold() && cappedTopology.isClosed() && cappedTopology.genus > 0 &&
      (options.method == Method::Cut || cappedTopology.genus <= kMostHandlesToCut);
  if (options.method != Method::Voxel && cuttable)
  {
    range.report(0.1, "repair: cutting the handles");
    try
    {
      // The caps' centres stay off the loops: a loop through a cap would cut the tube's end.
      std::vector<char> avoid(capped.vertexCount(), 0);
      std::fill(avoid.begin() + mesh.vertexCount(), avoid.end(), 1);
      const HandleCut cut = cutHandles(capped, avoid);
      report.handles.clear();
      report.cutLengths.clear();
      for (const HandleLoop& loop : cut.cuts)
      {
        report.handles.push_back(loop.location);
        report.cutLengths.push_back(loop.length);
      }
      // The caps of the ends go again (the small loops' caps stay: they close what touched).
      std::vector<char> keep(cut.mesh.faceCount(), 1);
      for (int f = 0; f < cut.mesh.faceCount(); ++f)
      {
        const int source = cut.sourceFace[f];
        keep[f] = !(source >= mesh.faceCount() && capOf[source] >= 0);
      }
      out = extractFaces(cut.mesh, keep).mesh;
      report.method = "cut";
      report.reopened = openings == 2;
      report.voxelSize = 0.0;
      report.verticesExtracted = 0;
      done = true;
    }
    catch (const TopologyError& error)
    {
      cutProblem = error.what();
      if (options.method == Method::Cut)
      {
        throw;
      }
    }
  }
  if (!done)
  {
    if (!cutProblem.empty())
    {
      report.warnings.push_back("the handles could not be cut (" + cutProblem +
                                "); the surface was voxelized instead");
    }
    if (cappedTopology.isCleanManifold() && cappedTopology.isClosed() && cappedTopology.genus > 0)
    {
      for (const HandleLoop& loop : findHandleLoops(capped))
      {
        report.handles.push_back(loop.location);
      }
    }
    out = voxelRepair(mesh, capped, capOf, openings, options, report, range);
  }
  report.vertices = out.vertexCount();

  range.report(0.9, "repair: measuring");
  // Both ways: a part of the input that the repair dropped (the re-extraction keeps one
  // component) lies far from the repaired surface, however close that lies to the input.
  const TriangleTree tree(mesh.V, mesh.F);
  double sum = 0.0, largest = 0.0;
  for (int v = 0; v < out.vertexCount(); ++v)
  {
    const double d = tree.closestPoint(out.V.row(v).transpose()).distance;
    sum += d;
    largest = std::max(largest, d);
  }
  const TriangleTree repairedTree(out.V, out.F);
  const std::vector<int> component = vertexComponents(mesh);
  const int components =
      component.empty() ? 0 : 1 + *std::max_element(component.begin(), component.end());
  std::vector<double> componentNearest(components, std::numeric_limits<double>::infinity());
  std::vector<int> componentVertices(components, 0);
  double back = 0.0, backLargest = 0.0;
  int counted = 0;
  for (int v = 0; v < mesh.vertexCount(); ++v)
  {
    if (component[v] < 0)
    {
      continue;
    }
    const double d = repairedTree.closestPoint(mesh.V.row(v).transpose()).distance;
    back += d;
    ++counted;
    backLargest = std::max(backLargest, d);
    componentNearest[component[v]] = std::min(componentNearest[component[v]], d);
    ++componentVertices[component[v]];
  }
  // A component none of whose vertices comes within a few voxels of the repaired surface is
  // not in it (the closing and the voxel grid move a surface by about one voxel).
  const double far = std::max(2.0, 4.0 * report.voxelSize);
  int dropped = 0, droppedVertices = 0;
  double nearestDropped = std::numeric_limits<double>::infinity();
  for (int c = 0; c < components; ++c)
  {
    if (componentNearest[c] > far)
    {
      ++dropped;
      droppedVertices += componentVertices[c];
      nearestDropped = std::min(nearestDropped, componentNearest[c]);
    }
  }
  report.repaired = true;
  report.meanDistance = sum / std::max(1, out.vertexCount());
  report.maxDistance = largest;
  report.inputToRepairedMeanDistance = back / std::max(1, counted);
  report.inputToRepairedMaxDistance = backLargest;
  report.inputComponents = components;
  report.droppedComponents = dropped;
  report.vertices = out.vertexCount();
  if (dropped > 0)
  {
    report.warnings.push_back("the repair kept one surface and dropped " + std::to_string(dropped) +
                              " of its " + std::to_string(components) + " components (" +
                              std::to_string(droppedVertices) + " vertices, the nearest " +
                              fixedNumber(nearestDropped, 1) +
                              " mm from the repaired surface): that part is not in the result");
  }
  report.seconds = seconds(start);
  range.report(1.0, "repair: done");
  return out;
}

TubeParameterization parameterizeRepairedTube(const TriangleMesh& input,
                                              const TubeParameterizationOptions& options,
                                              const TubeRepairOptions& repair,
                                              SurfaceRepairReport& report)
{
  report = SurfaceRepairReport{};
  if (input.faceCount() == 0)
  {
    return parameterizeTube(input, options); // refuses it with the usual message
  }
  const TopologyReport topology = analyzeTopology(input);
  const std::string defect = repairableDefect(topology);
  if (defect.empty())
  {
    return parameterizeTube(input, options);
  }
  report.defect = defect;
  if (!repair.enabled)
  {
    std::string message;
    for (const std::string& problem : tubeProblems(topology))
    {
      // A closed surface asked to be opened is not a problem in itself.
      if (!(options.preparation.openClosedSurface && problem.rfind("closed surface", 0) == 0))
      {
        message += (message.empty() ? "" : "; ") + problem;
      }
    }
    const std::string where = handleLocations(input);
    if (!where.empty())
    {
      message += "; handles " + where;
    }
    throw TopologyError(message + "; the repair is off (noRepair): with it on, each handle is cut "
                                  "where it is narrowest and closed (touching sheets are "
                                  "voxelized), which mends this");
  }
  const int n = input.vertexCount();
  for (const ParameterPin& pin : options.pins)
  {
    if (pin.vertex < 0 || pin.vertex >= n)
    {
      throw InvalidInputError("pinned vertex " + std::to_string(pin.vertex) +
                              " is not a vertex of the input (it has " + std::to_string(n) + ")");
    }
  }
  if (options.seamStartVertex >= n)
  {
    throw InvalidInputError("seam start vertex " + std::to_string(options.seamStartVertex) +
                            " is not a vertex of the input (it has " + std::to_string(n) + ")");
  }
  ProgressCallback repairProgress;
  if (options.progress)
  {
    repairProgress = [&options](double fraction, const std::string& stage)
    { options.progress(0.3 * fraction, stage); };
  }
  const TriangleMesh repaired =
      repairSurface(input, repair.surface, report, std::move(repairProgress));

  // The repaired surface has vertices of its own: each stands for the input vertex nearest it.
  const TriangleTree tree(input.V, input.F);
  std::vector<int> nearestVertex(repaired.vertexCount());
  for (int v = 0; v < repaired.vertexCount(); ++v)
  {
    const TriangleTree::ClosestPoint p = tree.closestPoint(repaired.V.row(v).transpose());
    int corner = 0;
    p.barycentric.maxCoeff(&corner);
    nearestVertex[v] = input.F(p.face, corner);
  }
  std::vector<int> nearestFace(repaired.faceCount());
  for (int f = 0; f < repaired.faceCount(); ++f)
  {
    const Eigen::Vector3d centre =
        (repaired.V.row(repaired.F(f, 0)) + repaired.V.row(repaired.F(f, 1)) +
         repaired.V.row(repaired.F(f, 2))) /
        3.0;
    nearestFace[f] = tree.closestPoint(centre).face;
  }
  TubeParameterizationOptions moved = options;
  const auto nearestRepaired = [&repaired](const Eigen::Vector3d& p)
  {
    Eigen::Index best = 0;
    (repaired.V.rowwise() - p.transpose()).rowwise().squaredNorm().minCoeff(&best);
    return static_cast<int>(best);
  };
  for (ParameterPin& pin : moved.pins)
  {
    pin.vertex = nearestRepaired(input.V.row(pin.vertex).transpose());
  }
  if (moved.seamStartVertex >= 0)
  {
    moved.seamStartVertex = nearestRepaired(input.V.row(moved.seamStartVertex).transpose());
  }
  if (options.progress)
  {
    moved.progress = [&options](double fraction, const std::string& stage)
    { options.progress(0.3 + 0.7 * fraction, stage); };
  }
  TubeParameterization result;
  try
  {
    result = parameterizeTube(repaired, moved);
  }
  catch (const TopologyError& error)
  {
    const std::string where = handleLocations(repaired);
    throw TopologyError(
        std::string("still not a tube after the repair (") +
        (report.method == "cut" ? std::string("handles cut")
                                : "voxelized at " + fixedNumber(report.voxelSize, 2) + " mm") +
        "): " + error.what() + (where.empty() ? std::string() : "; handles " + where));
  }
  for (int& v : result.tube.inputVertex)
  {
    v = nearestVertex[v];
  }
  for (int& f : result.tube.inputFace)
  {
    f = nearestFace[f];
  }
  return result;
}

TubeRepairOptions tubeRepairOptions(const char* repair, const char* voxelSize)
{
  TubeRepairOptions options;
  options.enabled = !(repair && *repair) || parseBoolean(repair);
  const auto size = parseNumbers(voxelSize, "RepairVoxelSize", 1);
  if (!size.empty())
  {
    if (!(size[0] >= 0.0 && size[0] <= 10.0))
    {
      throw InvalidInputError(
          "the repair voxel size must lie between 0 (automatic) and 10 mm, not " +
          fixedNumber(size[0], 3));
    }
    options.surface.resolution = size[0];
  }
  return options;
}

void recordRepair(vtkPolyData* model, const SurfaceRepairReport& report)
{
  if (!model || !report.repaired)
  {
    return;
  }
  vtkNew<vtkStringArray> text;
  text->SetName(arrays::SurfaceRepair);
  text->InsertNextValue(report.summary());
  model->GetFieldData()->AddArray(text);
}

} // namespace tubular
