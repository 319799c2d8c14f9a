#pragma once

#include "Mesh/MeshCleaning.h"
#include "Mesh/MeshConnectivity.h"
#include "Mesh/TriangleMesh.h"

#include <Eigen/Core>

#include <array>
#include <optional>
#include <vector>

namespace tubular
{

struct OpeningOptions
{
  /// Centres of the two openings (snapped to the nearest vertex). Default: the two extreme
  /// vertices along the surface's principal axis.
  std::optional<std::array<Eigen::Vector3d, 2>> centres;
  /// Geodesic radius (mm) of each removed disc. 0 chooses 1 % of the surface's extent along
  /// its principal axis, and at least two mean edge lengths.
  double radius = 0.0;
};

struct OpenedSurface
{
  /// The opened surface, with the index of each vertex in the closed input.
  DerivedMesh surface;
  /// The opening centres and radius that were used.
  std::array<Eigen::Vector3d, 2> centres;
  double radius = 0.0;
};

/// Turns a closed genus-0 surface into a tube by removing a small disc around each of two
/// points. The faces within `radius` (along edges) of each centre are removed, then faces that
/// would leave two sheets touching at a vertex, then every piece but the largest, so the result
/// is one manifold with exactly two boundary loops. Throws TopologyError when the input is not
/// a closed genus-0 manifold or the openings overlap, InvalidInputError for a bad radius.
OpenedSurface openClosedSurface(const TriangleMesh& mesh, const OpeningOptions& options = {});

/// The faces of `mesh` marked in `keep` (#F), less those that would leave two sheets touching
/// at a vertex, and less every edge-connected piece but the largest: what remains of a surface
/// after holes are cut into it is one manifold sheet. `c` is the connectivity of `mesh`.
DerivedMesh keepOneSheet(const TriangleMesh& mesh, const MeshConnectivity& c,
                         std::vector<char> keep);

} // namespace tubular
