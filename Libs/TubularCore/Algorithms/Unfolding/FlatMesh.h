#pragma once

#include "Mesh/TriangleMesh.h"
#include "Parameterization/CylindricalMap.h"

#include <array>
#include <vector>

namespace tubular
{

/// A parameterized tube cut open along its angle-0 line and laid out in the plane.
struct FlatMesh
{
  /// The planar mesh: vertex (angle, axial, 0), the 2*pi x h rectangle; faces counter-clockwise
  /// seen from +z. Vertices of the cut appear twice (angle 0 and angle 2*pi).
  TriangleMesh plane;
  /// #V of `plane`: where each flat vertex lies on the surface (RAS mm).
  Vertices surface;
  /// #V of `plane`: the input vertex it copies, or -1 for a point inserted on a cut edge.
  std::vector<int> surfaceVertex;
  /// #V of `plane`: the input edge (a, b) and weight w with surface point (1 - w) x_a + w x_b;
  /// (v, v) and 0 for a copied vertex. Per-vertex data of the input interpolates the same way.
  std::vector<std::array<int, 2>> surfaceEdge;
  std::vector<double> surfaceWeight;
  /// #F of `plane`: the input face it lies in (faces the cut crosses are split).
  std::vector<int> sourceFace;
  /// Length h of the rectangle.
  double length = 0.0;
};

/// Cuts the surface along the iso-line angle = 0 (§4.2.2), from the first end to the second,
/// splitting the faces it crosses so that no area is lost or counted twice, and puts every
/// vertex at its (angle, axial) position. Requires a valid map (no flipped faces). Throws
/// InvalidInputError when the angle-0 line is not one curve from end to end (a folded map).
FlatMesh unfoldToRectangle(const TriangleMesh& mesh, const CylindricalMap& map);

/// The flat mesh's vertices scaled uniformly by sqrt(A_M / (2 pi h)), so that areas come out in
/// square millimetres on average (a non-uniform scale would undo the parameterization).
double millimetreScale(const TriangleMesh& mesh, const CylindricalMap& map);

} // namespace tubular
