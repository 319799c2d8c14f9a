#include "Mesh/TubePreparation.h"

#include "Core/Errors.h"
#include "Mesh/BoundaryEars.h"
#include "Mesh/MeshCleaning.h"
#include "Mesh/MeshConnectivity.h"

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

  TopologyReport report = analyzeTopology(tube.mesh);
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
    report = analyzeTopology(tube.mesh);
  }
  const auto problems = tubeProblems(report);
  if (!problems.empty())
  {
    throw TopologyError(joined(problems));
  }

  tube.reorientedFaceCount = orientOutward(tube.mesh);
  if (options.flipEars)
  {
    // Flip what can be flipped; cut off ear tips that cannot, then boundary fans; trimming may
    // expose new ears.
    for (int round = 0; round < 8; ++round)
    {
      const EarFlipResult ears = flipBoundaryEars(tube.mesh);
      tube.flippedEarCount += ears.flippedEdgeCount;
      tube.remainingEars = ears.remainingEars;
      int trimmed = 0;
      DerivedMesh trimmedMesh;
      if (!ears.remainingEars.empty())
      {
        trimmedMesh = trimEarTips(tube.mesh, ears.remainingEars, trimmed);
        tube.trimmedEarCount += trimmed;
      }
      if (trimmed == 0)
      {
        trimmedMesh = trimBoundaryFans(tube.mesh, trimmed);
        tube.trimmedFanCount += trimmed;
      }
      if (trimmed == 0)
      {
        break;
      }
      for (int& v : trimmedMesh.sourceVertex)
      {
        v = tube.inputVertex[v];
      }
      for (int& f : trimmedMesh.sourceFace)
      {
        f = tube.inputFace[f];
      }
      tube.inputFace = std::move(trimmedMesh.sourceFace);
      tube.mesh = std::move(trimmedMesh.mesh);
      tube.inputVertex = std::move(trimmedMesh.sourceVertex);
    }
    const auto left = tubeProblems(analyzeTopology(tube.mesh));
    if (!left.empty())
    {
      throw TopologyError("after cutting off boundary ears and fans: " + joined(left));
    }
  }
  const MeshConnectivity connectivity = buildConnectivity(tube.mesh);
  tube.ends = identifyTubeEnds(tube.mesh, connectivity, options.firstEndPoint);
  tube.topology = analyzeTopology(tube.mesh, connectivity);
  return tube;
}

} // namespace tubular
