#pragma once

// Two scans of one colon with a known correspondence, for prone-supine registration: the
// detection phantom's material colon (its teniae, irregular folds per third and polyps at
// material coordinates) placed in each scan with its own centreline, a non-uniform stretch
// along the colon, a twist about the centreline, a distension, the body turned over, its own
// mesh and its own ends.

#include "Mesh/TriangleMesh.h"
#include "Phantoms/PolypPhantoms.h"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

namespace tubular::phantoms
{

struct ColonScanPlacement
{
  int vertexCount = 60000;
  bool staggered = true;
  /// Non-uniform stretch along the colon: the local stretch runs from 1 - stretch to 1 + stretch
  /// (three waves along the colon, seeded phase).
  double stretch = 0.0;
  /// The whole length changed by this fraction.
  double lengthChange = 0.0;
  /// Twist about the centreline (radians): the wall turned by up to +-twist, varying along.
  double twist = 0.0;
  /// Distension: the radius times 1 +- distension, varying along.
  double distension = 0.0;
  /// A constant turn of the wall about its centreline (radians).
  double roll = 0.0;
  /// The body turned half a turn about its long (superior) axis: prone against supine.
  bool turnedOver = false;
  /// The centreline's control points moved by up to this many mm (seeded): the colon lying
  /// otherwise.
  double wobble = 0.0;
  /// The part of the material colon the scan holds, in [0, 1] (its ends cut elsewhere).
  double from = 0.0, to = 1.0;
  /// The scan's first end (its first ring) is the material's last.
  bool reversed = false;
  /// Stretches of the material colon collapsed in this scan (material positions [a, b] in
  /// [from, to]): the air, and so the surface, falls into segments.
  std::vector<std::array<double, 2>> collapsed;
  std::uint64_t seed = 1;
};

struct ColonScan
{
  TriangleMesh mesh; // an open tube; its first ring is the scan's first end
  /// The wall point of material coordinates (theta, s) in this scan (RAS mm); s is clamped to
  /// the part the scan holds.
  std::function<Eigen::Vector3d(double theta, double s)> point;
  /// Whether material position s lies in the scan.
  std::function<bool(double s)> holds;
  /// The material polyps' tops in this scan (RAS mm).
  std::vector<Eigen::Vector3d> polypTops;
  /// With collapsed stretches: the segments, open tubes in the scan's order (ring order), and
  /// per face of `mesh` its segment (1, 2, ...; 0 where collapsed). Without: empty.
  std::vector<TriangleMesh> segments;
  std::vector<int> faceSegment;
};

ColonScan placeColonScan(const ColonMaterial& material, const ColonScanPlacement& placement);

/// The supine and prone placements the tests, the benchmark and the phantom files share: each
/// on its own centreline (control points moved by up to 12 mm), the prone on aligned rings
/// against the supine's staggered ones, the body turned over, 8 % longer, its ends cut at 2 % and
/// 98.5 %. `wholeCase` adds the rest of what differs between two scans: stretched along by
/// +-15 %, twisted by +-35 degrees, distended by +-15 %, rolled by 120 degrees, scanned from its
/// other end.
std::pair<ColonScanPlacement, ColonScanPlacement>
supineAndPronePlacements(int supineVertices, int proneVertices, bool wholeCase);

} // namespace tubular::phantoms
