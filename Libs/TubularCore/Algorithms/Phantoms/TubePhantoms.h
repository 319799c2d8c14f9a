#pragma once

#include "Mesh/TriangleMesh.h"

#include <cstdint>
#include <vector>

namespace tubular::phantoms
{

/// Open cylinder of radius r around the z axis from z = 0 to z = length, `around` vertices per
/// ring and `along` rings. `staggered` twists successive rings by half a step; aligned rings
/// make a prism whose faces are planar quads (a developable surface).
TriangleMesh openCylinder(double radius, double length, int around, int along,
                          bool staggered = true);

/// Planar annulus in the z = 0 plane between radii `inner` and `outer`, with rings spaced
/// geometrically so that the triangles are close to equilateral.
TriangleMesh planarAnnulus(double inner, double outer, int around, int rings);

/// Cone frustum around the z axis with radius r0 at z = 0 and r1 at z = length.
TriangleMesh coneFrustum(double r0, double r1, double length, int around, int along);

/// Surface of revolution around the z axis with radius profile r(z) = r0 + (rMax - r0)
/// sin^2(pi z / length): it swells from r0 to rMax and back.
TriangleMesh swollenTube(double r0, double rMax, double length, int around, int along);

/// A vessel-like tube: a centreline bending through about 120 degrees out of plane, a radius
/// tapering from `radius` to 0.7 `radius` with a mild bulge, and an elliptic cross-section
/// (semi-axes ratio 1.3) that turns along the tube.
TriangleMesh curvedVessel(double radius, double length, int around, int along);

/// A polyp of the colon phantom.
struct Polyp
{
  enum class Kind
  {
    Sessile,     // a low dome on the wall
    Pedunculated // a long finger reaching into the lumen
  };
  Kind kind = Kind::Sessile;
  double position = 0.0; // along the centreline, in [0, 1]
  double angle = 0.0;    // around it, radians
  double height = 0.0;   // mm, towards the centreline
  double radius = 0.0;   // mm, of the footprint
};

struct ColonSpec
{
  /// Approximate number of vertices; the grid keeps triangles near equilateral.
  int vertexCount = 40000;
  double length = 900.0;     // mm along the centreline
  double radius = 22.0;      // mm, mean lumen radius
  double foldSpacing = 28.0; // mm between haustral folds
  double foldDepth = 0.28;   // fraction of the radius
  /// Height of the finger-like polyps (fraction of the radius) and radius of their stalk
  /// (fraction of the head's radius).
  double fingerHeight = 0.65;
  double fingerHeadRadius = 0.135;
  double stalkRatio = 0.55;
  int sessilePolyps = 4;
  int pedunculatedPolyps = 3;
  std::uint64_t seed = 7;
};

struct ColonPhantom
{
  TriangleMesh mesh;
  std::vector<Polyp> polyps;
  /// #F: 0 for the wall, k for faces of polyp k - 1.
  std::vector<int> polypLabel;
  int around = 0;
  int along = 0;
};

/// A colon-like tube: a winding centreline through the abdomen (ascending, transverse,
/// descending and sigmoid parts), haustral folds between three taeniae, and polyps of both
/// kinds at seeded positions. Deterministic for a given spec.
ColonPhantom colonPhantom(const ColonSpec& spec = {});

/// A closed, elongated, bone-like surface (genus 0), S-shaped like a clavicle with swollen
/// ends, about `length` mm long, with about `vertexCount` vertices.
TriangleMesh boneLikeSurface(double length = 150.0, int vertexCount = 20000);

} // namespace tubular::phantoms
