#pragma once

#include "Mesh/TriangleMesh.h"

#include <Eigen/Core>

#include <vector>

namespace tubular
{

/// A bounding-volume hierarchy over the faces of a mesh, for segment tests and closest points.
class TriangleTree
{
public:
  /// Keeps references to V and F: they must outlive the tree.
  TriangleTree(const Vertices& V, const Faces& F);

  /// Whether the segment from `from` to `to` crosses a face (end points excluded).
  bool segmentHits(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const;

  struct ClosestPoint
  {
    int face = -1;
    Eigen::Vector3d point = Eigen::Vector3d::Zero();
    Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();
    double distance = 0.0;
  };
  /// The point of the mesh nearest `p`.
  ClosestPoint closestPoint(const Eigen::Vector3d& p) const;

private:
  struct Node
  {
    Eigen::Vector3d low, high;
    int left = -1, right = -1; // children, or -1 for a leaf
    int begin = 0, end = 0;    // faces order_[begin, end) of a leaf
  };
  int build(int begin, int end);

  const Vertices& V_;
  const Faces& F_;
  std::vector<int> order_;
  std::vector<Node> nodes_;
  std::vector<Eigen::Vector3d> centroids_;
};

/// Whether the segment from p to q crosses triangle (a, b, c), end points excluded
/// (Moeller-Trumbore). `t` receives the crossing's parameter along p -> q.
bool segmentCrossesTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& q,
                            const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                            const Eigen::Vector3d& c, double* t = nullptr);

} // namespace tubular
