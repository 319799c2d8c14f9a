#pragma once

#include "Mesh/TriangleTree.h"
#include "Unfolding/Centreline.h"
#include "Unfolding/FlatMesh.h"

#include <Eigen/Core>

#include <array>

#include <memory>
#include <optional>
#include <vector>

namespace tubular
{

/// Where the flat plane lies in an image of the flat view. Pixels count from the top-left
/// corner; the plane's x (the angle, for a single rectangle) runs along the width and its y (the
/// axial coordinate) up the height, the first end at the bottom. The plane's box (lower left
/// `origin`, `size`) is scaled uniformly and centred.
struct FlatImageLayout
{
  int width = 0;
  int height = 0;
  double pixelsPerUnit = 1.0;
  /// Image coordinates (pixels from the left edge, from the bottom edge) of the box's lower left.
  double left = 0.0;
  double bottom = 0.0;
  /// The box's height in plane units (h for a single rectangle).
  double length = 0.0;
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  Eigen::Vector2d size = Eigen::Vector2d::Zero();

  /// The plane point (angle, axial for a single rectangle) at the centre of pixel (x, y).
  Eigen::Vector2d parameterOfPixel(int x, int y) const;
  /// The pixel (x, y) whose area contains the plane point (x, y).
  Eigen::Vector2i pixelOfParameter(double x, double y) const;
};

/// The layout for a flat view of length h (the 2*pi x h rectangle) in an image of width x
/// height pixels; a zero width or height is chosen from the other to fit the rectangle exactly.
/// Throws InvalidInputError when both are zero or one is negative.
FlatImageLayout layoutFlatImage(double length, int width, int height);
/// The same for a plane whose box is `extent` (lower left, upper right), e.g. several strips.
FlatImageLayout layoutFlatImage(const std::array<Eigen::Vector2d, 2>& extent, int width,
                                int height);

/// A point of the surface found from the flat view.
struct SurfaceHit
{
  int flatFace = -1;
  Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();
  /// The plane point: (angle, axial) for a single rectangle, the laid-out position for strips.
  Eigen::Vector2d parameter = Eigen::Vector2d::Zero();
  /// The strip (0 for a single rectangle) and (angle, axial) on its segment's own cylinder.
  int strip = 0;
  Eigen::Vector2d local = Eigen::Vector2d::Zero();
  Eigen::Vector3d point = Eigen::Vector3d::Zero(); // on the surface, RAS mm
  Eigen::Vector3d outwardNormal = Eigen::Vector3d::Zero();
};

/// The endoluminal view's vertical view angle (degrees; about 100 degrees across a 16:10 view),
/// and how far back along the centreline the camera stands from the spot (mm, 1.5 local radii
/// within these bounds).
constexpr double kEndoluminalViewAngle = 80.0;
constexpr double kEndoluminalBack[2] = {12.0, 45.0};

/// A camera looking at a surface point.
struct CameraPose
{
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d focalPoint = Eigen::Vector3d::Zero();
  Eigen::Vector3d viewUp = Eigen::Vector3d::UnitZ();
  double viewAngle = 60.0; // degrees
  /// True when the centreline point does not see the target and the camera stands on the
  /// target's inward normal instead.
  bool fallback = false;
};

/// Links the flat view and the surface: flat point -> surface point, its centreline point and a
/// camera; surface point -> flat point. Keeps references to the flat mesh and the normals.
class FlatNavigator
{
public:
  /// `surfaceNormals`: outward unit normals per flat vertex (see flatSurfaceNormals()).
  FlatNavigator(const FlatMesh& flat, const Centreline& centreline,
                const Eigen::MatrixX3d& surfaceNormals);
  /// For a flat mesh of several strips: one centreline per strip, each over its segment's own
  /// axial coordinate.
  FlatNavigator(const FlatMesh& flat, std::vector<Centreline> centrelines,
                const Eigen::MatrixX3d& surfaceNormals);
  ~FlatNavigator();

  /// The surface point at a plane point ((angle, axial) for a single rectangle), or nothing
  /// outside the rectangle or between strips.
  std::optional<SurfaceHit> hitAtParameter(const Eigen::Vector2d& parameter) const;
  /// The centreline point of a hit (on its strip's centreline).
  Eigen::Vector3d centrelinePoint(const SurfaceHit& hit) const;
  /// The plane point of the surface point nearest `point`.
  Eigen::Vector2d parameterOfPoint(const Eigen::Vector3d& point) const;
  /// A virtual colonoscopy camera looking at the hit: on the centreline 1.5 local radii (12 to
  /// 45 mm) back from the hit's centreline point towards the first end, nearer or ahead where a
  /// fold hides the hit (at least 10 mm from it), else at the hit's own centreline point; a
  /// wide view (kEndoluminalViewAngle). Where no centreline point sees the target, the camera
  /// moves onto the target's inward normal at the local radius (closer if needed; `fallback`).
  CameraPose cameraFor(const SurfaceHit& hit) const;
  /// Marks (sets to 1) the flat vertices a camera at `pose` sees: within `maxDistance` mm, inside
  /// its view (pose.viewAngle high, `aspect` times as wide), the wall facing it (seen from the
  /// lumen), and not hidden by the wall in between (a fold). `seen` has one entry per flat vertex.
  void markSeen(const CameraPose& pose, double aspect, double maxDistance,
                std::vector<char>& seen) const;
  /// The share of the wall's area (in 3D) of the flat vertices marked in `seen`.
  double seenShare(const std::vector<char>& seen) const;
  /// Whether the segment from `eye` to `target` reaches the target without crossing the surface.
  bool sees(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) const;

private:
  const Centreline& centrelineOf(int strip) const;

  const FlatMesh& flat_;
  std::vector<Centreline> centrelines_;
  const Eigen::MatrixX3d& normals_;
  TriangleTree surfaceTree_;
  // A uniform grid over the plane's box listing the flat faces that overlap each cell.
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero(), size_ = Eigen::Vector2d::Ones();
  int columns_ = 1, rows_ = 1;
  std::vector<std::vector<int>> cells_;
};

} // namespace tubular
