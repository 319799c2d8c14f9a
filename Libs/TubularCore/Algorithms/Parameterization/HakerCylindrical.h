#pragma once

#include "Core/Progress.h"
#include "Mesh/TriangleMesh.h"
#include "Mesh/TubeOrientation.h"
#include "Parameterization/CylindricalMap.h"

namespace tubular
{

struct HakerOptions
{
  ProgressCallback progress;
};

/// The reference conformal method of Haker et al. (thesis §2.6): the axial coordinate from a
/// Dirichlet problem (0 and 1 on the ends); the surface cut along the line of steepest descent
/// of that function, traced through the faces from the second end to the first; the angle
/// from a second Dirichlet problem, 0 and 2*pi on the two sides of the cut and, along both
/// ends, the integral of the normal derivative of the axial function over the boundary faces
/// scaled to 2*pi; h = 2*pi / (flux of the axial gradient through the second end). The work is
/// done on the mesh refined along the cut; the map is returned for the input vertices.
/// Requires a prepared tube (see prepareTube). Throws SolverError when a solve or the tracing
/// fails.
CylindricalMap hakerCylindricalMap(const TriangleMesh& mesh, const TubeEnds& ends,
                                   const HakerOptions& options = {});

} // namespace tubular
