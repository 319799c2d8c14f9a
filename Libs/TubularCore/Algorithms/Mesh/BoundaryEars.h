#pragma once

#include "Mesh/MeshCleaning.h"
#include "Mesh/MeshConnectivity.h"
#include "Mesh/TriangleMesh.h"

#include <vector>

namespace tubular
{

struct EarFlipResult
{
  /// Number of edge flips performed.
  int flippedEdgeCount = 0;
  /// Faces that still have all three corners on one boundary loop (no legal flip was found).
  std::vector<int> remainingEars;
};

/// Removes "ears": faces whose three corners lie on one boundary loop. Such a face collapses to
/// zero area in any map that puts its boundary on a circle, so its interior edge is flipped
/// (the quad it forms with its neighbour gets the other diagonal). A flip is taken only when
/// the new diagonal is not already an edge, both new faces are non-degenerate, face the same
/// side as before, and are not ears. Requires a consistently oriented manifold; edits `mesh`
/// in place (vertices unchanged, face count unchanged).
EarFlipResult flipBoundaryEars(TriangleMesh& mesh);
/// The same with the mesh's connectivity at hand (it describes the mesh before the flips; after
/// a flip it is out of date).
EarFlipResult flipBoundaryEars(TriangleMesh& mesh, const MeshConnectivity& connectivity);

/// Removes the ears among `ears` that have two boundary edges (their tip vertex belongs to no
/// other face), so the boundary runs along their interior edge instead. Ears whose removal
/// would pinch the boundary are kept. For ears no flip can remove.
DerivedMesh trimEarTips(const TriangleMesh& mesh, const std::vector<int>& ears, int& trimmed);

/// Removes boundary fans: an interior vertex whose neighbours all lie on one boundary loop, its
/// ring closed by a single interior edge between two of them. No sequence of half-edge
/// collapses that keeps every face off a single boundary can remove such a vertex, so the
/// progressive mesh of the stretch method could never reach its base. The fan's faces (and the
/// boundary vertices inside it) are cut off, so the boundary runs along the closing edge.
/// Returns the surface without them; `trimmed` counts the fans.
DerivedMesh trimBoundaryFans(const TriangleMesh& mesh, int& trimmed);

/// Faces whose three corners lie on one boundary loop.
std::vector<int> findBoundaryEars(const TriangleMesh& mesh);
std::vector<int> findBoundaryEars(const TriangleMesh& mesh, const MeshConnectivity& connectivity);

/// The faces of the boundary fans trimBoundaryFans() cuts off (`fans` counts the fans); only
/// the faces near the boundary are looked at.
std::vector<int> boundaryFanFaces(const TriangleMesh& mesh, const MeshConnectivity& connectivity,
                                  int& fans);

} // namespace tubular
