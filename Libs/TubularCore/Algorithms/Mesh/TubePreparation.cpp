#include "Mesh/TubePreparation.h"

#include "Core/Errors.h"
#include "Mesh/BoundaryEars.h"
#include "Mesh/MeshCleaning.h"
#include "Mesh/MeshConnectivity.h"
#include "Mesh/TubeOrientation.h"

#include <algorithm>

namespace tubular
{

namespace
{

std::string joined(const std::vector<std::string>& problems)
{
  std::string message;
  for (size_t i = 0; i < problems.size(); ++i)
  {
    message += (i ? "; " : "") + problems[i];
  }
  return message;
}

void checkWellFormed(const TriangleMesh& input)
{
  if (input.faceCount() == 0)
  {
    throw InvalidInputError("the surface has no triangles");
  }
  for (int v = 0; v < input.vertexCount(); ++v)
  {
    if (!input.V.row(v).allFinite())
    {
      throw InvalidInputError("vertex " + std::to_string(v) + " has a NaN or infinite coordinate");
    }
  }
  const int n = input.vertexCount();
  for (int f = 0; f < input.faceCount(); ++f)
  {
    for (int k = 0; k < 3; ++k)
    {
      if (input.F(f, k) < 0 || input.F(f, k) >= n)
      {
        throw InvalidInputError("triangle " + std::to_string(f) + " refers to vertex " +
                                std::to_string(input.F(f, k)) + " but there are only " +
                                std::to_string(n) + " vertices");
      }
    }
  }
}

// Takes a mesh derived from the tube's (faces cut off), keeping the map to the input.
void adopt(PreparedTube& tube, DerivedMesh derived)
{
  for (int& v : derived.sourceVertex)
  {
    v = tube.inputVertex[v];
  }
  for (int& f : derived.sourceFace)
  {
    f = tube.inputFace[f];
  }
  tube.inputFace = std::move(derived.sourceFace);
  tube.mesh = std::move(derived.mesh);
  tube.inputVertex = std::move(derived.sourceVertex);
}

} // namespace

PreparedTube prepareTube(const TriangleMesh& input, const TubePreparationOptions& options)
{
  checkWellFormed(input);
  PreparedTube tube;
  // Coincident vertices (duplicated points) make zero-area faces; merge them first.
  const DerivedMesh used = removeUnusedVertices(input);
  DerivedMesh merged = mergeDuplicateVertices(used.mesh);
  tube.mergedVertexCount = used.mesh.vertexCount() - merged.mesh.vertexCount();
  tube.droppedFaceCount = input.faceCount() - merged.mesh.faceCount();
  tube.mesh = std::move(merged.mesh);
  tube.inputFace = merged.sourceFace; // removeUnusedVertices keeps the faces in order
  tube.inputVertex.resize(merged.sourceVertex.size());
  for (size_t v = 0; v < merged.sourceVertex.size(); ++v)
  {
    tube.inputVertex[v] = used.sourceVertex[merged.sourceVertex[v]];
  }

  // One connectivity for the mesh as it is, rebuilt only when the mesh changes.
  MeshConnectivity connectivity = buildConnectivity(tube.mesh);
  TopologyReport report = analyzeTopology(tube.mesh, connectivity);
  if (report.isClosed() && report.isCleanManifold() && report.genus == 0)
  {
    if (!options.openClosedSurface)
    {
      throw TopologyError("closed surface without boundary; a tube has exactly 2 boundary "
                          "loops; ask for the surface to be opened at both ends");
    }
    OpenedSurface opened = openClosedSurface(tube.mesh, options.opening);
    for (int& v : opened.surface.sourceVertex)
    {
      v = tube.inputVertex[v];
    }
    for (int& f : opened.surface.sourceFace)
    {
      f = tube.inputFace[f];
    }
    tube.inputFace = opened.surface.sourceFace;
    tube.mesh = std::move(opened.surface.mesh);
    tube.inputVertex = std::move(opened.surface.sourceVertex);
    tube.opened = true;
    tube.opening = std::move(opened);
    connectivity = buildConnectivity(tube.mesh);
    report = analyzeTopology(tube.mesh, connectivity);
  }
  const auto problems = tubeProblems(report);
  if (!problems.empty())
  {
    if (report.isClosed() && options.openClosedSurface)
    {
      // Asked to be opened, as it should: what stops it is the rest.
      std::vector<std::string> rest(problems.begin(), problems.end());
      rest.erase(std::remove_if(rest.begin(), rest.end(),
                                [](const std::string& p)
                                { return p.rfind("closed surface", 0) == 0; }),
                 rest.end());
      throw TopologyError("the closed surface cannot be opened at both ends into a tube: " +
                          joined(rest));
    }
    throw TopologyError(joined(problems));
  }

  tube.reorientedFaceCount = orientOutward(tube.mesh, connectivity);
  bool changed = tube.reorientedFaceCount > 0;
  if (options.flipEars)
  {
    // Flip what can be flipped; cut off ear tips that cannot, then boundary fans; trimming may
    // expose new ears. All of it happens at the boundary.
    for (int round = 0; round < 8; ++round)
    {
      const EarFlipResult ears = flipBoundaryEars(tube.mesh, connectivity);
      tube.flippedEarCount += ears.flippedEdgeCount;
      tube.remainingEars = ears.remainingEars;
      if (ears.flippedEdgeCount > 0)
      {
        connectivity = buildConnectivity(tube.mesh);
        changed = true;
      }
      int trimmed = 0;
      if (!ears.remainingEars.empty())
      {
        DerivedMesh trimmedMesh = trimEarTips(tube.mesh, ears.remainingEars, trimmed);
        tube.trimmedEarCount += trimmed;
        if (trimmed > 0)
        {
          adopt(tube, std::move(trimmedMesh));
        }
      }
      if (trimmed == 0)
      {
        const std::vector<int> fanFaces = boundaryFanFaces(tube.mesh, connectivity, trimmed);
        tube.trimmedFanCount += trimmed;
        if (trimmed > 0)
        {
          std::vector<char> kept(tube.mesh.faceCount(), 1);
          for (int f : fanFaces)
          {
            kept[f] = 0;
          }
          adopt(tube, extractFaces(tube.mesh, kept));
        }
      }
      if (trimmed == 0)
      {
        break;
      }
      connectivity = buildConnectivity(tube.mesh);
      changed = true;
    }
    if (changed)
    {
      const auto left = tubeProblems(analyzeTopology(tube.mesh, connectivity));
      if (!left.empty())
      {
        throw TopologyError("after cutting off boundary ears and fans: " + joined(left));
      }
    }
  }
  tube.ends = identifyTubeEnds(tube.mesh, connectivity, options.firstEndPoint);
  tube.topology = changed ? analyzeTopology(tube.mesh, connectivity) : report;
  return tube;
}

} // namespace tubular
