#pragma once

#include "Mesh/TriangleMesh.h"

namespace tubular
{

/// Reduces a manifold surface towards `targetFaces` triangles by half-edge collapses ordered by
/// quadric error (vertices keep their positions, so the surface does not shrink). A collapse is
/// refused when it would change the topology, turn a face's normal by more than 45 degrees, or
/// leave a triangle more than 8 times as long as it is high, so the result stays fit for
/// parameterization. Returns the input unchanged when it has no more than `targetFaces`
/// triangles. Throws TopologyError when the surface is not a manifold.
TriangleMesh decimateMesh(const TriangleMesh& mesh, int targetFaces);

} // namespace tubular
