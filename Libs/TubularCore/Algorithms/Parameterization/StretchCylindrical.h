#pragma once

#include "Core/Progress.h"
#include "Mesh/TriangleMesh.h"
#include "Mesh/TubeOrientation.h"
#include "Parameterization/CylindricalMap.h"

namespace tubular
{

struct StretchOptions
{
  /// A full sweep over all vertices runs whenever the vertex count has grown by this factor.
  double growthFactor = 1.1;
  /// Sweeps repeat until the relative improvement of the total stretch drops below this.
  double tolerance = 1e-3;
  /// Upper bound on the sweeps run at one level.
  int maximumSweepsPerLevel = 30;
  /// Iterations of a global quasi-Newton pass over all vertices after the last level.
  int globalIterations = 0;
  /// Up to this many vertices, every sweep is followed by a global quasi-Newton pass of
  /// `globalLevelIterations` iterations (cheap at coarse levels, where it moves whole regions
  /// that vertex-by-vertex sweeps move only slowly).
  int globalLevelVertices = 4000;
  int globalLevelIterations = 50;
  ProgressCallback progress;
};

/// What a stretch run did and how long each stage took.
struct StretchStatistics
{
  double hierarchySeconds = 0.0;
  double embeddingSeconds = 0.0; // vertex splits and sweeps, length optimization excluded
  double lengthSeconds = 0.0;    // Brent's method on the stored Jacobians
  int sweeps = 0;
  int baseVerticesFirstEnd = 0;
  int baseVerticesSecondEnd = 0;
  int unorderedCollapses = 0;
  int emptyKernels = 0; // splits placed next to their parent because the kernel was empty
};

/// The stretch-minimizing map onto the cylinder of optimal length (§2.5, Algorithm 1): a
/// progressive mesh down to six vertices; a trivial embedding of the base mesh; each vertex
/// split placed at the centre of the kernel of its one-ring and moved to its optimum of the
/// symmetric stretch (Eq. 2.21, singular values scaled by sqrt(2*pi*h / A_M)) without leaving
/// the kernel, so no triangle ever flips (boundary vertices move only along their circle);
/// full sweeps when the vertex count has grown by `growthFactor`, in the order of each
/// vertex's last improvement, until the improvement drops below `tolerance`; after each sweep
/// h is optimized by Brent's method on the stored Jacobians. The angle is periodic throughout;
/// the surface is never cut. Requires a prepared tube (see prepareTube). Throws TopologyError
/// when the surface cannot be simplified to a base mesh.
CylindricalMap stretchCylindricalMap(const TriangleMesh& mesh, const TubeEnds& ends,
                                     const StretchOptions& options = {},
                                     StretchStatistics* statistics = nullptr);

} // namespace tubular
