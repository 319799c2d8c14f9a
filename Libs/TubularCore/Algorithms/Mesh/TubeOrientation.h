#pragma once

#include "Mesh/MeshConnectivity.h"
#include "Mesh/TriangleMesh.h"

#include <Eigen/Core>

#include <optional>
#include <vector>

namespace tubular
{

/// The two ends of a tube. Each loop lists its vertices in the direction of increasing angle:
/// with outward normals, that is the faces' edge direction on the first end and the reverse on
/// the second.
struct TubeEnds
{
  std::vector<int> first;  // the boundary mapped to axial coordinate 0
  std::vector<int> second; // the boundary mapped to axial coordinate h
};

/// Makes the face orientation consistent and outward: the surface, closed at each boundary by a
/// fan, encloses a positive volume. A closed surface is oriented the same way; a flat surface
/// (zero volume) keeps the orientation of its first face. Returns the number of faces whose
/// winding was reversed. Requires an orientable manifold (see analyzeTopology).
int orientOutward(TriangleMesh& mesh);
/// The same with the mesh's connectivity at hand, kept up to date.
int orientOutward(TriangleMesh& mesh, MeshConnectivity& connectivity);

/// Chooses which boundary is the first end: the one whose centroid is nearest `nearFirstEnd`
/// when given, else the one with the smaller superior (z) coordinate, ties broken by the smaller
/// right (x), then anterior (y) coordinate, then the shorter loop. Requires two boundary loops
/// and faces oriented by orientOutward(). The frame (angle direction, axial direction, outward
/// normal) is then right-handed.
TubeEnds identifyTubeEnds(const TriangleMesh& mesh, const MeshConnectivity& connectivity,
                          const std::optional<Eigen::Vector3d>& nearFirstEnd = std::nullopt);

} // namespace tubular

namespace tubular
{

/// The ends of a tube whose first end contains vertex `firstEndVertex` (used after a mesh has
/// been refined and its loops have gained vertices). Requires outward faces and two loops.
TubeEnds tubeEndsContaining(const TriangleMesh& mesh, const MeshConnectivity& connectivity,
                            int firstEndVertex);

} // namespace tubular
