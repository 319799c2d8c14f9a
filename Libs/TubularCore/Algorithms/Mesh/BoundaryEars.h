#pragma once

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

/// Faces whose three corners lie on one boundary loop.
std::vector<int> findBoundaryEars(const TriangleMesh& mesh);

} // namespace tubular
