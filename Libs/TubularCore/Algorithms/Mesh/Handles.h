#pragma once

#include "Mesh/TriangleMesh.h"

#include <Eigen/Core>

#include <vector>

namespace tubular
{

/// A closed loop on a surface that cannot be shrunk to a point: it runs around or through a
/// handle.
struct HandleLoop
{
  std::vector<int> vertices; // the loop, first vertex not repeated
  double length = 0.0;       // mm
  /// The loop vertex nearest the loop's centroid: where to look for the handle.
  Eigen::Vector3d location = Eigen::Vector3d::Zero();
};

/// For a closed, connected, orientable manifold of genus g, one short non-contractible loop per
/// handle (g loops, shortest first), to tell a user where a segmentation has a handle. The loops
/// are the shortest system of loops through one vertex (a shortest-path tree from it, and a
/// spanning tree of the dual graph that leaves out the edges of the shortest loops, after
/// Erickson and Whittlesey), each cut back to its cycle beyond the shared stem; the shorter
/// half of the 2g loops is returned. Empty for genus 0. The caller checks that the surface is a
/// closed manifold.
std::vector<HandleLoop> findHandleLoops(const TriangleMesh& mesh);

} // namespace tubular
