#pragma once

#include "Mesh/TriangleMesh.h"
#include "Parameterization/CylindricalMap.h"

#include <Eigen/Core>

#include <array>
#include <vector>

namespace tubular
{

/// One strip of a flat view that shows several side by side (the segments of a colon that
/// collapsed in places, or one long colon cut into pieces): it shows the axial range
/// [from, to] of its segment's 2*pi x length rectangle, with (angle, axial) at layout position
/// offset + scale * (angle, axial - from).
struct FlatStrip
{
  int segment = 1; // 1, 2, ... in colon order
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();
  double scale = 1.0;
  double from = 0.0, to = 0.0;
  double length = 0.0; // its segment's cylinder length h
  /// Its segment's samples in the joined centreline: first, count.
  int centrelineFirst = 0, centrelineCount = 0;

  /// The layout position of (angle, axial) of this strip's segment.
  Eigen::Vector2d place(const Eigen::Vector2d& local) const
  {
    return offset + scale * Eigen::Vector2d(local.x(), local.y() - from);
  }
  /// Whether `layout` lies on the strip's rectangle (up to `tolerance` layout units).
  bool holds(const Eigen::Vector2d& layout, double tolerance = 0.0) const;
};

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

  /// Several strips side by side: `plane` holds the laid-out positions, `local` (#V x 2) each
  /// vertex's own (angle, axial) on its segment's cylinder and `faceStrip` (#F) each face's
  /// strip. A single rectangle: all three empty (the plane position is the angle and axial).
  std::vector<FlatStrip> strips;
  Eigen::MatrixX2d local;
  std::vector<int> faceStrip;

  /// (angle, axial) of vertex v on its own cylinder.
  Eigen::Vector2d localOf(int v) const
  {
    return local.rows() ? Eigen::Vector2d(local.row(v).transpose())
                        : Eigen::Vector2d(plane.V(v, 0), plane.V(v, 1));
  }
  /// The strip of face f (0 for a single rectangle).
  int stripOf(int f) const { return faceStrip.empty() ? 0 : faceStrip[f]; }
  /// The laid-out plane's box: lower left and upper right ([0, 0] and [2*pi, h] for one
  /// rectangle).
  std::array<Eigen::Vector2d, 2> extent() const;
};

/// The strips of a flat view laid side by side, left to right in the given order, `gap` layout
/// units apart, their first ends at the bottom: each (plane, axial 0) of its own rectangle;
/// `scales` (layout units per parameter unit, one per piece) make segments of different
/// widths comparable. The pieces' per-vertex data follow (surface, normals, ...); the joined
/// mesh's `local` holds the pieces' own (angle, axial). `segments` names each piece's segment.
FlatMesh layOutStrips(const std::vector<const FlatMesh*>& pieces, const std::vector<int>& segments,
                      const std::vector<double>& scales, double gap);

/// The part of a single rectangle between two axial levels, the faces the levels cross split so
/// that no area is lost; for per-vertex data, each vertex of the part is (1 - w) of input vertex
/// `from[v][0]` and w of `from[v][1]` (the same vertex twice, w = 0, where it is copied).
struct FlatClip
{
  FlatMesh flat;
  std::vector<std::array<int, 2>> from;
  std::vector<double> weight;

  /// Per-vertex rows of the input carried to the part (normalized when `unit`).
  Eigen::MatrixX3d carry(const Eigen::MatrixX3d& perVertex, bool unit) const;
};
FlatClip clipFlatMesh(const FlatMesh& flat, double from, double to);

/// The same flat mesh turned half a turn in its plane: (angle, axial) -> (2*pi - angle, h -
/// axial), so that its second end comes first and the wall is still seen from inside.
void turnFlatMesh(FlatMesh& flat);

/// Cuts the surface along the iso-line angle = 0 (§4.2.2), from the first end to the second,
/// splitting the faces it crosses so that no area is lost or counted twice, and puts every
/// vertex at its (angle, axial) position. Requires a valid map (no flipped faces). Throws
/// InvalidInputError when the angle-0 line is not one curve from end to end (a folded map).
FlatMesh unfoldToRectangle(const TriangleMesh& mesh, const CylindricalMap& map);

/// The flat mesh's vertices scaled uniformly by sqrt(A_M / (2 pi h)), so that areas come out in
/// square millimetres on average (a non-uniform scale would undo the parameterization).
double millimetreScale(const TriangleMesh& mesh, const CylindricalMap& map);

} // namespace tubular
