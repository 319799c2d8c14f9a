#pragma once

#include "Mesh/TriangleTree.h"
#include "Unfolding/Centreline.h"
#include "Unfolding/FlatMesh.h"

#include <Eigen/Core>

#include <memory>
#include <optional>
#include <vector>

namespace tubular
{

/// Where the 2*pi x h rectangle lies in an image of the flat view. Pixels count from the
/// top-left corner; the angle runs along the width and the axial coordinate up the height, the
/// first end at the bottom. The rectangle is scaled uniformly and centred.
struct FlatImageLayout
{
  int width = 0;
  int height = 0;
  double pixelsPerUnit = 1.0;
  /// Image coordinates (pixels from the left edge, from the bottom edge) of angle 0, axial 0.
  double left = 0.0;
  double bottom = 0.0;
  double length = 0.0;

  /// (angle, axial) at the centre of pixel (x, y).
  Eigen::Vector2d parameterOfPixel(int x, int y) const;
  /// The pixel (x, y) whose area contains (angle, axial).
  Eigen::Vector2i pixelOfParameter(double angle, double axial) const;
};

/// The layout for a flat view of length h in an image of width x height pixels; a zero width
/// or height is chosen from the other to fit the rectangle exactly. Throws InvalidInputError
/// when both are zero or one is negative.
FlatImageLayout layoutFlatImage(double length, int width, int height);

/// A point of the surface found from the flat view.
struct SurfaceHit
{
  int flatFace = -1;
  Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();
  Eigen::Vector2d parameter = Eigen::Vector2d::Zero(); // (angle, axial)
  Eigen::Vector3d point = Eigen::Vector3d::Zero();     // on the surface, RAS mm
  Eigen::Vector3d outwardNormal = Eigen::Vector3d::Zero();
};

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
/// camera; surface point -> flat point. Keeps references to its arguments.
class FlatNavigator
{
public:
  /// `surfaceNormals`: outward unit normals per flat vertex (see flatSurfaceNormals()).
  FlatNavigator(const FlatMesh& flat, const Centreline& centreline,
                const Eigen::MatrixX3d& surfaceNormals);
  ~FlatNavigator();

  /// The surface point at (angle, axial), or nothing outside the rectangle.
  std::optional<SurfaceHit> hitAtParameter(const Eigen::Vector2d& parameter) const;
  /// (angle, axial) of the surface point nearest `point`.
  Eigen::Vector2d parameterOfPoint(const Eigen::Vector3d& point) const;
  /// A camera at the centreline point c(t) of the hit looking at it, view up along the
  /// centreline (towards the second end). Where the centreline point does not see the target,
  /// the camera moves onto the target's inward normal at the local radius (closer if needed).
  CameraPose cameraFor(const SurfaceHit& hit) const;
  /// Whether the segment from `eye` to `target` reaches the target without crossing the surface.
  bool sees(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) const;

private:
  const FlatMesh& flat_;
  const Centreline& centreline_;
  const Eigen::MatrixX3d& normals_;
  TriangleTree surfaceTree_;
  // A uniform grid over the rectangle listing the flat faces that overlap each cell.
  int columns_ = 1, rows_ = 1;
  std::vector<std::vector<int>> cells_;
};

} // namespace tubular
