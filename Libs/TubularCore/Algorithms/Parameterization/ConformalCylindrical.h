#pragma once

#include "Core/Progress.h"
#include "Mesh/TriangleMesh.h"
#include "Mesh/TubeOrientation.h"
#include "Parameterization/CylindricalMap.h"

#include <vector>

namespace tubular
{

/// A vertex held at a given place of the cylinder (a landmark).
struct ParameterPin
{
  int vertex = -1;
  double angle = 0.0; // radians; any value, taken modulo 2*pi
  double axial = 0.0; // axial coordinate, in the units of h
};

struct ConformalOptions
{
  /// Vertices held at given positions (end of §2.4.5). Without pins the rotation is fixed by
  /// putting angle 0 at the seam's first vertex.
  std::vector<ParameterPin> pins;
  /// First vertex of the seam (on the first end); -1 lets the shortest path choose. The map
  /// does not depend on the seam, up to the rotation fixed by its first vertex.
  int seamStartVertex = -1;
  ProgressCallback progress;
};

/// Conformal map onto the cylinder of optimal length (§2.4), in the well-posed form: minimize
/// the Dirichlet energy minus the image area (the conformal energy) over maps with the
/// periodic edge vectors of Eq. 2.4, axial coordinate 0 on the first end and h on the second,
/// h free. The problem separates into two Laplacian solves that share one symbolic analysis:
/// axial = h * phi with phi harmonic (0 and 1 on the ends), h = 2*pi / (phi^T L phi); the
/// angle is harmonic with the 2*pi jump across the seam and free ends. Pins add equality
/// conditions; each pinned angle takes the 2*pi branch closest to the unpinned map.
/// Requires a prepared tube (see prepareTube): outward faces, ends from identifyTubeEnds.
/// Throws InvalidInputError for a bad pin, SolverError when a factorization fails.
CylindricalMap conformalCylindricalMap(const TriangleMesh& mesh, const TubeEnds& ends,
                                       const ConformalOptions& options = {});

} // namespace tubular
