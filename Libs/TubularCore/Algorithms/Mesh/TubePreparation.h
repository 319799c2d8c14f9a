#pragma once

#include "Mesh/MeshTopology.h"
#include "Mesh/SurfaceOpening.h"
#include "Mesh/TriangleMesh.h"
#include "Mesh/TubeOrientation.h"

#include <Eigen/Core>

#include <optional>
#include <vector>

namespace tubular
{

struct TubePreparationOptions
{
  /// Open a closed genus-0 surface at two points instead of refusing it.
  bool openClosedSurface = false;
  OpeningOptions opening;
  /// A point near the end that becomes the first boundary (axial coordinate 0).
  std::optional<Eigen::Vector3d> firstEndPoint;
  /// Flip the interior edge of faces with all corners on one boundary (see flipBoundaryEars).
  bool flipEars = true;
};

/// A surface ready to be parameterized: one orientable manifold with two boundaries and genus
/// 0, faces oriented outward, no ears (unless none could be removed), ends identified.
struct PreparedTube
{
  TriangleMesh mesh;
  TubeEnds ends;
  /// #V of `mesh`: index of each vertex in the input mesh.
  std::vector<int> inputVertex;
  /// #F of `mesh`: the input face each face stands for (a flipped ear keeps its face's index).
  std::vector<int> inputFace;
  bool opened = false;
  std::optional<OpenedSurface> opening; // centres and radius, when opened (surface left empty)
  /// Vertices merged into another one at exactly the same position (their zero-area faces
  /// dropped), as some exporters leave them.
  int mergedVertexCount = 0;
  /// Faces dropped because they lost a corner to the merge (or repeated one in the input).
  int droppedFaceCount = 0;
  int reorientedFaceCount = 0;
  int flippedEarCount = 0;
  /// Ears no flip could remove, cut off the boundary instead.
  int trimmedEarCount = 0;
  /// Interior vertices whose neighbours all lay on one boundary, cut off with their faces (see
  /// trimBoundaryFans).
  int trimmedFanCount = 0;
  std::vector<int> remainingEars;
  TopologyReport topology;
};

/// Checks and prepares a tube. Throws InvalidInputError for malformed input (no faces, NaN
/// coordinates, bad indices) and TopologyError naming every topological problem, e.g.
/// "3 boundary loops (113, 72, 66 edges); a tube has exactly 2".
PreparedTube prepareTube(const TriangleMesh& input, const TubePreparationOptions& options = {});

} // namespace tubular
